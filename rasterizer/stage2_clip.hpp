// stage2_clip.hpp — primitive assembly's second half: homogeneous clipping.
//
// A vertex is a flat array of floats: clip-space position (x, y, z, w) first, then the varyings.
// D3D's view volume is  0 <= z <= w,  -w <= x, y <= w.  softvs clips against
//   w >= kMinW   — only w > 0 may reach the divide (D3D11 §15.4); kMinW keeps 1/w finite
//   z >= 0, z <= w  — near and far
//   |x| <= gx*w, |y| <= gy*w  — a guard band, not the viewport: triangles that leave the screen but
//                   stay inside the band are not cut at all (the scanline stage clamps spans to the
//                   viewport); the band only keeps window coordinates inside the fixed-point range
//                   (fixed_point.hpp: |x_window| <= 2^(29 - subpixel bits) px).
// Only the planes that some vertex is outside of are clipped against (a triangle fully inside
// costs three outcode tests), and a triangle fully outside one plane is dropped.
//
// Crack-free: a new vertex on an edge is always interpolated *from the inside vertex toward the
// outside one*, whichever triangle the edge belongs to, so two triangles sharing an edge get
// bit-identical new vertices (SwiftShader's Clipper does the same).
#pragma once

#include <array>
#include <cstdint>

#include "hlsl_lanes.hpp"
#include "varyings.hpp"

namespace softvs {

template <std::size_t N>
using ClipVertex = std::array<float, N>;  // x, y, z, w, varyings...

inline constexpr float kMinW = 1e-30f;  // a normal float; |x| <= gx*w keeps x/w bounded anyway

struct GuardBand {
    float gx, gy;  // the band in NDC units: |x/w| <= gx
    // The widest band that keeps |window coordinate| <= limit (the grid's guard_window) for a
    // width x height viewport: x_window = (x/w + 1) * width/2 <= (1 + g) * width/2 <= limit when
    // g = limit/width - 1 (and limit >= 2*width, so that g >= 1: the band is never narrower than
    // the screen).
    static GuardBand for_viewport(int width, int height, double limit) {
        return {float(limit / width - 1.0), float(limit / height - 1.0)};
    }
};

enum ClipPlane : std::uint32_t {
    kPlaneW = 1u << 0,
    kPlaneNear = 1u << 1,
    kPlaneFar = 1u << 2,
    kPlaneLeft = 1u << 3,
    kPlaneRight = 1u << 4,
    kPlaneBottom = 1u << 5,
    kPlaneTop = 1u << 6,
};
inline constexpr int kClipPlaneCount = 7;
static_assert(kClipPlaneCount <= 8, "outcodes are stored as one byte per vertex (stage1_vertex.hpp)");

// Signed distance to plane `p` (>= 0 is inside), in double so that the intersection parameter
// below is computed from exact products of the float inputs. (The window kernel, window_kernel.cpp,
// computes the same distances four vertices at a time.)
inline double plane_distance(int p, double x, double y, double z, double w, const GuardBand& g) {
    switch (p) {
        case 0:
            return w - double(kMinW);
        case 1:
            return z;
        case 2:
            return w - z;
        case 3:
            return x + double(g.gx) * w;
        case 4:
            return double(g.gx) * w - x;
        case 5:
            return y + double(g.gy) * w;
        default:
            return double(g.gy) * w - y;
    }
}
inline double plane_distance(int p, const float* v, const GuardBand& g) {
    return plane_distance(p, v[0], v[1], v[2], v[3], g);
}

// Bit p is set when the vertex is outside plane p. NaN compares false, so a NaN vertex is "inside"
// every plane here; setup rejects it before snapping.
inline std::uint32_t outcode(const float* v, const GuardBand& g) {
    std::uint32_t code = 0;
    for (int p = 0; p < kClipPlaneCount; ++p)
        if (plane_distance(p, v, g) < 0) code |= 1u << p;
    return code;
}

// The point where the edge from `in` (distance d_in >= 0 to the plane) to `out` (d_out < 0) crosses
// the plane, interpolated from the inside vertex toward the outside one (crack-free, see above).
// `Layout` tells which varyings are noperspective: they are interpolated by screen distance, not by
// clip-space distance.
template <typename Layout, std::size_t N>
void cut_at_plane(const ClipVertex<N>& in, const ClipVertex<N>& out, double d_in, double d_out,
                  ClipVertex<N>& r) {
    const double t = d_in / (d_in - d_out);
    // Screen-space parameter for noperspective varyings: the point at clip parameter t is at screen
    // parameter s = t * w_out / w(t) along the projected edge (when w_out > 0).
    const double w_t = in[3] + t * (double(out[3]) - in[3]);
    const double s = (out[3] > 0 && w_t > 0) ? t * out[3] / w_t : t;
    for (std::size_t k = 0; k < N; ++k) {
        const double u = (k >= 4 && Layout::interpolation[k] == Interpolation::noperspective) ? s : t;
        r[k] = float(in[k] + u * (double(out[k]) - in[k]));
    }
}

// A convex polygon from clipping one triangle: at most 3 + one vertex per plane.
template <std::size_t N>
struct ClipPolygon {
    std::array<ClipVertex<N>, 3 + kClipPlaneCount> v;
    int count = 0;
};

// Clips triangle (a, b, c) against the planes in `planes`. The result is a fan around v[0];
// fewer than 3 vertices means nothing is left. `Layout` tells which varyings are noperspective
// (interpolated by screen distance, not by clip-space distance) and which are flat (taken from the
// provoking vertex a).
template <typename Layout, std::size_t N>
void clip_triangle(const ClipVertex<N>& a, const ClipVertex<N>& b, const ClipVertex<N>& c,
                   std::uint32_t planes, const GuardBand& g, ClipPolygon<N>& out) {
    ClipPolygon<N> scratch;
    ClipPolygon<N>* src = &out;
    ClipPolygon<N>* dst = &scratch;
    src->v[0] = a, src->v[1] = b, src->v[2] = c, src->count = 3;
    for (int p = 0; p < kClipPlaneCount; ++p) {
        if (!(planes & (1u << p))) continue;
        dst->count = 0;
        for (int i = 0; i < src->count; ++i) {
            const ClipVertex<N>& cur = src->v[i];
            const ClipVertex<N>& nxt = src->v[(i + 1) % src->count];
            const double dc = plane_distance(p, cur.data(), g), dn = plane_distance(p, nxt.data(), g);
            const bool cur_in = dc >= 0, nxt_in = dn >= 0;
            if (cur_in) dst->v[dst->count++] = cur;
            if (cur_in == nxt_in) continue;
            cut_at_plane<Layout>(cur_in ? cur : nxt, cur_in ? nxt : cur, cur_in ? dc : dn, cur_in ? dn : dc,
                                 dst->v[dst->count++]);
        }
        std::swap(src, dst);
        if (src->count < 3) break;
    }
    if (src != &out) out = *src;
    if constexpr (Layout::has(Interpolation::flat)) {
        for (int i = 0; i < out.count; ++i)
            for (std::size_t k = 4; k < N; ++k)
                if (Layout::interpolation[k] == Interpolation::flat) out.v[i][k] = a[k];
    }
}

}  // namespace softvs
