// window_kernel.hpp — the vertex stage's last step, four vertices at once: each vertex's window
// vertex (stage3_setup.hpp's vertex_window: its outcode and window position), the same double
// operations in the same order, four doubles a vector where the CPU has AVX. Compiled once per
// instruction set with the span kernels (span_kernel.hpp's Kernels::window_lanes).
#pragma once

#include <cstdint>

#include "rasterizer/window_vertex.hpp"

namespace softvs::span {

// A draw's guard band, clipping's smallest w and viewport, as the one-vertex functions read them.
struct WindowParams {
    double gx, gy, min_w;                        // GuardBand's gx and gy, kMinW (as doubles)
    double width, height, sample_dx, sample_dy;  // the viewport
    double one, max_window;                      // its grid's pixel and largest window coordinate
    bool float_edges;
};

// Vertices 0 .. n - 1 (n <= 4) of the clip positions (x[k], y[k], z[k], w[k]): their window vertices,
// outcodes included, into windows[k].
using WindowLanesKernel = void (*)(const float* x, const float* y, const float* z, const float* w, int n,
                                   const WindowParams& p, WindowVertex* windows);

}  // namespace softvs::span
