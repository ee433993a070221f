#include "limits.hpp"

#include <charconv>
#include <cstdio>
#include <limits>

namespace softvs::scenes {

std::uint64_t saturating_mul(std::uint64_t a, std::uint64_t b) {
    std::uint64_t r;
    return __builtin_mul_overflow(a, b, &r) ? std::numeric_limits<std::uint64_t>::max() : r;
}

std::uint64_t saturating_add(std::uint64_t a, std::uint64_t b) {
    std::uint64_t r;
    return __builtin_add_overflow(a, b, &r) ? std::numeric_limits<std::uint64_t>::max() : r;
}

std::string format_bytes(std::uint64_t bytes) {
    static constexpr const char* kUnits[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    double v = double(bytes);
    int unit = 0;
    while (v >= 1024 && unit < 6) v /= 1024, ++unit;
    char text[32];
    std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.3g %s", v, kUnits[unit]);
    return text;
}

bool parse_bytes(const std::string& text, std::uint64_t& bytes) {
    std::uint64_t n = 0;
    const char* end = text.data() + text.size();
    const auto [p, ec] = std::from_chars(text.data(), end, n);
    if (ec != std::errc() || p == text.data()) return false;
    int shift = 0;
    if (p != end) {
        const std::string suffix(p, end);
        if (suffix == "k" || suffix == "K" || suffix == "KiB")
            shift = 10;
        else if (suffix == "M" || suffix == "MiB")
            shift = 20;
        else if (suffix == "G" || suffix == "GiB")
            shift = 30;
        else if (suffix == "T" || suffix == "TiB")
            shift = 40;
        else
            return false;
    }
    if (shift > 0 && n > (std::numeric_limits<std::uint64_t>::max() >> shift)) return false;
    bytes = n << shift;
    return true;
}

void MemoryBudget::charge(std::uint64_t bytes, const std::string& what) {
    used_ = saturating_add(used_, bytes);
    if (used_ > limit_)
        throw LimitError(what + ": needs about " + format_bytes(used_) +
                         " of memory in all, more than the limit of " + format_bytes(limit_) +
                         "; raise it with --max-memory");
}

}  // namespace softvs::scenes
