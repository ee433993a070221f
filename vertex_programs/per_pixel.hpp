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
    // Interpolated as a block of floats (In rounded to float, for a program in double arithmetic:
    // the interpolators are float).
    using Inputs = SignatureLayout<In>;
    struct Out {
        hlsl::float4 SV_Position;
        std::array<float, Inputs::floats> INPUTS;  // P's In, interpolated
    };

    Out operator()(const In& in, const Globals& g) const {
        return {hlsl::float4(P{}(in, g).SV_Position), Inputs::to_floats(in)};
    }
    // The pixel stage: P on the interpolated inputs.
    hlsl::float4 pixel(const Out& frag, const Globals& g) const {
        return hlsl::float4(P{}(Inputs::from_floats(frag.INPUTS), g).COLOR0);
    }
};

}  // namespace softvs::programs
