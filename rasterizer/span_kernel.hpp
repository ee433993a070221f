// span_kernel.hpp — the default pixel state's inner loop: one span of one row, 8 pixels a step.
//
// This is stage 5's fragment code (stage5_scanline.hpp) for the commonest case, a program without a
// pixel stage whose COLOR0 is interpolated perspective-correct and written as the pixel's colour (the
// D3D9 fixed-function pixel stage), under the default state (LESS, depth write, replace). Each lane
// does exactly the scalar code's IEEE operations in the same order — no FMA, no reciprocal
// approximation, the same rounding — so the image is the same to the bit, whichever kernel runs:
//
//   e_i   = float(E_i)                                   the exact integer edge functions, rounded once
//   z     = (z0 + e1*inv_area2*dz1) + e2*inv_area2*dz2   depth, screen-linear; LESS; write
//   q_i   = (e_i*kw_i) / ((e0*kw0 + e1*kw1) + e2*kw2)     perspective-correct weights (as 1/x, then *)
//   c     = (c0 + q1*dc1) + q2*dc2                        COLOR0, per channel
//   rgba8 = round_half_even(saturate(c) * 255)            D3D's UNORM conversion (NaN -> 0)
//
// The edge functions are exact int64 in the scalar code. Here they are doubles: a covered pixel's E_i
// lies in [0, area2], so while area2 < 2^53 every E_i of the span, and every step between two of
// them, is an integer a double holds exactly, and float(double(E)) is float(E). The caller checks
// area2 and keeps the scalar loop for larger triangles (possible only far into the guard band).
//
// The kernels are compiled once per instruction set (span_kernel.cpp: SSE2, AVX2, AVX-512) and the
// best one the CPU and OS support is chosen at run time (span_dispatch.cpp). The vectors are GCC/Clang
// vector extensions: plain IEEE operations per lane, in the source's order, for both compilers — no
// library in between whose emulations (of float conversion, min/max with NaN) we would have to audit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "rasterizer/triage_kernel.hpp"
#include "rasterizer/window_kernel.hpp"

namespace softvs::span {

// Per triangle: what the scalar fragment code reads from SetupTriangle, COLOR0's floats only.
struct GouraudTriangle {
    float inv_area2, z0, dz1, dz2;
    float kw[3];
    float c0[4], dc1[4], dc2[4];
};

// Per span: the edge functions at its first pixel centre and their step to the next pixel.
struct SpanStart {
    double e[3], step[3];
};

// A triangle's pixel box, row by row (a triangle of up to a few thousand pixels, whose per-row span
// bounds and kernel calls would cost more than the box's uncovered lanes): the edge functions at the box's
// first pixel centre, their steps per pixel and per row, and which edges are right edges. A pixel is covered
// when E_i >= 0 on every left or horizontal edge and > 0 on every right one: the walk's top-left rule
// (stage5_scanline.hpp's cover_small). Every E_i of the box is below 2^31 in magnitude (kMaxBoxSide),
// and so are its steps: the kernel computes them in 32-bit integers.
struct BoxStart {
    std::int32_t e[3], step[3], row_step[3];
    bool right[3];
};
// A row of a walked triangle too large for the box kernel: its span's first pixel and length, E at
// that pixel (exact integers), and the row, counted from the row the kernel's pointers start at.
struct RowSpan {
    double e[3];
    int row, x, count;
};
// A box's pixels covered (depth-tested) and written: at most 97 * 97 each. 32 bits, so that the pair
// comes back in one register: a pair of 64-bit counts comes back in two, which the caller stores and
// reloads as one 16-byte vector, a load the CPU cannot forward from the two stores.
struct BoxCounts {
    std::uint32_t tested, written;
};

// One span of `count` pixels: depth and colour point at its first pixel. Returns the fragments that
// passed the depth test (written).
using Rgba8Kernel = std::uint64_t (*)(const GouraudTriangle&, const SpanStart&, int count, float* depth,
                                      std::uint8_t* color);
using Rgba32fKernel = std::uint64_t (*)(const GouraudTriangle&, const SpanStart&, int count, float* depth,
                                        float* color);

// Deferred shading (band_target.hpp) splits the same work in two: the depth test and write,
// recording which triangle (`id`) each passing pixel now shows, and later the colour of the pixels a
// triangle kept, computed once per pixel whatever the overdraw.
using DepthKernel = std::uint64_t (*)(const GouraudTriangle&, const SpanStart&, int count, float* depth,
                                      std::uint32_t* ids, std::uint32_t id);
// A box of `rows` rows of `count` pixels from column `first`, in rows of `width` pixels stored
// contiguously (BandTarget's and RenderTarget's); depth and colour point at the first row's pixel 0.
// Pixels of those rows outside the box may be read and written back unchanged.
using Rgba8BoxKernel = BoxCounts (*)(const GouraudTriangle&, const BoxStart&, int first, int count, int rows,
                                     int width, float* depth, std::uint8_t* color);
// A walked triangle's spans (`spans` of them; E steps by step[i] a pixel) in one call, in rows of
// `width` pixels stored contiguously; depth and colour point at pixel 0 of the row spans count from.
// Pixels of those rows outside the spans may be read and written back unchanged. Returns the
// fragments written.
using Rgba8RowsKernel = std::uint64_t (*)(const GouraudTriangle&, const double* step, const RowSpan* spans,
                                          int count, int width, float* depth, std::uint8_t* color);
using ColorRgba8Kernel = void (*)(const GouraudTriangle&, const SpanStart&, int count, std::uint8_t* color);
using ColorRgba32fKernel = void (*)(const GouraudTriangle&, const SpanStart&, int count, float* color);

enum class Isa { sse2, avx2, avx512 };
std::string_view to_string(Isa isa);

struct Kernels {
    Isa isa;
    Rgba8Kernel rgba8;
    Rgba8BoxKernel rgba8_box;
    Rgba8RowsKernel rgba8_rows;
    Rgba32fKernel rgba32f;
    DepthKernel depth_only;
    ColorRgba8Kernel color_rgba8;
    ColorRgba32fKernel color_rgba32f;
    WindowLanesKernel window_lanes;  // not a span's: the vertex stage's, dispatched with them
    TriageKernel triage;             // setup's; null where the set has none (SSE2's)
    // The box kernel takes triangles at most this many pixels wide and tall (at most kMaxBoxSide):
    // with 4 lanes a step, a large box's uncovered lanes cost more than the walk (docs/performance.md).
    int box_side;
    // The vertex stage runs a program in this many lanes (hlsl_lanes.hpp): 4 under SSE2, 8 (an AVX
    // register) under AVX2 and AVX-512 (16, in a ZMM register, measured slower: docs/performance.md).
    int vertex_lanes;
};

// Whether this CPU (and its OS) runs `isa`'s kernels.
bool supported(Isa isa);
// The kernels of one instruction set (for tests and benchmarks: every supported one must give the
// same bytes).
Kernels kernels_for(Isa isa);
// The kernels the pipeline uses: the best supported set, or the one the environment variable
// SOFTVS_SPAN_ISA names (sse2, avx2, avx512; for measuring one against another), chosen once.
const Kernels& kernels();

// The box kernel takes triangles at most this many pixels wide and tall (Kernels::box_side, when
// their colour is written at once, under the default 8 subpixel bits): E over their box, |ex| |Py - Y1| +
// |ey| |Px - X1|, stays below 2 * (97 * 256)^2 < 1.24e9 < 2^31 in 1/256 px units (stage5_scanline.hpp's
// box_rgba8 asserts it; the bound allows up to 126). A choice, measured on the sphere scenes
// (docs/performance.md): 32, 48, 64, 96 and 126 px under AVX-512, 32 and 96 under AVX2 and SSE2.
inline constexpr int kMaxBoxSide = 96;

// The largest area2 for which the doubles are exact (see above).
inline constexpr std::int64_t kMaxExactArea2 = std::int64_t(1) << 53;
// Where a kernel is called once per span (rgba32f, the deferred depth test, the deferred colours),
// spans shorter than this go to the scalar code: the call's set-up (broadcasting the triangle's
// constants, the tail's copies) is not worth it for a pixel or two. A choice, not a measured optimum.
// rgba8_rows takes every span of its triangle: it sets up once for all of them.
inline constexpr int kMinKernelSpan = 4;

}  // namespace softvs::span

namespace softvs {

// The lanes the vertex stage runs a program in: `requested` (4, or 8 with AVX2) when this CPU has its
// instruction set (std::runtime_error otherwise, as for SOFTVS_SPAN_ISA); with 0, those the
// environment variable SOFTVS_VERTEX_LANES names (for measuring one against another, read once), or
// else the span kernels' set's (kernels(): the best the CPU has, or SOFTVS_SPAN_ISA's), or 4 when
// `widest` is below 8.
int vertex_lanes(int requested = 0, int widest = 8);

}  // namespace softvs
