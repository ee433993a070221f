// fixed_point.hpp — the fixed-point grid that setup snaps to, and why nothing overflows.
//
// Window coordinates are snapped to 1/2^B pixel, B subpixel bits: 8 by default (D3D11 requires
// "exactly" 8), 4, 12 or 16 as a precision knob (RasterConfig). They are held in int32 and all
// edge arithmetic is exact in int64.
//
// The bound: whatever B, a fixed-point coordinate stays within |X|, |Y| <= 2^30. The guard band
// (stage2_clip.hpp) keeps clipped vertices within |x_window| <= guard_window = 2^(29-B) px, and setup
// (stage3_setup.hpp) drops any triangle with a vertex past max_window = 2^(30-B) px (a factor 2 of
// margin for the clipper's float rounding; NaN fails that test too). For B = 8 that is 2^21 and
// 2^22 px. With a pixel centre P inside the viewport (|P| <= 2^15 px <= 2^30 in fixed point for
// B <= 15; for B = 16 the image side is limited to 4096 px, so |P| <= 2^28):
//   - edge vectors:   |X1 - X0| <= 2^31
//   - edge function:  E(P) = ex*(Py - Y1) - ey*(Px - X1): each product < 2^31 * 2^30.01 = 2^61.01,
//                     so |E| < 2^62.01                                          (< 2^63: no overflow)
//   - twice the area: the same form, < 2^62.01
//   - scanline DDA numerator N = (Xa - half)*dy + (Ys - Ya)*dx < 2^61.01 + 2^61.01, its denominator
//     2^B * dy <= 2^47, its per-row step 2^B * dx <= 2^47                       (< 2^63)
// So more subpixel bits buy precision with range: the guard band is 2^13 = 8192 px at B = 16
// against 2^21 px at B = 8, and an image side must stay below half of it (check_viewport).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace softvs::fixed {

// floor(n / d) for d > 0, exact for negative n too (C++ division truncates toward zero).
constexpr std::int64_t floor_div(std::int64_t n, std::int64_t d) {
    const std::int64_t q = n / d;
    return (n % d != 0 && n < 0) ? q - 1 : q;
}
constexpr std::int64_t ceil_div(std::int64_t n, std::int64_t d) { return -floor_div(-n, d); }

// The grid of B subpixel bits. B is a runtime value: it enters only as shifts and products per
// triangle and per row (the per-pixel step is precomputed), so a constant would buy nothing.
struct Grid {
    int bits = 8;
    std::int64_t one = 256;                               // one pixel
    std::int64_t half = 128;                              // the pixel centre offset
    double guard_window = double(std::int64_t(1) << 21);  // px, see above: 2^(29 - B)
    double max_window = double(std::int64_t(1) << 22);    // px: 2 * guard_window

    static constexpr int kMinBits = 4, kMaxBits = 16;
    static constexpr bool valid_bits(int b) { return b == 4 || b == 8 || b == 12 || b == 16; }

    // Throws std::invalid_argument for anything but 4, 8, 12 or 16 bits.
    static Grid with_bits(int b) {
        if (!valid_bits(b)) throw std::invalid_argument("subpixel bits must be 4, 8, 12 or 16");
        Grid g;
        g.bits = b, g.one = std::int64_t(1) << b, g.half = g.one / 2;
        g.guard_window = double(std::int64_t(1) << (29 - b)), g.max_window = 2 * g.guard_window;
        return g;
    }

    // The first pixel index whose centre (one*p + half) is >= the fixed-point coordinate v:
    // ceil((v - half) / one) = -floor((half - v) / one), a shift since one = 2^bits (>> floors).
    constexpr std::int64_t first_centre_at_or_after(std::int64_t v) const { return -((half - v) >> bits); }

    // The guard band must be at least twice the image in each direction.
    void check_viewport(int width, int height) const {
        if (width > guard_window / 2 || height > guard_window / 2)
            throw std::invalid_argument(
                "an image side of " + std::to_string(width > height ? width : height) +
                " px is too large for " + std::to_string(bits) + " subpixel bits (at most " +
                std::to_string(std::int64_t(guard_window / 2)) + " px)");
    }
};

}  // namespace softvs::fixed
