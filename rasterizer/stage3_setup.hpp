// stage3_setup.hpp — triangle setup: divide by w, viewport, snap, cull, and the per-triangle
// constants the scanline stage needs.
//
// Conventions (written down once, here):
//   - Viewport: x_window = (x/w + 1) * width/2,  y_window = (1 - y/w) * height/2  (row 0 at the top).
//     Pixel (px, py) has its centre at (px + 0.5, py + 0.5): the D3D10+/GL convention, not D3D9's
//     integer centres (D3D9 content gets D3D9 placement with a -0.5 px viewport offset).
//   - Snapping: to 1/2^B px (B = 8 by default), round to nearest even (fixed_point.hpp). Culling
//     and interpolation both use the snapped positions, as D3D11 §15.16 requires.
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

#include "coverage.hpp"
#include "draw_state.hpp"
#include "fixed_point.hpp"
#include "rounding.hpp"
#include "stage2_clip.hpp"
#include "window_kernel.hpp"
#include "window_vertex.hpp"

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
// Twice the signed area from window positions (> 0 clockwise, 0 degenerate): fixed point in exact
// int64 (coordinates widened before subtracting: X1 - X0 of two int32 can need 32 bits, see
// fixed_point.hpp), or float.
template <typename Coord, typename Area>
Area signed_area2(const Coord (&X)[3], const Coord (&Y)[3]) {
    return (Area(X[1]) - X[0]) * (Area(Y[2]) - Y[0]) - (Area(X[2]) - X[0]) * (Area(Y[1]) - Y[0]);
}
inline bool culled(CullMode cull, bool clockwise) {
    return (cull == CullMode::clockwise && clockwise) || (cull == CullMode::counter_clockwise && !clockwise);
}
}  // namespace detail

// A WindowVertex (window_vertex.hpp) is what setup reads of a vertex, the same for every triangle
// that shares it (so computed once per vertex, with its outcode, by the vertex stage; see draw.hpp;
// four at a time by the window kernel, window_kernel.hpp).

// The window position of clip position (x, y, z, w), in double.
struct WindowPosition {
    double x, y, z;
    WindowPosition(double cx, double cy, double cz, double cw, const Viewport& vp) {
        const double inv_w = 1.0 / cw;
        // A sample offset (dx, dy) moves the geometry by (-dx, -dy): the pixel centres then sample
        // the image at centre + offset.
        x = (cx * inv_w + 1.0) * 0.5 * double(vp.width) - vp.sample_dx;
        y = (1.0 - cy * inv_w) * 0.5 * double(vp.height) - vp.sample_dy;
        z = cz * inv_w;
    }
};

// The window vertex at window position (xw, yw, zw) of a vertex with clip w, valid or not.
inline WindowVertex snapped(double xw, double yw, double zw, float w, bool valid, const Viewport& vp) {
    WindowVertex v{};
    v.valid = valid;
    if (!v.valid) return v;
    if (vp.float_edges) {
        v.fX = float(xw), v.fY = float(yw);
    } else {
        v.X = std::int32_t(round_to_int(xw * double(vp.grid.one)));
        v.Y = std::int32_t(round_to_int(yw * double(vp.grid.one)));
    }
    v.z = float(zw), v.w = w;
    return v;
}

inline WindowVertex to_window(const float* p, const Viewport& vp) {
    const WindowPosition wp(p[0], p[1], p[2], p[3], vp);
    // The negated comparisons also catch NaN.
    const double max = vp.grid.max_window;
    const bool valid = std::fabs(wp.x) <= max && std::fabs(wp.y) <= max && std::isfinite(wp.z) && p[3] > 0;
    return snapped(wp.x, wp.y, wp.z, p[3], valid, vp);
}

// The vertex stage's window vertex of clip position p: to_window's, with its outcode, and X set to
// kUnreadyX when the vertex is outside a clip plane or not valid (window_vertex.hpp).
inline WindowVertex vertex_window(const float* p, const GuardBand& g, const Viewport& vp) {
    WindowVertex v = to_window(p, vp);
    v.code = std::uint8_t(outcode(p, g));
    if (v.code != 0 || !v.valid) v.X = kUnreadyX;
    return v;
}

// What the window kernel (window_kernel.hpp), which computes vertex_window four vertices
// at a time, reads of a draw's guard band and viewport.
inline span::WindowParams window_params(const GuardBand& g, const Viewport& vp) {
    return {double(g.gx), double(g.gy), double(kMinW),       double(vp.width),   double(vp.height),
            vp.sample_dx, vp.sample_dy, double(vp.grid.one), vp.grid.max_window, vp.float_edges};
}

namespace detail {
// area2 from three window vertices in fixed point, exact in int64, or with float edges in float: all
// the facing test reads of them. Its sign is read before it is converted to double for setup.
[[gnu::always_inline]] inline std::int64_t fixed_area2(const WindowVertex& a, const WindowVertex& b,
                                                       const WindowVertex& c) {
    const std::int32_t X[3] = {a.X, b.X, c.X}, Y[3] = {a.Y, b.Y, c.Y};
    return signed_area2<std::int32_t, std::int64_t>(X, Y);
}
[[gnu::always_inline]] inline float float_area2(const WindowVertex& a, const WindowVertex& b,
                                                const WindowVertex& c) {
    const float X[3] = {a.fX, b.fX, c.fX}, Y[3] = {a.fY, b.fY, c.fY};
    return signed_area2<float, float>(X, Y);
}

// Setup of a triangle that passed the facing test, oriented (area2 > 0) by the order of the
// pointers: v[0] is the provoking vertex. The window vertices are read through the pointers, not
// copied into local arrays and swapped there: GCC would move such arrays' 4-byte elements in
// pairs, and an 8-byte load of two 4-byte stores just made is not forwarded but waits for them to
// reach the cache.
template <std::size_t kBackFloats, std::size_t N>
SetupResult setup_oriented(const ClipVertex<N>* const (&v)[3], const WindowVertex* const (&wv)[3],
                           double area2, bool back, const Viewport& vp, SetupTriangle<N - 4>& t,
                           bool test_centres) {
    const fixed::Grid& grid = vp.grid;
    const WindowVertex &w0 = *wv[0], &w1 = *wv[1], &w2 = *wv[2];
    // Rows whose centre line y = 256*row + 128 satisfies Ymin <= y < Ymax. A sample exactly on a
    // horizontal top edge is inside and on a bottom edge outside (the top-left rule); on a lone top
    // or bottom vertex the span comes out empty by itself.
    if (vp.float_edges) {  // the first row whose centre row + 0.5 is >= y, in float
        auto first_row = [&](float y) { return std::clamp(std::ceil(y - 0.5f), 0.0f, float(vp.height)); };
        t.row_begin = std::int32_t(first_row(std::min({w0.fY, w1.fY, w2.fY})));
        t.row_end = std::int32_t(first_row(std::max({w0.fY, w1.fY, w2.fY})));
        for (int i = 0; i < 3; ++i) t.X.window[i] = wv[i]->fX, t.Y.window[i] = wv[i]->fY;
    } else {
        const auto y_min = std::min({w0.Y, w1.Y, w2.Y}), y_max = std::max({w0.Y, w1.Y, w2.Y});
        t.row_begin = std::int32_t(std::max<std::int64_t>(0, grid.first_centre_at_or_after(y_min)));
        t.row_end = std::int32_t(std::min<std::int64_t>(vp.height, grid.first_centre_at_or_after(y_max)));
        for (int i = 0; i < 3; ++i) t.X.fixed[i] = wv[i]->X, t.Y.fixed[i] = wv[i]->Y;
        // Nor can a pixel whose centre is left or right of every vertex be covered (outside the
        // closed triangle, some edge function is negative).
        const auto x_min = std::min({w0.X, w1.X, w2.X}), x_max = std::max({w0.X, w1.X, w2.X});
        const std::int64_t first = std::max<std::int64_t>(0, grid.first_centre_at_or_after(x_min));
        const std::int64_t end =
            std::min<std::int64_t>(vp.width, grid.first_centre_at_or_after(std::int64_t(x_max) + 1));
        const std::int64_t columns = end - first, rows = t.row_end - t.row_begin;
        if (columns <= 0 || rows <= 0) t.row_end = t.row_begin;
        // Nor, in a box of one or two centres, one that the rule does not cover: tested here, such a
        // triangle is neither binned nor tested again by the scanline stage.
        else if (test_centres && columns * rows <= 2 &&
                 !covers_centre(t.X.fixed, t.Y.fixed, grid, first, t.row_begin, columns == 2, rows == 2))
            t.row_end = t.row_begin;
    }
    // A triangle that covers no pixel centre is drawn (and counted) as nothing: binning skips it,
    // and its interpolation constants, four divisions, are never needed: in the small-triangle
    // sphere, two thirds of the triangles drawn (docs/performance.md).
    if (t.row_begin >= t.row_end) return SetupResult::drawn;
    t.z0 = w0.z, t.dz1 = w1.z - w0.z, t.dz2 = w2.z - w0.z;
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
    const double w_min = std::min({double(w0.w), double(w1.w), double(w2.w)});
    for (int i = 0; i < 3; ++i) t.kw[i] = float(w_min / double(wv[i]->w));
    return SetupResult::drawn;
}

// The facing test on area2, in int64 (fixed point) or float as computed, then setup on it as a double
// (exact from float; from fixed point |area2| < 2^62.01 rounds once, symmetrically: -double(a) is
// double(-a)).
template <std::size_t kBackFloats, std::size_t N, typename Area>
[[gnu::always_inline]] inline SetupResult setup_facing(Area area2, const ClipVertex<N>& a,
                                                       const ClipVertex<N>& b, const ClipVertex<N>& c,
                                                       const WindowVertex& wa, const WindowVertex& wb,
                                                       const WindowVertex& wc, const Viewport& vp,
                                                       CullMode cull, SetupTriangle<N - 4>& t,
                                                       CullMode back_faces, bool test_centres) {
    if (area2 == 0) return SetupResult::culled;
    const bool clockwise = area2 > 0;
    if (culled(cull, clockwise)) return SetupResult::culled;
    const bool back = kBackFloats > 0 && culled(back_faces, clockwise);
    if (clockwise)
        return setup_oriented<kBackFloats>({&a, &b, &c}, {&wa, &wb, &wc}, double(area2), back, vp, t,
                                           test_centres);
    // Oriented so that area2 > 0; vertex 0 stays the provoking vertex.
    return setup_oriented<kBackFloats>({&a, &c, &b}, {&wa, &wc, &wb}, -double(area2), back, vp, t,
                                       test_centres);
}
}  // namespace detail

// Sets up the triangle (a, b, c) of clip vertices, whose window vertices are wa, wb, wc. Returns
// `culled` for back faces and zero area, `outside` for non-finite or out-of-range positions
// (impossible after clipping unless the program wrote NaN/Inf), and `drawn` with `t` filled.
// kBackFloats > 0 (a two-sided signature, varyings.hpp): a triangle of the `back_faces` winding
// takes varyings [kBackFloats, 2 kBackFloats) as its first kBackFloats, by the same exact facing
// test that culls. With test_centres, a tiny triangle (coverage.hpp's covers_centre) whose box holds
// one or two pixel centres and which covers neither is drawn as nothing (an empty row range, not
// binned); explain --pixel sets it false, to report that triangle's coverage test at its pixel. This
// part, the facing test, is inlined into setup's loop: with back faces culled, half a closed mesh's
// triangles end here, and they then cost no call.
template <std::size_t kBackFloats = 0, std::size_t N>
[[gnu::always_inline]] inline SetupResult setup_triangle(
    const ClipVertex<N>& a, const ClipVertex<N>& b, const ClipVertex<N>& c, const WindowVertex& wa,
    const WindowVertex& wb, const WindowVertex& wc, const Viewport& vp, CullMode cull,
    SetupTriangle<N - 4>& t, CullMode back_faces = CullMode::none, bool test_centres = false) {
    if (!wa.valid || !wb.valid || !wc.valid) return SetupResult::outside;
    return vp.float_edges ? detail::setup_facing<kBackFloats>(detail::float_area2(wa, wb, wc), a, b, c, wa,
                                                              wb, wc, vp, cull, t, back_faces, test_centres)
                          : detail::setup_facing<kBackFloats>(detail::fixed_area2(wa, wb, wc), a, b, c, wa,
                                                              wb, wc, vp, cull, t, back_faces, test_centres);
}

// The same, computing the window vertices here (for vertices of one triangle only: clipped ones).
template <std::size_t kBackFloats = 0, std::size_t N>
SetupResult setup_triangle(const ClipVertex<N>& a, const ClipVertex<N>& b, const ClipVertex<N>& c,
                           const Viewport& vp, CullMode cull, SetupTriangle<N - 4>& t,
                           CullMode back_faces = CullMode::none, bool test_centres = false) {
    return setup_triangle<kBackFloats>(a, b, c, to_window(a.data(), vp), to_window(b.data(), vp),
                                       to_window(c.data(), vp), vp, cull, t, back_faces, test_centres);
}

}  // namespace softvs
