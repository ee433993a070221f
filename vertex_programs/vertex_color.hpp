// vertex_color.hpp — per-vertex material colour for any program, without changing a line of it.
//
// glTF multiplies a material's baseColorFactor by the vertex colour COLOR_0; D3D9's fixed-function
// pipeline had the same idea (D3DRS_DIFFUSEMATERIALSOURCE = D3DMCS_COLOR1). WithVertexColor<P> reads
// COLOR0 as well as P's inputs and runs P with g_MatDiffuse and g_MatAmbient multiplied by it, so the
// lesson's programs stay exactly as the lesson wrote them. Programs are drawn through it for meshes
// that have vertex colours (unless they read COLOR0 themselves).
#pragma once

#include "rasterizer/program.hpp"

namespace softvs::programs {

// The globals with the material colours modulated by a vertex colour.
template <typename Globals, typename Color>
Globals with_material_color(Globals g, const Color& color) {
    if constexpr (requires { g.g_MatDiffuse; })
        g.g_MatDiffuse = g.g_MatDiffuse * decltype(g.g_MatDiffuse)(color);
    if constexpr (requires { g.g_MatAmbient; })
        g.g_MatAmbient = g.g_MatAmbient * decltype(g.g_MatAmbient)(color);
    return g;
}

template <VertexProgram P>
struct WithVertexColor {
    static constexpr const char* name = P::name;
    struct In : P::In {
        hlsl::float4 COLOR0;
    };
    using Globals = typename P::Globals;
    using Out = typename P::Out;

    P program;  // (its observer, when explain watches it)
    Out operator()(const In& in, const Globals& g) const {
        return program(in, with_material_color(g, in.COLOR0));
    }
};

}  // namespace softvs::programs
