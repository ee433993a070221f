// ambient_emissive — the lesson's first step: no diffuse term, so no normal at all.
//
//   Out.Position = mul(Position, g_WVP);
//   Out.Diffuse  = saturate(g_MatEmissive + g_LightAmbient * g_MatAmbient);
#pragma once

#include "rasterizer/hlsl.hpp"
#include "shipped.hpp"

namespace softvs::programs {
using namespace softvs::hlsl;

// A is the vertex stage's arithmetic (a precision knob): hlsl::Float as in D3D9, hlsl::Double, or
// hlsl::FastRsqrt; SOFTVS_ARITHMETIC names float3, float4x4, ... and `real` (the scalar) in it.
template <typename A = hlsl::Float>
struct AmbientEmissiveOf {
    SOFTVS_ARITHMETIC(A)
    static constexpr const char* name = "ambient_emissive";
    static constexpr const char* summary = "emissive + ambient only: flat colour, no normal read";
    static constexpr bool vertex_lanes = true;  // no branch on a vertex's values (rasterizer/hlsl_lanes.hpp)

    struct In {
        float4 POSITION;
    };
    struct Globals {
        float4x4 g_WVP;
        float4 g_LightAmbient, g_MatAmbient, g_MatEmissive;
    };
    struct Out {
        float4 SV_Position;
        float4 COLOR0;
    };

    Out operator()(const In& in, const Globals& g) const {
        Out out;
        out.SV_Position = mul(in.POSITION, g.g_WVP);
        float4 color = g.g_MatEmissive + g.g_LightAmbient * g.g_MatAmbient;
        observe("colour before saturate", color);
        out.COLOR0 = saturate(color);
        return out;
    }
};

using AmbientEmissive = AmbientEmissiveOf<>;  // the lesson's: float
SOFTVS_SHIPPED_PROGRAM(AmbientEmissiveOf);

}  // namespace softvs::programs
