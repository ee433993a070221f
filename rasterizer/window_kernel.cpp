// window_kernel.cpp — the window kernel (window_kernel.hpp), compiled once per instruction set as the
// span kernels are (span_kernel.cpp: everything here is in that set's namespace or file-local, and
// nothing from a header but the plain WindowVertex is used).
#include "rasterizer/window_kernel.hpp"

#include <immintrin.h>

#include <cstddef>

#ifndef SOFTVS_SPAN_NS
#error "SOFTVS_SPAN_NS names the instruction set this unit is compiled for"
#endif

namespace softvs::span::SOFTVS_SPAN_NS {
namespace {

// The second 16-byte block's third word holds `valid` in its low byte and `code` in the next.
static_assert(offsetof(WindowVertex, valid) == 24 && offsetof(WindowVertex, code) == 25);

using f64x4 = double __attribute__((vector_size(32)));  // two SSE2 registers, or one AVX register
using i64x4 = std::int64_t __attribute__((vector_size(32)));
using f32x4 = float __attribute__((vector_size(16)));
using i32x4 = std::int32_t __attribute__((vector_size(16)));

f32x4 load4(const float* p) {
    f32x4 v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
}

// round_to_int (rounding.hpp) per lane: cvtsd2si's rounding by MXCSR (nearest even in every pipeline
// thread). A valid vertex's X and Y are below 2^30 in magnitude (fixed_point.hpp), where the 32-bit
// conversion is the 64-bit one's low half.
i32x4 round_to_int32(f64x4 v) {
#if SOFTVS_SPAN_LANES == 4
    const __m128i lo = _mm_cvtpd_epi32(_mm_setr_pd(v[0], v[1])),
                  hi = _mm_cvtpd_epi32(_mm_setr_pd(v[2], v[3]));
    return i32x4(_mm_unpacklo_epi64(lo, hi));
#else
    return i32x4(_mm256_cvtpd_epi32(__m256d(v)));
#endif
}

f64x4 abs(f64x4 v) { return f64x4(i64x4(v) & 0x7fff'ffff'ffff'ffff); }  // the sign bit cleared

}  // namespace

void window_lanes(const float* px, const float* py, const float* pz, const float* pw, int n,
                  const WindowParams& p, WindowVertex* windows) {
    const f32x4 wf = load4(pw);
    const f64x4 x = __builtin_convertvector(load4(px), f64x4), y = __builtin_convertvector(load4(py), f64x4),
                z = __builtin_convertvector(load4(pz), f64x4), w = __builtin_convertvector(wf, f64x4);
    // outcode: bit i when the vertex is outside plane i (stage2_clip.hpp's plane_distance < 0).
    i64x4 code = {};
    const f64x4 distance[7] = {w - p.min_w, z, w - z, x + p.gx * w, p.gx * w - x, y + p.gy * w, p.gy * w - y};
    for (int plane = 0; plane < 7; ++plane) code |= (distance[plane] < 0.0) & (std::int64_t(1) << plane);
    // to_window: WindowPosition, then snapped.
    const f64x4 inv_w = 1.0 / w;
    const f64x4 xw = (x * inv_w + 1.0) * 0.5 * p.width - p.sample_dx;
    const f64x4 yw = (1.0 - y * inv_w) * 0.5 * p.height - p.sample_dy;
    const f64x4 zw = z * inv_w;
    const i64x4 valid64 =
        (abs(xw) <= p.max_window) & (abs(yw) <= p.max_window) & (abs(zw) < __builtin_inf()) & (w > 0.0);
    const i32x4 valid = __builtin_convertvector(valid64, i32x4);  // -1 or 0
    const i32x4 zero = {};
    // The fields of four WindowVertex, one vector each; an invalid vertex is all zeros (`valid` false),
    // as snapped() makes it.
    const i32x4 fixed_x = p.float_edges ? zero : round_to_int32(xw * p.one);
    const i32x4 fixed_y = p.float_edges ? zero : round_to_int32(yw * p.one);
    const i32x4 float_x = p.float_edges ? i32x4(__builtin_convertvector(xw, f32x4)) : zero;
    const i32x4 float_y = p.float_edges ? i32x4(__builtin_convertvector(yw, f32x4)) : zero;
    // The outcode is kept for an invalid vertex too: clipping reads it. X is kUnreadyX unless valid
    // and inside every plane.
    const i32x4 code32 = __builtin_convertvector(code, i32x4);
    const i32x4 ready = valid & (code32 == 0);
    __m128 r0 = __m128((fixed_x & ready) | (kUnreadyX & ~ready)), r1 = __m128(fixed_y & valid),
           r2 = __m128(float_x & valid), r3 = __m128(float_y & valid);
    __m128 r4 = __m128(i32x4(__builtin_convertvector(zw, f32x4)) & valid), r5 = __m128(i32x4(wf) & valid),
           r6 = __m128((valid & 1) | (code32 << 8)), r7 = __m128(zero);  // valid, code, then padding
    _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
    _MM_TRANSPOSE4_PS(r4, r5, r6, r7);
    const __m128 first[4] = {r0, r1, r2, r3}, second[4] = {r4, r5, r6, r7};
    for (int k = 0; k < n; ++k) {
        auto* out = reinterpret_cast<__m128i*>(windows + k);
        _mm_store_si128(out, __m128i(first[k])), _mm_store_si128(out + 1, __m128i(second[k]));
    }
}

}  // namespace softvs::span::SOFTVS_SPAN_NS
