// span_kernel.cpp — the span kernels (span_kernel.hpp), compiled once per instruction set.
//
// CMake builds this file three times, with SOFTVS_SPAN_NS = sse2, avx2 or avx512 and the matching
// -m flags. Everything here is in that namespace or file-local, and nothing from a header is
// instantiated: an inline function emitted in an AVX-512 object could be the copy the linker keeps for
// the whole program, and crash a CPU without AVX-512.
#include "rasterizer/span_kernel.hpp"

// The intrinsics are static or gnu_inline always_inline: none is emitted as a shared symbol; the
// std::array instantiations are of this unit's own (internal) types.
#include <immintrin.h>
#include <array>

#ifndef SOFTVS_SPAN_NS
#error "SOFTVS_SPAN_NS names the instruction set this unit is compiled for"
#endif

namespace softvs::span::SOFTVS_SPAN_NS {
namespace {

// Lanes per step: one register of floats (SOFTVS_SPAN_LANES, set with the instruction set's flags).
constexpr int kLanes = SOFTVS_SPAN_LANES;
static_assert(kLanes == 4 || kLanes == 8 || kLanes == 16);
using f32v = float __attribute__((vector_size(4 * kLanes)));
using i32v = std::int32_t __attribute__((vector_size(4 * kLanes)));
using u32v = std::uint32_t __attribute__((vector_size(4 * kLanes)));
using f32h = float __attribute__((vector_size(2 * kLanes)));   // half the lanes,
using f64h = double __attribute__((vector_size(4 * kLanes)));  // as doubles (they are twice as wide)

// Constant-initialised (a dynamic initialiser here would run this unit's instructions at start-up).
#if SOFTVS_SPAN_LANES == 4
constexpr i32v kLaneIndex = {0, 1, 2, 3};
constexpr f64h kLowLanes = {0, 1}, kHighLanes = {2, 3};
inline f32v concat(f32h l, f32h h) { return __builtin_shufflevector(l, h, 0, 1, 2, 3); }
#elif SOFTVS_SPAN_LANES == 8
constexpr i32v kLaneIndex = {0, 1, 2, 3, 4, 5, 6, 7};
constexpr f64h kLowLanes = {0, 1, 2, 3}, kHighLanes = {4, 5, 6, 7};
inline f32v concat(f32h l, f32h h) { return __builtin_shufflevector(l, h, 0, 1, 2, 3, 4, 5, 6, 7); }
#else
constexpr i32v kLaneIndex = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
constexpr f64h kLowLanes = {0, 1, 2, 3, 4, 5, 6, 7}, kHighLanes = {8, 9, 10, 11, 12, 13, 14, 15};
inline f32v concat(f32h l, f32h h) {  // one vinsertf32x8 (a shuffle would zero-extend l and h first)
    return _mm512_insertf32x8(_mm512_castps256_ps512(l), h, 1);
}
#endif

// *p = m ? v : *p per lane: AVX-512 stores through a mask register (no load, no blend).
template <typename V, typename T>
inline void store_where(T* p, i32v m, V v);

// Lane-wise m ? a : b, for a comparison's mask m (all ones or all zeros per lane).
[[maybe_unused]] inline f32v select(i32v m, f32v a, f32v b) { return f32v((m & i32v(a)) | (~m & i32v(b))); }
[[maybe_unused]] inline i32v select(i32v m, i32v a, i32v b) { return (m & a) | (~m & b); }

template <typename V, typename T>
inline V load(const T* p) {
    V v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
}
template <typename V, typename T>
inline void store(T* p, V v) {
    __builtin_memcpy(p, &v, sizeof v);
}

template <typename V, typename T>
inline void store_where(T* p, i32v m, V v) {
#if SOFTVS_SPAN_LANES == 16
    _mm512_mask_storeu_epi32(p, _mm512_movepi32_mask(__m512i(m)), __m512i(v));
#elif SOFTVS_SPAN_LANES == 8 && defined(__AVX512VL__)
    _mm256_mask_storeu_epi32(p, _mm256_movepi32_mask(__m256i(m)), __m256i(v));
#else
    store(p, select(m, v, load<V>(p)));
#endif
}

// The instruction set's own max, min and float-to-int conversion (the vector types are the
// intrinsics' types). maxps(a, b) is a > b ? a : b and minps(a, b) is a < b ? a : b, so
// min(max(x, 0), 1) is hlsl::saturate's x > 0 ? (x < 1 ? x : 1) : 0 to the bit: NaN fails x > 0 and
// gives 0, -0 gives +0. cvtps2dq rounds by MXCSR, round-to-nearest-even in every pipeline thread
// (float_env.hpp), as to_unorm8's cvtss2si does.
#if SOFTVS_SPAN_LANES == 4
inline f32v max(f32v a, f32v b) { return _mm_max_ps(a, b); }
inline f32v min(f32v a, f32v b) { return _mm_min_ps(a, b); }
inline i32v round_to_int(f32v a) { return i32v(_mm_cvtps_epi32(a)); }
inline bool any(i32v m) { return _mm_movemask_ps(__m128(m)) != 0; }
#elif SOFTVS_SPAN_LANES == 8
inline f32v max(f32v a, f32v b) { return _mm256_max_ps(a, b); }
inline f32v min(f32v a, f32v b) { return _mm256_min_ps(a, b); }
inline i32v round_to_int(f32v a) { return i32v(_mm256_cvtps_epi32(a)); }
inline bool any(i32v m) { return _mm256_movemask_ps(__m256(m)) != 0; }
#else
inline f32v max(f32v a, f32v b) { return _mm512_max_ps(a, b); }
inline f32v min(f32v a, f32v b) { return _mm512_min_ps(a, b); }
inline i32v round_to_int(f32v a) { return i32v(_mm512_cvtps_epi32(a)); }
inline bool any(i32v m) { return _mm512_movepi32_mask(__m512i(m)) != 0; }
#endif

// to_unorm8 (target.hpp) per lane: saturate, * 255, round half to even.
inline i32v to_unorm8(f32v c) {
    const f32v one = f32v{} + 1.0f, zero = f32v{};
    return round_to_int(min(max(c, zero), one) * 255.0f);
}

// One edge function over kLanes consecutive pixels, as two vectors of doubles (exact integers).
struct EdgeLanes {
    f64h low, high;
    f32v rounded() const {  // float(E) per lane: one rounding of the exact value
        return concat(__builtin_convertvector(low, f32h), __builtin_convertvector(high, f32h));
    }
};

using Edges = std::array<EdgeLanes, 3>;

// The triangle's constants, one per lane, loaded once per span (the stores to depth and colour
// could alias the GouraudTriangle as far as the compiler knows, so it would reload them per step).
struct Constants {
    f32v inv_area2, z0, dz1, dz2, kw0, kw1, kw2, c0[4], dc1[4], dc2[4];
    explicit Constants(const GouraudTriangle& g) {
        const f32v one = f32v{} + 1.0f;
        inv_area2 = one * g.inv_area2, z0 = one * g.z0, dz1 = one * g.dz1, dz2 = one * g.dz2;
        kw0 = one * g.kw[0], kw1 = one * g.kw[1], kw2 = one * g.kw[2];
        for (int ch = 0; ch < 4; ++ch)
            c0[ch] = one * g.c0[ch], dc1[ch] = one * g.dc1[ch], dc2[ch] = one * g.dc2[ch];
    }
};

// The depth test and write for kLanes pixels whose edge functions are e; `live` masks the lanes
// inside the span. Returns the lanes that passed.
template <typename E>  // Edges or IntEdges
inline i32v depth_step(const Constants& g, const E& e, i32v live, float* depth) {
    const f32v e1 = e[1].rounded(), e2 = e[2].rounded();
    const f32v s1 = e1 * g.inv_area2, s2 = e2 * g.inv_area2;
    const f32v z = (g.z0 + s1 * g.dz1) + s2 * g.dz2;
    const f32v stored = load<f32v>(depth);
    const i32v passed = (z < stored) & live;
    store_where(depth, passed, z);
    return passed;
}

// COLOR0, perspective-correct, for kLanes pixels: the first kChannels channels.
struct Color {
    f32v c[4];
};
template <int kChannels = 4, typename E = Edges>
inline Color color_step(const Constants& g, const E& e) {
    const f32v e0 = e[0].rounded(), e1 = e[1].rounded(), e2 = e[2].rounded();
    const f32v p0 = e0 * g.kw0, p1 = e1 * g.kw1, p2 = e2 * g.kw2;
    const f32v inv_p = 1.0f / ((p0 + p1) + p2);
    const f32v q1 = p1 * inv_p, q2 = p2 * inv_p;
    Color out;
    for (int ch = 0; ch < kChannels; ++ch) out.c[ch] = (g.c0[ch] + q1 * g.dc1[ch]) + q2 * g.dc2[ch];
    return out;
}

// The 8-bit pixels of a Color. With kConstantAlpha, alpha is c0's byte: when dc1 = dc2 = 0,
// (c0 + q1*0) + q2*0 is c0 or, for c0 = -0, +0 — the same byte — provided q1 and q2 are finite (0*inf
// would be NaN, whose byte is 0). They are when every kw_i >= 2^-100: some E_i >= 1 (they are integers
// summing to area2 >= 1), so the sum of the p_i is a normal float >= 2^-100 even with FTZ, 1/sum is
// finite, and q_i = p_i * (1/sum) <= (1 + 2^-24)^2. The lesson's programs have alpha 1 everywhere.
template <bool kConstantAlpha>
inline i32v rgba8_pixels(const Color& c, i32v alpha) {
    const i32v a = kConstantAlpha ? alpha : to_unorm8(c.c[3]) << 24;
    return to_unorm8(c.c[0]) | (to_unorm8(c.c[1]) << 8) | (to_unorm8(c.c[2]) << 16) |
           a;  // bytes R, G, B, A in memory (little-endian)
}
bool constant_alpha(const GouraudTriangle& t) {
    constexpr float kMinWeight = 0x1p-100f;
    return t.dc1[3] == 0 && t.dc2[3] == 0 && t.kw[0] >= kMinWeight && t.kw[1] >= kMinWeight &&
           t.kw[2] >= kMinWeight;
}

// E at pixels x .. x + kLanes - 1 of a span whose first pixel has edge functions e and steps `step`:
// every product and sum is an integer below 2^53 for pixels in the span (|x * step| <= |E(x) -
// E(0)| <= area2), so exact, as stepping by adds (steps_of_lanes) is.
inline Edges lanes_at(const double* e, const double* step, int x) {
    Edges out;
    for (int i = 0; i < 3; ++i)
        out[i] = {e[i] + (kLowLanes + double(x)) * step[i], e[i] + (kHighLanes + double(x)) * step[i]};
    return out;
}
// The step from one whole step's lanes to the next's: kLanes pixels.
inline std::array<f64h, 3> steps_of_lanes(const double* step) {
    std::array<f64h, 3> out;
    for (int i = 0; i < 3; ++i) out[i] = (f64h{} + double(kLanes)) * step[i];
    return out;
}

// Runs `body(e, live, a, b)` over the span, kLanes pixels a step, with a and b pointing at the step's
// first pixel in two per-pixel buffers (kA and kB elements a pixel; kB = 0: no second buffer). The last,
// partial step works on copies of the span's tail so that nothing past the span is read or written.
template <int kA, int kB, typename A, typename B, typename Body>
inline void for_each_step(const SpanStart& s, int count, A* a, B* b, Body&& body) {
    int x = 0;
    if (count >= kLanes) {
        Edges e = lanes_at(s.e, s.step, 0);
        const std::array<f64h, 3> step = steps_of_lanes(s.step);
        for (; x + kLanes <= count; x += kLanes) {
            body(e, ~i32v{}, a + kA * x, b + kB * x);
            for (int i = 0; i < 3; ++i) e[i].low += step[i], e[i].high += step[i];
        }
    }
    if (x == count) return;
    const unsigned tail = unsigned(count - x);
    A a_tail[kA * kLanes] = {};
    B b_tail[(kB > 0 ? kB : 1) * kLanes] = {};
    __builtin_memcpy(a_tail, a + kA * x, sizeof(A) * kA * tail);
    if constexpr (kB > 0) __builtin_memcpy(b_tail, b + kB * x, sizeof(B) * kB * tail);
    body(lanes_at(s.e, s.step, x), kLaneIndex < int(tail), a_tail, b_tail);
    __builtin_memcpy(a + kA * x, a_tail, sizeof(A) * kA * tail);
    if constexpr (kB > 0) __builtin_memcpy(b + kB * x, b_tail, sizeof(B) * kB * tail);
}

inline std::uint64_t passed_lanes(i32v passed_count) {
    std::uint64_t n = 0;
    for (int j = 0; j < kLanes; ++j) n += std::uint32_t(-passed_count[j]);
    return n;
}

template <bool kConstantAlpha>
std::uint64_t rgba8_span(const Constants& g, const SpanStart& s, int count, float* depth,
                         std::uint8_t* color) {
    constexpr int kChannels = kConstantAlpha ? 3 : 4;
    const i32v alpha = to_unorm8(g.c0[3]) << 24;
    i32v passed = {};
    for_each_step<1, 4>(s, count, depth, color, [&](const Edges& e, i32v live, float* d, std::uint8_t* c) {
        const i32v pass = depth_step(g, e, live, d);
        const i32v rgba = rgba8_pixels<kConstantAlpha>(color_step<kChannels>(g, e), alpha);
        store_where(c, pass, rgba);
        passed += pass;  // -1 per passing lane
    });
    return passed_lanes(passed);
}

// A box's edge functions as 32-bit integers (span_kernel.hpp: every E of the box is below 2^31 in
// magnitude). The arithmetic is unsigned, modulo 2^32: a sum or product modulo 2^32 is the exact
// value's residue, so a lane of the box is exact whatever the intermediate values, and lanes outside
// it, which may wrap, are masked off. float(E) is one rounding of the exact integer, as in the scalar
// code; and E >= 0 is E > -1, so coverage is one integer comparison per edge with `left` (-1 on a
// left or horizontal edge, 0 on a right one).
struct IntEdgeLanes {
    u32v v;
    f32v rounded() const { return __builtin_convertvector(i32v(v), f32v); }
};
using IntEdges = std::array<IntEdgeLanes, 3>;

struct IntBox {
    std::uint32_t e[3], step[3], row_step[3];  // at the box's first pixel; per column; per row
    i32v left[3];
    explicit IntBox(const BoxStart& b) {
        for (int i = 0; i < 3; ++i) {
            e[i] = std::uint32_t(b.e[i]), step[i] = std::uint32_t(b.step[i]),
            row_step[i] = std::uint32_t(b.row_step[i]);
            left[i] = i32v{} + (b.right[i] ? 0 : -1);
        }
    }
    i32v covered(const IntEdges& lanes) const {
        return (i32v(lanes[0].v) > left[0]) & (i32v(lanes[1].v) > left[1]) & (i32v(lanes[2].v) > left[2]);
    }
};

// The box, row by row: rgba8_span's steps with the lanes the top-left rule does not cover masked
// off. A box is narrow, so most steps would be a span's partial last step (copied in and out);
// instead every step reads and writes kLanes pixels of the row itself, moved left to end at the row's
// end where it would pass it, the lanes outside the box masked (a lane outside it is written back as
// it was read: the row is this thread's alone). Every row has the same steps at the same columns, so
// each step's E offsets and lanes in the box are set up once, and a row's E is the row before's plus
// the row step: a step's E is then three adds (from scalars, with products and broadcasts, E and
// the coverage test took about a third of a step's time).
//
// kSteps > 0: the box is that many steps wide, known when compiled. Most boxes are one step (87 % of
// the 640x480 sphere's with 16 lanes), and with one the step's offsets and lanes in the box stay in
// registers instead of arrays on the stack read every row.
template <bool kConstantAlpha, int kSteps>
BoxCounts rgba8_box_steps(const Constants& g, const BoxStart& b, int first, int count, int rows, int width,
                          float* depth, std::uint8_t* color) {
    constexpr int kChannels = kConstantAlpha ? 3 : 4;
    constexpr int kMaxSteps = (kMaxBoxSide + 1 + kLanes - 1) / kLanes;  // at most kMaxBoxSide + 1 columns
    const i32v alpha = to_unorm8(g.c0[3]) << 24;
    i32v passed = {}, tested = {};
    const int last = first + count - 1, steps = kSteps > 0 ? kSteps : (count + kLanes - 1) / kLanes;
    const IntBox box(b);
    constexpr int kArraySteps = kSteps > 0 ? kSteps : kMaxSteps;
    int at[kArraySteps];
    u32v offset[kArraySteps][3];  // E at the step's lanes minus E at the row's first column
    i32v in_box[kArraySteps];
    for (int k = 0; k < steps; ++k) {
        const int x = first + k * kLanes;
        at[k] = x + kLanes <= width ? x : width - kLanes;
        const i32v column = kLaneIndex + at[k];
        in_box[k] = (column >= x) & (column <= last);
        for (int i = 0; i < 3; ++i) offset[k][i] = u32v(column - first) * box.step[i];
    }
    u32v row_e[3], row_step[3];  // E at the row's first column, and its step to the next row
    for (int i = 0; i < 3; ++i) row_e[i] = u32v{} + box.e[i], row_step[i] = u32v{} + box.row_step[i];
    for (int row = 0; row < rows; ++row) {
        float* const d = depth + std::ptrdiff_t(row) * width;
        std::uint8_t* const c = color + 4 * std::ptrdiff_t(row) * width;
        for (int k = 0; k < steps; ++k) {
            IntEdges e;
            for (int i = 0; i < 3; ++i) e[i].v = row_e[i] + offset[k][i];
            const i32v covered = box.covered(e) & in_box[k];
            if (!any(covered)) continue;  // a triangle fills at most half its box: skip the division
            tested += covered;
            const i32v pass = depth_step(g, e, covered, d + at[k]);
            store_where(c + 4 * at[k], pass,
                        rgba8_pixels<kConstantAlpha>(color_step<kChannels>(g, e), alpha));
            passed += pass;
        }
        for (int i = 0; i < 3; ++i) row_e[i] += row_step[i];
    }
    return {std::uint32_t(passed_lanes(tested)), std::uint32_t(passed_lanes(passed))};
}

template <bool kConstantAlpha>
BoxCounts rgba8_box_rows(const Constants& g, const BoxStart& b, int first, int count, int rows, int width,
                         float* depth, std::uint8_t* color) {
    if (count <= kLanes)
        return rgba8_box_steps<kConstantAlpha, 1>(g, b, first, count, rows, width, depth, color);
    return rgba8_box_steps<kConstantAlpha, 0>(g, b, first, count, rows, width, depth, color);
}

// A box in rows narrower than a step (an image narrower than kLanes): each row a span's, with its
// tail's copies.
template <bool kConstantAlpha>
BoxCounts rgba8_box_narrow(const Constants& g, const BoxStart& b, int first, int count, int rows, int width,
                           float* depth, std::uint8_t* color) {
    constexpr int kChannels = kConstantAlpha ? 3 : 4;
    const i32v alpha = to_unorm8(g.c0[3]) << 24;
    i32v left[3];
    for (int i = 0; i < 3; ++i) left[i] = i32v{} + (b.right[i] ? 0 : -1);
    i32v passed = {}, tested = {};
    SpanStart s{{double(b.e[0]), double(b.e[1]), double(b.e[2])},
                {double(b.step[0]), double(b.step[1]), double(b.step[2])}};
    for (int row = 0; row < rows; ++row, depth += width, color += 4 * width) {
        for_each_step<1, 4>(s, count, depth + first, color + 4 * first,
                            [&](const Edges& e, i32v live, float* d, std::uint8_t* c) {
                                i32v covered = live;
                                for (int i = 0; i < 3; ++i) {
                                    const f32v ei = e[i].rounded();
                                    covered &= (ei > 0.0f) | ((ei == 0.0f) & left[i]);
                                }
                                tested += covered;
                                const i32v pass = depth_step(g, e, covered, d);
                                store_where(c, pass,
                                            rgba8_pixels<kConstantAlpha>(color_step<kChannels>(g, e), alpha));
                                passed += pass;
                            });
        for (int i = 0; i < 3; ++i) s.e[i] += double(b.row_step[i]);
    }
    return {std::uint32_t(passed_lanes(tested)), std::uint32_t(passed_lanes(passed))};
}

template <bool kConstantAlpha>
BoxCounts rgba8_box_any(const Constants& g, const BoxStart& b, int first, int count, int rows, int width,
                        float* depth, std::uint8_t* color) {
    return width < kLanes ? rgba8_box_narrow<kConstantAlpha>(g, b, first, count, rows, width, depth, color)
                          : rgba8_box_rows<kConstantAlpha>(g, b, first, count, rows, width, depth, color);
}

// The spans of a walked triangle, for_each_step's steps without its tail's copies: as in the box, a
// last step that would pass the row's end is moved left to end there, the lanes outside the span
// masked (their E, from lanes_at at a negative offset, may be inexact; the span's lanes are exact).
template <bool kConstantAlpha>
std::uint64_t rgba8_rows_wide(const Constants& g, const double* step, const RowSpan* spans, int n, int width,
                              float* depth, std::uint8_t* color) {
    constexpr int kChannels = kConstantAlpha ? 3 : 4;
    const i32v alpha = to_unorm8(g.c0[3]) << 24;
    const std::array<f64h, 3> lane_step = steps_of_lanes(step);
    i32v passed = {};
    for (const RowSpan* s = spans; s != spans + n; ++s) {
        float* const d = depth + std::ptrdiff_t(s->row) * width;
        std::uint8_t* const c = color + 4 * std::ptrdiff_t(s->row) * width;
        auto draw = [&](const Edges& e, i32v live, int at) {
            const i32v pass = depth_step(g, e, live, d + at);
            store_where(c + 4 * at, pass, rgba8_pixels<kConstantAlpha>(color_step<kChannels>(g, e), alpha));
            passed += pass;
        };
        const int end = s->x + s->count;
        int x = s->x;
        if (s->count >= kLanes) {
            Edges e = lanes_at(s->e, step, 0);
            for (; x + kLanes <= end; x += kLanes) {
                draw(e, ~i32v{}, x);
                for (int i = 0; i < 3; ++i) e[i].low += lane_step[i], e[i].high += lane_step[i];
            }
        }
        if (x < end) {
            const int at = x + kLanes <= width ? x : width - kLanes;
            const i32v column = kLaneIndex + at;
            draw(lanes_at(s->e, step, at - s->x), (column >= x) & (column < end), at);
        }
    }
    return passed_lanes(passed);
}

template <bool kConstantAlpha>
void color_rgba8_span(const Constants& g, const SpanStart& s, int count, std::uint8_t* color) {
    constexpr int kChannels = kConstantAlpha ? 3 : 4;
    const i32v alpha = to_unorm8(g.c0[3]) << 24;
    for_each_step<4, 0>(
        s, count, color, static_cast<char*>(nullptr), [&](const Edges& e, i32v live, std::uint8_t* c, char*) {
            const i32v rgba = rgba8_pixels<kConstantAlpha>(color_step<kChannels>(g, e), alpha);
            store_where(c, live, rgba);
        });
}

void store_rgba32f(const Color& c, i32v mask, float* color) {
    for (int j = 0; j < kLanes; ++j)
        if (mask[j])
            for (int ch = 0; ch < 4; ++ch) color[4 * j + ch] = c.c[ch][j];
}

}  // namespace

std::uint64_t rgba8(const GouraudTriangle& triangle, const SpanStart& s, int count, float* depth,
                    std::uint8_t* color) {
    const Constants g(triangle);
    return constant_alpha(triangle) ? rgba8_span<true>(g, s, count, depth, color)
                                    : rgba8_span<false>(g, s, count, depth, color);
}

BoxCounts rgba8_box(const GouraudTriangle& triangle, const BoxStart& b, int first, int count, int rows,
                    int width, float* depth, std::uint8_t* color) {
    const Constants g(triangle);
    return constant_alpha(triangle) ? rgba8_box_any<true>(g, b, first, count, rows, width, depth, color)
                                    : rgba8_box_any<false>(g, b, first, count, rows, width, depth, color);
}

std::uint64_t rgba8_rows(const GouraudTriangle& triangle, const double* step, const RowSpan* spans, int count,
                         int width, float* depth, std::uint8_t* color) {
    if (width < kLanes) {  // rows narrower than a step (an image narrower than kLanes): span by span
        std::uint64_t written = 0;
        for (const RowSpan* s = spans; s != spans + count; ++s) {
            const SpanStart start{{s->e[0], s->e[1], s->e[2]}, {step[0], step[1], step[2]}};
            const std::ptrdiff_t first = std::ptrdiff_t(s->row) * width + s->x;
            written += rgba8(triangle, start, s->count, depth + first, color + 4 * first);
        }
        return written;
    }
    const Constants g(triangle);
    return constant_alpha(triangle) ? rgba8_rows_wide<true>(g, step, spans, count, width, depth, color)
                                    : rgba8_rows_wide<false>(g, step, spans, count, width, depth, color);
}

std::uint64_t rgba32f(const GouraudTriangle& triangle, const SpanStart& s, int count, float* depth,
                      float* color) {
    const Constants g(triangle);
    i32v passed = {};
    for_each_step<1, 4>(s, count, depth, color, [&](const Edges& e, i32v live, float* d, float* c) {
        const i32v pass = depth_step(g, e, live, d);
        store_rgba32f(color_step(g, e), pass, c);
        passed += pass;
    });
    return passed_lanes(passed);
}

std::uint64_t depth_only(const GouraudTriangle& triangle, const SpanStart& s, int count, float* depth,
                         std::uint32_t* ids, std::uint32_t id) {
    const Constants g(triangle);
    const i32v owner = i32v{} + std::int32_t(id);
    i32v passed = {};
    for_each_step<1, 1>(s, count, depth, ids, [&](const Edges& e, i32v live, float* d, std::uint32_t* o) {
        const i32v pass = depth_step(g, e, live, d);
        store_where(o, pass, owner);
        passed += pass;
    });
    return passed_lanes(passed);
}

void color_rgba8(const GouraudTriangle& triangle, const SpanStart& s, int count, std::uint8_t* color) {
    const Constants g(triangle);
    constant_alpha(triangle) ? color_rgba8_span<true>(g, s, count, color)
                             : color_rgba8_span<false>(g, s, count, color);
}

void color_rgba32f(const GouraudTriangle& triangle, const SpanStart& s, int count, float* color) {
    const Constants g(triangle);
    for_each_step<4, 0>(
        s, count, color, static_cast<char*>(nullptr),
        [&](const Edges& e, i32v live, float* c, char*) { store_rgba32f(color_step(g, e), live, c); });
}

}  // namespace softvs::span::SOFTVS_SPAN_NS
