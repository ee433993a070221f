// triage_kernel.cpp — the triage kernel (triage_kernel.hpp), compiled once per instruction set as the
// span kernels are (span_kernel.cpp: everything here is in that set's namespace or file-local, and
// nothing from a header but the plain WindowVertex is used). Only AVX-512 defines it: it needs
// 64-bit multiplies, shifts and minima in vectors, which AVX2 and SSE2 lack.
#include "rasterizer/triage_kernel.hpp"

#include <immintrin.h>

#ifndef SOFTVS_SPAN_NS
#error "SOFTVS_SPAN_NS names the instruction set this unit is compiled for"
#endif

#if SOFTVS_SPAN_LANES == 16
namespace softvs::span::SOFTVS_SPAN_NS {
namespace {

static_assert(sizeof(WindowVertex) == 32 && offsetof(WindowVertex, X) == 0 && offsetof(WindowVertex, Y) == 4);

// coverage.hpp's kTinyExtent: the centre test decides for triangles less than this many pixels
// wide and tall (a copy: this unit includes no other header; triage_kernel_test probes both sides of it).
constexpr std::int64_t kTinyExtent = 8;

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

// 8 triangles' vertices as int64 lanes.
struct Vertex8 {
    __m512i X, Y;
};
Vertex8 unpack(__m512i xy) {
    return {_mm512_srai_epi64(_mm512_slli_epi64(xy, 32), 32), _mm512_srai_epi64(xy, 32)};
}

// 16 triangles' (X, Y) pairs: xy[h][v] holds vertex v of triangles 8h .. 8h + 7.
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

__m512i min3(__m512i a, __m512i b, __m512i c) { return _mm512_min_epi64(a, _mm512_min_epi64(b, c)); }
__m512i max3(__m512i a, __m512i b, __m512i c) { return _mm512_max_epi64(a, _mm512_max_epi64(b, c)); }

// The grid's first_centre_at_or_after, -((half - v) >> bits), per lane.
__m512i first_centre(__m512i v, __m512i half, __m128i bits) {
    return _mm512_sub_epi64(_mm512_setzero_si512(), _mm512_sra_epi64(_mm512_sub_epi64(half, v), bits));
}

// The classes of 8 triangles (a, b, c), in the lanes of `ready` (all valid, all inside): as setup
// decides them (stage3_setup.hpp's setup_facing and setup_oriented, coverage.hpp's covers_centre).
__m512i classify(const TriageParams& p, Vertex8 a, Vertex8 b, Vertex8 c) {
    const __m512i zero = _mm512_setzero_si512(), one = _mm512_set1_epi64(1);
    const __m512i area2 =
        _mm512_sub_epi64(_mm512_mullo_epi64(_mm512_sub_epi64(b.X, a.X), _mm512_sub_epi64(c.Y, a.Y)),
                         _mm512_mullo_epi64(_mm512_sub_epi64(c.X, a.X), _mm512_sub_epi64(b.Y, a.Y)));
    const __mmask8 clockwise = _mm512_cmpgt_epi64_mask(area2, zero);
    const __mmask8 counter = _mm512_cmplt_epi64_mask(area2, zero);
    const __mmask8 culled = __mmask8(~(clockwise | counter) | (p.cull_clockwise ? clockwise : 0) |
                                     (p.cull_counter_clockwise ? counter : 0));
    // The rows and columns whose centres the box can hold, clamped to the viewport.
    const __m128i bits = _mm_cvtsi32_si128(p.bits);
    const __m512i half = _mm512_set1_epi64(std::int64_t(1) << (p.bits - 1));
    const __m512i x_min = min3(a.X, b.X, c.X), x_max = max3(a.X, b.X, c.X);
    const __m512i y_min = min3(a.Y, b.Y, c.Y), y_max = max3(a.Y, b.Y, c.Y);
    const __m512i row_begin = _mm512_max_epi64(zero, first_centre(y_min, half, bits));
    const __m512i row_end = _mm512_min_epi64(_mm512_set1_epi64(p.height), first_centre(y_max, half, bits));
    const __m512i first = _mm512_max_epi64(zero, first_centre(x_min, half, bits));
    const __m512i end =
        _mm512_min_epi64(_mm512_set1_epi64(p.width), first_centre(_mm512_add_epi64(x_max, one), half, bits));
    const __m512i columns = _mm512_sub_epi64(end, first), rows = _mm512_sub_epi64(row_end, row_begin);
    const __mmask8 empty = _mm512_cmple_epi64_mask(columns, zero) | _mm512_cmple_epi64_mask(rows, zero);
    // A box of one or two centres, of a triangle less than kTinyExtent px wide and tall: the centre test.
    const __m512i two = _mm512_set1_epi64(2), tiny = _mm512_set1_epi64(kTinyExtent << p.bits);
    const __mmask8 small = _mm512_cmple_epi64_mask(_mm512_mullo_epi64(columns, rows), two) &
                           _mm512_cmplt_epi64_mask(_mm512_sub_epi64(x_max, x_min), tiny) &
                           _mm512_cmplt_epi64_mask(_mm512_sub_epi64(y_max, y_min), tiny);
    // Oriented as setup orients it (area2 > 0, vertex 0 first): vertices 1 and 2 swapped when
    // counter-clockwise.
    const __m512i px = _mm512_add_epi64(_mm512_sll_epi64(first, bits), half);
    const __m512i py = _mm512_add_epi64(_mm512_sll_epi64(row_begin, bits), half);
    const __m512i dx[3] = {_mm512_sub_epi64(a.X, px),
                           _mm512_sub_epi64(_mm512_mask_blend_epi64(counter, b.X, c.X), px),
                           _mm512_sub_epi64(_mm512_mask_blend_epi64(counter, c.X, b.X), px)};
    const __m512i dy[3] = {_mm512_sub_epi64(a.Y, py),
                           _mm512_sub_epi64(_mm512_mask_blend_epi64(counter, b.Y, c.Y), py),
                           _mm512_sub_epi64(_mm512_mask_blend_epi64(counter, c.Y, b.Y), py)};
    const __m512i next_x = _mm512_maskz_mov_epi64(_mm512_cmpeq_epi64_mask(columns, two), one);
    const __m512i next_y = _mm512_maskz_mov_epi64(_mm512_cmpeq_epi64_mask(rows, two), one);
    __m512i here = zero, there = zero;  // covers_centre's ORs of f_i at the two centres
    for (int i = 0; i < 3; ++i) {
        const int ia = (i + 1) % 3, ib = (i + 2) % 3;
        const __m512i ex = _mm512_sub_epi64(dx[ib], dx[ia]), ey = _mm512_sub_epi64(dy[ib], dy[ia]);
        // f = E + centre_bias(ey) - 1: E less one on right edges (ey > 0).
        const __m512i e =
            _mm512_sub_epi64(_mm512_mullo_epi64(dx[ia], dy[ib]), _mm512_mullo_epi64(dx[ib], dy[ia]));
        const __m512i f = _mm512_mask_sub_epi64(e, _mm512_cmpgt_epi64_mask(ey, zero), e, one);
        here = _mm512_or_si512(here, f);
        const __m512i step = _mm512_sub_epi64(_mm512_mullo_epi64(ex, next_y), _mm512_mullo_epi64(ey, next_x));
        there = _mm512_or_si512(there, _mm512_add_epi64(f, _mm512_sll_epi64(step, bits)));
    }
    const __mmask8 uncovered = small & _mm512_cmplt_epi64_mask(_mm512_and_si512(here, there), zero);
    // The class, the first that applies.
    __m512i out = _mm512_mask_blend_epi64(counter, _mm512_set1_epi64(std::int64_t(Triage::clockwise)),
                                          _mm512_set1_epi64(std::int64_t(Triage::counter_clockwise)));
    out = _mm512_mask_mov_epi64(out, empty | uncovered, _mm512_set1_epi64(std::int64_t(Triage::nothing)));
    return _mm512_mask_mov_epi64(out, culled, _mm512_set1_epi64(std::int64_t(Triage::culled)));
}

}  // namespace

void triage(const TriageParams& p, std::size_t first, std::size_t count, Triage* out) {
    const std::uint32_t* indices = p.indices + 3 * first;
    for (std::size_t done = 0; done < count; done += 16, indices += 48, out += 16) {
        const int n = count - done < 16 ? int(count - done) : 16;
        const Loaded g = load_vertices(p, indices, n);
        alignas(64) std::uint8_t classes[16];
        for (int h = 0; h < 2; ++h) {
            const Vertex8 a = unpack(g.xy[h][0]), b = unpack(g.xy[h][1]), c = unpack(g.xy[h][2]);
            // Ready: all three valid and inside every plane (window_vertex.hpp's kUnreadyX).
            const __m512i unready = _mm512_set1_epi64(kUnreadyX);
            const __mmask8 ready = __mmask8(g.in_range >> (8 * h)) & _mm512_cmpneq_epi64_mask(a.X, unready) &
                                   _mm512_cmpneq_epi64_mask(b.X, unready) &
                                   _mm512_cmpneq_epi64_mask(c.X, unready);
            const __m512i cls = _mm512_mask_mov_epi64(_mm512_set1_epi64(std::int64_t(Triage::setup)), ready,
                                                      classify(p, a, b, c));
            _mm_storel_epi64(reinterpret_cast<__m128i*>(classes + 8 * h), _mm512_cvtepi64_epi8(cls));
        }
        __builtin_memcpy(out, classes, std::size_t(n));
    }
}

}  // namespace softvs::span::SOFTVS_SPAN_NS
#endif
