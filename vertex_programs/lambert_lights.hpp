// lambert_lights — the lesson's Lambert, per vertex, summed over every punctual light of the scene
// (glTF's KHR_lights_punctual, or the scene file's "lights"; rasterizer/lights.hpp): directional,
// point and spot lights with glTF's falloff, read from light arrays as D3D9 shaders read theirs.
//
//   int g_LightCount;  float4 g_LightPosition[8], g_LightDirection[8], g_LightColor[8], g_LightFalloff[8];
//   VS_OUTPUT main(float4 Position : POSITION, float3 Normal : NORMAL) {
//       Out.Position = mul(Position, g_WVP);
//       float3 P = mul(Position, g_World).xyz;
//       float3 N = normalize(mul(Normal, (float3x3)g_WIT));
//       float4 color = g_MatEmissive + g_LightAmbient * g_MatAmbient;
//       for (int i = 0; i < g_LightCount; i++) {
//           float3 L = -g_LightDirection[i].xyz;  float attenuation = 1;
//           if (g_LightPosition[i].w != 0) {                    // point or spot
//               float3 toLight = g_LightPosition[i].xyz - P;
//               float d2 = dot(toLight, toLight);
//               L = normalize(toLight);
//               float range = g_LightFalloff[i].x;               // glTF's window, then 1 / d^2
//               float window = range > 0 ? saturate(1 - square(d2 / (range * range))) : 1;
//               float cone = saturate(dot(g_LightDirection[i].xyz, -L) * g_LightFalloff[i].y
//                                     + g_LightFalloff[i].z);
//               attenuation = window / d2 * cone * cone;
//           }
//           color += g_LightColor[i] * g_MatDiffuse * (attenuation * max(0, dot(N, L)));
//       }
//       Out.Diffuse = saturate(color);
//   }
// With only a directional light it computes what lambert_wit does, operation for operation. A vertex
// exactly at a point or spot light divides by d^2 = 0, as the shader would: its colour is NaN.
#pragma once

#include "rasterizer/hlsl.hpp"
#include "shipped.hpp"

namespace softvs::programs {
using namespace softvs::hlsl;

template <typename A = hlsl::Float>
struct LambertLightsOf {
    SOFTVS_ARITHMETIC(A)
    static constexpr const char* name = "lambert_lights";
    static constexpr const char* summary =
        "Lambert over every punctual light (directional, point, spot; glTF falloff), normal by g_WIT";
    static constexpr int kMaxLights = 8;  // D3D9's fixed-function limit

    struct In {
        float4 POSITION;
        float3 NORMAL;
    };
    struct Globals {
        float4x4 g_World, g_WVP, g_WIT;
        float4 g_LightAmbient, g_MatDiffuse, g_MatAmbient, g_MatEmissive;
        int g_LightCount;
        float4 g_LightPosition[kMaxLights], g_LightDirection[kMaxLights], g_LightColor[kMaxLights],
            g_LightFalloff[kMaxLights];
    };
    struct Out {
        float4 SV_Position;
        float4 COLOR0;
    };

    Out operator()(const In& in, const Globals& g) const {
        Out out;
        out.SV_Position = mul(in.POSITION, g.g_WVP);
        float3 P = float3(mul(in.POSITION, g.g_World));
        float3 N = normalize(mul(in.NORMAL, float3x3(g.g_WIT)));
        float4 color = g.g_MatEmissive + g.g_LightAmbient * g.g_MatAmbient;
        for (int i = 0; i < g.g_LightCount; ++i) {
            float3 L = -float3(g.g_LightDirection[i]);
            real attenuation = 1;
            if (g.g_LightPosition[i].w != 0) {
                float3 to_light = float3(g.g_LightPosition[i]) - P;
                real d2 = dot(to_light, to_light);
                L = normalize(to_light);
                real range = g.g_LightFalloff[i].x;
                real window =
                    range > 0 ? saturate(1 - (d2 / (range * range)) * (d2 / (range * range))) : real(1);
                real cone = saturate(dot(float3(g.g_LightDirection[i]), -L) * g.g_LightFalloff[i].y +
                                     g.g_LightFalloff[i].z);
                attenuation = window / d2 * (cone * cone);
                observe("attenuation", attenuation);
            }
            color = color + g.g_LightColor[i] * g.g_MatDiffuse * (attenuation * max(0, dot(N, L)));
        }
        observe("colour before saturate", color);
        out.COLOR0 = saturate(color);
        return out;
    }
};

SOFTVS_SHIPPED_PROGRAM(LambertLightsOf);

}  // namespace softvs::programs
