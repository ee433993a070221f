// programs_test — the shipped vertex programs, called directly as functors, with their Globals filled
// by softvs::make_globals from an ObjectState (as the pipeline does) or by hand. Expected colours are
// worked out by hand in the comments next to them.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <iostream>
#include <limits>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "rasterizer/draw.hpp"
#include "rasterizer/float_env.hpp"
#include "rasterizer/hlsl.hpp"
#include "rasterizer/mesh.hpp"
#include "rasterizer/normal_matrix.hpp"
#include "rasterizer/program.hpp"
#include "rasterizer/stage1_vertex.hpp"
#include "scenes/render.hpp"
#include "scenes/scene.hpp"
#include "test_util.hpp"  // readable failure messages for glm vectors
#include "vertex_programs/ambient_emissive.hpp"
#include "vertex_programs/half_lambert.hpp"
#include "vertex_programs/half_lambert_clamped.hpp"
#include "vertex_programs/lambert_lights.hpp"
#include "vertex_programs/lambert_wit.hpp"
#include "vertex_programs/lambert_world.hpp"
#include "vertex_programs/normals.hpp"
#include "vertex_programs/textured.hpp"
#include "vertex_programs/two_sided.hpp"
#include "vertex_programs/unlit.hpp"
#include "vertex_programs/vertex_color.hpp"

namespace softvs {
namespace {

using namespace softvs::hlsl;
using namespace softvs::programs;

constexpr double kDeg = std::numbers::pi / 180.0;

static_assert(VertexProgram<AmbientEmissive>);
static_assert(VertexProgram<LambertWorld>);
static_assert(VertexProgram<LambertWit>);
static_assert(VertexProgram<HalfLambert>);
static_assert(VertexProgram<HalfLambertClamped>);
static_assert(VertexProgram<Normals>);

// What a Globals/In struct declares, as requires-expressions (in a concept, so a missing member is
// simply false rather than an error).
template <typename G>
concept DeclaresWIT = requires(G g) {
    g.g_WIT;
};
template <typename G>
concept DeclaresWorld = requires(G g) {
    g.g_World;
};
template <typename In>
concept ReadsNormal = requires(In in) {
    in.NORMAL;
};

// Runs program P on one vertex with its globals filled from `s`, as the pipeline would.
template <typename P>
typename P::Out run(const ObjectState& s, float4 position, float3 normal) {
    typename P::In in{};
    in.POSITION = position;
    if constexpr (ReadsNormal<typename P::In>) in.NORMAL = normal;
    return P{}(in, make_globals<typename P::Globals>(s));
}

// A state where COLOR0.rgb is exactly the diffuse factor: diffuse 1, no ambient, no emissive.
ObjectState factor_state() {
    ObjectState s;
    s.light_dir = {0, 0, 1};  // the light travels along +z, so -L = (0,0,-1)
    s.light_diffuse = {1, 1, 1, 1};
    s.light_ambient = {0, 0, 0, 0};
    s.mat_diffuse = {1, 1, 1, 1};
    s.mat_ambient = {0, 0, 0, 0};
    s.mat_emissive = {0, 0, 0, 0};
    return s;
}

// The lesson's material: emissive 0.05, light ambient 0.2, ambient = diffuse = (0.8, 0.5, 0.3).
ObjectState material_state() {
    ObjectState s;
    s.mat_emissive = {0.05, 0.05, 0.05, 0};
    s.light_ambient = {0.2, 0.2, 0.2, 1};
    s.mat_ambient = {0.8, 0.5, 0.3, 1};
    s.light_diffuse = {1, 1, 1, 1};
    s.mat_diffuse = {0.8, 0.5, 0.3, 1};
    return s;
}

// Light travelling (0, -sqrt(3)/2, 1/2): for N = (0,0,-1), N.(-L) = (-1)(-1/2) = 0.5 exactly in float;
// for N = (0,0,1) it is -0.5 exactly.
constexpr double kHalfSqrt3 = 0.86602540378443864676;
const double3 kSlantLight{0, -kHalfSqrt3, 0.5};

const float4 kOrigin{0, 0, 0, 1};

// ---- the diffuse factor at N.L = -1, 0, 1 ----------------------------------------------------------

// Why: Lambert is max(0, N.L): the back side and the terminator are both black, facing the light is 1.
TEST(Lambert, FactorAtMinusOneZeroOneIsZeroZeroOne) {
    const ObjectState s = factor_state();
    // -L = (0,0,-1): N = (0,0,1) -> -1, N = (1,0,0) -> 0, N = (0,0,-1) -> 1.
    EXPECT_EQ(run<LambertWit>(s, kOrigin, {0, 0, 1}).COLOR0.r, 0.0f);
    EXPECT_EQ(run<LambertWit>(s, kOrigin, {1, 0, 0}).COLOR0.r, 0.0f);
    EXPECT_EQ(run<LambertWit>(s, kOrigin, {0, 0, -1}).COLOR0.r, 1.0f);
    // The wrong-normal variant agrees while World is the identity.
    EXPECT_EQ(run<LambertWorld>(s, kOrigin, {0, 0, 1}).COLOR0.r, 0.0f);
    EXPECT_EQ(run<LambertWorld>(s, kOrigin, {1, 0, 0}).COLOR0.r, 0.0f);
    EXPECT_EQ(run<LambertWorld>(s, kOrigin, {0, 0, -1}).COLOR0.r, 1.0f);
}

// Why: Half-Lambert is (0.5 N.L + 0.5)^2: -1 -> 0, 0 -> 0.5^2 = 0.25, 1 -> 1.
TEST(HalfLambert, FactorAtMinusOneZeroOneIsZeroQuarterOne) {
    const ObjectState s = factor_state();
    EXPECT_EQ(run<HalfLambert>(s, kOrigin, {0, 0, 1}).COLOR0.r, 0.0f);
    EXPECT_EQ(run<HalfLambert>(s, kOrigin, {1, 0, 0}).COLOR0.r, 0.25f);
    EXPECT_EQ(run<HalfLambert>(s, kOrigin, {0, 0, -1}).COLOR0.r, 1.0f);
}

// Why: Half-Lambert must not clamp N.L first: -0.5 -> (0.5*-0.5 + 0.5)^2 = 0.25^2 = 0.0625, not 0.5^2 = 0.25.
TEST(HalfLambert, DoesNotClampBeforeRemapping) {
    ObjectState s = factor_state();
    s.light_dir = kSlantLight;
    const float4 c = run<HalfLambert>(s, kOrigin, {0, 0, 1}).COLOR0;  // N.(-L) = 1*(-0.5) = -0.5
    EXPECT_EQ(c.r, 0.0625f);
    EXPECT_EQ(c.g, 0.0625f);
    EXPECT_EQ(c.b, 0.0625f);
    EXPECT_EQ(run<LambertWit>(s, kOrigin, {0, 0, 1}).COLOR0.r, 0.0f);  // while Lambert clamps to 0
}

// Why: the clamped reading flattens the dark side to (0 * 0.5 + 0.5)^2 = 0.25, where Valve's goes to 0.
TEST(HalfLambertClamped, DarkSideIsAQuarterLitSideAsHalfLambert) {
    ObjectState s = factor_state();
    EXPECT_EQ(run<HalfLambertClamped>(s, kOrigin, {0, 0, 1}).COLOR0.r, 0.25f);  // N.L = -1
    EXPECT_EQ(run<HalfLambertClamped>(s, kOrigin, {1, 0, 0}).COLOR0.r, 0.25f);  // N.L = 0
    EXPECT_EQ(run<HalfLambertClamped>(s, kOrigin, {0, 0, -1}).COLOR0.r, 1.0f);  // N.L = 1
    s.light_dir = kSlantLight;                                                  // N.L = -0.5
    EXPECT_EQ(run<HalfLambertClamped>(s, kOrigin, {0, 0, 1}).COLOR0.r, 0.25f);
    EXPECT_EQ(run<HalfLambert>(s, kOrigin, {0, 0, 1}).COLOR0.r, 0.0625f);
}

// ---- full colours ---------------------------------------------------------------------------------

// Why: the whole lighting equation emissive + La*Ma + Ld*Md*max(0, N.L), at N.L = 0.5.
TEST(Lambert, FullColourAtHalfCosineByHand) {
    ObjectState s = material_state();
    s.light_dir = kSlantLight;
    const float4 c = run<LambertWit>(s, kOrigin, {0, 0, -1}).COLOR0;  // N.(-L) = 0.5
    // r = 0.05 + 0.2*0.8 + 1*0.8*0.5 = 0.05 + 0.16 + 0.40 = 0.61
    // g = 0.05 + 0.2*0.5 + 1*0.5*0.5 = 0.05 + 0.10 + 0.25 = 0.40
    // b = 0.05 + 0.2*0.3 + 1*0.3*0.5 = 0.05 + 0.06 + 0.15 = 0.26
    // a = 0 + 1*1 + 1*1*0.5 = 1.5 -> saturated to 1
    EXPECT_FLOAT_EQ(c.r, 0.61f);
    EXPECT_FLOAT_EQ(c.g, 0.40f);
    EXPECT_FLOAT_EQ(c.b, 0.26f);
    EXPECT_EQ(c.a, 1.0f);
    // lambert_world is the same under the identity world.
    const float4 w = run<LambertWorld>(s, kOrigin, {0, 0, -1}).COLOR0;
    EXPECT_FLOAT_EQ(w.r, 0.61f);
    EXPECT_FLOAT_EQ(w.g, 0.40f);
    EXPECT_FLOAT_EQ(w.b, 0.26f);
}

// Why: the sum is saturated: facing the light, red is 0.05 + 0.16 + 0.8 = 1.01 -> 1.
TEST(Lambert, FullColourSaturatesRedAtOne) {
    ObjectState s = material_state();
    s.light_dir = {0, 0, 1};
    const float4 c = run<LambertWit>(s, kOrigin, {0, 0, -1}).COLOR0;  // N.(-L) = 1
    // r = 0.05 + 0.16 + 0.8 = 1.01 -> 1; g = 0.05 + 0.10 + 0.5 = 0.65; b = 0.05 + 0.06 + 0.3 = 0.41.
    EXPECT_EQ(c.r, 1.0f);
    EXPECT_FLOAT_EQ(c.g, 0.65f);
    EXPECT_FLOAT_EQ(c.b, 0.41f);
}

// Why: Half-Lambert's full colour at N.L = 0.5: factor (0.75)^2 = 0.5625.
TEST(HalfLambert, FullColourAtHalfCosineByHand) {
    ObjectState s = material_state();
    s.light_dir = kSlantLight;
    const float4 c = run<HalfLambert>(s, kOrigin, {0, 0, -1}).COLOR0;
    // r = 0.05 + 0.16 + 0.8*0.5625 = 0.21 + 0.45 = 0.66
    // g = 0.05 + 0.10 + 0.5*0.5625 = 0.15 + 0.28125 = 0.43125
    // b = 0.05 + 0.06 + 0.3*0.5625 = 0.11 + 0.16875 = 0.27875
    EXPECT_FLOAT_EQ(c.r, 0.66f);
    EXPECT_FLOAT_EQ(c.g, 0.43125f);
    EXPECT_FLOAT_EQ(c.b, 0.27875f);
}

// Why: ambient_emissive reads no normal at all and gives emissive + La*Ma.
TEST(AmbientEmissive, IgnoresNormalsAndGivesEmissivePlusAmbient) {
    static_assert(!ReadsNormal<AmbientEmissive::In>, "ambient_emissive must not declare NORMAL");
    EXPECT_EQ(declared_inputs<AmbientEmissive::In>(), (std::vector<std::string>{"POSITION"}));
    ObjectState s = material_state();
    s.world = scaling(1, 0.4, 2);  // would change any normal-dependent term; must not matter here
    const float4 c = run<AmbientEmissive>(s, kOrigin, {}).COLOR0;
    // r = 0.05 + 0.2*0.8 = 0.21, g = 0.05 + 0.2*0.5 = 0.15, b = 0.05 + 0.2*0.3 = 0.11, a = 0 + 1*1 = 1.
    EXPECT_FLOAT_EQ(c.r, 0.21f);
    EXPECT_FLOAT_EQ(c.g, 0.15f);
    EXPECT_FLOAT_EQ(c.b, 0.11f);
    EXPECT_EQ(c.a, 1.0f);
}

// ---- the normal transform -------------------------------------------------------------------------

// Why: under a non-uniform scale the world matrix tilts normals the wrong way; g_WIT does not.
TEST(NormalTransform, LambertWorldDiffersFromLambertWitUnderNonUniformScale) {
    ObjectState s = factor_state();
    s.world = mul(scaling(1, 0.4, 2), rotation_y(90 * kDeg));  // rotation_y(90°): (x,y,z) -> (z, y, -x)
    s.light_dir = {0, -1, 0};                                  // -L = +Y
    const float3 n(1, 1, 1);
    // Correct (g_WIT): n * S^-1 * R = (1, 2.5, 0.5) -> (0.5, 2.5, -1); N.(+Y) = 2.5/sqrt(7.5) = 0.9128709.
    // Wrong (World):   n * S * R    = (1, 0.4, 2)   -> (2, 0.4, -1);   N.(+Y) = 0.4/sqrt(5.16) = 0.1760902.
    const float wit = run<LambertWit>(s, kOrigin, n).COLOR0.r;
    const float world = run<LambertWorld>(s, kOrigin, n).COLOR0.r;
    EXPECT_NEAR(wit, 0.9128709, 1e-6);
    EXPECT_NEAR(world, 0.1760902, 1e-6);
    EXPECT_GT(wit - world, 0.7f);
}

// Why: under rotation times uniform scale, World and its inverse-transpose give the same direction.
TEST(NormalTransform, LambertWorldEqualsLambertWitUnderRotationAndUniformScale) {
    ObjectState s = material_state();
    s.world = mul(scaling(3, 3, 3), rotation_axis({1, 2, 3}, 40 * kDeg));
    s.light_dir = glm::normalize(double3(-1, -2, 0.5));
    // Each axis both ways, so at least three of these face the light whatever the rotation.
    const float3 normals[] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0},
                              {0, 1, 0}, {0, -1, 0}, {1, 1, 1}, {0.3f, -0.8f, 0.52f}};
    int lit = 0;
    for (const float3& n : normals) {
        const float4 a = run<LambertWit>(s, kOrigin, n).COLOR0;
        const float4 b = run<LambertWorld>(s, kOrigin, n).COLOR0;
        for (int i = 0; i < 4; ++i)
            EXPECT_NEAR(a[i], b[i], 1e-6) << "normal " << n.x << "," << n.y << "," << n.z;
        if (a.g > 0.15f + 1e-3f) ++lit;  // above emissive + ambient: the diffuse term took part
    }
    EXPECT_GE(lit, 3);
}

// Why: translation never touches a normal: appending translation(100, -50, 7) leaves every colour as is.
TEST(NormalTransform, TranslationNeverChangesTheColour) {
    ObjectState a = material_state();
    a.world = mul(scaling(1, 0.4, 2), rotation_axis({1, 2, 3}, 40 * kDeg));
    a.light_dir = glm::normalize(double3(-1, -2, 0.5));
    ObjectState b = a;
    b.world = mul(a.world, translation(100, -50, 7));
    const float3 n = normalize(float3(0.3f, 0.8f, -0.52f));
    const float4 p(0.5f, -1, 2, 1);
    EXPECT_EQ(run<LambertWit>(a, p, n).COLOR0, run<LambertWit>(b, p, n).COLOR0);
    EXPECT_EQ(run<LambertWorld>(a, p, n).COLOR0, run<LambertWorld>(b, p, n).COLOR0);
    EXPECT_EQ(run<HalfLambert>(a, p, n).COLOR0, run<HalfLambert>(b, p, n).COLOR0);
    EXPECT_EQ(run<Normals>(a, p, n).COLOR0, run<Normals>(b, p, n).COLOR0);
    // ...while the position did move: x by 100.
    EXPECT_NEAR(run<Normals>(b, p, n).SV_Position.x - run<Normals>(a, p, n).SV_Position.x, 100.0, 1e-4);
}

// Why: a mirrored world (det < 0) must still give outward normals, or mirrored objects light inside out.
TEST(NormalTransform, MirroredWorldKeepsSphereNormalOutward) {
    // Unit sphere, vertex (1,0,0) with normal (1,0,0): mirrored, it is at (-1,0,0), so the outward normal
    // is (-1,0,0) and the `normals` view shows N*0.5 + 0.5 = (0, 0.5, 0.5): no red.
    ObjectState s;
    s.world = scaling(-1, 1, 1);
    const Normals::Out o = run<Normals>(s, {1, 0, 0, 1}, {1, 0, 0});
    EXPECT_EQ(o.SV_Position, float4(-1, 0, 0, 1));  // view = proj = identity: WVP = World
    EXPECT_NEAR(o.COLOR0.r, 0.0, 1e-7);
    EXPECT_EQ(o.COLOR0.g, 0.5f);
    EXPECT_EQ(o.COLOR0.b, 0.5f);
    EXPECT_EQ(o.COLOR0.a, 1.0f);
}

// Why: the `normals` view shows +X red, +Y green, +Z blue for the identity world.
TEST(NormalTransform, NormalsViewColoursAxes) {
    const ObjectState s;
    EXPECT_EQ(run<Normals>(s, kOrigin, {1, 0, 0}).COLOR0, float4(1, 0.5f, 0.5f, 1));
    EXPECT_EQ(run<Normals>(s, kOrigin, {0, 2, 0}).COLOR0, float4(0.5f, 1, 0.5f, 1));  // normalised first
    EXPECT_EQ(run<Normals>(s, kOrigin, {0, 0, -1}).COLOR0, float4(0.5f, 0.5f, 0, 1));
}

// ---- SV_Position ----------------------------------------------------------------------------------

// Why: SV_Position is mul(POSITION, g_WVP) as a row vector, with a hand-built matrix of distinct entries.
TEST(Position, SvPositionIsRowVectorTimesWvp) {
    AmbientEmissive::Globals g{};
    // g_WVP rows (1,2,3,4), (5,6,7,8), (9,10,11,12), (13,14,15,16) (glm columns = HLSL rows).
    g.g_WVP = float4x4(float4(1, 2, 3, 4), float4(5, 6, 7, 8), float4(9, 10, 11, 12), float4(13, 14, 15, 16));
    // (1,2,3,4) * WVP = r0 + 2r1 + 3r2 + 4r3 = (90, 100, 110, 120).
    const AmbientEmissive::Out o = AmbientEmissive{}({float4(1, 2, 3, 4)}, g);
    EXPECT_EQ(o.SV_Position, float4(90, 100, 110, 120));
}

// Why: make_globals composes g_WVP as World * View * Proj (world applied first) for every program.
TEST(Position, MakeGlobalsComposesWorldViewProjInOrder) {
    ObjectState s;
    s.world = translation(1, 2, 3);
    s.view = scaling(2, 2, 2);
    s.proj =
        perspective_fov_lh(90 * kDeg, 2, 1, 9);  // rows (0.5,0,0,0), (0,1,0,0), (0,0,9/8,1), (0,0,-9/8,0)
    // (1,1,1,1) -> world (2,3,4,1) -> view (4,6,8,1) -> proj (4*0.5, 6, 8*1.125 - 1.125, 8) = (2, 6, 7.875,
    // 8). (View before World would give (2,2,2) + (1,2,3) = (3,4,5) -> (1.5, 4, 4.5, 5) instead.)
    const float4 p(1, 1, 1, 1);
    const float3 n(0, 0, 1);
    for (const float4& got : {run<AmbientEmissive>(s, p, n).SV_Position, run<LambertWit>(s, p, n).SV_Position,
                              run<LambertWorld>(s, p, n).SV_Position, run<HalfLambert>(s, p, n).SV_Position,
                              run<Normals>(s, p, n).SV_Position}) {
        EXPECT_NEAR(got.x, 2.0, 1e-5);
        EXPECT_NEAR(got.y, 6.0, 1e-5);
        EXPECT_NEAR(got.z, 7.875, 1e-5);
        EXPECT_NEAR(got.w, 8.0, 1e-5);
    }
}

// ---- what make_globals fills ------------------------------------------------------------------------

// Why: a program gets only the globals it declares, so ambient_emissive never pays for g_WIT's inverse.
TEST(Globals, AmbientEmissiveDeclaresNoWit) {
    static_assert(!DeclaresWIT<AmbientEmissive::Globals>, "ambient_emissive must not declare g_WIT");
    static_assert(!DeclaresWIT<LambertWorld::Globals>, "lambert_world uses g_World, not g_WIT");
    static_assert(DeclaresWorld<LambertWorld::Globals>);
    static_assert(DeclaresWIT<LambertWit::Globals> && DeclaresWIT<HalfLambert::Globals> &&
                  DeclaresWIT<Normals::Globals>);
    EXPECT_EQ(describe_globals<AmbientEmissive::Globals>(),
              (std::vector<std::string>{"float4x4 g_WVP", "float4 g_LightAmbient", "float4 g_MatAmbient",
                                        "float4 g_MatEmissive"}));
}

// Why: describe_globals lists exactly the members with their HLSL types, in declaration order (what
// `softvs programs` prints), read from the struct itself.
TEST(Globals, LambertWitDeclaredGlobalsInDeclarationOrder) {
    EXPECT_EQ(
        describe_globals<LambertWit::Globals>(),
        (std::vector<std::string>{"float4x4 g_WVP", "float4x4 g_WIT", "float3 g_LightDir",
                                  "float4 g_LightDiffuse", "float4 g_LightAmbient", "float4 g_MatDiffuse",
                                  "float4 g_MatAmbient", "float4 g_MatEmissive"}));
    EXPECT_EQ(describe_globals<Normals::Globals>(),
              (std::vector<std::string>{"float4x4 g_WVP", "float4x4 g_WIT"}));
    EXPECT_TRUE(user_globals<LambertWit::Globals>().empty());
    EXPECT_EQ(declared_inputs<LambertWit::In>(), (std::vector<std::string>{"POSITION", "NORMAL"}));
}

// Why: make_globals must fill each declared global from the state, rounded to float, with the right value.
TEST(Globals, MakeGlobalsFillsDeclaredValues) {
    // g_WIT of scale (1, 0.4, 2) is diag(1, 2.5, 0.5), made scale-free (largest entry in [1, 2), an
    // exact power-of-two factor: normal_matrix.hpp) to diag(0.5, 1.25, 0.25); translation dropped;
    // light and material are copied.
    ObjectState s = material_state();
    s.world = mul(scaling(1, 0.4, 2), translation(5, 6, 7));
    s.light_dir = {0, -1, 0};
    const LambertWit::Globals g = make_globals<LambertWit::Globals>(s);
    EXPECT_EQ(g.g_WIT[0], float4(0.5f, 0, 0, 0));
    EXPECT_EQ(g.g_WIT[1], float4(0, 1.25f, 0, 0));
    EXPECT_EQ(g.g_WIT[2], float4(0, 0, 0.25f, 0));
    EXPECT_EQ(g.g_WIT[3], float4(0, 0, 0, 1));  // translation dropped
    EXPECT_EQ(g.g_WVP[3], float4(5, 6, 7, 1));  // view = proj = identity: WVP = World
    EXPECT_EQ(g.g_LightDir, float3(0, -1, 0));
    EXPECT_EQ(g.g_MatDiffuse, float4(0.8f, 0.5f, 0.3f, 1));
    EXPECT_EQ(g.g_MatEmissive, float4(0.05f, 0.05f, 0.05f, 0));
    EXPECT_EQ(g.g_LightAmbient, float4(0.2f, 0.2f, 0.2f, 1));
}

// Why: input assembly widens a float3 POSITION to w = 1 (as D3D9 does) and copies NORMAL.
TEST(Globals, FetchVertexWidensPositionToWOne) {
    Mesh m;
    m.positions = {{1, 2, 3}, {4, 5, 6}};
    m.normals = {{0, 0, 1}, {0, 1, 0}};
    const LambertWit::In in = fetch_vertex<LambertWit::In>(m, 1);
    EXPECT_EQ(in.POSITION, float4(4, 5, 6, 1));
    EXPECT_EQ(in.NORMAL, float3(0, 1, 0));
    EXPECT_EQ(fetch_vertex<AmbientEmissive::In>(m, 0).POSITION, float4(1, 2, 3, 1));
}

// ---- lambert_lights ---------------------------------------------------------------------------

// With the lesson's light alone, lambert_lights computes what lambert_wit does, to the bit.
TEST(LambertLights, OneDirectionalLightIsLambertWit) {
    const scenes::Scene s = scenes::load_scene(test::source_dir() / "scenes/lesson_nonuniform_sphere.json");
    scenes::RenderOptions o;
    o.threads = 2, o.program = "lambert_wit";
    const RenderTarget wit = scenes::render_scene(s, o).target;
    o.program = "lambert_lights";
    EXPECT_EQ(scenes::render_scene(s, o).target.color_u8(), wit.color_u8());
}

// One vertex at the origin facing +Y, white material, no ambient: its colour is the light's times
// glTF's falloff, computed here in double.
float4 lit_by(const PunctualLight& light) {
    using P = programs::LambertLightsOf<>;
    ObjectState state;
    state.light_ambient = {0, 0, 0, 1};
    state.lights = {light};
    const P::Globals g = make_globals<P::Globals>(state);
    return P{}(P::In{float4(0, 0, 0, 1), float3(0, 1, 0)}, g).COLOR0;
}

TEST(LambertLights, PointAndSpotFalloffAreGltfs) {
    PunctualLight point;
    point.type = LightType::point, point.color = {0.5, 0.5, 0.5};
    for (double h : {0.5, 1.0, 2.0}) {  // no range: 1 / d^2, N.L = 1 straight above
        point.position = {0, h, 0};
        EXPECT_NEAR(lit_by(point).r, std::min(1.0, 0.5 / (h * h)), 1e-6) << h;
    }
    point.position = {0.6, 0.8, 0};  // d = 1, N.L = 0.8
    EXPECT_NEAR(lit_by(point).r, 0.5 * 0.8, 1e-6);
    point.range = 2;  // the window: saturate(1 - (d / range)^4)
    EXPECT_NEAR(lit_by(point).r, 0.5 * 0.8 * (1 - std::pow(0.5, 4)), 1e-6);
    point.range = 0.9;  // past the range: dark
    EXPECT_EQ(lit_by(point).r, 0.0f);

    PunctualLight spot;
    spot.type = LightType::spot, spot.color = {1, 1, 1}, spot.position = {0, 1, 0};
    spot.inner_cone = 0.2, spot.outer_cone = 0.4;
    const double scale = 1 / (std::cos(0.2) - std::cos(0.4)), offset = -std::cos(0.4) * scale;
    for (double degrees : {0.0, 5.0, 15.0, 20.0, 30.0}) {  // the spot turned away from the vertex
        const double a = degrees * 3.141592653589793 / 180;
        spot.direction = {std::sin(a), -std::cos(a), 0};
        const double cone = std::clamp(std::cos(a) * scale + offset, 0.0, 1.0);
        EXPECT_NEAR(lit_by(spot).r, cone * cone, 1e-5) << degrees;
    }
}

TEST(LambertLights, NineLightsDoNotFitItsEight) {
    ObjectState state;
    state.lights.resize(9);
    using P = programs::LambertLightsOf<>;
    EXPECT_THROW((void)make_globals<P::Globals>(state), GlobalsError);
    state.lights.resize(8);
    EXPECT_EQ(make_globals<P::Globals>(state).g_LightCount, 8);
}

// Every shipped program, in every arithmetic, with and without vertex colours, one- and two-sided,
// textured or not, is rasterized by the stages the library compiles once (draw.hpp): a program whose
// outputs stopped matching them would compile them again in its own translation unit, silently.
template <typename P>
constexpr bool draws_with_the_librarys_stages() {
    bool ok = std::is_same_v<PixelStageOf<P>, ColorStage>;
    if constexpr (programs::TwoSidedLightable<P>)
        ok = ok && std::is_same_v<PixelStageOf<programs::TwoSided<P>>, TwoSidedColorStage>;
    if constexpr (programs::Texturable<P>) {
        ok = ok && std::is_same_v<PixelStageOf<programs::Textured<P>>, TexturedStage>;
        if constexpr (requires(typename P::In in) { in.NORMAL; })
            ok = ok && std::is_same_v<PixelStageOf<programs::Textured<P, true>>, TwoSidedTexturedStage>;
    }
    return ok;
}
template <typename P>
constexpr bool with_colours_too() {
    return draws_with_the_librarys_stages<P>() &&
           draws_with_the_librarys_stages<programs::WithVertexColor<P>>();
}
template <template <typename> typename POf>
constexpr bool all_variants_draw_with_the_librarys_stages() {
    return with_colours_too<POf<hlsl::Float>>() && with_colours_too<POf<hlsl::Double>>() &&
           with_colours_too<POf<hlsl::FastRsqrt>>();
}
static_assert(all_variants_draw_with_the_librarys_stages<programs::AmbientEmissiveOf>());
static_assert(all_variants_draw_with_the_librarys_stages<programs::HalfLambertOf>());
static_assert(all_variants_draw_with_the_librarys_stages<programs::HalfLambertClampedOf>());
static_assert(all_variants_draw_with_the_librarys_stages<programs::LambertLightsOf>());
static_assert(all_variants_draw_with_the_librarys_stages<programs::LambertWitOf>());
static_assert(all_variants_draw_with_the_librarys_stages<programs::LambertWorldOf>());
static_assert(all_variants_draw_with_the_librarys_stages<programs::NormalsOf>());
static_assert(all_variants_draw_with_the_librarys_stages<programs::UnlitOf>());

// ---- the vertex stage in lanes (rasterizer/hlsl_lanes.hpp) ------------------------------------------

// Which programs run four vertices at once: those without a branch on a vertex's values, in the
// lesson's float arithmetic only (a compile-time check).
static_assert(hlsl::RunsInLanes<programs::LambertWit> && hlsl::RunsInLanes<programs::LambertWorld> &&
              hlsl::RunsInLanes<programs::HalfLambert> && hlsl::RunsInLanes<programs::HalfLambertClamped> &&
              hlsl::RunsInLanes<programs::AmbientEmissive> && hlsl::RunsInLanes<programs::Normals> &&
              hlsl::RunsInLanes<programs::Unlit>);
static_assert(
    !hlsl::RunsInLanes<programs::LambertLightsOf<hlsl::Float>>);  // branches on each light's distance
static_assert(!hlsl::RunsInLanes<programs::LambertWitOf<hlsl::Double>> &&
              !hlsl::RunsInLanes<programs::LambertWitOf<hlsl::FastRsqrt>>);

// Floats that probe the lanes: the ordinary, the signed zeros, subnormals (flushed), the largest,
// the infinities and NaN.
float probe_float(std::uint32_t& state) {
    state = state * 1664525u + 1013904223u;
    const std::uint32_t r = state >> 8;
    switch (r % 16) {
        case 0:
            return 0.0f;
        case 1:
            return -0.0f;
        case 2:
            return std::numeric_limits<float>::denorm_min() * float(r % 7 + 1);
        case 3:
            return std::numeric_limits<float>::max();
        case 4:
            return (r & 256) ? std::numeric_limits<float>::infinity()
                             : -std::numeric_limits<float>::infinity();
        case 5:
            return std::numeric_limits<float>::quiet_NaN();
        case 6:
            return 1e-20f;
        default:
            return (float(r % 20001) - 10000.0f) / 2500.0f;  // [-4, 4]
    }
}
template <typename T>
void fill_probes(T& value, std::uint32_t& state) {
    static_assert(std::is_trivially_copyable_v<T> && sizeof(T) % sizeof(float) == 0);
    float f[sizeof(T) / sizeof(float)];
    for (float& x : f) x = probe_float(state);
    std::memcpy(&value, f, sizeof(T));
}

bool same_bits_or_both_nan(float a, float b) {
    return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b));
}

// The lane widths this CPU runs (4 always; 8 with AVX2), saying when it skips 8.
std::vector<int> lane_widths_here() {
    if (span::supported(span::Isa::avx2)) return {4, 8};
    std::cout << "[ SKIPPED ] 8 lanes: this CPU has no AVX2\n";
    return {4};
}

// Why: a program runs in lanes only because each lane does that vertex's float operations in the
// same order, so every output must be the same bits as the program run once per vertex, zero's sign
// included, for any globals and inputs and any count of the last lanes. A NaN must be a NaN: which
// one (its sign) follows the order the compiler gives a commutative operation's operands, in the
// scalar code too, and nothing downstream tells NaNs apart (every comparison is false, saturate
// makes each 0).
template <typename P, int N>
void expect_lanes_equal_one_vertex_at_a_time(std::uint32_t seed) {
    const ScopedFloatEnvironment flush;  // as every pipeline thread runs
    std::uint32_t state = seed;
    for (int round = 0; round < 200; ++round) {
        typename P::Globals g{};
        if (round % 2 == 0)
            g = make_globals<typename P::Globals>(material_state());
        else
            fill_probes(g, state);
        typename P::In in[kVertexBatch];
        for (auto& v : in) fill_probes(v, state);
        const std::size_t count = 1 + std::size_t(round) % kVertexBatch;
        using Floats = decltype(OutputLayout<typename P::Out>::to_floats(std::declval<typename P::Out>()));
        std::vector<Floats> lanes;
        std::vector<std::pair<std::size_t, std::size_t>> calls;  // each call's first vertex and count
        const auto lane_globals = globals_in_lanes<P, N>(g);
        // Compiled as the vertex stage compiles it, for N lanes' registers, and stored as it stores
        // them; the one-vertex reference outside it, in the baseline's code.
        hlsl::compiled_for_lanes<N>([&] {
            run_in_lanes<P, N>(in, count, lane_globals,
                               [&](std::size_t k, const auto& lane_out, std::size_t n) {
                                   calls.emplace_back(k, n);
                                   std::array<Floats, N> floats{};
                                   lanes::scatter_to_floats<N>(lane_out, floats.data());
                                   lanes.insert(lanes.end(), floats.begin(), floats.begin() + n);
                               });
        });
        ASSERT_EQ(lanes.size(), count);
        for (std::size_t c = 0; c < calls.size(); ++c)
            EXPECT_EQ(calls[c], std::pair(c * N, std::min<std::size_t>(N, count - c * N)));
        for (std::size_t i = 0; i < count; ++i) {
            const auto one = OutputLayout<typename P::Out>::to_floats(P{}(in[i], g));
            for (std::size_t f = 0; f < one.size(); ++f)
                EXPECT_TRUE(same_bits_or_both_nan(one[f], lanes[i][f]))
                    << P::name << " in " << N << " lanes, vertex " << i << " of " << count << ", float " << f
                    << ": " << one[f] << " one at a time, " << lanes[i][f] << " in lanes";
        }
    }
}
template <typename P>
void expect_lanes_equal_one_vertex_at_a_time(std::uint32_t seed) {
    for (const int lanes : lane_widths_here()) {
        if (lanes == 4) expect_lanes_equal_one_vertex_at_a_time<P, 4>(seed);
        if (lanes == 8) expect_lanes_equal_one_vertex_at_a_time<P, 8>(seed);
    }
}
TEST(VertexLanes, EveryLaneProgramGivesTheBitsOfOneVertexAtATime) {
    expect_lanes_equal_one_vertex_at_a_time<programs::LambertWit>(1);
    expect_lanes_equal_one_vertex_at_a_time<programs::LambertWorld>(2);
    expect_lanes_equal_one_vertex_at_a_time<programs::HalfLambert>(3);
    expect_lanes_equal_one_vertex_at_a_time<programs::HalfLambertClamped>(4);
    expect_lanes_equal_one_vertex_at_a_time<programs::AmbientEmissive>(5);
    expect_lanes_equal_one_vertex_at_a_time<programs::Normals>(6);
    expect_lanes_equal_one_vertex_at_a_time<programs::Unlit>(7);
}

// Why: setup reads each vertex's outcode and snapped window position, which the vertex stage
// computes four at a time for a program in lanes (the window kernel, window_kernel.hpp); on every
// instruction set the CPU has, they must be what the one-vertex functions give, on the planes and
// the guard band's edges, for w at and below zero, NaN and the infinities, under every grid and edge
// mode and with a sample offset, for 1 to 4 vertices (and nothing written past them).
TEST(VertexLanes, OutcodesAndWindowPositionsAreTheOneVertexOnes) {
    const ScopedFloatEnvironment flush;
    std::uint32_t state = 21;
    for (const int bits : {4, 8, 16})
        for (const bool float_edges : {false, true}) {
            Viewport vp{640,
                        480,
                        bits == 8 ? 0.0 : 0.25,
                        bits == 8 ? 0.0 : -0.125,
                        fixed::Grid::with_bits(bits),
                        float_edges};
            const GuardBand guard = GuardBand::for_viewport(vp.width, vp.height, vp.grid.guard_window);
            for (int round = 0; round < 2000; ++round) {
                float p[4][4];
                for (auto& v : p)
                    for (float& c : v) c = probe_float(state);
                if (round % 3 ==
                    0) {  // exactly on the planes: x = gx w, y = -gy w (w a power of 2), z = w, z = 0
                    p[0][3] = p[1][3] = 4.0f;
                    p[0][0] = guard.gx * p[0][3], p[1][1] = -guard.gy * p[1][3], p[2][2] = p[2][3],
                    p[3][2] = 0;
                }
                float x[4], y[4], z[4], w[4];
                for (int k = 0; k < 4; ++k) x[k] = p[k][0], y[k] = p[k][1], z[k] = p[k][2], w[k] = p[k][3];
                for (const span::Isa isa : {span::Isa::sse2, span::Isa::avx2, span::Isa::avx512}) {
                    if (!span::supported(isa)) continue;
                    const int n = 1 + round % 4;  // the vertex stage's last lanes may be partial
                    WindowVertex windows[kVertexLanes];
                    std::memset(windows, 0xa5, sizeof windows);
                    span::kernels_for(isa).window_lanes(x, y, z, w, n, window_params(guard, vp), windows);
                    for (int k = 0; k < kVertexLanes; ++k) {
                        if (k >= n) {  // nothing written past the n vertices
                            EXPECT_EQ(reinterpret_cast<const unsigned char*>(&windows[k])[0], 0xa5);
                            EXPECT_EQ(windows[k].code, 0xa5);
                            continue;
                        }
                        EXPECT_EQ(windows[k].code, outcode(p[k], guard)) << span::to_string(isa);
                        const WindowVertex one = vertex_window(p[k], guard, vp), &lane = windows[k];
                        EXPECT_EQ(lane.valid, one.valid) << span::to_string(isa);
                        EXPECT_EQ(lane.X, one.X) << span::to_string(isa);
                        EXPECT_EQ(lane.Y, one.Y) << span::to_string(isa);
                        for (auto [a, b] : {std::pair{lane.fX, one.fX},
                                            {lane.fY, one.fY},
                                            {lane.z, one.z},
                                            {lane.w, one.w}})
                            EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0)
                                << a << " " << b << " " << span::to_string(isa);
                    }
                }
            }
        }
}

// Why: the vertex stage's lanes, 4 or 8 of them, must cover every vertex once, in chunks and
// batches whose last lanes are partial, and store what the program gives for it, with the outcode
// and window position setup reads.
TEST(VertexLanes, TheVertexStageStoresWhatTheProgramGivesForEachVertex) {
    Mesh mesh;
    std::uint32_t state = 11;
    for (int i = 0; i < 4101; ++i) {  // 8 chunks of 512 (two threads), then 5 vertices: 5 of 8 lanes
        float p[3], n[3];
        for (float& x : p) x = (float(state = state * 1664525u + 1013904223u) / 4294967296.0f) * 4 - 2;
        for (float& x : n) x = (float(state = state * 1664525u + 1013904223u) / 4294967296.0f) * 2 - 1;
        mesh.positions.push_back({p[0], p[1], p[2]});
        mesh.normals.push_back({n[0], n[1], n[2]});
    }
    ObjectState s = material_state();
    s.world = hlsl::scaling(1, 3, 0.5);
    s.view = hlsl::look_at_lh({0, 0, -0.8}, {0, 0, 0}, {0, 1, 0});  // some vertices behind the eye
    s.proj = hlsl::perspective_fov_lh(1.0, 4.0 / 3.0, 0.5, 10);
    s.light_dir = kSlantLight;
    const auto g = make_globals<LambertWit::Globals>(s);
    const Viewport vp{640, 480};
    const GuardBand guard = GuardBand::for_viewport(vp.width, vp.height, vp.grid.guard_window);
    ThreadPool pool(2);
    for (const int lanes : lane_widths_here()) {
        SCOPED_TRACE(std::to_string(lanes) + " lanes");
        std::vector<ClipVertex<OutputLayout<LambertWit::Out>::floats>> out;
        std::vector<WindowVertex> windows(mesh.vertex_count());
        run_vertex_stage(LambertWit{}, g, mesh, out, pool,
                         softvs::detail::OutcodeAndWindow{guard, vp, windows.data()}, {}, lanes);
        ASSERT_EQ(out.size(), mesh.vertex_count());
        const ScopedFloatEnvironment flush;
        std::size_t outside = 0;
        for (std::size_t i = 0; i < out.size(); ++i) {
            const auto one = OutputLayout<LambertWit::Out>::to_floats(
                LambertWit{}(fetch_vertex<LambertWit::In>(mesh, i), g));
            ASSERT_EQ(std::memcmp(one.data(), out[i].data(), sizeof(one)), 0) << "vertex " << i;
            ASSERT_EQ(windows[i].code, outcode(one.data(), guard)) << "vertex " << i;
            const WindowVertex w = vertex_window(one.data(), guard, vp);
            ASSERT_TRUE(windows[i].valid == w.valid && windows[i].X == w.X && windows[i].Y == w.Y &&
                        std::memcmp(&windows[i].z, &w.z, sizeof w.z) == 0 &&
                        std::memcmp(&windows[i].w, &w.w, sizeof w.w) == 0)
                << "vertex " << i;
            outside += windows[i].code != 0;
        }
        EXPECT_GT(outside, 0u);  // the outcodes were put to the test
        EXPECT_LT(outside, out.size());
    }
}

// A program over an arithmetic that reads every stream the vertex stage feeds, for the lanes' input
// assembly: colours and both sets of texture coordinates as well as position and normal.
template <typename A = hlsl::Float>
struct EveryStreamOf {
    SOFTVS_ARITHMETIC(A)
    static constexpr const char* name = "every_stream";
    static constexpr bool vertex_lanes = true;
    struct In {
        float4 POSITION;
        float3 NORMAL;
        float4 COLOR0;
        float2 TEXCOORD0, TEXCOORD1;
    };
    struct Globals {
        float4x4 g_WVP;
    };
    struct Out {  // outputs of every width, a float4 at an odd float, so that each store's place is checked
        float4 SV_Position;
        float3 TEXCOORD0;
        float4 COLOR0;
        real TEXCOORD1;
        float2 TEXCOORD2;
    };
    Out operator()(const In& in, const Globals& g) const {
        Out out;
        out.SV_Position = mul(in.POSITION, g.g_WVP);
        out.TEXCOORD0 = float3(in.COLOR0) * in.NORMAL;
        out.COLOR0 = float4(in.TEXCOORD1, in.NORMAL.x, in.COLOR0.w);
        out.TEXCOORD1 = in.COLOR0.w * 0.5f;  // not 1: see hlsl_lanes.hpp on x * 1
        out.TEXCOORD2 = in.TEXCOORD0;
        return out;
    }
};

// Why: the lanes' outputs reach each vertex's floats member by member (vertex_lanes.hpp); a float,
// float2 and float3 as well as a float4 must land where the one-vertex program puts them.
TEST(VertexLanes, OutputsOfEveryWidthGiveTheBitsOfOneVertexAtATime) {
    expect_lanes_equal_one_vertex_at_a_time<EveryStreamOf<>>(8);
}

// Why: the vertex stage reads a mesh's streams a lane's vertices at a time straight into the lanes
// when nothing deforms them, and through fetch_vertex when something does (here a morph target);
// both must give each vertex what the program gives it one at a time, in lanes of any width.
TEST(VertexLanes, EveryStreamReachesTheLanesAsOneVertexAtATime) {
    using P = EveryStreamOf<>;
    static_assert(hlsl::RunsInLanes<P>);
    Mesh mesh;
    MorphTarget target;
    std::uint32_t state = 31;
    for (int i = 0; i < 1032; ++i) {  // 4 chunks of 256, then 8 vertices: 4 lanes twice, 8 once
        auto v3 = [&] { return float3(probe_float(state), probe_float(state), probe_float(state)); };
        mesh.positions.push_back(v3()), mesh.normals.push_back(v3());
        mesh.colors.push_back(
            {probe_float(state), probe_float(state), probe_float(state), probe_float(state)});
        mesh.texcoords.push_back({probe_float(state), probe_float(state)});
        mesh.texcoords1.push_back({probe_float(state), probe_float(state)});
        target.positions.push_back(v3()), target.normals.push_back(v3());
    }
    mesh.targets.push_back(target);
    // The mesh's last vertex has no next one to read 16 bytes into: that step reads a float a lane
    // (without spare capacity, so that AddressSanitizer would see a read past the streams). A
    // second mesh, one vertex shorter, ends in a partial step.
    for (auto* v : {&mesh.positions, &mesh.normals}) v->shrink_to_fit();
    Mesh shorter = mesh;
    for (auto* v : {&shorter.positions, &shorter.normals}) v->pop_back(), v->shrink_to_fit();
    shorter.colors.pop_back(), shorter.texcoords.pop_back(), shorter.texcoords1.pop_back();
    shorter.targets[0].positions.pop_back(), shorter.targets[0].normals.pop_back();
    const std::vector<float> weights{0.25f};
    ObjectState s;
    s.proj = hlsl::perspective_fov_lh(1.0, 1.5, 0.5, 10);
    const auto g = make_globals<P::Globals>(s);
    ThreadPool pool(2);
    for (const Mesh* m : {&mesh, &shorter})
        for (const int lanes : lane_widths_here())
            for (const VertexDeform deform : {VertexDeform{}, VertexDeform{&weights, nullptr}}) {
                SCOPED_TRACE(std::to_string(lanes) + " lanes, " + std::to_string(m->vertex_count()) +
                             " vertices");
                std::vector<ClipVertex<OutputLayout<P::Out>::floats>> out;
                run_vertex_stage(P{}, g, *m, out, pool, NothingAfter{}, deform, lanes);
                ASSERT_EQ(out.size(), m->vertex_count());
                const ScopedFloatEnvironment flush;
                for (std::size_t i = 0; i < out.size(); ++i) {
                    const auto one =
                        OutputLayout<P::Out>::to_floats(P{}(fetch_vertex<P::In>(*m, i, deform), g));
                    for (std::size_t f = 0; f < one.size(); ++f)
                        ASSERT_TRUE(same_bits_or_both_nan(one[f], out[i][f]))
                            << "vertex " << i << ", float " << f << (deform.morph_weights ? ", morphed" : "");
                }
            }
}

// Why: the vertex stage's lanes are 4 or 8, 8 only where the CPU has AVX2, and asking for any other
// (or for 8 without AVX2) must be refused, not run.
TEST(VertexLanes, OnlyFourOrEightWhereTheCpuHasThem) {
    EXPECT_EQ(vertex_lanes(4), 4);
    for (const int bad : {1, 2, 5, 16, -4}) EXPECT_THROW(vertex_lanes(bad), std::runtime_error) << bad;
    if (span::supported(span::Isa::avx2)) {
        EXPECT_EQ(vertex_lanes(8), 8);
    } else {
        EXPECT_THROW(vertex_lanes(8), std::runtime_error);
    }
    const int chosen = vertex_lanes();
    EXPECT_TRUE(chosen == 4 || chosen == 8);
    if (!std::getenv("SOFTVS_VERTEX_LANES")) {  // the environment overrides both
        EXPECT_EQ(chosen, span::kernels().vertex_lanes);
        EXPECT_EQ(vertex_lanes(0, 4), 4);  // at most the widest asked for (Clang's default)
    }
}

// The lanes refuse what would make them differ from one vertex at a time (hlsl_lanes.hpp): no
// comparison or truth value, no double.
template <typename T>
concept MultipliesByADouble = requires(T x) {
    x * 0.3;
};
template <typename T>
concept TakesMaxWithADouble = requires(T x) {
    max(x, 0.3);
};
template <typename T>
concept Compares = requires(T x) {
    x < x;
};
template <typename T>
concept IsATruthValue = requires(T x) {
    bool(x);
};
static_assert(MultipliesByADouble<float> && !MultipliesByADouble<FloatLanes>);
static_assert(TakesMaxWithADouble<float> && !TakesMaxWithADouble<FloatLanes>);
static_assert(Compares<float> && !Compares<FloatLanes>);
static_assert(IsATruthValue<float> && !IsATruthValue<FloatLanes>);

}  // namespace
}  // namespace softvs
