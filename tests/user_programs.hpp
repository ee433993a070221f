// user_programs.hpp — a program softvs does not ship, as a user writes it, for the library's tests
// and benchmarks.
#pragma once

#include <cmath>

#include <softvs/softvs.hpp>

namespace softvs::test {

using namespace softvs::hlsl;

// A program softvs does not ship: Blinn-Phong with a point light, per vertex (ambient + diffuse +
// specular, alpha the material's). g_LightPos,
// g_SpecularColor and g_SpecularPower are user globals; the rest softvs computes.
struct BlinnPhong {
    static constexpr const char* name = "blinn_phong";
    static constexpr const char* summary = "Blinn-Phong, point light, per vertex";
    struct In {
        float4 POSITION;
        float3 NORMAL;
    };
    struct Globals {
        float4x4 g_WVP, g_World, g_WIT;
        float3 g_EyePos, g_LightPos;
        float4 g_LightDiffuse, g_LightAmbient, g_MatDiffuse, g_SpecularColor;
        float g_SpecularPower;
    };
    struct Out {
        float4 SV_Position;
        float4 COLOR0;
    };
    Out operator()(const In& in, const Globals& g) const {
        Out out;
        out.SV_Position = mul(in.POSITION, g.g_WVP);
        const float3 P = float3(mul(in.POSITION, g.g_World));
        const float3 N = normalize(mul(in.NORMAL, float3x3(g.g_WIT)));
        const float3 L = normalize(g.g_LightPos - P);
        const float3 H = normalize(L + normalize(g.g_EyePos - P));
        const float diffuse = max(0, dot(N, L));
        const float specular = diffuse > 0 ? std::pow(max(0, dot(N, H)), g.g_SpecularPower) : 0.0f;
        out.COLOR0 = saturate(g.g_LightAmbient * g.g_MatDiffuse +
                              g.g_LightDiffuse * g.g_MatDiffuse * diffuse + g.g_SpecularColor * specular);
        out.COLOR0.a = g.g_MatDiffuse.a;
        return out;
    }
};

// The values of its user globals.
inline void give_blinn_phong_globals(GlobalValues& g) {
    g.set("g_LightPos", float3(-3, 3, -5));
    g.set("g_SpecularColor", float4(0.6f, 0.6f, 0.6f, 1));
    g.set("g_SpecularPower", 64.0f);
}

}  // namespace softvs::test
