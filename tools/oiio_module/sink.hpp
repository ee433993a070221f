// sink.hpp — the module's side of softvs_oiio_sink (abi.hpp): results and errors handed back, and
// no exception let out of a call.
#pragma once

#include <cstring>
#include <exception>
#include <new>
#include <string>

#include "tools/oiio_module/abi.hpp"

namespace softvs::oiio_module {

inline int fail(softvs_oiio_sink* sink, const char* message) {
    sink->error(sink->context, message);
    return 0;
}
inline int fail(softvs_oiio_sink* sink, const std::string& message) { return fail(sink, message.c_str()); }

// Copies `bytes` into a buffer the caller gives.
inline int deliver(softvs_oiio_sink* sink, const void* data, std::size_t bytes) {
    void* to = sink->buffer(sink->context, bytes);
    if (!to) return fail(sink, "out of memory");
    if (bytes) std::memcpy(to, data, bytes);
    return 1;
}

// Runs `body` (which returns 1 or fail(...)), turning an exception into a failure.
template <typename Body>
int guarded(softvs_oiio_sink* sink, Body body) noexcept {
    try {
        return body();
    } catch (const std::bad_alloc&) {
        return fail(sink, "out of memory");
    } catch (const std::exception& e) {
        return fail(sink, e.what());
    } catch (...) {
        return fail(sink, "an unknown error in OpenImageIO");
    }
}

}  // namespace softvs::oiio_module
