// coverage.hpp — which pixel centres a set-up triangle covers, in fixed point: its three edge
// functions and the top-left rule, as the scanline walk applies them (stage5_scanline.hpp). Setup
// (stage3_setup.hpp) asks the same question of a small triangle before binning it.
#pragma once

#include <algorithm>
#include <cstdint>

#include "fixed_point.hpp"

namespace softvs::detail {

// The three edge functions of a set-up triangle in fixed point. Edge i runs from vertex i+1 to
// vertex i+2; E_i(P) = ex*(Py - Y1) - ey*(Px - X1) is twice the area of (v_{i+1}, v_{i+2}, P),
// positive inside (area2 > 0) and equal to area2 at vertex i. Exact in int64 (fixed_point.hpp).
struct FixedEdges {
    std::int64_t ex[3], ey[3], ox[3], oy[3];
    std::int32_t x_min, x_max;  // the vertices' extent in x
    FixedEdges(const std::int32_t (&X)[3], const std::int32_t (&Y)[3]) {
        for (int i = 0; i < 3; ++i) {
            const int a = (i + 1) % 3, b = (i + 2) % 3;
            ex[i] = std::int64_t(X[b]) - X[a], ey[i] = std::int64_t(Y[b]) - Y[a];
            ox[i] = X[a], oy[i] = Y[a];
        }
        x_min = std::min({X[0], X[1], X[2]}), x_max = std::max({X[0], X[1], X[2]});
    }
    // E_i at the pixel centre (x, row), and its steps to the next pixel, -2^B*ey, and row, 2^B*ex.
    std::int64_t at(int i, const fixed::Grid& grid, std::int64_t x, int row) const {
        return ex[i] * (grid.one * row + grid.half - oy[i]) - ey[i] * (grid.one * x + grid.half - ox[i]);
    }
    std::int64_t step(int i, const fixed::Grid& grid) const { return -grid.one * ey[i]; }
    std::int64_t row_step(int i, const fixed::Grid& grid) const { return grid.one * ex[i]; }
};

// The walk's rule at one pixel centre: a centre is inside a left edge (ey < 0) when E >= 0 and inside
// a right edge (ey > 0) when E > 0, and for the rows setup keeps a horizontal edge has E >= 0 (a top
// edge's centres are on or below it, a bottom edge's strictly above). So covered means E_i + bias_i > 0
// for all i, bias 1 except on right edges.
inline std::int64_t centre_bias(std::int64_t ey) { return ey > 0 ? 0 : 1; }
inline std::int64_t centre_bias(const FixedEdges& edges, int i) { return centre_bias(edges.ey[i]); }
inline bool centre_covered(const std::int64_t (&e)[3], const std::int64_t (&bias)[3]) {
    return e[0] + bias[0] > 0 && e[1] + bias[1] > 0 && e[2] + bias[2] > 0;
}

// Setup's test (stage3_setup.hpp) decides for triangles less than this many pixels wide and tall.
inline constexpr std::int64_t kTinyExtent = 8;

// Whether the triangle (X, Y) covers the pixel centre (x, row) or the one at (x + next_x, row + next_y),
// next = (0, 0), (1, 0) or (0, 1), both within its extent; true, as far as this says, for a triangle
// not less than kTinyExtent px wide and tall.
//
// E_i at a centre P (FixedEdges::at) is the cross product of the offsets from P of the edge's
// vertices a = i+1 and b = i+2, dxa*dyb - dxb*dya. The offsets are below 2^19 (8 px of 2^16
// subpixels), so it is exact in int64 with room to spare, and so are its steps. And
// f_i = E_i + bias_i - 1 >= 0 is centre_covered's E_i + bias_i > 0, so a centre is covered when no
// f_i is negative: when their OR is not. No branch but the answer's. Not inlined: inlined into
// setup's function it spilled most of its values there (docs/performance.md).
[[gnu::noinline]] inline bool covers_centre(const std::int32_t (&X)[3], const std::int32_t (&Y)[3],
                                            const fixed::Grid& grid, std::int64_t x, int row, int next_x,
                                            int next_y) {
    const std::int64_t tiny = kTinyExtent << grid.bits;
    if (std::int64_t(std::max({X[0], X[1], X[2]})) - std::min({X[0], X[1], X[2]}) >= tiny ||
        std::int64_t(std::max({Y[0], Y[1], Y[2]})) - std::min({Y[0], Y[1], Y[2]}) >= tiny)
        return true;
    const std::int64_t px = (x << grid.bits) + grid.half, py = (std::int64_t(row) << grid.bits) + grid.half;
    const std::int64_t dx[3] = {X[0] - px, X[1] - px, X[2] - px}, dy[3] = {Y[0] - py, Y[1] - py, Y[2] - py};
    std::int64_t here = 0, there = 0;  // the ORs of f_i at the two centres
    for (int i = 0; i < 3; ++i) {
        const int a = (i + 1) % 3, b = (i + 2) % 3;
        const std::int64_t ex = dx[b] - dx[a], ey = dy[b] - dy[a];
        const std::int64_t f = dx[a] * dy[b] - dx[b] * dy[a] + centre_bias(ey) - 1;
        here |= f;
        // E's steps: -2^B*ey per column, 2^B*ex per row (FixedEdges::step, row_step).
        there |= f + ((ex * next_y - ey * next_x) << grid.bits);
    }
    return (here & there) >= 0;  // the sign of an AND: whether either OR is >= 0
}

}  // namespace softvs::detail
