// stage3_setup.hpp — triangle setup: divide by w, viewport, snap, cull, and the per-triangle
// constants the scanline stage needs.
//
// Conventions (written down once, here):
//   - Viewport: x_window = (x/w + 1) * width/2,  y_window = (1 - y/w) * height/2  (row 0 at the top).
//     Pixel (px, py) has its centre at (px + 0.5, py + 0.5): the D3D10+/GL convention, not D3D9's
//     integer centres (D3D9 content gets D3D9 placement with a -0.5 px viewport offset).
//   - Snapping: to 1/2^B px (B = 8 by default), round to nearest even (fixed_point.hpp). Culling and
//   interpolation
//     both use the snapped positions, as D3D11 §15.16 requires.
//   - Winding is as the viewer sees the image. In y-down window coordinates, twice the signed area
//     area2 = (X1-X0)(Y2-Y0) - (X2-X0)(Y1-Y0) is > 0 for a clockwise triangle.
//   - Depth is z/w, interpolated linearly in screen space (D3D). Varyings are interpolated from the
//     exact integer edge functions: perspective-correct by default, by screen distance if
//     noperspective, from vertex 0 (the provoking vertex) if flat.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "fixed_point.hpp"
#include "raster_config.hpp"
#include "rounding.hpp"
#include "stage2_clip.hpp"

namespace softvs {

// Which on-screen winding is discarded, as D3D9's D3DRS_CULLMODE names it: D3DCULL_CCW (the D3D9
// default, for left-handed content with clockwise front faces) culls counter-clockwise triangles.
enum class CullMode { none, clockwise, counter_clockwise };

// The front/back flip for mirrored objects: a world matrix with det < 0 reverses every triangle's
// on-screen winding, so the same faces stay front only if the cull winding flips too (glTF rule).
inline CullMode mirrored(CullMode c) {
    return c == CullMode::clockwise           ? CullMode::counter_clockwise
           : c == CullMode::counter_clockwise ? CullMode::clockwise
                                              : CullMode::none;
}

struct Viewport {
    int width, height;
    double sample_dx = 0,
           sample_dy = 0;  // where pixels are sampled, relative to their centres (supersampling)
};

// Everything the scanline stage needs about one triangle, oriented so that area2 > 0. Positions
// are snapped fixed point (exact int64 edge arithmetic) unless the float-edges knob is on
// (kFloatEdges: float window positions, float edge functions; see RasterConfig).
template <std::size_t V, bool kFloatEdges = false>  // V = number of varying floats
struct SetupTriangle {
    using Coord = std::conditional_t<kFloatEdges, float, std::int32_t>;  // 1/2^B px, or px in float
    using Area = std::conditional_t<kFloatEdges, float, std::int64_t>;
    Coord X[3], Y[3];                 // window positions
    Area area2;                       // > 0
    std::int32_t row_begin, row_end;  // pixel rows [begin, end) whose centres can be covered, clamped
    float inv_area2;                  // 1 / area2, for screen-linear weights
    float kw[3];                      // perspective weights: w_min / w_i, in (0, 1]
    // Depth and varyings as vertex 0's value plus differences to vertices 1 and 2: interpolating
    // v0 + l1 (v1 - v0) + l2 (v2 - v0) reproduces a constant exactly (l0 v0 + l1 v1 + l2 v2 would
    // not: the weights' rounding makes 1 into 0.99999994), and vertex 0 is also the flat value.
    float z0, dz1, dz2;
    std::array<float, V> a0, da1, da2;
};

enum class SetupResult { drawn, culled, outside };

// Sets up the triangle (a, b, c) of clip vertices. Returns `culled` for back faces and zero area,
// `outside` for non-finite or out-of-range positions (impossible after clipping unless the program
// wrote NaN/Inf), and `drawn` with `t` filled.
template <RasterConfig C, std::size_t N>
SetupResult setup_triangle(const ClipVertex<N>& a, const ClipVertex<N>& b, const ClipVertex<N>& c,
                           const Viewport& vp, CullMode cull, SetupTriangle<N - 4, C.float_edges>& t) {
    using Grid = fixed::Grid<C.subpixel_bits>;
    const ClipVertex<N>* v[3] = {&a, &b, &c};
    double w[3];
    float z[3];
    for (int i = 0; i < 3; ++i) {
        const ClipVertex<N>& p = *v[i];
        const double inv_w = 1.0 / double(p[3]);
        // A sample offset (dx, dy) moves the geometry by (-dx, -dy): the pixel centres then sample
        // the image at centre + offset.
        const double xw = (double(p[0]) * inv_w + 1.0) * 0.5 * vp.width - vp.sample_dx;
        const double yw = (1.0 - double(p[1]) * inv_w) * 0.5 * vp.height - vp.sample_dy;
        const double zw = double(p[2]) * inv_w;
        // The negated comparisons also catch NaN.
        if (!(std::fabs(xw) <= Grid::max_window) || !(std::fabs(yw) <= Grid::max_window) ||
            !std::isfinite(zw) || !(p[3] > 0))
            return SetupResult::outside;
        if constexpr (C.float_edges) {
            t.X[i] = float(xw), t.Y[i] = float(yw);
        } else {
            t.X[i] = std::int32_t(round_to_int(xw * double(Grid::one)));
            t.Y[i] = std::int32_t(round_to_int(yw * double(Grid::one)));
        }
        z[i] = float(zw);
        w[i] = p[3];
    }
    using Area = typename SetupTriangle<N - 4, C.float_edges>::Area;
    // Widened before subtracting: X1 - X0 of two int32 can need 32 bits (see fixed_point.hpp).
    Area area2 =
        (Area(t.X[1]) - t.X[0]) * (Area(t.Y[2]) - t.Y[0]) - (Area(t.X[2]) - t.X[0]) * (Area(t.Y[1]) - t.Y[0]);
    if (area2 == 0) return SetupResult::culled;
    const bool clockwise = area2 > 0;
    if ((cull == CullMode::clockwise && clockwise) || (cull == CullMode::counter_clockwise && !clockwise))
        return SetupResult::culled;
    if (!clockwise) {  // orient so that area2 > 0; vertex 0 stays the provoking vertex
        std::swap(t.X[1], t.X[2]), std::swap(t.Y[1], t.Y[2]), std::swap(z[1], z[2]);
        std::swap(w[1], w[2]), std::swap(v[1], v[2]);
        area2 = -area2;
    }
    t.z0 = z[0], t.dz1 = z[1] - z[0], t.dz2 = z[2] - z[0];
    for (std::size_t k = 0; k < N - 4; ++k) {
        const float a0 = (*v[0])[4 + k];
        t.a0[k] = a0, t.da1[k] = (*v[1])[4 + k] - a0, t.da2[k] = (*v[2])[4 + k] - a0;
    }
    t.area2 = area2;
    t.inv_area2 = float(1.0 / double(area2));
    const double w_min = std::min({w[0], w[1], w[2]});
    for (int i = 0; i < 3; ++i) t.kw[i] = float(w_min / w[i]);

    // Rows whose centre line y = 256*row + 128 satisfies Ymin <= y < Ymax. A sample exactly on a
    // horizontal top edge is inside and on a bottom edge outside (the top-left rule); on a lone top
    // or bottom vertex the span comes out empty by itself.
    const auto y_min = std::min({t.Y[0], t.Y[1], t.Y[2]});
    const auto y_max = std::max({t.Y[0], t.Y[1], t.Y[2]});
    if constexpr (C.float_edges) {  // the first row whose centre row + 0.5 is >= y, in float
        auto first_row = [&](float y) { return std::clamp(std::ceil(y - 0.5f), 0.0f, float(vp.height)); };
        t.row_begin = std::int32_t(first_row(y_min)), t.row_end = std::int32_t(first_row(y_max));
    } else {
        t.row_begin = std::int32_t(std::max<std::int64_t>(0, Grid::first_centre_at_or_after(y_min)));
        t.row_end = std::int32_t(std::min<std::int64_t>(vp.height, Grid::first_centre_at_or_after(y_max)));
    }
    return SetupResult::drawn;
}

}  // namespace softvs
