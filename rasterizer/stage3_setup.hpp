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

#include "draw_state.hpp"
#include "fixed_point.hpp"
#include "rounding.hpp"
#include "stage2_clip.hpp"

namespace softvs {

struct Viewport {
    int width, height;
    double sample_dx = 0,
           sample_dy = 0;  // where pixels are sampled, relative to their centres (supersampling)
    fixed::Grid grid{};    // the snapping grid (its guard band also bounds float edges)
    bool float_edges = false;
};

// Everything the scanline stage needs about one triangle, oriented so that area2 > 0. Positions
// are snapped fixed point (exact int64 edge arithmetic), or float window positions with the
// float-edges knob (RasterConfig): the draw says which member of X and Y is set.
template <std::size_t V>  // V = number of varying floats
struct SetupTriangle {
    union Coords {
        std::int32_t fixed[3];  // 1/2^B px
        float window[3];        // px
    };
    Coords X, Y;                      // window positions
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

namespace detail {
// Twice the signed area from window positions, oriented (area2 > 0) and culled: fixed point in
// exact int64 (coordinates widened before subtracting: X1 - X0 of two int32 can need 32 bits, see
// fixed_point.hpp), or float. Returns 0 for a culled or degenerate triangle.
template <typename Coord, typename Area>
Area signed_area2(const Coord (&X)[3], const Coord (&Y)[3]) {
    return (Area(X[1]) - X[0]) * (Area(Y[2]) - Y[0]) - (Area(X[2]) - X[0]) * (Area(Y[1]) - Y[0]);
}
inline bool culled(CullMode cull, bool clockwise) {
    return (cull == CullMode::clockwise && clockwise) || (cull == CullMode::counter_clockwise && !clockwise);
}
}  // namespace detail

// A clip vertex after the divide by w and the viewport, snapped: what setup reads of a vertex, the
// same for every triangle that shares it (so computed once per vertex, with its outcode, by the
// vertex stage; see draw.hpp).
struct WindowVertex {
    std::int32_t X, Y;  // fixed point, 1/2^B px (unset with float edges)
    float fX, fY;       // px, with float edges (unset otherwise)
    float z;            // z/w
    float w;
    bool valid;  // finite and within the grid's range, w > 0
};

inline WindowVertex to_window(const float* p, const Viewport& vp) {
    const fixed::Grid& grid = vp.grid;
    WindowVertex v{};
    const double inv_w = 1.0 / double(p[3]);
    // A sample offset (dx, dy) moves the geometry by (-dx, -dy): the pixel centres then sample
    // the image at centre + offset.
    const double xw = (double(p[0]) * inv_w + 1.0) * 0.5 * vp.width - vp.sample_dx;
    const double yw = (1.0 - double(p[1]) * inv_w) * 0.5 * vp.height - vp.sample_dy;
    const double zw = double(p[2]) * inv_w;
    // The negated comparisons also catch NaN.
    v.valid =
        std::fabs(xw) <= grid.max_window && std::fabs(yw) <= grid.max_window && std::isfinite(zw) && p[3] > 0;
    if (!v.valid) return v;
    if (vp.float_edges) {
        v.fX = float(xw), v.fY = float(yw);
    } else {
        v.X = std::int32_t(round_to_int(xw * double(grid.one)));
        v.Y = std::int32_t(round_to_int(yw * double(grid.one)));
    }
    v.z = float(zw), v.w = p[3];
    return v;
}

// Sets up the triangle (a, b, c) of clip vertices, whose window vertices are wa, wb, wc. Returns
// `culled` for back faces and zero area, `outside` for non-finite or out-of-range positions
// (impossible after clipping unless the program wrote NaN/Inf), and `drawn` with `t` filled.
// kBackFloats > 0 (a two-sided signature, varyings.hpp): a triangle of the `back_faces` winding
// takes varyings [kBackFloats, 2 kBackFloats) as its first kBackFloats, by the same exact facing
// test that culls.
template <std::size_t kBackFloats = 0, std::size_t N>
SetupResult setup_triangle(const ClipVertex<N>& a, const ClipVertex<N>& b, const ClipVertex<N>& c,
                           const WindowVertex& wa, const WindowVertex& wb, const WindowVertex& wc,
                           const Viewport& vp, CullMode cull, SetupTriangle<N - 4>& t,
                           CullMode back_faces = CullMode::none) {
    const fixed::Grid& grid = vp.grid;
    const ClipVertex<N>* v[3] = {&a, &b, &c};
    const WindowVertex* wv[3] = {&wa, &wb, &wc};
    double w[3];
    float z[3];
    std::int32_t X[3], Y[3];
    float fX[3], fY[3];
    for (int i = 0; i < 3; ++i) {
        if (!wv[i]->valid) return SetupResult::outside;
        X[i] = wv[i]->X, Y[i] = wv[i]->Y, fX[i] = wv[i]->fX, fY[i] = wv[i]->fY;
        z[i] = wv[i]->z, w[i] = wv[i]->w;
    }
    double area2 = vp.float_edges ? double(detail::signed_area2<float, float>(fX, fY))
                                  : double(detail::signed_area2<std::int32_t, std::int64_t>(X, Y));
    if (area2 == 0) return SetupResult::culled;
    const bool clockwise = area2 > 0;
    if (detail::culled(cull, clockwise)) return SetupResult::culled;
    [[maybe_unused]] const bool back = kBackFloats > 0 && detail::culled(back_faces, clockwise);
    if (!clockwise) {  // orient so that area2 > 0; vertex 0 stays the provoking vertex
        std::swap(X[1], X[2]), std::swap(Y[1], Y[2]), std::swap(fX[1], fX[2]), std::swap(fY[1], fY[2]);
        std::swap(z[1], z[2]), std::swap(w[1], w[2]), std::swap(v[1], v[2]), std::swap(wv[1], wv[2]);
        area2 = -area2;
    }
    // Rows whose centre line y = 256*row + 128 satisfies Ymin <= y < Ymax. A sample exactly on a
    // horizontal top edge is inside and on a bottom edge outside (the top-left rule); on a lone top
    // or bottom vertex the span comes out empty by itself. The positions t keeps are copied from the
    // window vertices, not from X, Y, fX, fY: GCC copies those arrays' 4-byte elements in pairs, and an
    // 8-byte load of two 4-byte stores just made is not forwarded but waits for them to reach the
    // cache (a fifth of setup's time in the million-triangle scene).
    if (vp.float_edges) {  // the first row whose centre row + 0.5 is >= y, in float
        auto first_row = [&](float y) { return std::clamp(std::ceil(y - 0.5f), 0.0f, float(vp.height)); };
        t.row_begin = std::int32_t(first_row(std::min({fY[0], fY[1], fY[2]})));
        t.row_end = std::int32_t(first_row(std::max({fY[0], fY[1], fY[2]})));
        for (int i = 0; i < 3; ++i) t.X.window[i] = wv[i]->fX, t.Y.window[i] = wv[i]->fY;
    } else {
        const auto y_min = std::min({Y[0], Y[1], Y[2]}), y_max = std::max({Y[0], Y[1], Y[2]});
        t.row_begin = std::int32_t(std::max<std::int64_t>(0, grid.first_centre_at_or_after(y_min)));
        t.row_end = std::int32_t(std::min<std::int64_t>(vp.height, grid.first_centre_at_or_after(y_max)));
        for (int i = 0; i < 3; ++i) t.X.fixed[i] = wv[i]->X, t.Y.fixed[i] = wv[i]->Y;
        // Nor can a pixel whose centre is left or right of every vertex be covered (outside the
        // closed triangle, some edge function is negative).
        const auto x_min = std::min({X[0], X[1], X[2]}), x_max = std::max({X[0], X[1], X[2]});
        if (std::max<std::int64_t>(0, grid.first_centre_at_or_after(x_min)) >=
            std::min<std::int64_t>(vp.width, grid.first_centre_at_or_after(std::int64_t(x_max) + 1)))
            t.row_end = t.row_begin;
    }
    // A triangle that covers no pixel centre is drawn (and counted) as nothing: binning skips it,
    // and its interpolation constants, four divisions, are never needed. A fifth of the triangles
    // drawn in the million-triangle scene are such, and more in the small-triangle sphere.
    if (t.row_begin >= t.row_end) return SetupResult::drawn;
    t.z0 = z[0], t.dz1 = z[1] - z[0], t.dz2 = z[2] - z[0];
    for (std::size_t k = 0; k < N - 4; ++k) {
        std::size_t from = 4 + k;
        if constexpr (kBackFloats > 0)
            if (back && k < kBackFloats) from += kBackFloats;
        const float a0 = (*v[0])[from];
        t.a0[k] = a0, t.da1[k] = (*v[1])[from] - a0, t.da2[k] = (*v[2])[from] - a0;
    }
    // area2 is exact in double for fixed point: |area2| < 2^62.01 rounds once, as the int64 did
    // when it was converted to double for 1/area2.
    t.inv_area2 = float(1.0 / area2);
    const double w_min = std::min({w[0], w[1], w[2]});
    for (int i = 0; i < 3; ++i) t.kw[i] = float(w_min / w[i]);
    return SetupResult::drawn;
}

// The same, computing the window vertices here (for vertices of one triangle only: clipped ones).
template <std::size_t kBackFloats = 0, std::size_t N>
SetupResult setup_triangle(const ClipVertex<N>& a, const ClipVertex<N>& b, const ClipVertex<N>& c,
                           const Viewport& vp, CullMode cull, SetupTriangle<N - 4>& t,
                           CullMode back_faces = CullMode::none) {
    return setup_triangle<kBackFloats>(a, b, c, to_window(a.data(), vp), to_window(b.data(), vp),
                                       to_window(c.data(), vp), vp, cull, t, back_faces);
}

}  // namespace softvs
