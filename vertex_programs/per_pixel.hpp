// per_pixel.hpp — the same program evaluated per pixel: the accuracy reference for Gouraud.
//
// Gouraud (the lesson) lights each vertex and interpolates the colour. PerPixel<P> instead passes
// P's *inputs* through as varyings (perspective-correct), and runs P itself at every pixel on the
// interpolated inputs: the normal is interpolated and re-normalised by P, so the lighting is
// evaluated where the pixel is. The difference between the two images is the model error of
// per-vertex lighting, which falls as the mesh gets finer (`softvs tradeoff --tessellation`).
#pragma once

#include <array>
#include <bit>
#include <type_traits>

#include "rasterizer/program.hpp"

namespace softvs::programs {

template <VertexProgram P>
struct PerPixel {
    static constexpr const char* name = P::name;
    using In = typename P::In;
    using Globals = typename P::Globals;
    // Interpolated as a block of floats: In must be floats only (it may derive from another In).
    static_assert(std::is_trivially_copyable_v<In> && alignof(In) == alignof(float) && sizeof(In) % sizeof(float) == 0,
                  "per-pixel evaluation interpolates the inputs, which must be floats");
    struct Out {
        hlsl::float4 SV_Position;
        std::array<float, sizeof(In) / sizeof(float)> INPUTS;  // P's In, interpolated
    };

    Out operator()(const In& in, const Globals& g) const {
        return {P{}(in, g).SV_Position, std::bit_cast<decltype(Out::INPUTS)>(in)};
    }
    // The pixel stage: P on the interpolated inputs.
    hlsl::float4 pixel(const Out& frag, const Globals& g) const {
        return P{}(std::bit_cast<In>(frag.INPUTS), g).COLOR0;
    }
};

}  // namespace softvs::programs
