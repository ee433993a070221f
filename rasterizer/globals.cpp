#include "globals.hpp"

#include "program.hpp"

namespace softvs {

namespace {
constexpr std::string_view kKnownGlobals[] = {
#define SOFTVS_NAME(name, value) #name,
#define SOFTVS_ARRAY_NAME(name, source, what, value) #name,
    SOFTVS_GLOBALS(SOFTVS_NAME) SOFTVS_ARRAY_GLOBALS(SOFTVS_ARRAY_NAME)
#undef SOFTVS_ARRAY_NAME
#undef SOFTVS_NAME
};
}  // namespace

bool is_known_global(std::string_view name) {
    for (std::string_view k : kKnownGlobals)
        if (k == name) return true;
    return false;
}

std::string known_global_names() {
    std::string s;
    for (std::string_view k : kKnownGlobals) s += (s.empty() ? "" : ", ") + std::string(k);
    return s;
}

std::string describe_shape(const std::vector<std::size_t>& dims) {
    if (dims.empty()) return "a number";
    std::string s;
    for (std::size_t i = 0; i + 1 < dims.size(); ++i) s += std::to_string(dims[i]) + " arrays of ";
    const std::size_t last = dims.back();
    return s + (dims.size() == 1 ? "an array of " : "") + std::to_string(last) +
           (last == 1 ? " number" : " numbers");
}

}  // namespace softvs
