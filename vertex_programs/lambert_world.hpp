// lambert_world — the lesson's wrong way, kept for teaching: the normal is transformed by the
// world matrix itself. Right only while World is a rotation times a uniform scale; under a
// non-uniform scale the normals tilt toward the stretched axis and the lighting is wrong.
//
//   float3 N = normalize(mul(Normal, (float3x3)g_World));     // <- the bug
#pragma once

#include "rasterizer/hlsl.hpp"
#include "shipped.hpp"

namespace softvs::programs {
using namespace softvs::hlsl;

// A is the vertex stage's arithmetic (a precision knob): hlsl::Float as in D3D9, hlsl::Double, or
// hlsl::FastRsqrt; SOFTVS_ARITHMETIC names float3, float4x4, ... and `real` (the scalar) in it.
template <typename A = hlsl::Float>
struct LambertWorldOf {
    SOFTVS_ARITHMETIC(A)
    static constexpr const char* name = "lambert_world";
    static constexpr const char* summary =
        "Lambert, normal by the world matrix (wrong under non-uniform scale)";
    static constexpr bool vertex_lanes = true;  // no branch on a vertex's values (rasterizer/hlsl_lanes.hpp)

    struct In {
        float4 POSITION;
        float3 NORMAL;
    };
    struct Globals {
        float4x4 g_WVP, g_World;
        float3 g_LightDir;
        float4 g_LightDiffuse, g_LightAmbient, g_MatDiffuse, g_MatAmbient, g_MatEmissive;
    };
    struct Out {
        float4 SV_Position;
        float4 COLOR0;
    };

    Out operator()(const In& in, const Globals& g) const {
        Out out;
        out.SV_Position = mul(in.POSITION, g.g_WVP);
        float3 N = normalize(mul(in.NORMAL, float3x3(g.g_World)));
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

using LambertWorld = LambertWorldOf<>;  // the lesson's: float
SOFTVS_SHIPPED_PROGRAM(LambertWorldOf);

}  // namespace softvs::programs
