// streaming.hpp — non-temporal stores, for data one thread writes and another reads.
#pragma once

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include <emmintrin.h>

namespace softvs {

// Copies t to `to` (16-byte aligned) with non-temporal stores, past the caches. With two or more
// threads, what one stage writes the next often reads on the other core: a set-up triangle is read
// by the thread that owns its band, a shaded vertex by the one that sets up its triangles. Written
// through the cache, each line would move from the writer's cache to the reader's (slow between the
// cores of different core complexes), after the writer had read it in and invalidated the reader's
// copy from the draw before. Measured: docs/performance.md. The writer calls _mm_sfence before
// another thread reads; with one thread everything is written as usual and stays in cache.
template <typename T>
void stream_to(T* to, const T& t) {
    static_assert(sizeof(T) % 16 == 0 && std::is_trivially_copyable_v<T>);
    assert(reinterpret_cast<std::uintptr_t>(to) % 16 == 0);
    const auto* from = reinterpret_cast<const __m128i*>(&t);
    auto* out = reinterpret_cast<__m128i*>(to);
    for (std::size_t i = 0; i < sizeof(T) / 16; ++i) _mm_stream_si128(out + i, _mm_loadu_si128(from + i));
}

// Whether a pass over `threads` threads streams what it writes for the next pass (above).
inline bool streams_between(std::size_t threads) { return threads > 1; }

// slot = t: streamed when `stream` and T is whole 16-byte blocks, else through the cache.
template <typename T>
void store(T& slot, const T& t, bool stream) {
    if constexpr (sizeof(T) % 16 == 0)
        if (stream) return stream_to(&slot, t);
    slot = t;
}

}  // namespace softvs
