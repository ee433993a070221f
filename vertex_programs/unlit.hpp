// unlit — KHR_materials_unlit: the material's base colour, no lighting (times the vertex colour when
// the mesh has one, as every program is: vertex_color.hpp). softvs draws a glTF primitive whose
// material is unlit with it.
//
//   float4x4 g_WVP;  float4 g_MatDiffuse;
//   VS_OUTPUT main(float4 Position : POSITION) {
//       Out.Position = mul(Position, g_WVP);
//       Out.Diffuse = saturate(g_MatDiffuse);
//   }
#pragma once

#include "rasterizer/hlsl.hpp"
#include "shipped.hpp"

namespace softvs::programs {
using namespace softvs::hlsl;

template <typename A = hlsl::Float>
struct UnlitOf {
    SOFTVS_ARITHMETIC(A)
    static constexpr const char* name = "unlit";
    static constexpr const char* summary = "the material's base colour, no lighting (KHR_materials_unlit)";
    static constexpr bool vertex_lanes = true;  // no branch on a vertex's values (rasterizer/hlsl_lanes.hpp)

    struct In {
        float4 POSITION;
    };
    struct Globals {
        float4x4 g_WVP;
        float4 g_MatDiffuse;
    };
    struct Out {
        float4 SV_Position;
        float4 COLOR0;
    };

    Out operator()(const In& in, const Globals& g) const {
        Out out;
        out.SV_Position = mul(in.POSITION, g.g_WVP);
        observe("colour before saturate", g.g_MatDiffuse);
        out.COLOR0 = saturate(g.g_MatDiffuse);
        return out;
    }
};

using Unlit = UnlitOf<>;
SOFTVS_SHIPPED_PROGRAM(UnlitOf);

}  // namespace softvs::programs
