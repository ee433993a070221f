// window_vertex.hpp — what setup reads of a vertex besides its outputs: its outcode (stage2_clip.hpp)
// and its clip position after the divide by w and the viewport, snapped (stage3_setup.hpp's
// to_window). A plain struct, also written by the per-instruction-set window kernel
// (window_kernel.cpp) and read by the triage kernel (triage_kernel.cpp), which include no other
// header.
#pragma once

#include <cstdint>

namespace softvs {

struct alignas(16) WindowVertex {  // whole 16-byte blocks: the window kernel stores two a vertex
    std::int32_t X, Y;             // fixed point, 1/2^B px (unset with float edges; X see below)
    float fX, fY;                  // px, with float edges (unset otherwise)
    float z;                       // z/w
    float w;
    bool valid;         // finite and within the grid's range, w > 0
    std::uint8_t code;  // outcode: bit i when outside clip plane i, valid or not
};

// The vertex stage's X of a vertex whose position setup does not read as it stands: outside a clip
// plane (clipped first) or not valid. The triage kernel tells them by it, without reading `valid`
// and `code`. Never a position: a valid vertex has |X| <= 2^30 (fixed_point.hpp).
inline constexpr std::int32_t kUnreadyX = -2147483647 - 1;

}  // namespace softvs
