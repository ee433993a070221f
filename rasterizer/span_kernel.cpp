// span_kernel.cpp — the span kernels (span_kernel.hpp), compiled once per instruction set.
//
// CMake builds this file three times, with SOFTVS_SPAN_NS = sse2, avx2 or avx512 and the matching
// -m flags. Everything here is in that namespace or file-local, and nothing from a header is
// instantiated: an inline function emitted in an AVX-512 object could be the copy the linker keeps for
// the whole program, and crash a CPU without AVX-512.
#include "rasterizer/span_kernel.hpp"

// The intrinsics are static or gnu_inline always_inline: none is emitted as a shared symbol.
#include <immintrin.h>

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
inline f32v concat(f32h l, f32h h) {
    return __builtin_shufflevector(l, h, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
}
#endif

// Lane-wise m ? a : b, for a comparison's mask m (all ones or all zeros per lane).
inline f32v select(i32v m, f32v a, f32v b) { return f32v((m & i32v(a)) | (~m & i32v(b))); }
inline i32v select(i32v m, i32v a, i32v b) { return (m & a) | (~m & b); }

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

// The instruction set's own max, min and float-to-int conversion (the vector types are the
// intrinsics' types). maxps(a, b) is a > b ? a : b and minps(a, b) is a < b ? a : b, so
// min(max(x, 0), 1) is hlsl::saturate's x > 0 ? (x < 1 ? x : 1) : 0 to the bit: NaN fails x > 0 and
// gives 0, -0 gives +0. cvtps2dq rounds by MXCSR, round-to-nearest-even in every pipeline thread
// (float_env.hpp), as to_unorm8's cvtss2si does.
#if SOFTVS_SPAN_LANES == 4
inline f32v max(f32v a, f32v b) { return _mm_max_ps(a, b); }
inline f32v min(f32v a, f32v b) { return _mm_min_ps(a, b); }
inline i32v round_to_int(f32v a) { return i32v(_mm_cvtps_epi32(a)); }
#elif SOFTVS_SPAN_LANES == 8
inline f32v max(f32v a, f32v b) { return _mm256_max_ps(a, b); }
inline f32v min(f32v a, f32v b) { return _mm256_min_ps(a, b); }
inline i32v round_to_int(f32v a) { return i32v(_mm256_cvtps_epi32(a)); }
#else
inline f32v max(f32v a, f32v b) { return _mm512_max_ps(a, b); }
inline f32v min(f32v a, f32v b) { return _mm512_min_ps(a, b); }
inline i32v round_to_int(f32v a) { return i32v(_mm512_cvtps_epi32(a)); }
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

// The depth test and write and the COLOR0 interpolation for kLanes pixels whose edge functions are
// e0, e1, e2; `live` masks the lanes inside the span. Returns the lanes that passed, and the four
// channels in `c`.
struct Step {
    i32v passed;
    f32v c[4];
};
template <int kChannels = 4>
inline Step shade(const Constants& g, const EdgeLanes (&e)[3], i32v live, float* depth) {
    const f32v e0 = e[0].rounded(), e1 = e[1].rounded(), e2 = e[2].rounded();
    const f32v s1 = e1 * g.inv_area2, s2 = e2 * g.inv_area2;
    const f32v z = (g.z0 + s1 * g.dz1) + s2 * g.dz2;
    const f32v stored = load<f32v>(depth);
    Step out;
    out.passed = (z < stored) & live;
    store(depth, select(out.passed, z, stored));

    const f32v p0 = e0 * g.kw0, p1 = e1 * g.kw1, p2 = e2 * g.kw2;
    const f32v inv_p = 1.0f / ((p0 + p1) + p2);
    const f32v q1 = p1 * inv_p, q2 = p2 * inv_p;
    for (int ch = 0; ch < kChannels; ++ch) out.c[ch] = (g.c0[ch] + q1 * g.dc1[ch]) + q2 * g.dc2[ch];
    return out;
}

// Runs `body(e, live, depth_at_x, color_at_x)` over the span, kLanes pixels a step; the last,
// partial step works on copies of the span's tail so that nothing past the span is read or written.
template <typename Pixel, typename Body>
inline void for_each_step(const SpanStart& s, int count, float* depth, Pixel* color, Body&& body) {
    EdgeLanes e[3];
    f64h step[3];
    for (int i = 0; i < 3; ++i) {
        e[i] = {s.e[i] + kLowLanes * s.step[i], s.e[i] + kHighLanes * s.step[i]};
        step[i] = (f64h{} + double(kLanes)) * s.step[i];
    }
    int x = 0;
    for (; x + kLanes <= count; x += kLanes) {
        body(e, ~i32v{}, depth + x, color + 4 * x);
        for (int i = 0; i < 3; ++i) e[i].low += step[i], e[i].high += step[i];
    }
    if (x == count) return;
    const unsigned tail = unsigned(count - x);
    float depth_tail[kLanes] = {};
    Pixel color_tail[4 * kLanes] = {};
    __builtin_memcpy(depth_tail, depth + x, sizeof(float) * tail);
    __builtin_memcpy(color_tail, color + 4 * x, sizeof(Pixel) * 4 * tail);
    body(e, kLaneIndex < int(tail), depth_tail, color_tail);
    __builtin_memcpy(depth + x, depth_tail, sizeof(float) * tail);
    __builtin_memcpy(color + 4 * x, color_tail, sizeof(Pixel) * 4 * tail);
}

inline std::uint64_t passed_lanes(i32v passed_count) {
    std::uint64_t n = 0;
    for (int j = 0; j < kLanes; ++j) n += std::uint32_t(-passed_count[j]);
    return n;
}

}  // namespace

namespace {
// The 8-bit kernel, with alpha interpolated or, kConstantAlpha, known to be c0's: when dc1 = dc2 = 0,
// (c0 + q1*0) + q2*0 is c0 or, for c0 = -0, +0 — the same byte — provided q1 and q2 are finite (0*inf
// would be NaN, whose byte is 0). They are when every kw_i >= 2^-100: some E_i >= 1 (they are integers
// summing to area2 >= 1), so the sum of the p_i is a normal float >= 2^-100 even with FTZ, 1/sum is
// finite, and q_i = p_i * (1/sum) <= (1 + 2^-24)^2. The lesson's programs have alpha 1 everywhere.
template <bool kConstantAlpha>
std::uint64_t rgba8_span(const Constants& g, const SpanStart& s, int count, float* depth,
                         std::uint8_t* color) {
    const i32v alpha = kConstantAlpha ? to_unorm8(g.c0[3]) << 24 : i32v{};
    i32v passed = {};
    for_each_step(s, count, depth, color, [&](const EdgeLanes(&e)[3], i32v live, float* d, std::uint8_t* c) {
        const Step st = shade < kConstantAlpha ? 3 : 4 > (g, e, live, d);
        const i32v a = kConstantAlpha ? alpha : to_unorm8(st.c[3]) << 24;
        const i32v rgba = to_unorm8(st.c[0]) | (to_unorm8(st.c[1]) << 8) | (to_unorm8(st.c[2]) << 16) |
                          a;  // bytes R, G, B, A in memory (little-endian)
        store(c, select(st.passed, rgba, load<i32v>(c)));
        passed += st.passed;  // -1 per passing lane
    });
    return passed_lanes(passed);
}
}  // namespace

std::uint64_t rgba8(const GouraudTriangle& triangle, const SpanStart& s, int count, float* depth,
                    std::uint8_t* color) {
    const Constants g(triangle);
    constexpr float kMinWeight = 0x1p-100f;
    const bool constant_alpha = triangle.dc1[3] == 0 && triangle.dc2[3] == 0 &&
                                triangle.kw[0] >= kMinWeight && triangle.kw[1] >= kMinWeight &&
                                triangle.kw[2] >= kMinWeight;
    return constant_alpha ? rgba8_span<true>(g, s, count, depth, color)
                          : rgba8_span<false>(g, s, count, depth, color);
}

std::uint64_t rgba32f(const GouraudTriangle& triangle, const SpanStart& s, int count, float* depth,
                      float* color) {
    const Constants g(triangle);
    i32v passed = {};
    for_each_step(s, count, depth, color, [&](const EdgeLanes(&e)[3], i32v live, float* d, float* c) {
        const Step st = shade(g, e, live, d);
        for (int j = 0; j < kLanes; ++j)
            if (st.passed[j])
                for (int ch = 0; ch < 4; ++ch) c[4 * j + ch] = st.c[ch][j];
        passed += st.passed;
    });
    return passed_lanes(passed);
}

}  // namespace softvs::span::SOFTVS_SPAN_NS
