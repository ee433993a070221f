// window_vertex.hpp — what setup reads of a vertex besides its outputs: its clip position after the
// divide by w and the viewport, snapped (stage3_setup.hpp's to_window). A plain struct, also written
// by the per-instruction-set window kernel (window_kernel.cpp), which includes no other header.
#pragma once

#include <cstdint>

namespace softvs {

struct alignas(16) WindowVertex {  // whole 16-byte blocks: the window kernel stores two a vertex
    std::int32_t X, Y;             // fixed point, 1/2^B px (unset with float edges)
    float fX, fY;                  // px, with float edges (unset otherwise)
    float z;                       // z/w
    float w;
    bool valid;  // finite and within the grid's range, w > 0
};

}  // namespace softvs
