// normals — a debugging view: the world-space normal (by g_WIT) as a colour, N * 0.5 + 0.5,
// so +X is red, +Y green, +Z blue, and a face pointing along -X has no red.
//
//   float3 N = normalize(mul(Normal, (float3x3)g_WIT));
//   Out.Diffuse = saturate(float4(N * 0.5 + 0.5, 1));
#pragma once

#include "rasterizer/hlsl.hpp"
#include "shipped.hpp"

namespace softvs::programs {
using namespace softvs::hlsl;

// A is the vertex stage's arithmetic (a precision knob): hlsl::Float as in D3D9, hlsl::Double, or
// hlsl::FastRsqrt; SOFTVS_ARITHMETIC names float3, float4x4, ... and `real` (the scalar) in it.
template <typename A = hlsl::Float>
struct NormalsOf {
    SOFTVS_ARITHMETIC(A)
    static constexpr const char* name = "normals";
    static constexpr const char* summary = "world normal (by g_WIT) as colour: N * 0.5 + 0.5";
    static constexpr bool vertex_lanes = true;  // no branch on a vertex's values (rasterizer/hlsl_lanes.hpp)

    struct In {
        float4 POSITION;
        float3 NORMAL;
    };
    struct Globals {
        float4x4 g_WVP, g_WIT;
    };
    struct Out {
        float4 SV_Position;
        float4 COLOR0;
    };

    Out operator()(const In& in, const Globals& g) const {
        Out out;
        out.SV_Position = mul(in.POSITION, g.g_WVP);
        float3 N = normalize(mul(in.NORMAL, float3x3(g.g_WIT)));
        observe("N", N);
        out.COLOR0 = saturate(float4(N * 0.5f + 0.5f, 1.0f));
        return out;
    }
};

using Normals = NormalsOf<>;  // the lesson's: float
SOFTVS_SHIPPED_PROGRAM(NormalsOf);

}  // namespace softvs::programs
