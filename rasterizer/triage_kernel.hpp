// triage_kernel.hpp — setup's first look at an indexed triangle list, 16 triangles at a time with
// AVX-512 and 8 with AVX2: which triangles setup must see and which it can count and forget. In a
// closed mesh half the triangles face away, and of a fine mesh's front faces most cover no pixel
// centre; the triage kernel decides both, exactly as setup would (stage3_setup.hpp's facing test,
// row and column range and covers_centre, coverage.hpp), in integer lanes. Setup then sets up only
// the triangles that draw something, and every triangle the kernel is unsure of (an index past the
// last vertex, a vertex outside a clip plane or not valid) takes setup's own path, the one SSE2
// takes for all of them.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rasterizer/window_vertex.hpp"

namespace softvs::span {

enum class Triage : std::uint8_t {
    setup,              // the scalar path decides: an index past the end, a vertex clipped or not valid
    culled,             // zero area or the culled winding
    nothing,            // drawn, covering no pixel centre: counted, never binned
    clockwise,          // drawn, to be set up as it stands (area2 > 0)
    counter_clockwise,  // drawn, to be set up with vertices 1 and 2 swapped
};

// What the kernel reads of a draw: its indices and window vertices, its culling, its grid and
// viewport (fixed point only: with float edges setup takes every triangle).
struct TriageParams {
    const std::uint32_t* indices;  // three a triangle
    const WindowVertex* windows;
    std::uint32_t vertices;  // 1 .. kMaxTriageVertices (an index out of range reads vertex 0 instead)
    bool cull_clockwise, cull_counter_clockwise;
    int bits;           // the grid's subpixel bits (fixed_point.hpp)
    int width, height;  // the viewport
};
// The gathers' offsets are int32 in units of 8 bytes, four a 32-byte vertex: 4 * 2^29 = 2^31.
inline constexpr std::uint32_t kMaxTriageVertices = std::uint32_t(1) << 29;

// Triangles first .. first + count - 1 of the list: their classes into out[0 .. count - 1].
using TriageKernel = void (*)(const TriageParams& p, std::size_t first, std::size_t count, Triage* out);

}  // namespace softvs::span
