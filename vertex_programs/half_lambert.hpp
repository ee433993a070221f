// half_lambert — the lesson's applied problem: Valve's Half-Lambert (Half-Life, 1998).
// The cosine N.L is NOT clamped first: it is scaled by 0.5, offset by 0.5 and squared, which maps
// [-1, 1] to [0, 1] and wraps the light around the dark side. Not physical; looks right.
// (Clamping with max(0, .) first would flatten the whole dark side to 0.25.)
//
//   float d = dot(N, -g_LightDir);
//   d = d * 0.5 + 0.5;
//   d = d * d;
#pragma once

#include "rasterizer/hlsl.hpp"
#include "shipped.hpp"

namespace softvs::programs {
using namespace softvs::hlsl;

// A is the vertex stage's arithmetic (a precision knob): hlsl::Float as in D3D9, hlsl::Double, or
// hlsl::FastRsqrt; SOFTVS_ARITHMETIC names float3, float4x4, ... and `real` (the scalar) in it.
template <typename A = hlsl::Float>
struct HalfLambertOf {
    SOFTVS_ARITHMETIC(A)
    static constexpr const char* name = "half_lambert";
    static constexpr const char* summary = "Half-Lambert (N.L * 0.5 + 0.5)^2, normal by g_WIT";
    static constexpr bool vertex_lanes = true;  // no branch on a vertex's values (rasterizer/hlsl_lanes.hpp)

    struct In {
        float4 POSITION;
        float3 NORMAL;
    };
    struct Globals {
        float4x4 g_WVP, g_WIT;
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
        float3 N = normalize(mul(in.NORMAL, float3x3(g.g_WIT)));
        observe("N", N);
        real d = dot(N, -g.g_LightDir);  // the cosine, unclamped
        observe("N.L", d);
        d = d * 0.5f;
        observe("d * 0.5", d);
        d = d + 0.5f;
        observe("d + 0.5", d);
        d = d * d;
        observe("d * d", d);
        float4 color =
            g.g_MatEmissive + g.g_LightAmbient * g.g_MatAmbient + g.g_LightDiffuse * g.g_MatDiffuse * d;
        observe("colour before saturate", color);
        out.COLOR0 = saturate(color);
        return out;
    }
};

using HalfLambert = HalfLambertOf<>;  // the lesson's: float
SOFTVS_SHIPPED_PROGRAM(HalfLambertOf);

}  // namespace softvs::programs
