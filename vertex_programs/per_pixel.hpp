// per_pixel.hpp — the same program evaluated per pixel: the accuracy reference for Gouraud.
//
// Gouraud (the lesson) lights each vertex and interpolates the colour. PerPixel<P> instead passes
// P's *inputs* through as varyings (perspective-correct), and runs P itself at every pixel on the
// interpolated inputs: the normal is interpolated and re-normalised by P, so the lighting is
// evaluated where the pixel is. The difference between the two images is the model error of
// per-vertex lighting, which falls as the mesh gets finer (`softvs tradeoff --tessellation`).
// PerPixel<P, true> also interpolates the vertex colour and modulates the material by it per pixel,
// as WithVertexColor<P> does per vertex.
#pragma once

#include <array>
#include <bit>
#include <type_traits>

#include "rasterizer/program.hpp"
#include "vertex_color.hpp"

namespace softvs::programs {

template <VertexProgram P, bool kVertexColor = false>
struct PerPixel {
    static constexpr const char* name = P::name;
    using In = std::conditional_t<kVertexColor, typename WithVertexColor<P>::In, typename P::In>;
    using Globals = typename P::Globals;
    // Interpolated as a block of floats (In rounded to float, for a program in double arithmetic:
    // the interpolators are float).
    using Inputs = SignatureLayout<typename P::In>;
    static constexpr std::size_t kColorFloats = kVertexColor ? 4 : 0;
    struct Out {
        hlsl::float4 SV_Position;
        std::array<float, Inputs::floats + kColorFloats> INPUTS;  // P's In (and COLOR0), interpolated
    };

    Out operator()(const In& in, const Globals& g) const {
        Out out{hlsl::float4(P{}(in, g).SV_Position), {}};
        const auto inputs = Inputs::to_floats(in);
        std::copy(inputs.begin(), inputs.end(), out.INPUTS.begin());
        if constexpr (kVertexColor)
            for (int k = 0; k < 4; ++k) out.INPUTS[Inputs::floats + k] = in.COLOR0[k];
        return out;
    }
    // The pixel stage: P on the interpolated inputs.
    hlsl::float4 pixel(const Out& frag, const Globals& g) const {
        std::array<float, Inputs::floats> inputs;
        std::copy_n(frag.INPUTS.begin(), Inputs::floats, inputs.begin());
        const typename P::In in = Inputs::from_floats(inputs);
        if constexpr (kVertexColor) {
            const float* c = frag.INPUTS.data() + Inputs::floats;
            return hlsl::float4(P{}(in, with_material_color(g, hlsl::float4(c[0], c[1], c[2], c[3]))).COLOR0);
        } else {
            return hlsl::float4(P{}(in, g).COLOR0);
        }
    }
};

}  // namespace softvs::programs
