// program.hpp — what a vertex program is, and how the pipeline feeds it.
//
// A vertex program is a functor with three nested aggregates, read like an HLSL signature:
//   struct In      { float3 POSITION; float3 NORMAL; };          // member names are the semantics
//   struct Globals { float4x4 g_WVP; float4x4 g_WIT; ... };      // the shader constants it declares
//   struct Out     { float4 SV_Position; float4 COLOR0; };       // SV_Position first, then varyings
//   Out operator()(const In&, const Globals&) const;
// plus `static constexpr const char* name`.
//
// The pipeline fills only what a program declares: each In member from the mesh stream of the same
// semantic, each Globals member from the object's state under the same name, or, for a name softvs
// does not know, from the user's values (globals.hpp). A global that is not declared is never
// computed — g_WIT (an inverse in double) costs nothing for a program without it.
#pragma once

#include <concepts>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "draw_state.hpp"
#include "globals.hpp"
#include "hlsl.hpp"
#include "lights.hpp"
#include "mesh.hpp"
#include "normal_matrix.hpp"
#include "skinning.hpp"
#include "varyings.hpp"

namespace softvs {

// COLOR0 is what reaches the colour buffer: as in D3D9's fixed-function pixel stage with no texture,
// the interpolated diffuse colour is the pixel's colour. A program may instead have a pixel stage,
// `float4 pixel(const Out&, const Globals&) const`, run on the interpolated outputs (PerPixel<P>),
// or `float4 pixel(const Out& frag, const Out& ddx, const Out& ddy, const Globals&) const`, which also
// gets the outputs' derivatives across the pixel's 2x2 quad (stage5_scanline.hpp; Textured<P>).
// clang-format off
template <typename P>
concept VertexProgram =
    std::is_aggregate_v<typename P::In> && std::is_aggregate_v<typename P::Globals> &&
    OutputSignature<typename P::Out> &&
    requires(const P& p, const typename P::In& in, const typename P::Globals& g) {
        { p(in, g) } -> std::same_as<typename P::Out>;
        { P::name } -> std::convertible_to<std::string_view>;
    } &&
    (requires(typename P::Out& out) { hlsl::float4(out.COLOR0); } ||
     requires(const P& p, const typename P::Out& out, const typename P::Globals& g) {
         { p.pixel(out, g) } -> std::convertible_to<hlsl::float4>;
     } ||
     requires(const P& p, const typename P::Out& out, const typename P::Globals& g) {
         { p.pixel(out, out, out, g) } -> std::convertible_to<hlsl::float4>;
     });
// clang-format on

// What the CPU side knows about one object when it draws it. Everything is double: matrices are
// composed in double and rounded to float once, when they become a program's globals (as D3D9
// applications do with D3DXMATRIX products uploaded by SetVertexShaderConstantF).
struct ObjectState {
    hlsl::double4x4 world{1.0}, view{1.0}, proj{1.0};
    hlsl::double3 light_dir{0, 0, 1};  // the direction the light travels, unit length
    hlsl::double4 light_diffuse{1, 1, 1, 1}, light_ambient{0, 0, 0, 1};
    hlsl::double4 mat_diffuse{1, 1, 1, 1}, mat_ambient{1, 1, 1, 1}, mat_emissive{0, 0, 0, 0};
    hlsl::double3 eye{0, 0, 0};                                           // camera position in world space
    NormalMatrix normal_method = NormalMatrix::inverse_transpose_double;  // how g_WIT is computed
    // A skinned object's bones (skinning.hpp), inverseBindMatrix x joint world each; `world` then only
    // places the model (the identity for a bare glTF file). Empty: not skinned.
    std::vector<hlsl::double4x4> bones;
    // Every punctual light (lights.hpp), for programs that read the light arrays. Empty: the light
    // above (light_dir, light_diffuse) is the only one, a directional light.
    std::vector<PunctualLight> lights;
};

// The lights a program's light arrays hold, and how many (without making them).
inline std::size_t light_count(const ObjectState& s) { return s.lights.empty() ? 1 : s.lights.size(); }
inline std::vector<PunctualLight> lights_of(const ObjectState& s) {
    if (!s.lights.empty()) return s.lights;
    PunctualLight l;
    l.direction = s.light_dir, l.color = hlsl::double3(s.light_diffuse);
    return {l};
}

// The globals softvs knows, each with how it is computed. One list serves both filling a program's
// Globals and telling a user which of them a program reads (`softvs programs`).
#define SOFTVS_GLOBALS(X)                                   \
    X(g_World, s.world)                                     \
    X(g_View, s.view)                                       \
    X(g_Proj, s.proj)                                       \
    X(g_WorldView, hlsl::mul(s.world, s.view))              \
    X(g_ViewProj, hlsl::mul(s.view, s.proj))                \
    X(g_WVP, hlsl::mul(hlsl::mul(s.world, s.view), s.proj)) \
    X(g_WIT, normal_matrix(s.world, s.normal_method))       \
    X(g_LightDir, s.light_dir)                              \
    X(g_LightDiffuse, s.light_diffuse)                      \
    X(g_LightAmbient, s.light_ambient)                      \
    X(g_MatDiffuse, s.mat_diffuse)                          \
    X(g_MatAmbient, s.mat_ambient)                          \
    X(g_MatEmissive, s.mat_emissive)                        \
    X(g_EyePos, s.eye)                                      \
    X(g_LightCount, light_count(s))

// The array globals, of a size the program chooses (float4x4 g_Bones[64], float4 g_LightColor[8]):
// element k from the object's bones (skinning.hpp) or lights (lights.hpp), rounded once; the
// elements past the last are zero, as unset shader constants are.
#define SOFTVS_ARRAY_GLOBALS(X)                                                                 \
    X(g_Bones, s.bones, "bones in the skin", s.bones[k])                                        \
    X(g_BonesIT, s.bones, "bones in the skin", bone_normal_matrix(s.bones[k], s.normal_method)) \
    X(g_LightPosition, lights, "lights", light_position(lights[k]))                             \
    X(g_LightDirection, lights, "lights", light_direction(lights[k]))                           \
    X(g_LightColor, lights, "lights", light_color(lights[k]))                                   \
    X(g_LightFalloff, lights, "lights", light_falloff(lights[k]))

template <typename M>
void check_array_size(const M&, std::size_t count, const char* name, const char* what,
                      const GlobalSources& sources) {
    static_assert(std::is_array_v<M>, "an array global is declared as an array: float4 g_LightColor[8]");
    if (count > std::extent_v<M>)
        throw GlobalsError("the program " + sources.program_name + " (drawing " + sources.object_name +
                           ") declares " + global_type_name<M>() + " " + name + " but there are " +
                           std::to_string(count) + " " + what);
}

// Each declared global: the known ones from their double value, rounded once to the member's type
// (float for the lesson's programs, double for a program in double arithmetic, hlsl::Double), the
// user's from `sources` (globals.hpp; throws GlobalsError for one that is missing or misshapen).
template <typename G>
G make_globals(const ObjectState& s, const GlobalSources& sources = {}) {
    G g{};
#define SOFTVS_FILL(name, value) \
    if constexpr (requires { g.name; }) g.name = decltype(g.name)(value);
    SOFTVS_GLOBALS(SOFTVS_FILL)
#undef SOFTVS_FILL
    constexpr bool reads_lights = requires { g.g_LightPosition; }
    || requires { g.g_LightDirection; }
    || requires { g.g_LightColor; }
    || requires { g.g_LightFalloff; };
    [[maybe_unused]] const std::vector<PunctualLight> lights =
        reads_lights ? lights_of(s) : std::vector<PunctualLight>{};
#define SOFTVS_FILL_ARRAY(name, source, what, value)                     \
    if constexpr (requires { g.name; }) {                                \
        check_array_size(g.name, source.size(), #name, what, sources);   \
        for (std::size_t k = 0; k < source.size(); ++k)                  \
            g.name[k] = std::remove_cvref_t<decltype(g.name[k])>(value); \
    }
    SOFTVS_ARRAY_GLOBALS(SOFTVS_FILL_ARRAY)
#undef SOFTVS_FILL_ARRAY
    bind_user_globals(g, sources);
    return g;
}

// The input semantics softvs can feed, each from its mesh stream.
template <typename In>
std::vector<std::string> declared_inputs() {
    std::vector<std::string> names;
    if constexpr (requires(In in) { in.POSITION; }) names.push_back("POSITION");
    if constexpr (requires(In in) { in.NORMAL; }) names.push_back("NORMAL");
    if constexpr (requires(In in) { in.COLOR0; }) names.push_back("COLOR0");
    if constexpr (requires(In in) { in.TEXCOORD0; }) names.push_back("TEXCOORD0");
    if constexpr (requires(In in) { in.TEXCOORD1; }) names.push_back("TEXCOORD1");
    if constexpr (requires(In in) { in.BLENDINDICES; }) names.push_back("BLENDINDICES");
    if constexpr (requires(In in) { in.BLENDWEIGHT; }) names.push_back("BLENDWEIGHT");
    return names;
}

// Throws when the mesh lacks a stream the program reads.
template <typename In>
void check_inputs(const Mesh& m) {
    auto need = [](bool present, const char* semantic) {
        if (!present)
            throw std::invalid_argument(std::string("the program reads ") + semantic +
                                        " but the mesh has no such stream");
    };
    if constexpr (requires(In in) { in.NORMAL; }) need(!m.normals.empty(), "NORMAL");
    if constexpr (requires(In in) { in.COLOR0; }) need(!m.colors.empty(), "COLOR0");
    if constexpr (requires(In in) { in.TEXCOORD0; }) need(!m.texcoords.empty(), "TEXCOORD0");
    if constexpr (requires(In in) { in.TEXCOORD1; }) need(!m.texcoords1.empty(), "TEXCOORD1");
    static_assert(
        requires(In in) { in.BLENDINDICES; } == requires(In in) { in.BLENDWEIGHT; },
        "a program that skins declares both BLENDINDICES and BLENDWEIGHT");
    if constexpr (requires(In in) { in.BLENDINDICES; }) {
        need(!m.skin.empty(), "BLENDINDICES");
        if (m.skin.size() > 1)
            throw std::invalid_argument(
                "the program reads one set of BLENDINDICES and BLENDWEIGHT but the "
                "mesh has " +
                std::to_string(m.skin.size()) +
                " sets: draw it with a program that does not skin itself, and the "
                "input assembler skins it with all of them");
    }
}

// A program that declares BLENDINDICES skins the vertex itself (skinning.hpp).
template <typename In>
inline constexpr bool skins_itself = requires(In in) {
    in.BLENDINDICES;
};

// Element i of a base stream with the mesh's morph targets added: base + sum of weight_t * delta_t,
// in double in target order, rounded to float once (D3D9's vertex tweening, for any number of
// targets). No weights, or no targets: the base element itself.
inline hlsl::float3 morphed(const Mesh& m, const std::vector<hlsl::float3>& base, std::size_t i,
                            const std::vector<float>* weights, bool normal) {
    if (!weights || m.targets.empty()) return base[i];
    hlsl::double3 sum(base[i]);
    for (std::size_t t = 0; t < std::min(weights->size(), m.targets.size()); ++t) {
        const std::vector<hlsl::float3>& delta = normal ? m.targets[t].normals : m.targets[t].positions;
        if (!delta.empty()) sum += double((*weights)[t]) * hlsl::double3(delta[i]);
    }
    return hlsl::float3(sum);
}

// Vertex i's position and (when `normal` is given) normal as the program gets them: morphed with the
// deform's weights, then skinned by its palette unless the program skins itself.
inline void deformed_vertex(const Mesh& m, std::size_t i, const VertexDeform& deform, bool skin,
                            hlsl::float3& position, hlsl::float3* normal) {
    position = morphed(m, m.positions, i, deform.morph_weights, false);
    if (normal) *normal = morphed(m, m.normals, i, deform.morph_weights, true);
    if (skin && deform.bones && !m.skin.empty()) skin_vertex(m, i, *deform.bones, position, normal);
}

// `deform` with a palette made of `bones` (in `palette`, which must outlive it) unless it has one
// already or there are no bones: how a skinned object's ObjectState::bones reach the input assembler.
inline VertexDeform with_bones(VertexDeform deform, const std::vector<hlsl::double4x4>& bones,
                               NormalMatrix method, BonePalette& palette) {
    if (bones.empty() || deform.bones) return deform;
    palette = make_palette(bones, method);
    deform.bones = &palette;
    return deform;
}

// Input assembly for vertex i. POSITION may be float3 or float4 (w = 1, as D3D9 fills it). The
// streams are float; a program in double arithmetic gets them widened (exactly). Morph targets and
// skinning (DrawState::deform) are applied here, before the program runs. Inlined into the vertex
// stage's loop: the call cost 14 of the loop's 306 instructions a vertex.
template <typename In>
[[gnu::always_inline]] inline In fetch_vertex(const Mesh& m, std::size_t i, const VertexDeform& deform = {}) {
    In in{};
    using Position = decltype(in.POSITION);
    hlsl::float3 position, normal;
    constexpr bool reads_normal = requires { in.NORMAL; };
    if (deform == VertexDeform{}) {  // the streams as they are: read here, not through a call's outputs
        position = m.positions[i];
        if constexpr (reads_normal) normal = m.normals[i];
    } else {
        deformed_vertex(m, i, deform, !skins_itself<In>, position, reads_normal ? &normal : nullptr);
    }
    if constexpr (Position::length() == 4)
        in.POSITION = Position(position, 1.0f);
    else
        in.POSITION = Position(position);
    if constexpr (reads_normal) in.NORMAL = decltype(in.NORMAL)(normal);
    if constexpr (requires { in.COLOR0; }) in.COLOR0 = decltype(in.COLOR0)(m.colors[i]);
    if constexpr (requires { in.TEXCOORD0; }) in.TEXCOORD0 = decltype(in.TEXCOORD0)(m.texcoords[i]);
    if constexpr (requires { in.TEXCOORD1; }) in.TEXCOORD1 = decltype(in.TEXCOORD1)(m.texcoords1[i]);
    if constexpr (skins_itself<In>) {
        in.BLENDINDICES = decltype(in.BLENDINDICES)(m.skin[0].joints[i]);
        in.BLENDWEIGHT = decltype(in.BLENDWEIGHT)(m.skin[0].weights[i]);
    }
    return in;
}

}  // namespace softvs
