// half_lambert_clamped — Half-Lambert read the other way: the cosine clamped with max(0, .) first, as
// a reader might take "Half-Lambert of the Lambert term". Shipped to show the difference: the whole
// dark side gets (0 * 0.5 + 0.5)^2 = 0.25, flat, where Valve's (half_lambert) keeps wrapping the
// light around it down to 0 at the far pole.
//
//   float d = max(0, dot(N, -g_LightDir));
//   d = d * 0.5 + 0.5;
//   d = d * d;
#pragma once

#include "rasterizer/hlsl.hpp"
#include "shipped.hpp"

namespace softvs::programs {
using namespace softvs::hlsl;

template <typename A = hlsl::Float>
struct HalfLambertClampedOf {
    SOFTVS_ARITHMETIC(A)
    static constexpr const char* name = "half_lambert_clamped";
    static constexpr const char* summary = "Half-Lambert on the clamped cosine (max(0, N.L) * 0.5 + 0.5)^2";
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
        real d = dot(N, -g.g_LightDir);
        observe("N.L", d);
        d = max(0, d);  // the clamp Valve's Half-Lambert does not have
        observe("max(0, N.L)", d);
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

using HalfLambertClamped = HalfLambertClampedOf<>;
SOFTVS_SHIPPED_PROGRAM(HalfLambertClampedOf);

}  // namespace softvs::programs
