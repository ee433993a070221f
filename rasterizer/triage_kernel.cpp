// triage_kernel.cpp — the triage kernel (triage_kernel.hpp), compiled once per instruction set as the
// span kernels are (span_kernel.cpp: everything here is in that set's namespace or file-local, and
// nothing from a header but the plain WindowVertex is used). AVX-512 and AVX2 define it; SSE2 has no
// signed 32 x 32 -> 64-bit multiply for the areas.
#include "rasterizer/triage_kernel.hpp"

#include <immintrin.h>

#ifndef SOFTVS_SPAN_NS
#error "SOFTVS_SPAN_NS names the instruction set this unit is compiled for"
#endif

namespace softvs::span::SOFTVS_SPAN_NS {
namespace {
// Both kernels read a vertex's X and Y as one 8-byte pair, 32 bytes apart.
static_assert(sizeof(WindowVertex) == 32 && offsetof(WindowVertex, X) == 0 && offsetof(WindowVertex, Y) == 4);
// coverage.hpp's kTinyExtent: the centre test decides for triangles less than this many pixels
// wide and tall (a copy: this unit includes no other header; triage_kernel_test probes both sides of it).
[[maybe_unused]] constexpr int kTinyExtent = 8;
}  // namespace
}  // namespace softvs::span::SOFTVS_SPAN_NS

#if SOFTVS_SPAN_LANES == 16
namespace softvs::span::SOFTVS_SPAN_NS {
namespace {

// The first n of 16 lanes (none for n <= 0).
__mmask16 first_lanes(int n) { return __mmask16(n >= 16 ? 0xffff : (1u << (n < 0 ? 0 : n)) - 1); }

// Vertex `which` (0, 1, 2) of 16 triangles from their 48 consecutive indices r0, r1, r2.
__m512i vertex_indices(int which, __m512i r0, __m512i r1, __m512i r2) {
    alignas(64) std::int32_t from_first_two[16], from_third[16];
    for (int k = 0; k < 16; ++k) {
        const int e = 3 * k + which;  // its place in the 48
        from_first_two[k] = e < 32 ? e : 0;
        from_third[k] = e < 32 ? k : 16 + (e - 32);
    }
    const __m512i t = _mm512_permutex2var_epi32(r0, _mm512_load_si512(from_first_two), r1);
    return _mm512_permutex2var_epi32(t, _mm512_load_si512(from_third), r2);
}

// 16 triangles' (X, Y) pairs: xy[h][v] holds vertex v of triangles 8h .. 8h + 7, a pair per 64 bits.
struct Loaded {
    __mmask16 in_range;  // the lanes of triangles whose indices are all in range
    __m512i xy[2][3];
};
// Triangles 0 .. n - 1 (n <= 16) from `indices` on.
Loaded load_vertices(const TriageParams& p, const std::uint32_t* indices, int n) {
    const __m512i r0 = _mm512_maskz_loadu_epi32(first_lanes(3 * n), indices);
    const __m512i r1 = _mm512_maskz_loadu_epi32(first_lanes(3 * n - 16), indices + 16);
    const __m512i r2 = _mm512_maskz_loadu_epi32(first_lanes(3 * n - 32), indices + 32);
    const __m512i vertices = _mm512_set1_epi32(std::int32_t(p.vertices));
    Loaded g;
    g.in_range = first_lanes(n);
    __m512i offsets[3];
    for (int v = 0; v < 3; ++v) {
        const __m512i index = vertex_indices(v, r0, r1, r2);
        g.in_range &= _mm512_cmplt_epu32_mask(index, vertices);
        offsets[v] = index;
    }
    // Scalar loads, not AVX-512's gathers: measured faster (docs/performance.md). An index out of range reads
    // vertex 0 instead (vertices > 0).
    alignas(64) std::uint32_t safe[3][16];
    for (int v = 0; v < 3; ++v) _mm512_store_si512(safe[v], _mm512_maskz_mov_epi32(g.in_range, offsets[v]));
    alignas(64) std::int64_t xy[3][16];
    for (int k = 0; k < 16; ++k)
        for (int v = 0; v < 3; ++v) __builtin_memcpy(&xy[v][k], &p.windows[safe[v][k]], 8);
    for (int v = 0; v < 3; ++v)
        g.xy[0][v] = _mm512_load_si512(&xy[v][0]), g.xy[1][v] = _mm512_load_si512(&xy[v][8]);
    return g;
}

// 16 triangles' vertex coordinates as int32 lanes: X[v] and Y[v] of vertex v.
struct Vertices16 {
    __m512i X[3], Y[3];
};
Vertices16 split(const Loaded& g) {
    alignas(64) std::int32_t even[16], odd[16];
    for (int k = 0; k < 16; ++k) even[k] = 2 * k, odd[k] = 2 * k + 1;
    Vertices16 v;
    for (int i = 0; i < 3; ++i) {
        v.X[i] = _mm512_permutex2var_epi32(g.xy[0][i], _mm512_load_si512(even), g.xy[1][i]);
        v.Y[i] = _mm512_permutex2var_epi32(g.xy[0][i], _mm512_load_si512(odd), g.xy[1][i]);
    }
    return v;
}

__m512i min3(__m512i a, __m512i b, __m512i c) { return _mm512_min_epi32(a, _mm512_min_epi32(b, c)); }
__m512i max3(__m512i a, __m512i b, __m512i c) { return _mm512_max_epi32(a, _mm512_max_epi32(b, c)); }

// The grid's first_centre_at_or_after, -((half - v) >> bits), per lane.
__m512i first_centre(__m512i v, __m512i half, __m128i bits) {
    return _mm512_sub_epi32(_mm512_setzero_si512(), _mm512_sra_epi32(_mm512_sub_epi32(half, v), bits));
}
// Lanes 8h .. 8h + 7 of 32-bit v, sign-extended to 64 bits.
__m512i widen(__m512i v, int h) {  // (the extract's lane index must be a constant)
    return _mm512_cvtepi32_epi64(h == 0 ? _mm512_castsi512_si256(v) : _mm512_extracti64x4_epi64(v, 1));
}
// a * b - c * d per 64-bit lane, from sign-extended 32-bit values (vpmuldq's signed 32 x 32 -> 64).
__m512i cross(__m512i a, __m512i b, __m512i c, __m512i d) {
    return _mm512_sub_epi64(_mm512_mul_epi32(a, b), _mm512_mul_epi32(c, d));
}
// Two masks of 8 triangles each as one of 16.
__mmask16 join(__mmask8 low, __mmask8 high) { return __mmask16(low | (unsigned(high) << 8)); }

// The classes of 16 triangles, in the lanes of `ready` (all valid, all inside): as setup decides them
// (stage3_setup.hpp's setup_facing and setup_oriented, coverage.hpp's covers_centre). A ready
// vertex's coordinates are within the guard band (|X|, |Y| <= 2^29 + 1/2 px, fixed_point.hpp), so
// their differences, the box and the offsets from a pixel centre fit int32, as in AVX2's kernel;
// the products that need 64 bits are vpmuldq's, eight lanes at a time.
__m512i classify(const TriageParams& p, const Vertices16& v) {
    const __m512i zero = _mm512_setzero_si512(), one = _mm512_set1_epi32(1);
    const __m512i d1x = _mm512_sub_epi32(v.X[1], v.X[0]), d2y = _mm512_sub_epi32(v.Y[2], v.Y[0]);
    const __m512i d2x = _mm512_sub_epi32(v.X[2], v.X[0]), d1y = _mm512_sub_epi32(v.Y[1], v.Y[0]);
    __mmask8 clockwise8[2], counter8[2];
    for (int h = 0; h < 2; ++h) {
        const __m512i area2 = cross(widen(d1x, h), widen(d2y, h), widen(d2x, h), widen(d1y, h));
        clockwise8[h] = _mm512_cmpgt_epi64_mask(area2, zero),
        counter8[h] = _mm512_cmplt_epi64_mask(area2, zero);
    }
    const __mmask16 clockwise = join(clockwise8[0], clockwise8[1]), counter = join(counter8[0], counter8[1]);
    const __mmask16 culled = __mmask16(~(clockwise | counter) | (p.cull_clockwise ? clockwise : 0) |
                                       (p.cull_counter_clockwise ? counter : 0));
    // The rows and columns whose centres the box can hold, clamped to the viewport.
    const __m128i bits = _mm_cvtsi32_si128(p.bits);
    const __m512i half = _mm512_set1_epi32(1 << (p.bits - 1));
    const __m512i x_min = min3(v.X[0], v.X[1], v.X[2]), x_max = max3(v.X[0], v.X[1], v.X[2]);
    const __m512i y_min = min3(v.Y[0], v.Y[1], v.Y[2]), y_max = max3(v.Y[0], v.Y[1], v.Y[2]);
    const __m512i row_begin = _mm512_max_epi32(zero, first_centre(y_min, half, bits));
    const __m512i row_end = _mm512_min_epi32(_mm512_set1_epi32(p.height), first_centre(y_max, half, bits));
    const __m512i first = _mm512_max_epi32(zero, first_centre(x_min, half, bits));
    const __m512i end =
        _mm512_min_epi32(_mm512_set1_epi32(p.width), first_centre(_mm512_add_epi32(x_max, one), half, bits));
    const __m512i columns = _mm512_sub_epi32(end, first), rows = _mm512_sub_epi32(row_end, row_begin);
    const __mmask16 empty = _mm512_cmple_epi32_mask(columns, zero) | _mm512_cmple_epi32_mask(rows, zero);
    // A box of one or two centres of a triangle less than kTinyExtent px wide and tall: the centre
    // test (then columns and rows are below 10, so their product does not overflow).
    const __m512i two = _mm512_set1_epi32(2), tiny = _mm512_set1_epi32(kTinyExtent << p.bits);
    const __mmask16 small = _mm512_cmple_epi32_mask(_mm512_mullo_epi32(columns, rows), two) &
                            _mm512_cmplt_epi32_mask(_mm512_sub_epi32(x_max, x_min), tiny) &
                            _mm512_cmplt_epi32_mask(_mm512_sub_epi32(y_max, y_min), tiny);
    // Oriented as setup orients it (area2 > 0, vertex 0 first): vertices 1 and 2 swapped when
    // counter-clockwise. The offsets from the box's first centre are within 2^28 + 2^29.
    const __m512i px = _mm512_add_epi32(_mm512_sll_epi32(first, bits), half);
    const __m512i py = _mm512_add_epi32(_mm512_sll_epi32(row_begin, bits), half);
    const __m512i dx[3] = {_mm512_sub_epi32(v.X[0], px),
                           _mm512_sub_epi32(_mm512_mask_blend_epi32(counter, v.X[1], v.X[2]), px),
                           _mm512_sub_epi32(_mm512_mask_blend_epi32(counter, v.X[2], v.X[1]), px)};
    const __m512i dy[3] = {_mm512_sub_epi32(v.Y[0], py),
                           _mm512_sub_epi32(_mm512_mask_blend_epi32(counter, v.Y[1], v.Y[2]), py),
                           _mm512_sub_epi32(_mm512_mask_blend_epi32(counter, v.Y[2], v.Y[1]), py)};
    const __mmask16 next_x = _mm512_cmpeq_epi32_mask(columns, two),
                    next_y = _mm512_cmpeq_epi32_mask(rows, two);
    const __m512i zero64 = _mm512_setzero_si512(), one64 = _mm512_set1_epi64(1);
    __mmask8 uncovered8[2];
    for (int h = 0; h < 2; ++h) {
        __m512i here = zero64, there = zero64;  // covers_centre's ORs of f_i at the two centres
        const __mmask8 nx = __mmask8(next_x >> (8 * h)), ny = __mmask8(next_y >> (8 * h));
        for (int i = 0; i < 3; ++i) {
            const int ia = (i + 1) % 3, ib = (i + 2) % 3;
            const __m512i xa = widen(dx[ia], h), xb = widen(dx[ib], h), ya = widen(dy[ia], h),
                          yb = widen(dy[ib], h);
            const __m512i ex = _mm512_sub_epi64(xb, xa), ey = _mm512_sub_epi64(yb, ya);
            // f = E + centre_bias(ey) - 1: E less one on right edges (ey > 0).
            const __m512i e = cross(xa, yb, xb, ya);
            const __m512i f = _mm512_mask_sub_epi64(e, _mm512_cmpgt_epi64_mask(ey, zero64), e, one64);
            here = _mm512_or_si512(here, f);
            // E's step to the second centre: 2^B*ex a row, -2^B*ey a column (FixedEdges).
            const __m512i step =
                _mm512_sub_epi64(_mm512_maskz_mov_epi64(ny, ex), _mm512_maskz_mov_epi64(nx, ey));
            there = _mm512_or_si512(there, _mm512_add_epi64(f, _mm512_sll_epi64(step, bits)));
        }
        uncovered8[h] = _mm512_cmplt_epi64_mask(_mm512_and_si512(here, there), zero64);
    }
    const __mmask16 uncovered = small & join(uncovered8[0], uncovered8[1]);
    // The class, the first that applies.
    __m512i out = _mm512_mask_blend_epi32(counter, _mm512_set1_epi32(int(Triage::clockwise)),
                                          _mm512_set1_epi32(int(Triage::counter_clockwise)));
    out = _mm512_mask_mov_epi32(out, empty | uncovered, _mm512_set1_epi32(int(Triage::nothing)));
    return _mm512_mask_mov_epi32(out, culled, _mm512_set1_epi32(int(Triage::culled)));
}

}  // namespace

void triage(const TriageParams& p, std::size_t first, std::size_t count, Triage* out) {
    const std::uint32_t* indices = p.indices + 3 * first;
    for (std::size_t done = 0; done < count; done += 16, indices += 48, out += 16) {
        const int n = count - done < 16 ? int(count - done) : 16;
        const Loaded g = load_vertices(p, indices, n);
        const Vertices16 v = split(g);
        // Ready: all three valid and inside every plane (window_vertex.hpp's kUnreadyX).
        const __m512i unready = _mm512_set1_epi32(kUnreadyX);
        const __mmask16 ready = g.in_range & _mm512_cmpneq_epi32_mask(v.X[0], unready) &
                                _mm512_cmpneq_epi32_mask(v.X[1], unready) &
                                _mm512_cmpneq_epi32_mask(v.X[2], unready);
        const __m512i cls =
            _mm512_mask_mov_epi32(_mm512_set1_epi32(int(Triage::setup)), ready, classify(p, v));
        alignas(16) std::uint8_t classes[16];
        _mm_store_si128(reinterpret_cast<__m128i*>(classes), _mm512_cvtepi32_epi8(cls));
        __builtin_memcpy(out, classes, std::size_t(n));
    }
}

}  // namespace softvs::span::SOFTVS_SPAN_NS

#elif SOFTVS_SPAN_LANES == 8 && !defined(__AVX512F__)
// AVX2: 8 triangles a step. It has no 64-bit multiply, minimum or arithmetic shift, but a ready
// vertex's coordinates are within the guard band (|X|, |Y| <= 2^29 + 1/2 px, fixed_point.hpp), so
// their differences, the box and the offsets from a pixel centre fit int32, and the products that
// need 64 bits are vpmuldq's, signed 32 x 32 -> 64, four lanes at a time.
namespace softvs::span::SOFTVS_SPAN_NS {
namespace {

__m256i min3(__m256i a, __m256i b, __m256i c) { return _mm256_min_epi32(a, _mm256_min_epi32(b, c)); }
__m256i max3(__m256i a, __m256i b, __m256i c) { return _mm256_max_epi32(a, _mm256_max_epi32(b, c)); }
__m256i first_centre(__m256i v, __m256i half, __m128i bits) {
    return _mm256_sub_epi32(_mm256_setzero_si256(), _mm256_sra_epi32(_mm256_sub_epi32(half, v), bits));
}
// Lanes 4h .. 4h + 3 of 32-bit v, sign-extended to 64 bits.
__m256i widen(__m256i v, int h) {
    return _mm256_cvtepi32_epi64(h == 0 ? _mm256_castsi256_si128(v) : _mm256_extracti128_si256(v, 1));
}
// a * b - c * d per 64-bit lane, from 32-bit values (sign-extended).
__m256i cross(__m256i a, __m256i b, __m256i c, __m256i d) {
    return _mm256_sub_epi64(_mm256_mul_epi32(a, b), _mm256_mul_epi32(c, d));
}
// Two masks of four 64-bit lanes as one of eight 32-bit lanes.
__m256i narrow(__m256i low, __m256i high) {
    const __m256 packed = _mm256_shuffle_ps(_mm256_castsi256_ps(low), _mm256_castsi256_ps(high), 0x88);
    return _mm256_permutevar8x32_epi32(_mm256_castps_si256(packed),
                                       _mm256_setr_epi32(0, 1, 4, 5, 2, 3, 6, 7));
}

// The classes of 8 triangles (vertex v's coordinates in X[v], Y[v]), as the AVX-512 classify.
void classify(const TriageParams& p, const __m256i (&X)[3], const __m256i (&Y)[3], std::int64_t* out) {
    const __m256i zero = _mm256_setzero_si256(), one = _mm256_set1_epi32(1);
    const __m256i unready = _mm256_set1_epi32(kUnreadyX);
    const __m256i ready = _mm256_andnot_si256(
        _mm256_or_si256(
            _mm256_cmpeq_epi32(X[0], unready),
            _mm256_or_si256(_mm256_cmpeq_epi32(X[1], unready), _mm256_cmpeq_epi32(X[2], unready))),
        _mm256_set1_epi32(-1));
    // The facing test on the exact area2, four triangles at a time.
    const __m256i d1x = _mm256_sub_epi32(X[1], X[0]), d2y = _mm256_sub_epi32(Y[2], Y[0]);
    const __m256i d2x = _mm256_sub_epi32(X[2], X[0]), d1y = _mm256_sub_epi32(Y[1], Y[0]);
    __m256i clockwise64[2], counter64[2];
    for (int h = 0; h < 2; ++h) {
        const __m256i area2 = cross(widen(d1x, h), widen(d2y, h), widen(d2x, h), widen(d1y, h));
        clockwise64[h] = _mm256_cmpgt_epi64(area2, zero), counter64[h] = _mm256_cmpgt_epi64(zero, area2);
    }
    const __m256i clockwise = narrow(clockwise64[0], clockwise64[1]);
    const __m256i counter = narrow(counter64[0], counter64[1]);
    __m256i culled = _mm256_andnot_si256(_mm256_or_si256(clockwise, counter), _mm256_set1_epi32(-1));
    if (p.cull_clockwise) culled = _mm256_or_si256(culled, clockwise);
    if (p.cull_counter_clockwise) culled = _mm256_or_si256(culled, counter);
    // The rows and columns whose centres the box can hold, clamped to the viewport.
    const __m128i bits = _mm_cvtsi32_si128(p.bits);
    const __m256i half = _mm256_set1_epi32(1 << (p.bits - 1));
    const __m256i x_min = min3(X[0], X[1], X[2]), x_max = max3(X[0], X[1], X[2]);
    const __m256i y_min = min3(Y[0], Y[1], Y[2]), y_max = max3(Y[0], Y[1], Y[2]);
    const __m256i row_begin = _mm256_max_epi32(zero, first_centre(y_min, half, bits));
    const __m256i row_end = _mm256_min_epi32(_mm256_set1_epi32(p.height), first_centre(y_max, half, bits));
    const __m256i first = _mm256_max_epi32(zero, first_centre(x_min, half, bits));
    const __m256i end =
        _mm256_min_epi32(_mm256_set1_epi32(p.width), first_centre(_mm256_add_epi32(x_max, one), half, bits));
    const __m256i columns = _mm256_sub_epi32(end, first), rows = _mm256_sub_epi32(row_end, row_begin);
    const __m256i empty = _mm256_or_si256(_mm256_cmpgt_epi32(one, columns), _mm256_cmpgt_epi32(one, rows));
    // A box of one or two centres of a tiny triangle (then columns and rows are below 10: no overflow).
    const __m256i two = _mm256_set1_epi32(2), tiny = _mm256_set1_epi32(kTinyExtent << p.bits);
    const __m256i small =
        _mm256_andnot_si256(_mm256_cmpgt_epi32(_mm256_mullo_epi32(columns, rows), two),
                            _mm256_and_si256(_mm256_cmpgt_epi32(tiny, _mm256_sub_epi32(x_max, x_min)),
                                             _mm256_cmpgt_epi32(tiny, _mm256_sub_epi32(y_max, y_min))));
    // Oriented as setup orients it; the offsets from the box's first centre (within 2^28 + 2^29).
    const __m256i px = _mm256_add_epi32(_mm256_sll_epi32(first, bits), half);
    const __m256i py = _mm256_add_epi32(_mm256_sll_epi32(row_begin, bits), half);
    const __m256i dx[3] = {_mm256_sub_epi32(X[0], px),
                           _mm256_sub_epi32(_mm256_blendv_epi8(X[1], X[2], counter), px),
                           _mm256_sub_epi32(_mm256_blendv_epi8(X[2], X[1], counter), px)};
    const __m256i dy[3] = {_mm256_sub_epi32(Y[0], py),
                           _mm256_sub_epi32(_mm256_blendv_epi8(Y[1], Y[2], counter), py),
                           _mm256_sub_epi32(_mm256_blendv_epi8(Y[2], Y[1], counter), py)};
    const __m256i next_x = _mm256_cmpeq_epi32(columns, two), next_y = _mm256_cmpeq_epi32(rows, two);
    __m256i uncovered64[2];
    for (int h = 0; h < 2; ++h) {
        __m256i here = _mm256_setzero_si256(), there = _mm256_setzero_si256();
        const __m256i nx = widen(next_x, h), ny = widen(next_y, h);
        for (int i = 0; i < 3; ++i) {
            const int ia = (i + 1) % 3, ib = (i + 2) % 3;
            const __m256i xa = widen(dx[ia], h), xb = widen(dx[ib], h), ya = widen(dy[ia], h),
                          yb = widen(dy[ib], h);
            const __m256i ex = _mm256_sub_epi64(xb, xa), ey = _mm256_sub_epi64(yb, ya);
            // f = E + centre_bias(ey) - 1: E less one on right edges (ey > 0; the mask is -1).
            const __m256i f = _mm256_add_epi64(cross(xa, yb, xb, ya), _mm256_cmpgt_epi64(ey, zero));
            here = _mm256_or_si256(here, f);
            const __m256i step = _mm256_sub_epi64(_mm256_and_si256(ex, ny), _mm256_and_si256(ey, nx));
            there = _mm256_or_si256(there, _mm256_add_epi64(f, _mm256_sll_epi64(step, bits)));
        }
        uncovered64[h] = _mm256_cmpgt_epi64(zero, _mm256_and_si256(here, there));
    }
    const __m256i uncovered = _mm256_and_si256(small, narrow(uncovered64[0], uncovered64[1]));
    // The class, the first that applies.
    __m256i cls = _mm256_blendv_epi8(_mm256_set1_epi32(int(Triage::clockwise)),
                                     _mm256_set1_epi32(int(Triage::counter_clockwise)), counter);
    cls = _mm256_blendv_epi8(cls, _mm256_set1_epi32(int(Triage::nothing)), _mm256_or_si256(empty, uncovered));
    cls = _mm256_blendv_epi8(cls, _mm256_set1_epi32(int(Triage::culled)), culled);
    cls = _mm256_blendv_epi8(_mm256_set1_epi32(int(Triage::setup)), cls, ready);
    alignas(32) std::int32_t classes[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(classes), cls);
    for (int k = 0; k < 8; ++k) out[k] = classes[k];
}

}  // namespace

void triage(const TriageParams& p, std::size_t first, std::size_t count, Triage* out) {
    const std::uint32_t* indices = p.indices + 3 * first;
    for (std::size_t done = 0; done < count; done += 8, indices += 24, out += 8) {
        const int n = count - done < 8 ? int(count - done) : 8;
        // The positions by scalar loads; a triangle past the count or with an index past the end
        // gets unready vertices (class setup), and the class of one past the count is not stored.
        alignas(32) std::int32_t xs[3][8], ys[3][8];
        for (int k = 0; k < 8; ++k) {
            const bool live = k < n && indices[3 * k] < p.vertices && indices[3 * k + 1] < p.vertices &&
                              indices[3 * k + 2] < p.vertices;
            for (int v = 0; v < 3; ++v) {
                std::int32_t xy[2] = {kUnreadyX, 0};
                if (live) __builtin_memcpy(xy, &p.windows[indices[3 * k + v]], 8);
                xs[v][k] = xy[0], ys[v][k] = xy[1];
            }
        }
        __m256i X[3], Y[3];
        for (int v = 0; v < 3; ++v)
            X[v] = _mm256_load_si256(reinterpret_cast<const __m256i*>(xs[v])),
            Y[v] = _mm256_load_si256(reinterpret_cast<const __m256i*>(ys[v]));
        std::int64_t classes[8];
        classify(p, X, Y, classes);
        for (int k = 0; k < n; ++k) out[k] = Triage(classes[k]);
    }
}

}  // namespace softvs::span::SOFTVS_SPAN_NS
#endif
