// fixed_point.hpp — the fixed-point grid that setup snaps to, and why nothing overflows.
//
// Window coordinates are snapped to 1/256 pixel (8 subpixel bits, as D3D11 requires "exactly"),
// held in int32, and all edge arithmetic is exact in int64.
//
// Bound, from the guard band (stage2_clip.hpp): after clipping, every vertex has
//     |x_window|, |y_window| <= kMaxWindowCoord = 2^21 px,
// and setup (stage3_setup.hpp) drops any triangle with a vertex past 2 * kMaxWindowCoord = 2^22 px
// (a factor 2 of margin for the clipper's float rounding; NaN fails that test too). So, in fixed
// point, |X|, |Y| <= 2^30, and with a pixel centre P inside the viewport (|P| <= 2^15 px = 2^23):
//   - edge vectors:   |X1 - X0| <= 2^31
//   - edge function:  E(P) = ex*(Py - Y1) - ey*(Px - X1): each product <= 2^31 * (2^30 + 2^23)
//                     < 2^61.01, so |E| < 2^62.01                                (< 2^63: no overflow)
//   - twice the area: the same form, < 2^62.01
//   - scanline DDA numerator N = (Xa - 128)*dy + (Ys - Ya)*dx < 2^61.01 + 2^61.01, its denominator
//     256*dy <= 2^39, its per-row step 256*dx <= 2^39                            (< 2^63)
// int32 holds |X| <= 2^30. A wider guard band or more subpixel bits must redo these sums.
#pragma once

#include <cstdint>

namespace softvs::fixed {

inline constexpr int kSubpixelBits = 8;
inline constexpr std::int64_t kOne = 1 << kSubpixelBits;    // one pixel, 256
inline constexpr std::int64_t kHalf = kOne / 2;             // the pixel centre offset, 128
inline constexpr double kMaxWindowCoord = double(1 << 21);  // px, see above

// floor(n / d) for d > 0, exact for negative n too (C++ division truncates toward zero).
constexpr std::int64_t floor_div(std::int64_t n, std::int64_t d) {
    const std::int64_t q = n / d;
    return (n % d != 0 && n < 0) ? q - 1 : q;
}
constexpr std::int64_t ceil_div(std::int64_t n, std::int64_t d) { return -floor_div(-n, d); }

// The first pixel index whose centre (256*p + 128) is >= the fixed-point coordinate v.
constexpr std::int64_t first_centre_at_or_after(std::int64_t v) { return ceil_div(v - kHalf, kOne); }

}  // namespace softvs::fixed
