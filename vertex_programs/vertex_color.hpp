// vertex_color.hpp — per-vertex material colour for any program, without changing a line of it.
//
// glTF multiplies a material's baseColorFactor by the vertex colour COLOR_0; D3D9's fixed-function
// pipeline had the same idea (D3DRS_DIFFUSEMATERIALSOURCE = D3DMCS_COLOR1). WithVertexColor<P> reads
// COLOR0 as well as P's inputs and runs P with g_MatDiffuse and g_MatAmbient multiplied by it, so the
// lesson's programs stay exactly as the lesson wrote them. The registry uses it for meshes that have
// vertex colours.
#pragma once

#include "rasterizer/program.hpp"

namespace softvs::programs {

template <VertexProgram P>
struct WithVertexColor {
    static constexpr const char* name = P::name;
    struct In : P::In {
        hlsl::float4 COLOR0;
    };
    using Globals = typename P::Globals;
    using Out = typename P::Out;

    Out operator()(const In& in, const Globals& g) const {
        Globals per_vertex = g;
        if constexpr (requires { per_vertex.g_MatDiffuse; })
            per_vertex.g_MatDiffuse = g.g_MatDiffuse * in.COLOR0;
        if constexpr (requires { per_vertex.g_MatAmbient; })
            per_vertex.g_MatAmbient = g.g_MatAmbient * in.COLOR0;
        return P{}(in, per_vertex);
    }
};

}  // namespace softvs::programs
