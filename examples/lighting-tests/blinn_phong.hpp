// blinn_phong.hpp — Blinn-Phong with a point light: a vertex program softvs does not ship, written
// the way the shipped ones are. In HLSL:
//
//   float3 P = mul(position, g_World);                  // the vertex in world space
//   float3 N = normalize(mul(normal, (float3x3)g_WIT));
//   float3 L = normalize(g_LightPos - P);               // towards the light: it is a point
//   float3 V = normalize(g_EyePos - P);                 // towards the eye
//   float3 H = normalize(L + V);                        // Blinn's half vector
//   float diffuse = max(0, dot(N, L));
//   float specular = diffuse > 0 ? pow(max(0, dot(N, H)), g_SpecularPower) : 0;
//   oD0 = saturate(g_LightAmbient * g_MatAmbient + g_LightDiffuse * g_MatDiffuse * diffuse
//                  + g_SpecularColor * specular);
//
// N.H is 1, and the highlight brightest, where the surface normal is the half vector: where the
// surface mirrors the light into the eye. The highlight is dropped where the light is behind the
// surface (diffuse 0), or a back-lit face would still shine.
//
// g_LightPos, g_SpecularColor and g_SpecularPower are user globals (the scene file's "globals", or
// GlobalValues::set); every other global softvs computes from the scene.
#pragma once

#include <cmath>

#include <softvs/softvs.hpp>

namespace lighting {
using namespace softvs::hlsl;

struct BlinnPhong {
    static constexpr const char* name = "blinn_phong";
    static constexpr const char* summary = "Blinn-Phong, point light g_LightPos, (N.H)^g_SpecularPower";

    struct In {
        float4 POSITION;
        float3 NORMAL;
    };
    struct Globals {
        float4x4 g_WVP, g_World, g_WIT;
        float3 g_EyePos;
        float4 g_LightDiffuse, g_LightAmbient, g_MatDiffuse, g_MatAmbient;
        float3 g_LightPos;       // world space
        float4 g_SpecularColor;  // the highlight's colour; alpha 0 leaves the alpha to the material
        float g_SpecularPower;   // the higher, the smaller and sharper the highlight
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
        float3 L = normalize(g.g_LightPos - P);
        float3 V = normalize(g.g_EyePos - P);
        float3 H = normalize(L + V);
        float diffuse = max(0.0f, dot(N, L));
        float specular = diffuse > 0 ? std::pow(max(0.0f, dot(N, H)), g.g_SpecularPower) : 0.0f;
        out.COLOR0 = saturate(g.g_LightAmbient * g.g_MatAmbient +
                              g.g_LightDiffuse * g.g_MatDiffuse * diffuse + g.g_SpecularColor * specular);
        return out;
    }
};

}  // namespace lighting
