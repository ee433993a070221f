// stage5_scanline.hpp — scanline rasterization of one set-up triangle over a range of rows.
//
// For each pixel row, each non-horizontal edge bounds the span: a *left* edge (inside lies to its
// right) gives the first covered pixel, a *right* edge the first uncovered one. For a convex
// triangle the span is [max of the left bounds, min of the right bounds), so no edge bookkeeping
// is needed: all edges are walked on every row.
//
// Both bounds are the same formula: the first pixel whose centre is at or after the edge's x at
// this row's centre line, ceil((x_edge - 128) / 256) in fixed point. A centre exactly on a left
// edge is therefore inside, and exactly on a right edge outside: the top-left rule's "left" half
// (setup's row range gives the "top" half). x_edge is rational; it is walked row by row with an
// exact integer DDA (quotient and remainder), so no error accumulates however long the edge.
//
// Inside the span, the three edge functions are stepped exactly in int64 and give the barycentric
// weights for depth and varyings; nothing is accumulated in float. Each covered sample then goes to
// the output merger (stage6_output_merger.hpp). For the commonest case — no pixel stage, COLOR0
// written under the default state — a span is done by the span kernel (span_kernel.hpp) instead,
// 4 to 16 pixels a step with the same operations, so the same bytes.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include <emmintrin.h>

#include "band_target.hpp"
#include "coverage.hpp"
#include "fixed_point.hpp"
#include "pixel_stage.hpp"
#include "pixel_trace.hpp"
#include "points_lines.hpp"
#include "span_kernel.hpp"
#include "stage3_setup.hpp"
#include "stage6_output_merger.hpp"
#include "stats.hpp"
#include "target.hpp"
#include "varyings.hpp"

namespace softvs {

// One edge's span bound, ceil(N / D) with D > 0, advanced exactly from row to row.
struct EdgeWalker {
    std::int64_t q, r;    // N = q*D + r, 0 <= r < D
    std::int64_t D;       // 256 * dy
    std::int64_t sq, sr;  // the per-row step 256*dx = sq*D + sr, 0 <= sr < D

    // Edge from (xa, ya) to (xb, yb), ya < yb, starting at pixel row `row`.
    void start(const fixed::Grid& grid, std::int64_t xa, std::int64_t ya, std::int64_t xb, std::int64_t yb,
               std::int64_t row) {
        const std::int64_t dx = xb - xa, dy = yb - ya;
        D = grid.one * dy;
        const std::int64_t n = (xa - grid.half) * dy + (grid.one * row + grid.half - ya) * dx;
        q = fixed::floor_div(n, D), r = n - q * D;
        const std::int64_t step = grid.one * dx;
        sq = fixed::floor_div(step, D), sr = step - sq * D;
    }
    std::int64_t bound() const { return q + (r != 0); }  // ceil(N / D)
    void next_row() {  // without a branch: the carries follow the edge's slope, seldom a pattern
        q += sq, r += sr;
        const std::int64_t carry = r >= D;
        q += carry, r -= D & -carry;
    }
};

namespace detail {
// Whether the span kernel (span_kernel.hpp) can run pixel stage R under pixel state S: COLOR0
// interpolated (no pixel stage of the program's own), its four floats perspective-correct, and the
// default state. The program's other varyings reach no pixel then, so the kernel interpolates
// COLOR0 only.
template <typename R, typename S>
consteval bool span_kernel_runs() {
    if constexpr (!requires { R::color0; })
        return false;
    else if constexpr (!S::default_grid)
        return false;
    else {
        for (std::size_t k = R::color0; k < R::color0 + 4; ++k)
            if (R::Layout::interpolation[k] != Interpolation::perspective) return false;
        return !S::affine && S::depth_test == DepthTest::less && S::depth_write && S::blend == Blend::replace;
    }
}

// The span kernel's per-triangle constants: COLOR0's floats of t (COLOR0 is output kColor0).
template <std::size_t kColor0, std::size_t V>
span::GouraudTriangle gouraud_triangle(const SetupTriangle<V>& t) {
    constexpr std::size_t k0 = kColor0 - 4;  // among the varyings
    span::GouraudTriangle g{t.inv_area2, t.z0, t.dz1, t.dz2, {t.kw[0], t.kw[1], t.kw[2]}, {}, {}, {}};
    for (std::size_t ch = 0; ch < 4; ++ch)
        g.c0[ch] = t.a0[k0 + ch], g.dc1[ch] = t.da1[k0 + ch], g.dc2[ch] = t.da2[k0 + ch];
    return g;
}

// The scanline walk: for each row, each non-horizontal edge bounds the span (see the top of this
// file), and span(row, x_begin, x_end, e, step) gets E at the span's first pixel and its step.
template <typename Span>
void walk_spans(const FixedEdges& edges, const fixed::Grid& grid, int row_begin, int row_end, int width,
                Span&& span) {
    // Left edges first, then right ones: each row's loops then test no edge's side.
    EdgeWalker walkers[3];
    int n_left = 0, n_walkers = 0;
    for (const bool left : {true, false})
        for (int i = 0; i < 3; ++i) {
            // Horizontal edges bound rows only, by setup's row range. E grows with x when ey < 0: the
            // inside is to the right, so that is a left edge.
            if (edges.ey[i] == 0 || (edges.ey[i] < 0) != left) continue;
            const std::int64_t xa = edges.ox[i], ya = edges.oy[i], xb = xa + edges.ex[i],
                               yb = ya + edges.ey[i];
            if (edges.ey[i] > 0)
                walkers[n_walkers++].start(grid, xa, ya, xb, yb, row_begin);
            else
                walkers[n_walkers++].start(grid, xb, yb, xa, ya, row_begin);
            n_left += left;
        }
    const std::int64_t step[3] = {edges.step(0, grid), edges.step(1, grid), edges.step(2, grid)},
                       row_step[3] = {edges.row_step(0, grid), edges.row_step(1, grid),
                                      edges.row_step(2, grid)};
    // E at the row's pixel 0, stepped from row to row, and at the span's first pixel one product
    // more (not FixedEdges::at's four). No overflow: every value is an E at a pixel centre of the
    // viewport (or of the row after it), below 2^62.01 (fixed_point.hpp), or x * step <= 2^61.
    std::int64_t e_row[3] = {edges.at(0, grid, 0, row_begin), edges.at(1, grid, 0, row_begin),
                             edges.at(2, grid, 0, row_begin)};
    for (int row = row_begin; row < row_end; ++row) {
        std::int64_t x_begin = 0, x_end = width;
        for (int k = 0; k < n_left; ++k)
            x_begin = std::max(x_begin, walkers[k].bound()), walkers[k].next_row();
        for (int k = n_left; k < n_walkers; ++k)
            x_end = std::min(x_end, walkers[k].bound()), walkers[k].next_row();
        if (x_begin < x_end) {
            std::int64_t e[3] = {e_row[0] + x_begin * step[0], e_row[1] + x_begin * step[1],
                                 e_row[2] + x_begin * step[2]};
            span(row, x_begin, x_end, e, step);
        }
        for (int i = 0; i < 3; ++i) e_row[i] += row_step[i];
    }
}

// Small triangles skip the walk: its edge set-up (two 64-bit divisions per edge) costs more than
// testing every pixel centre of their bounding box by the walk's rule (centre_covered, coverage.hpp).
inline constexpr std::int64_t kSmallBoxPixels = 32;

// From the vertices' extent in x, [x_min, x_max] in fixed point, and the rows being drawn.
inline bool small_triangle(std::int32_t x_min, std::int32_t x_max, const fixed::Grid& grid, int row_begin,
                           int row_end) {
    const std::int64_t columns = ((std::int64_t(x_max) - x_min) >> grid.bits) + 2;
    return columns * (row_end - row_begin) <= kSmallBoxPixels;
}
inline bool small_triangle(const FixedEdges& edges, const fixed::Grid& grid, int row_begin, int row_end) {
    return small_triangle(edges.x_min, edges.x_max, grid, row_begin, row_end);
}

// Whether the triangle is at most `box_side` (span::Kernels::box_side) pixels wide and tall (its
// vertices' extent, whatever rows are being drawn), for the box kernel.
inline bool fits_box_kernel(const FixedEdges& edges, const std::int32_t (&Y)[3], const fixed::Grid& grid,
                            int box_side) {
    const std::int64_t side = std::int64_t(box_side) << grid.bits;
    const auto y_min = std::min({Y[0], Y[1], Y[2]}), y_max = std::max({Y[0], Y[1], Y[2]});
    return std::int64_t(edges.x_max) - edges.x_min <= side && std::int64_t(y_max) - y_min <= side;
}

// The first and last column whose pixel centre is within the vertices' extent [x_min, x_max],
// clamped to the viewport (shifts: floor for negatives).
inline std::pair<std::int64_t, std::int64_t> box_columns(std::int32_t x_min, std::int32_t x_max,
                                                         const fixed::Grid& grid, int width) {
    return {std::max<std::int64_t>(0, ((x_min - grid.half + grid.one - 1) >> grid.bits)),
            std::min<std::int64_t>(width - 1, (x_max - grid.half) >> grid.bits)};
}
inline std::pair<std::int64_t, std::int64_t> box_columns(const FixedEdges& edges, const fixed::Grid& grid,
                                                         int width) {
    return box_columns(edges.x_min, edges.x_max, grid, width);
}

template <typename Covered>
void cover_small(const FixedEdges& edges, const fixed::Grid& grid, int row_begin, int row_end, int width,
                 Covered&& covered) {
    const auto [first, last] = box_columns(edges, grid, width);
    if (first > last) return;
    std::int64_t bias[3], step[3];
    for (int i = 0; i < 3; ++i) bias[i] = centre_bias(edges, i), step[i] = edges.step(i, grid);
    for (int row = row_begin; row < row_end; ++row) {
        std::int64_t e[3] = {edges.at(0, grid, first, row), edges.at(1, grid, first, row),
                             edges.at(2, grid, first, row)};
        for (std::int64_t x = first; x <= last; ++x, e[0] += step[0], e[1] += step[1], e[2] += step[2])
            if (centre_covered(e, bias)) covered(row, x, e);
    }
}

// Pixels [x0, x1) of `row` are about to be read or written: a band target clears them the first
// time (band_target.hpp); a RenderTarget is always ready.
template <typename Target>
void touch(Target& target, int row, std::int64_t x0, std::int64_t x1) {
    if constexpr (requires { target.touch(row, 0, 0); }) target.touch(row, int(x0), int(x1));
}
// The same for pixels [x0, x1) of each of rows [row_begin, row_end): in one call where the target
// has one, else row by row.
template <typename Target>
void touch_rows(Target& target, int row_begin, int row_end, std::int64_t x0, std::int64_t x1) {
    if constexpr (requires { target.touch_rows(0, 0, 0, 0); })
        target.touch_rows(row_begin, row_end, int(x0), int(x1));
    else
        for (int row = row_begin; row < row_end; ++row) touch(target, row, x0, x1);
}

inline span::SpanStart span_start(const std::int64_t (&e)[3], const std::int64_t (&step)[3]) {
    return {{double(e[0]), double(e[1]), double(e[2])}, {double(step[0]), double(step[1]), double(step[2])}};
}

// explain --pixel (pixel_trace.hpp): the coverage test of triangle t at the traced pixel's centre,
// by the walk's rule (see cover_small), when the pixel's row is among the rows being drawn.
template <std::size_t V>
void observe_coverage(PixelTrace& trace, const FixedEdges& edges, const fixed::Grid& grid,
                      const SetupTriangle<V>& t, int row_begin, int row_end, int width) {
    if (trace.y < row_begin || trace.y >= row_end) return;
    PixelEvent e;
    e.draw = trace.draw, e.triangle = trace.triangle, e.topology = trace.topology;
    e.area2 = signed_area2<std::int32_t, std::int64_t>(t.X.fixed, t.Y.fixed);
    e.covered = trace.x >= 0 && trace.x < width;
    for (int i = 0; i < 3; ++i) {
        e.edge[i] = edges.at(i, grid, trace.x, trace.y);
        e.right_edge[i] = edges.ey[i] > 0;
        e.inside[i] = e.edge[i] + centre_bias(edges, i) > 0;
        e.covered = e.covered && e.inside[i];
    }
    trace.events.push_back(std::move(e));
}

// explain --pixel for a line: the diamond test at the traced pixel (points_lines.hpp).
template <std::size_t V>
void observe_line_coverage(PixelTrace& trace, const fixed::Grid& grid, const SetupTriangle<V>& t,
                           int row_begin, int row_end, int width) {
    if (trace.y < row_begin || trace.y >= row_end) return;
    PixelEvent e;
    e.draw = trace.draw, e.triangle = trace.triangle, e.topology = Topology::lines;
    e.covered = trace.x >= 0 && trace.x < width && line_covers(t, grid, trace.x, trace.y);
    trace.events.push_back(std::move(e));
}

// A target that defers colour (BandTarget, band_target.hpp), rather than one written directly.
template <typename Target>
concept DeferringTarget = requires(Target& t, const DeferredTriangle& d) {
    { t.defer(d) } -> std::same_as<std::uint32_t>;
};

// Whether small triangles of pixel stage R under state S take cover_small_rgba8: the span kernel's
// state (span_kernel_runs) into an 8-bit target, not traced by explain --pixel.
template <typename R, typename S>
consteval bool small_kernel_runs() {
    if constexpr (!span_kernel_runs<R, S>())
        return false;
    else
        return S::format == ColorFormat::rgba8 && !observes_pixels<S>();
}

// COLOR0 of one fragment as rgba8: the kernel's lane (span_kernel.hpp) with the four channels as one
// vector, each channel the scalar code's (c0 + q1*dc1) + q2*dc2, saturate, * 255, round half to even.
// maxps and minps give hlsl::saturate to the bit (NaN -> 0), as in span_kernel.cpp.
[[gnu::always_inline]] inline std::uint32_t rgba8_of(__m128 c0, __m128 dc1, __m128 dc2, float q1, float q2) {
    const __m128 c =
        _mm_add_ps(_mm_add_ps(c0, _mm_mul_ps(_mm_set1_ps(q1), dc1)), _mm_mul_ps(_mm_set1_ps(q2), dc2));
    const __m128 unit = _mm_min_ps(_mm_max_ps(c, _mm_setzero_ps()), _mm_set1_ps(1.0f));
    const __m128i bytes = _mm_cvtps_epi32(_mm_mul_ps(unit, _mm_set1_ps(255.0f)));  // 0..255 each
    const __m128i words = _mm_packs_epi32(bytes, bytes);
    return std::uint32_t(_mm_cvtsi128_si32(_mm_packus_epi16(words, words)));
}

// Stage 5 of a small triangle (small_triangle) whose pixel stage and state take it (small_kernel_runs):
// cover_small's test of each box centre, and each covered centre's fragment as the span kernel computes
// it. The fragment code of rasterize_rows, with its pixel stage, state and trace in general, costs
// several times these few operations, and most fragments of small triangles come through here. In a
// deferring band (band_target.hpp) each written pixel's id is cleared, as for any colour written at once.
// Returns false, having done nothing, when the triangle is not small. Flattened, with its edges set
// up in registers: the only call in it is BandTarget::widen.
template <std::size_t kColor0, std::size_t V, typename Target>
[[gnu::flatten]] bool cover_small_rgba8(const SetupTriangle<V>& t, int row_begin, int row_end, Target& target,
                                        PipelineStats& stats) {
    static constexpr fixed::Grid grid{};
    // Small or not from the x extent alone: a triangle that is not goes on to rasterize_rows, which
    // builds its own edges.
    const std::int32_t(&X)[3] = t.X.fixed;
    const std::int32_t(&Y)[3] = t.Y.fixed;
    const auto [x_min, x_max] = std::minmax({X[0], X[1], X[2]});
    if (!small_triangle(x_min, x_max, grid, row_begin, row_end)) return false;
    const auto [first, last] = box_columns(x_min, x_max, grid, target.width());
    constexpr std::size_t k0 = kColor0 - 4;  // among the varyings
    const __m128 c0 = _mm_loadu_ps(&t.a0[k0]), dc1 = _mm_loadu_ps(&t.da1[k0]), dc2 = _mm_loadu_ps(&t.da2[k0]);
    bool clear_ids = false;
    if constexpr (DeferringTarget<Target>) clear_ids = target.deferring();
    std::uint64_t tested = 0, written = 0;
    // Edges 0 and 1 in the lanes of one vector of doubles, edge 2 in another: for each, f = E - right
    // (FixedEdges::at; right = 1 on a right edge, ey > 0) at the box's first centre, and its steps to
    // the next column and row. A centre is covered when no f is negative (centre_covered: E + bias > 0
    // with bias = 1 - right), and its E is f + right. Every value used is an integer below 2^46 in
    // magnitude (a small box is under 32 px wide, setup's vertices within 2^30: |E| < 2^13 2^31 +
    // 2^14 2^31), so exact, and float(E) is one rounding of E, as from the int64. Adding +0 makes an
    // f of -0 (a product 0 * -y) +0, so the sign bits test the values; sums that cancel are +0.
    // Vertices (0, 1) and (1, 2) as pairs: edge 0 runs from vertex 1 to 2, edge 1 from 2 to 0, edge
    // 2 from 0 to 1 (the pairs' low lanes; the high lanes of edge 2's vectors are not used).
    const auto pair = [](const std::int32_t* v) {
        return _mm_cvtepi32_pd(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(v)));
    };
    const __m128d x01 = pair(&X[0]), x12 = pair(&X[1]), y01 = pair(&Y[0]), y12 = pair(&Y[1]);
    const __m128d x20 = _mm_shuffle_pd(x12, x01, 1), y20 = _mm_shuffle_pd(y12, y01, 1);
    const __m128d zero = _mm_setzero_pd(), unit = _mm_set1_pd(1.0), pixel = _mm_set1_pd(double(grid.one));
    const __m128d px = _mm_set1_pd(double(grid.one * first + grid.half));
    const __m128d py = _mm_set1_pd(double(grid.one * row_begin + grid.half));
    auto edges = [&](__m128d x_a, __m128d x_b, __m128d y_a, __m128d y_b, __m128d& f, __m128d& right,
                     __m128d& step, __m128d& row_step) {
        const __m128d ex = _mm_sub_pd(x_b, x_a), ey = _mm_sub_pd(y_b, y_a);
        right = _mm_and_pd(_mm_cmpgt_pd(ey, zero), unit);
        const __m128d e =
            _mm_sub_pd(_mm_mul_pd(ex, _mm_sub_pd(py, y_a)), _mm_mul_pd(ey, _mm_sub_pd(px, x_a)));
        f = _mm_add_pd(_mm_sub_pd(e, right), zero);
        step = _mm_sub_pd(zero, _mm_mul_pd(pixel, ey)), row_step = _mm_mul_pd(pixel, ex);
    };
    __m128d f01, right01, step01, row_step01, f2, right2, step2, row_step2;
    edges(x12, x20, y12, y20, f01, right01, step01, row_step01);
    edges(x01, x12, y01, y12, f2, right2, step2, row_step2);
    for (int row = row_begin; row < row_end && first <= last; ++row) {
        touch(target, row, first, last + 1);
        float* depth = target.depth_row(row);
        std::uint8_t* color = target.color_u8_row(row);
        __m128d g01 = f01, g2 = f2;
        f01 = _mm_add_pd(f01, row_step01), f2 = _mm_add_pd(f2, row_step2);
        for (std::int64_t x = first; x <= last;
             ++x, g01 = _mm_add_pd(g01, step01), g2 = _mm_add_pd(g2, step2)) {
            if (_mm_movemask_pd(g01) | (_mm_movemask_pd(g2) & 1)) continue;
            ++tested;
            const __m128 e01 = _mm_cvtpd_ps(_mm_add_pd(g01, right01));
            const float e0 = _mm_cvtss_f32(e01), e1 = _mm_cvtss_f32(_mm_shuffle_ps(e01, e01, 1));
            const float e2 = _mm_cvtss_f32(_mm_cvtsd_ss(_mm_setzero_ps(), _mm_add_sd(g2, right2)));
            const float s1 = e1 * t.inv_area2, s2 = e2 * t.inv_area2;
            const float z = t.z0 + s1 * t.dz1 + s2 * t.dz2;
            if (!(z < depth[x])) continue;  // LESS
            const float p0 = e0 * t.kw[0], p1 = e1 * t.kw[1], p2 = e2 * t.kw[2];
            const float inv_p = 1.0f / (p0 + p1 + p2);
            const std::uint32_t rgba = rgba8_of(c0, dc1, dc2, p1 * inv_p, p2 * inv_p);
            depth[x] = z, ++written;
            std::memcpy(color + 4 * x, &rgba, 4);
            if constexpr (DeferringTarget<Target>)
                if (clear_ids) target.id_row(row)[x] = BandTarget::kNoTriangle;
        }
    }
    stats.colors_computed += written;
    if constexpr (DeferringTarget<Target>) target.count_written(written);
    stats.fragments_tested += tested;
    stats.fragments_written += written;
    return true;
}

// Stage 5 of a triangle that fits the box kernel (span_kernel.hpp), for the pixel stages and states
// that take cover_small_rgba8 (small_kernel_runs): every row of its pixel box in one kernel call, the
// uncovered pixels masked off by the walk's rule, the colour written at once. Returns false, having
// done nothing, when the triangle does not fit or the band defers colour (overdrawn: it has no
// colour of its own to write then). Flattened, as cover_small_rgba8: the triangle's edges and
// constants go from registers to the kernel's arguments, not through FixedEdges in memory.
template <std::size_t kColor0, std::size_t V, typename Target>
[[gnu::flatten]] bool box_rgba8(const SetupTriangle<V>& t, int row_begin, int row_end, Target& target,
                                PipelineStats& stats) {
    static constexpr fixed::Grid grid{};
    // The kernel's edge functions are 32-bit: a box's E stays below this under the default grid.
    constexpr std::int64_t kBoxSide = std::int64_t(span::kMaxBoxSide + 1) << grid.bits;
    static_assert(2 * kBoxSide * kBoxSide < (std::int64_t(1) << 31));
    if constexpr (DeferringTarget<Target>)
        if (target.overdrawn()) return false;
    const span::Kernels& kernels = span::kernels();  // an out-of-line call: once a triangle
    const FixedEdges edges(t.X.fixed, t.Y.fixed);
    if (!fits_box_kernel(edges, t.Y.fixed, grid, kernels.box_side)) return false;
    const auto [first, last] = box_columns(edges, grid, target.width());
    std::uint64_t tested = 0, written = 0;
    if (first <= last && row_begin < row_end) {
        span::BoxStart b;
        for (int i = 0; i < 3; ++i) {
            b.e[i] = std::int32_t(edges.at(i, grid, first, row_begin));
            b.step[i] = std::int32_t(edges.step(i, grid));
            b.row_step[i] = std::int32_t(edges.row_step(i, grid));
            b.right[i] = edges.ey[i] > 0;
        }
        touch_rows(target, row_begin, row_end, first, last + 1);
        // Both targets store rows contiguously, `width` pixels apart (target.hpp, band_target.hpp).
        const span::BoxCounts n = kernels.rgba8_box(
            gouraud_triangle<kColor0>(t), b, int(first), int(last - first + 1), row_end - row_begin,
            target.width(), target.depth_row(row_begin), target.color_u8_row(row_begin));
        tested = n.tested, written = n.written;
    }
    stats.colors_computed += written;
    if constexpr (DeferringTarget<Target>) target.count_written(written);
    stats.fragments_tested += tested;
    stats.fragments_written += written;
    return true;
}

// The deferred triangle of a set-up triangle: its edge functions as planes in x and row, from
// FixedEdges::at: E_i = ex*(one*row + half - oy) - ey*(one*x + half - ox).
inline DeferredTriangle deferred_triangle(const span::GouraudTriangle& g, const FixedEdges& edges,
                                          const fixed::Grid& grid, bool exact) {
    DeferredTriangle d{g, {}, {}, {}, exact};
    for (int i = 0; i < 3; ++i) {
        d.rx[i] = edges.step(i, grid), d.ry[i] = edges.row_step(i, grid);
        d.c[i] = edges.ex[i] * (grid.half - edges.oy[i]) - edges.ey[i] * (grid.half - edges.ox[i]);
    }
    return d;
}

// Stage 5 of a deferred triangle: the depth test and write of each covered pixel, recording the
// triangle's id where it passes (the fragment code's depth operations, in kernels or scalar code).
template <typename Target>
void defer_spans(const span::Kernels& kernels, const span::GouraudTriangle& g, const DeferredTriangle& d,
                 const FixedEdges& edges, const fixed::Grid& grid, int row_begin, int row_end, Target& target,
                 std::uint64_t& tested, std::uint64_t& written) {
    const std::uint32_t id = target.defer(d);
    walk_spans(edges, grid, row_begin, row_end, target.width(),
               [&](int row, std::int64_t x_begin, std::int64_t x_end, std::int64_t(&e)[3],
                   const std::int64_t(&step)[3]) {
                   const int count = int(x_end - x_begin);
                   tested += std::uint64_t(count);
                   target.touch(row, int(x_begin), int(x_end));
                   float* depth = target.depth_row(row);
                   std::uint32_t* ids = target.id_row(row);
                   target.mark(row, int(x_begin), int(x_end));
                   if (d.exact && count >= span::kMinKernelSpan) {
                       written += kernels.depth_only(g, span_start(e, step), count, depth + x_begin,
                                                     ids + x_begin, id);
                       return;
                   }
                   for (std::int64_t x = x_begin; x < x_end; ++x, e[1] += step[1], e[2] += step[2]) {
                       const float s1 = float(e[1]) * g.inv_area2, s2 = float(e[2]) * g.inv_area2;
                       const float z = g.z0 + s1 * g.dz1 + s2 * g.dz2;
                       if (z < depth[x]) depth[x] = z, ids[x] = id, ++written;
                   }
               });
}

// Stage 5 of a walked triangle written at once into 8 bits: the walk's spans, up to kRows of them
// a kernel call (a call per span would set the triangle's constants up again on every row).
template <typename Target>
void span_rows(const span::Kernels& kernels, const span::GouraudTriangle& g, const FixedEdges& edges,
               const fixed::Grid& grid, int row_begin, int row_end, Target& target, std::uint64_t& tested,
               std::uint64_t& written) {
    constexpr int kRows = 32;
    span::RowSpan spans[kRows];
    const double step[3] = {double(edges.step(0, grid)), double(edges.step(1, grid)),
                            double(edges.step(2, grid))};
    int n = 0, first = row_begin;
    // Both targets store rows contiguously, `width` pixels apart (target.hpp, band_target.hpp).
    auto draw = [&] {
        written += kernels.rgba8_rows(g, step, spans, n, target.width(), target.depth_row(first),
                                      target.color_u8_row(first));
        n = 0;
    };
    walk_spans(
        edges, grid, row_begin, row_end, target.width(),
        [&](int row, std::int64_t x_begin, std::int64_t x_end, std::int64_t(&e)[3],
            const std::int64_t(&)[3]) {
            if (n == kRows) draw();
            if (n == 0) first = row;
            touch(target, row, x_begin, x_end);
            tested += std::uint64_t(x_end - x_begin);
            spans[n++] = {
                {double(e[0]), double(e[1]), double(e[2])}, row - first, int(x_begin), int(x_end - x_begin)};
        });
    if (n > 0) draw();
}

template <bool kFloatEdges, typename R, typename S, typename Target>
void rasterize_rows(const R& stage, const S& state, const SetupTriangle<R::Layout::varying_floats>& t,
                    const Viewport& vp, int row_begin, int row_end, Target& target, PipelineStats& stats,
                    bool line) {
    using Layout = typename R::Layout;
    constexpr std::size_t V = Layout::varying_floats;
    const int width = target.width();

    // Counted locally and added once: per-worker counters touched per pixel would share cache lines
    // between threads (false sharing) and cost more than the pixels.
    std::uint64_t tested = 0, written = 0;
    bool colors_deferred = false;  // by the band (band_target.hpp): counted when they are resolved

    // The outputs at a point of the triangle with edge functions e0, e1, e2 there (each twice the area
    // of the sub-triangle opposite its vertex, so e_i / area2 is vertex i's screen-linear weight), as
    // floats: SV_Position as a pixel shader would see it (w: unused), then the varyings.
    using Floats = std::array<float, 4 + V>;
    auto outputs_at = [&](std::int64_t x, int row, float e0, float e1, float e2, Floats& o,
                          float* weights = nullptr) {
        const float s1 = e1 * t.inv_area2, s2 = e2 * t.inv_area2;
        // Perspective-correct weights: e_i / w_i, renormalised (kw_i = w_min / w_i).
        const float p0 = e0 * t.kw[0], p1 = e1 * t.kw[1], p2 = e2 * t.kw[2];
        const float inv_p = 1.0f / (p0 + p1 + p2);
        const float q1 = p1 * inv_p, q2 = p2 * inv_p;
        for (std::size_t k = 0; k < V; ++k) {
            // Affine (a knob): perspective varyings interpolated as if noperspective.
            const Interpolation declared = Layout::interpolation[4 + k];
            const Interpolation mode = state.affine && declared == Interpolation::perspective
                                           ? Interpolation::noperspective
                                           : declared;
            switch (mode) {
                case Interpolation::perspective:
                    o[4 + k] = t.a0[k] + q1 * t.da1[k] + q2 * t.da2[k];
                    break;
                case Interpolation::noperspective:
                    o[4 + k] = t.a0[k] + s1 * t.da1[k] + s2 * t.da2[k];
                    break;
                case Interpolation::flat:
                    o[4 + k] = t.a0[k];
                    break;
            }
        }
        o[0] = float(x) + 0.5f, o[1] = float(row) + 0.5f, o[2] = t.z0 + s1 * t.dz1 + s2 * t.dz2, o[3] = 1.0f;
        if (weights) weights[0] = p0 * inv_p, weights[1] = q1, weights[2] = q2;
    };

    // One covered sample at (x, row) with edge functions e0, e1, e2; edges_at(x, row) gives them
    // anywhere (for a quad's derivatives).
    auto fragment = [&](int row, std::int64_t x, float* depth, float e0, float e1, float e2,
                        const auto& edges_at) {
        ++tested;
        // Screen-linear weights l_i = e_i / area2; depth is screen-linear (D3D).
        const float s1 = e1 * t.inv_area2, s2 = e2 * t.inv_area2;
        const float z = t.z0 + s1 * t.dz1 + s2 * t.dz2;
        const bool passes = depth_passes(state, z, depth[x]);
        [[maybe_unused]] PixelEvent* seen = nullptr;  // explain --pixel: this fragment is the traced one
        if constexpr (observes_pixels<S>())
            if (row == state.trace->y && x == state.trace->x && !state.trace->events.empty()) {
                seen = &state.trace->events.back();
                seen->fragment = true, seen->z = z, seen->stored_depth = depth[x],
                seen->depth_passed = passes;
                seen->screen[0] = e0 * t.inv_area2, seen->screen[1] = s1, seen->screen[2] = s2;
            }
        if (!passes) return;

        Floats o;
        float perspective[3];
        outputs_at(x, row, e0, e1, e2, o, perspective);
        hlsl::float4 color;
        if constexpr (R::quad) {
            const std::int64_t qx = x & ~std::int64_t(1);
            const int qy = row & ~1;
            Floats corner, right, below, dx, dy;
            auto at = [&](std::int64_t px, int py, Floats& out) {
                const std::array<float, 3> e = edges_at(px, py);
                outputs_at(px, py, e[0], e[1], e[2], out);
            };
            at(qx, qy, corner), at(qx + 1, qy, right), at(qx, qy + 1, below);
            for (std::size_t k = 0; k < corner.size(); ++k)
                dx[k] = right[k] - corner[k], dy[k] = below[k] - corner[k];
            color = stage.color(o, dx, dy);
        } else {
            color = stage.color(o);
        }
        const bool kept = alpha_passes(state, color);  // (D3D9 tests alpha before the depth write)
        if constexpr (observes_pixels<S>())
            if (seen) {
                std::copy(perspective, perspective + 3, seen->perspective);
                seen->varyings.assign(o.begin() + 4, o.end()), seen->color = color;
                seen->alpha_passed = kept;
            }
        if (!kept) return;
        if (state.depth_write) depth[x] = z;
        ++written;
        write_color(state, target, row, x, color);
    };

    if constexpr (kFloatEdges) {
        // The float-edges knob: what a naive rasterizer does. Each edge's x at the row's centre line
        // is computed in float from its lower vertex (the same inputs and operations for the two
        // triangles sharing the edge, so shared edges still agree), spans are [ceil(x_l - 0.5),
        // ceil(x_r - 0.5)), and the edge functions are evaluated in float at each pixel centre. It
        // is fast enough and usually right; it loses the fixed-point path's exactness: rounding in
        // the edge functions, and coverage of near-degenerate triangles decided by rounding.
        const float(&X)[3] = t.X.window;
        const float(&Y)[3] = t.Y.window;
        float ex[3], ey[3];
        int n_edges = 0;
        struct Edge {
            float xa, ya, dxdy;
            bool left;
        } edges[3];
        for (int i = 0; i < 3; ++i) {
            const int a = (i + 1) % 3, b = (i + 2) % 3;
            ex[i] = X[b] - X[a], ey[i] = Y[b] - Y[a];
            if (ey[i] == 0) continue;
            const int lo = ey[i] > 0 ? a : b, hi = ey[i] > 0 ? b : a;
            edges[n_edges++] = {X[lo], Y[lo], (X[hi] - X[lo]) / (Y[hi] - Y[lo]), ey[i] < 0};
        }
        auto float_edges_at = [&](std::int64_t x, int row) {
            const float px = float(x) + 0.5f, py = float(row) + 0.5f;
            std::array<float, 3> e;
            for (int i = 0; i < 3; ++i) {
                const int a = (i + 1) % 3;
                e[std::size_t(i)] = ex[i] * (py - Y[a]) - ey[i] * (px - X[a]);
            }
            return e;
        };
        for (int row = row_begin; row < row_end; ++row) {
            const float py = float(row) + 0.5f;
            float x_begin = 0, x_end = float(width);
            for (int k = 0; k < n_edges; ++k) {
                const Edge& e = edges[k];
                // Clamped before the conversion to an integer: x can be far off screen.
                const float bound =
                    std::clamp(std::ceil(e.xa + (py - e.ya) * e.dxdy - 0.5f), 0.0f, float(width));
                if (e.left)
                    x_begin = std::max(x_begin, bound);
                else
                    x_end = std::min(x_end, bound);
            }
            if (x_begin < x_end) touch(target, row, std::int64_t(x_begin), std::int64_t(x_end));
            float* depth = target.depth_row(row);
            for (auto x = std::int64_t(x_begin); x < std::int64_t(x_end); ++x) {
                const std::array<float, 3> e = float_edges_at(x, row);
                fragment(row, x, depth, e[0], e[1], e[2], float_edges_at);
            }
        }
    } else {
        static constexpr fixed::Grid kDefaultGrid{};
        const fixed::Grid& grid = S::default_grid ? kDefaultGrid : vp.grid;
        // Each pixel's colour is written at once: a deferring band must not overwrite it later.
        auto final_color = [&](int row, std::int64_t x, std::uint64_t written_before) {
            if constexpr (DeferringTarget<Target>)
                if (written != written_before && target.deferring())
                    target.id_row(row)[x] = BandTarget::kNoTriangle;
        };
        if (line) {  // the diamond test, with the line's own weights (points_lines.hpp)
            if constexpr (observes_pixels<S>())
                observe_line_coverage(*state.trace, grid, t, row_begin, row_end, width);
            const LineWeights weights(t, grid);
            auto unclamped_at = [&](std::int64_t x, int row) { return weights.at(x, row, false); };
            cover_line(t, grid, row_begin, row_end, width, [&](int row, std::int64_t x) {
                const std::uint64_t before = written;
                touch(target, row, x, x + 1);
                const std::array<float, 3> e = weights.at(x, row, true);
                fragment(row, x, target.depth_row(row), e[0], e[1], e[2], unclamped_at);
                final_color(row, x, before);
            });
        } else {
            const FixedEdges edges(t.X.fixed, t.Y.fixed);
            if constexpr (observes_pixels<S>())
                observe_coverage(*state.trace, edges, grid, t, row_begin, row_end, width);
            auto edges_at = [&](std::int64_t x, int row) {
                return std::array<float, 3>{float(edges.at(0, grid, x, row)),
                                            float(edges.at(1, grid, x, row)),
                                            float(edges.at(2, grid, x, row))};
            };
            auto scalar_span = [&](int row, std::int64_t x_begin, std::int64_t x_end, std::int64_t(&e)[3],
                                   const std::int64_t(&step)[3]) {
                touch(target, row, x_begin, x_end);
                float* depth = target.depth_row(row);
                for (std::int64_t x = x_begin; x < x_end;
                     ++x, e[0] += step[0], e[1] += step[1], e[2] += step[2])
                    fragment(row, x, depth, float(e[0]), float(e[1]), float(e[2]), edges_at);
            };
            if (small_triangle(edges, grid, row_begin, row_end)) {
                cover_small(edges, grid, row_begin, row_end, width,
                            [&](int row, std::int64_t x, const std::int64_t(&e)[3]) {
                                const std::uint64_t before = written;
                                touch(target, row, x, x + 1);
                                fragment(row, x, target.depth_row(row), float(e[0]), float(e[1]), float(e[2]),
                                         edges_at);
                                final_color(row, x, before);
                            });
            } else if constexpr (span_kernel_runs<R, S>()) {
                // The span kernel's doubles are exact while area2 < 2^53 (span_kernel.hpp); short spans
                // are cheaper in the scalar code than the kernel's per-span set-up.
                const bool exact =
                    signed_area2<std::int32_t, std::int64_t>(t.X.fixed, t.Y.fixed) < span::kMaxExactArea2;
                const span::GouraudTriangle gouraud = gouraud_triangle<R::color0>(t);
                if constexpr (DeferringTarget<Target>) colors_deferred = target.overdrawn();
                const span::Kernels& kernels = span::kernels();  // an out-of-line call: once a triangle
                if (colors_deferred) {
                    if constexpr (DeferringTarget<Target>)
                        defer_spans(kernels, gouraud, deferred_triangle(gouraud, edges, grid, exact), edges,
                                    grid, row_begin, row_end, target, tested, written);
                } else if (S::format == ColorFormat::rgba8 && exact) {
                    span_rows(kernels, gouraud, edges, grid, row_begin, row_end, target, tested, written);
                } else if (!exact) {
                    walk_spans(edges, grid, row_begin, row_end, width, scalar_span);
                } else if constexpr (S::format == ColorFormat::rgba32f) {
                    walk_spans(edges, grid, row_begin, row_end, width,
                               [&](int row, std::int64_t x_begin, std::int64_t x_end, std::int64_t(&e)[3],
                                   const std::int64_t(&step)[3]) {
                                   const int count = int(x_end - x_begin);
                                   if (count < span::kMinKernelSpan)
                                       return scalar_span(row, x_begin, x_end, e, step);
                                   tested += std::uint64_t(count);
                                   touch(target, row, x_begin, x_end);
                                   written += kernels.rgba32f(gouraud, span_start(e, step), count,
                                                              target.depth_row(row) + x_begin,
                                                              target.color_f32_row(row) + 4 * x_begin);
                               });
                }
            } else {
                walk_spans(edges, grid, row_begin, row_end, width, scalar_span);
            }
        }
    }
    if (!colors_deferred) stats.colors_computed += written;
    if constexpr (DeferringTarget<Target>) target.count_written(written);
    stats.fragments_tested += tested;
    stats.fragments_written += written;
}

}  // namespace detail

// Rasterizes rows [row_begin, row_end) of triangle t (already clamped to t's own rows) into the
// target (a RenderTarget, or a worker's BandTarget: band_target.hpp), each covered sample coloured by
// the draw's pixel stage (pixel_stage.hpp). S is the pixel state (stage6_output_merger.hpp); the grid
// and the edge mode are the draw's (Viewport). The two edge modes are two functions: one loop each,
// each small enough to keep its fragment code inlined.
// `line`: t is a line's (points_lines.hpp), decided in fixed point under either edge mode.
template <typename R, typename S, typename Target>
void rasterize_rows(const R& stage, const S& state, const SetupTriangle<R::Layout::varying_floats>& t,
                    const Viewport& vp, int row_begin, int row_end, Target& target, PipelineStats& stats,
                    bool line = false) {
    if constexpr (detail::small_kernel_runs<R, S>())
        if (!line && (detail::cover_small_rgba8<R::color0>(t, row_begin, row_end, target, stats) ||
                      detail::box_rgba8<R::color0>(t, row_begin, row_end, target, stats)))
            return;
    if (!S::default_grid && vp.float_edges && !line)
        detail::rasterize_rows<true>(stage, state, t, vp, row_begin, row_end, target, stats, false);
    else
        detail::rasterize_rows<false>(stage, state, t, vp, row_begin, row_end, target, stats, line);
}

}  // namespace softvs
