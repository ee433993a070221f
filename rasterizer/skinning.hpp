// skinning.hpp — glTF skins as D3D9's indexed vertex blending.
//
// Each vertex names bones of a palette (BLENDINDICES, four per influence set) with weights
// (BLENDWEIGHT); its position and normal are the weighted sums of what each bone makes of them. The
// palette is computed on the CPU in double: bone j = inverseBindMatrix_j x jointWorld_j (HLSL order,
// row vectors), rounded to float once, as g_Bones. Each bone's normal matrix, g_BonesIT, is computed
// from it as g_WIT is from the world and by the same knob (normal_matrix.hpp): the inverse-transpose,
// or the bone matrix itself, the lesson's mistake, which shows as soon as a joint scales non-uniformly.
//
// The blending is the float arithmetic of a skinning shader's first lines:
//   float3 P = 0, N = 0;
//   for each influence k:  P += w_k * mul(float4(Position, 1), g_Bones[j_k]).xyz;
//                          N += w_k * mul(Normal, (float3x3)g_BonesIT[j_k]);
// A program that declares BLENDINDICES and BLENDWEIGHT does this itself, with g_Bones and g_BonesIT as
// its globals. Any other program is given the skinned POSITION and NORMAL by the input assembler, so
// every program draws skinned meshes unchanged: they arrive in the model's world space, and g_World
// is the identity, or what places the model (glTF ignores a skinned mesh node's own transform).
#pragma once

#include <string>
#include <vector>

#include "hlsl.hpp"
#include "mesh.hpp"
#include "normal_matrix.hpp"

namespace softvs {

// g_Bones and g_BonesIT for one draw, in float.
struct BonePalette {
    std::vector<hlsl::float4x4> bones, normals;
};

// A bone's normal matrix by `method`. Unlike g_WIT it is not made scale-free: the blend adds the
// bones' results, so every bone's normal matrix must keep its own scale.
inline hlsl::double4x4 bone_normal_matrix(const hlsl::double4x4& bone, NormalMatrix method) {
    const hlsl::double3x3 a(bone);
    switch (method) {
        case NormalMatrix::inverse_transpose_float:
            return hlsl::double4x4(hlsl::double3x3(glm::transpose(glm::inverse(glm::mat3(a)))));
        case NormalMatrix::cofactor_sign: {
            const hlsl::double3x3 cof = cofactor(a);
            return hlsl::double4x4(cof * (glm::dot(a[0], cof[0]) < 0 ? -1.0 : 1.0));
        }
        case NormalMatrix::world:
            return hlsl::double4x4(a);
        default:
            return world_inverse_transpose(bone);
    }
}

// The palette from bones composed in double (ObjectState::bones), each rounded to float once.
inline BonePalette make_palette(const std::vector<hlsl::double4x4>& bones, NormalMatrix method) {
    BonePalette p;
    p.bones.reserve(bones.size()), p.normals.reserve(bones.size());
    for (const hlsl::double4x4& b : bones) {
        p.bones.emplace_back(b);
        p.normals.emplace_back(bone_normal_matrix(b, method));
    }
    return p;
}

// Vertex i's position and (when `normal` is given) normal, skinned by the palette. A bone index past
// the palette adds nothing (draws refuse such meshes first; bounds and views stay in range).
inline void skin_vertex(const Mesh& m, std::size_t i, const BonePalette& palette, hlsl::float3& position,
                        hlsl::float3* normal) {
    using namespace hlsl;
    const float4 p(position, 1.0f);
    float3 P(0.0f), N(0.0f);
    for (const SkinInfluences& set : m.skin)
        for (int k = 0; k < 4; ++k) {
            const float w = set.weights[i][k];
            const unsigned j = set.joints[i][k];
            if (j >= palette.bones.size()) continue;  // refused by every draw (validate_skin); never read
            P += w * float3(mul(p, palette.bones[j]));
            if (normal) N += w * mul(*normal, float3x3(palette.normals[j]));
        }
    position = P;
    if (normal) *normal = N;
}

// Every bone index of the mesh names one of `bone_count` bones (empty string), or what does not.
inline std::string validate_skin(const Mesh& m, std::size_t bone_count) {
    for (std::size_t k = 0; k < m.skin.size(); ++k)
        for (std::size_t i = 0; i < m.skin[k].joints.size(); ++i)
            for (int c = 0; c < 4; ++c)
                if (m.skin[k].joints[i][c] >= bone_count)
                    return "skin influence set " + std::to_string(k) + ": vertex " + std::to_string(i) +
                           " names bone " + std::to_string(m.skin[k].joints[i][c]) + " of a palette of " +
                           std::to_string(bone_count);
    return {};
}

}  // namespace softvs
