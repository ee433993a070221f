// lambert_wit — the lesson's exercise: Lambert lighting with the normal transformed by g_WIT,
// the inverse-transpose of the world matrix (computed on the CPU, in double, once per object).
//
//   float4x4 g_WVP, g_WIT;  float3 g_LightDir;
//   float4 g_LightDiffuse, g_LightAmbient, g_MatDiffuse, g_MatAmbient, g_MatEmissive;
//   VS_OUTPUT main(float4 Position : POSITION, float3 Normal : NORMAL) {
//       VS_OUTPUT Out;
//       Out.Position = mul(Position, g_WVP);
//       float3 N = normalize(mul(Normal, (float3x3)g_WIT));
//       Out.Diffuse = saturate(g_MatEmissive + g_LightAmbient * g_MatAmbient
//                              + g_LightDiffuse * g_MatDiffuse * max(0, dot(N, -g_LightDir)));
//       return Out;
//   }
#pragma once

#include "rasterizer/hlsl.hpp"
#include "shipped.hpp"

namespace softvs::programs {
using namespace softvs::hlsl;

// A is the vertex stage's arithmetic (a precision knob): hlsl::Float as in D3D9, hlsl::Double, or
// hlsl::FastRsqrt; SOFTVS_ARITHMETIC names float3, float4x4, ... and `real` (the scalar) in it.
template <typename A = hlsl::Float>
struct LambertWitOf {
    SOFTVS_ARITHMETIC(A)
    static constexpr const char* name = "lambert_wit";
    static constexpr const char* summary = "Lambert, normal by the world inverse-transpose g_WIT (correct)";
    static constexpr bool vertex_lanes = true;  // no branch on a vertex's values (rasterizer/hlsl_lanes.hpp)

    struct In {
        float4 POSITION;
        float3 NORMAL;
    };
    struct Globals {
        float4x4 g_WVP, g_WIT;
        float3 g_LightDir;  // the direction the light travels, world space, unit length
        float4 g_LightDiffuse, g_LightAmbient, g_MatDiffuse, g_MatAmbient, g_MatEmissive;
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
        real NdotL = dot(N, -g.g_LightDir);
        observe("N.L", NdotL);
        real diffuse = max(0, NdotL);
        observe("max(0, N.L)", diffuse);
        float4 color =
            g.g_MatEmissive + g.g_LightAmbient * g.g_MatAmbient + g.g_LightDiffuse * g.g_MatDiffuse * diffuse;
        observe("colour before saturate", color);
        out.COLOR0 = saturate(color);
        return out;
    }
};

using LambertWit = LambertWitOf<>;  // the lesson's: float
SOFTVS_SHIPPED_PROGRAM(LambertWitOf);

}  // namespace softvs::programs
