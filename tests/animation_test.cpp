// glTF animations (scenes/animation.hpp): the samplers against the specification's formulas, at and
// between keyframes and outside them; slerp against a rotation by the interpolated angle; the nine
// animations of InterpolationTest (STEP, LINEAR, CUBICSPLINE on translation, rotation, scale) posing
// their nodes as the formulas say, computed here from the file's own accessors; morph targets,
// blended by the input assembler with the mesh's or the animation's weights; and skins: positions and
// normals against the joint chain computed here, a skinning program against the input assembler's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <tiny_gltf.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "scenes/animation.hpp"
#include "scenes/explain.hpp"
#include "scenes/render.hpp"
#include "scenes/scene.hpp"
#include "test_util.hpp"
#include "vertex_programs/dispatch.hpp"

namespace softvs::test {
namespace {

using scenes::AnimationSampler, scenes::KeyInterpolation, scenes::sample;

AnimationSampler sampler(KeyInterpolation mode, std::vector<double> times, std::vector<double> values,
                         int components = 1) {
    return {std::move(times), std::move(values), components, mode};
}

TEST(AnimationSampler, StepHoldsEachKeyUntilTheNext) {
    const AnimationSampler s = sampler(KeyInterpolation::step, {1, 2, 4}, {10, 20, 40});
    EXPECT_EQ(sample(s, 0, false)[0], 10);  // before the first key: the first value
    EXPECT_EQ(sample(s, 1, false)[0], 10);
    EXPECT_EQ(sample(s, 1.999, false)[0], 10);
    EXPECT_EQ(sample(s, 2, false)[0], 20);  // at a key: its value
    EXPECT_EQ(sample(s, 3.5, false)[0], 20);
    EXPECT_EQ(sample(s, 9, false)[0], 40);  // after the last: the last
}

TEST(AnimationSampler, LinearInterpolatesEachComponent) {
    const AnimationSampler s = sampler(KeyInterpolation::linear, {0, 2}, {0, 10, -4, 2, 20, 4}, 3);
    const std::vector<double> v = sample(s, 0.5, false);  // s = 0.25
    EXPECT_DOUBLE_EQ(v[0], 0.5);
    EXPECT_DOUBLE_EQ(v[1], 12.5);
    EXPECT_DOUBLE_EQ(v[2], -2);
    EXPECT_EQ(sample(s, 2, false), (std::vector<double>{2, 20, 4}));
}

// Appendix C: v(u) = (2u^3 - 3u^2 + 1) v_k + d (u^3 - 2u^2 + u) b_k + (-2u^3 + 3u^2) v_k+1 + d (u^3 - u^2)
// a_k+1, each key stored as (in-tangent a, value v, out-tangent b), d the keys' time apart.
TEST(AnimationSampler, CubicSplineIsTheHermiteCurveOfTheValuesAndTangents) {
    // Keys at t = 1 and 3 (d = 2): v = 5 then 9; out-tangent of the first 3, in-tangent of the second -1.
    // The first key's in-tangent and the second's out-tangent must not matter.
    const AnimationSampler s = sampler(KeyInterpolation::cubic_spline, {1, 3}, {100, 5, 3, -1, 9, 100});
    const double u = 0.25, d = 2;
    const double expected = (2 * u * u * u - 3 * u * u + 1) * 5 + d * (u * u * u - 2 * u * u + u) * 3 +
                            (-2 * u * u * u + 3 * u * u) * 9 + d * (u * u * u - u * u) * -1;
    EXPECT_DOUBLE_EQ(sample(s, 1.5, false)[0], expected);
    EXPECT_DOUBLE_EQ(sample(s, 1, false)[0], 5);
    EXPECT_DOUBLE_EQ(sample(s, 3, false)[0], 9);
    EXPECT_DOUBLE_EQ(sample(s, 0, false)[0], 5);  // outside: the values, not the tangents
    EXPECT_DOUBLE_EQ(sample(s, 7, false)[0], 9);
}

std::array<double, 4> about_z(double radians) { return {0, 0, std::sin(radians / 2), std::cos(radians / 2)}; }

TEST(AnimationSampler, SlerpTurnsByTheInterpolatedAngleTheShortWay) {
    for (double s : {0.0, 0.1, 0.5, 0.9, 1.0}) {
        const auto q = scenes::slerp(about_z(0.3), about_z(2.1), s);
        const auto expected = about_z(0.3 + s * 1.8);
        for (int c = 0; c < 4; ++c) EXPECT_NEAR(q[c], expected[c], 1e-12) << s;
    }
    // -q is the same rotation: slerp goes the short way and gives the same quaternions.
    auto negated = about_z(2.1);
    for (double& c : negated) c = -c;
    const auto a = scenes::slerp(about_z(0.3), negated, 0.5),
               b = scenes::slerp(about_z(0.3), about_z(2.1), 0.5);
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(a[c], b[c], 1e-12);
    // Through the sampler: LINEAR rotations are slerped, CUBICSPLINE rotations come out unit length.
    const AnimationSampler lin = sampler(KeyInterpolation::linear, {0, 1}, {0, 0, 0, 1, 0, 0, 1, 0}, 4);
    const std::vector<double> half = sample(lin, 0.5, true);
    EXPECT_NEAR(half[2], std::sin(3.141592653589793 / 4), 1e-12);  // half of the 180-degree turn
    const AnimationSampler cub =
        sampler(KeyInterpolation::cubic_spline, {0, 1},
                {0, 0, 0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0}, 4);
    const std::vector<double> q = sample(cub, 0.5, true);
    EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1, 1e-12);
}

// ---- InterpolationTest ---------------------------------------------------------------------------------

const std::filesystem::path kModel = shared_dir() / "models/InterpolationTest/InterpolationTest.gltf";

std::vector<double> floats_of(const tinygltf::Model& m, int accessor) {
    const tinygltf::Accessor& a = m.accessors[std::size_t(accessor)];
    const tinygltf::BufferView& v = m.bufferViews[std::size_t(a.bufferView)];
    const int n = a.type == TINYGLTF_TYPE_SCALAR ? 1
                  : a.type == TINYGLTF_TYPE_VEC3 ? 3
                  : a.type == TINYGLTF_TYPE_MAT4 ? 16
                                                 : 4;
    const unsigned char* p = m.buffers[std::size_t(v.buffer)].data.data() + v.byteOffset + a.byteOffset;
    std::vector<double> out(a.count * std::size_t(n));
    for (std::size_t i = 0; i < out.size(); ++i) {
        float f;
        std::memcpy(&f, p + 4 * i, 4);
        out[i] = f;
    }
    return out;
}

// The animated property at time t, by the formulas (STEP, lerp / glm's slerp, Hermite), written
// here again from the raw accessor data.
std::vector<double> expected_value(const tinygltf::Model& m, const tinygltf::AnimationSampler& s, int n,
                                   double t, bool rotation) {
    const std::vector<double> times = floats_of(m, s.input), out = floats_of(m, s.output);
    const bool cubic = s.interpolation == "CUBICSPLINE";
    auto value = [&](std::size_t k, int element) {
        const std::size_t at = (cubic ? 3 * k + std::size_t(element) : k) * std::size_t(n);
        return std::vector<double>(out.begin() + std::ptrdiff_t(at), out.begin() + std::ptrdiff_t(at + n));
    };
    if (t <= times.front()) return value(0, 1);
    if (t >= times.back()) return value(times.size() - 1, 1);
    std::size_t k = 0;
    while (times[k + 1] <= t) ++k;
    const double d = times[k + 1] - times[k], u = (t - times[k]) / d;
    if (s.interpolation == "STEP") return value(k, 0);
    std::vector<double> r(static_cast<std::size_t>(n));
    if (!cubic) {
        const std::vector<double> a = value(k, 0), b = value(k + 1, 0);
        if (rotation) {
            const glm::dquat q =
                glm::slerp(glm::dquat(a[3], a[0], a[1], a[2]), glm::dquat(b[3], b[0], b[1], b[2]), u);
            return {q.x, q.y, q.z, q.w};
        }
        for (int c = 0; c < n; ++c) r[c] = a[c] + u * (b[c] - a[c]);
        return r;
    }
    const std::vector<double> v0 = value(k, 1), b0 = value(k, 2), v1 = value(k + 1, 1), a1 = value(k + 1, 0);
    for (int c = 0; c < n; ++c)
        r[c] = (2 * u * u * u - 3 * u * u + 1) * v0[c] + d * (u * u * u - 2 * u * u + u) * b0[c] +
               (-2 * u * u * u + 3 * u * u) * v1[c] + d * (u * u * u - u * u) * a1[c];
    if (rotation) {
        double len = 0;
        for (double x : r) len += x * x;
        for (double& x : r) x /= std::sqrt(len);
    }
    return r;
}

TEST(InterpolationTest, EveryAnimationPosesItsNodeAsTheFormulasSay) {
    if (!std::filesystem::exists(kModel)) GTEST_SKIP() << "SKIPPED: " << kModel << " is missing";
    tinygltf::Model m;
    tinygltf::TinyGLTF loader;
    std::string err, warn;
    ASSERT_TRUE(loader.LoadASCIIFromFile(&m, &err, &warn, kModel.string())) << err;
    ASSERT_EQ(m.animations.size(), 9u);
    int checked = 0;
    for (std::size_t a = 0; a < m.animations.size(); ++a) {
        const tinygltf::AnimationChannel& ch = m.animations[a].channels[0];
        const tinygltf::AnimationSampler& s = m.animations[a].samplers[std::size_t(ch.sampler)];
        const tinygltf::Node& node = m.nodes[std::size_t(ch.target_node)];
        const std::vector<double> times = floats_of(m, s.input);
        std::vector<double> at = {-1, times.back() + 1};  // outside, at every key and between keys
        for (std::size_t k = 0; k < times.size(); ++k) {
            at.push_back(times[k]);
            if (k + 1 < times.size()) at.push_back(0.3 * times[k] + 0.7 * times[k + 1]);
        }
        for (double t : at) {
            const scenes::Scene scene = scenes::load_scene(kModel, -1, {}, {m.animations[a].name, t});
            const bool rotation = ch.target_path == "rotation";
            const int n = rotation ? 4 : 3;
            const std::vector<double> v = expected_value(m, s, n, t, rotation);
            // The node's matrix T * R * S with the animated property replaced.
            std::vector<double> tr =
                node.translation.empty() ? std::vector<double>{0, 0, 0} : node.translation;
            std::vector<double> ro = node.rotation.empty() ? std::vector<double>{0, 0, 0, 1} : node.rotation;
            std::vector<double> sc = node.scale.empty() ? std::vector<double>{1, 1, 1} : node.scale;
            (ch.target_path == "translation" ? tr : rotation ? ro : sc) = v;
            const hlsl::double4x4 expected =
                glm::translate(hlsl::double4x4(1.0), hlsl::double3(tr[0], tr[1], tr[2])) *
                glm::mat4_cast(glm::normalize(glm::dquat(ro[3], ro[0], ro[1], ro[2]))) *
                glm::scale(hlsl::double4x4(1.0), hlsl::double3(sc[0], sc[1], sc[2]));
            const std::string name = "\"" + node.name + "\"";
            const auto object =
                std::find_if(scene.objects.begin(), scene.objects.end(),
                             [&](const scenes::Object& o) { return o.name.find(name) != std::string::npos; });
            ASSERT_NE(object, scene.objects.end()) << name;
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r)
                    EXPECT_NEAR(object->world[c][r], expected[c][r], 1e-9)
                        << m.animations[a].name << " at t = " << t << ", element " << c << "," << r;
            ++checked;
        }
    }
    EXPECT_GT(checked, 80);
}

TEST(InterpolationTest, AnimationsAreListedAndRefusedByName) {
    if (!std::filesystem::exists(kModel)) GTEST_SKIP() << "SKIPPED: " << kModel << " is missing";
    const scenes::Scene s = scenes::load_scene(kModel);
    ASSERT_EQ(s.animations.size(), 9u);
    EXPECT_EQ(s.animations[8].name, "Linear Translation");
    EXPECT_NEAR(s.animations[8].duration, 1.66667, 1e-4);
    // By index, the same as by name.
    const scenes::Scene by_index = scenes::load_scene(kModel, -1, {}, {"8", 0.9});
    const scenes::Scene by_name = scenes::load_scene(kModel, -1, {}, {"Linear Translation", 0.9});
    for (std::size_t o = 0; o < by_name.objects.size(); ++o)
        EXPECT_EQ(by_index.objects[o].world, by_name.objects[o].world);
    int moved = 0;
    for (std::size_t o = 0; o < s.objects.size(); ++o)
        moved += s.objects[o].world != by_name.objects[o].world;
    EXPECT_EQ(moved, 1);  // the one node it animates
    // A scene file's glTF object poses the same way.
    const scenes::Scene file =
        scenes::parse_scene(R"({ "objects": [ { "gltf": ")" + kModel.string() +
                                R"(", "animation": "Linear Translation", "time": 0.9 } ] })",
                            "animation test");
    ASSERT_EQ(file.objects.size(), by_name.objects.size());
    for (std::size_t o = 0; o < file.objects.size(); ++o)
        EXPECT_EQ(file.objects[o].world, by_name.objects[o].world);
    try {
        scenes::load_scene(kModel, -1, {}, {"Bounce", 0});
        ADD_FAILURE() << "no animation is called Bounce";
    } catch (const scenes::SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("Linear Translation"), std::string::npos) << e.what();
    }
}

// The accessor's VEC3 floats as float3s.
std::vector<float3> vec3s_of(const tinygltf::Model& m, int accessor) {
    const std::vector<double> f = floats_of(m, accessor);
    std::vector<float3> out;
    for (std::size_t i = 0; i + 2 < f.size(); i += 3)
        out.emplace_back(float(f[i]), float(f[i + 1]), float(f[i + 2]));
    return out;
}

// MorphPrimitivesTest: mesh.weights [0.5] and no animation. Each vertex reaches the program as
// base + 0.5 * delta (in double, rounded once), so the vertex stage's clip position is
// mul(that, g_WVP) in float, for both primitives.
TEST(MorphTargets, StaticWeightsDisplaceEveryVertex) {
    const std::filesystem::path file = shared_dir() / "models/MorphPrimitivesTest/MorphPrimitivesTest.gltf";
    if (!std::filesystem::exists(file)) GTEST_SKIP() << "SKIPPED: " << file << " is missing";
    tinygltf::Model m;
    tinygltf::TinyGLTF loader;
    std::string err, warn;
    ASSERT_TRUE(loader.LoadASCIIFromFile(&m, &err, &warn, file.string())) << err;
    const scenes::Scene s = scenes::load_scene(file);
    ASSERT_EQ(s.objects.size(), 2u);
    int moved = 0;
    for (std::size_t p = 0; p < 2; ++p) {
        const tinygltf::Primitive& prim = m.meshes[0].primitives[p];
        const std::vector<float3> base = vec3s_of(m, prim.attributes.at("POSITION")),
                                  delta = vec3s_of(m, prim.targets[0].at("POSITION"));
        EXPECT_EQ(s.objects[p].morph_weights, std::vector<float>{0.5f});
        for (std::size_t v = 0; v < base.size(); ++v) {
            const scenes::VertexExplanation e = scenes::explain_vertex(s, {}, std::to_string(p), v);
            const float3 position(hlsl::double3(base[v]) + 0.5 * hlsl::double3(delta[v]));
            const float4 clip = hlsl::mul(float4(position, 1.0f), hlsl::float4x4(e.wvp));
            for (int c = 0; c < 4; ++c) EXPECT_EQ(e.clip[c], clip[c]) << "primitive " << p << " vertex " << v;
            moved += delta[v] != float3(0.0f);
        }
    }
    EXPECT_GT(moved, 3);
}

// AnimatedMorphCube: its two weights follow the animation (LINEAR), and the vertices with them.
TEST(MorphTargets, AnimatedWeightsFollowTheSampler) {
    const std::filesystem::path file = shared_dir() / "models/AnimatedMorphCube/AnimatedMorphCube.gltf";
    if (!std::filesystem::exists(file)) GTEST_SKIP() << "SKIPPED: " << file << " is missing";
    tinygltf::Model m;
    tinygltf::TinyGLTF loader;
    std::string err, warn;
    ASSERT_TRUE(loader.LoadASCIIFromFile(&m, &err, &warn, file.string())) << err;
    const tinygltf::AnimationSampler& sampler = m.animations[0].samplers[0];
    EXPECT_EQ(scenes::load_scene(file).objects[0].morph_weights, (std::vector<float>{0, 0}));  // mesh.weights
    std::vector<std::vector<float>> seen;
    for (double t : {0.0, 0.7, 1.3, 2.05, 3.9}) {
        const scenes::Scene s = scenes::load_scene(file, -1, {}, {"0", t});
        const std::vector<double> w = expected_value(m, sampler, 2, t, false);
        ASSERT_EQ(s.objects[0].morph_weights.size(), 2u);
        for (int k = 0; k < 2; ++k) EXPECT_EQ(s.objects[0].morph_weights[k], float(w[k])) << "t = " << t;
        seen.push_back(s.objects[0].morph_weights);
        // The vertex the program gets: base + w0 * d0 + w1 * d1.
        const tinygltf::Primitive& prim = m.meshes[0].primitives[0];
        const std::vector<float3> base = vec3s_of(m, prim.attributes.at("POSITION")),
                                  d0 = vec3s_of(m, prim.targets[0].at("POSITION")),
                                  d1 = vec3s_of(m, prim.targets[1].at("POSITION"));
        for (std::size_t v = 0; v < base.size(); v += 5) {
            const scenes::VertexExplanation e = scenes::explain_vertex(s, {}, "0", v);
            const float3 position(hlsl::double3(base[v]) + double(float(w[0])) * hlsl::double3(d0[v]) +
                                  double(float(w[1])) * hlsl::double3(d1[v]));
            const float4 clip = hlsl::mul(float4(position, 1.0f), hlsl::float4x4(e.wvp));
            for (int c = 0; c < 4; ++c) EXPECT_EQ(e.clip[c], clip[c]) << "t = " << t << " vertex " << v;
        }
    }
    EXPECT_NE(seen[1], seen[3]);
}

TEST(AnimationCommand, PosesRendersListsAndRefuses) {
    if (!std::filesystem::exists(kModel)) GTEST_SKIP() << "SKIPPED: " << kModel << " is missing";
    const std::string model = kModel.string(), out = (output_dir() / "animation_").string();
    const CliRun info = run_softvs("info " + model, "animation");
    EXPECT_EQ(info.exit_code, 0) << info.err;
    EXPECT_NE(info.out.find("animations 9"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("[5] \"Linear Rotation\" 1.70833 s, 1 channel"), std::string::npos) << info.out;
    // Under a camera that holds still, the animated cube moves: two times, two images.
    for (const char* t : {"0", "0.4"}) {
        const std::string scene_file = out + t + ".json";
        std::ofstream(scene_file) << R"({ "image": { "width": 96, "height": 64 },
            "camera": { "eye": [0, 3, 30], "target": [0, 3, 0], "up": [0, 1, 0], "fov_y_degrees": 30,
                        "near": 1, "far": 100, "handedness": "right" },
            "objects": [ { "gltf": ")" + model +
                                         R"(", "animation": "Linear Translation", "time": )" + t + " } ] }";
        const CliRun r = run_softvs("render " + scene_file + " -o " + out + t + ".png", "animation");
        EXPECT_EQ(r.exit_code, 0) << r.err;
    }
    EXPECT_NE(slurp(out + "0.png"), slurp(out + "0.4.png"));  // the cube 3.2 units higher
    const std::string scene = (source_dir() / "scenes/lesson_nonuniform_sphere.json").string();
    for (const auto& [args, flag] : {std::pair{"info " + model + " --time 1", "--time"},
                                     std::pair{"info " + model + " --animation Bounce", "--animation"},
                                     std::pair{"info " + model + " --animation 0 --time nan", "--time"},
                                     std::pair{"info " + scene + " --animation 0", "--animation"}}) {
        const CliRun bad = run_softvs(args, "animation");
        EXPECT_EQ(bad.exit_code, 2) << args;
        EXPECT_NE(bad.err.find(flag), std::string::npos) << args << ": " << bad.err;
    }
}

// ---- Skins --------------------------------------------------------------------------------------------

// An input the program got, from explain's trace.
hlsl::double3 input_of(const scenes::VertexExplanation& e, const std::string& name) {
    for (const NamedValue& v : e.trace.inputs)
        if (v.name == name) return {v.numbers[0], v.numbers[1], v.numbers[2]};
    ADD_FAILURE() << "no input " << name;
    return {};
}

const std::filesystem::path kSkinnedSphere = source_dir() / "tests/gltf_cases/skinned_sphere.gltf";

// skinned_sphere.gltf (make_cases.py): bone 0 is the identity, bone 1 turns 30 degrees about Z after
// scaling by (2, 0.5, 1); a vertex's weight on bone 1 is (y + 1) / 2. Positions reach the program as
// the weighted bones' images, in world space (the node's translation by 10 ignored); normals by each
// bone's inverse-transpose, or, with the lesson's mistake as the knob, by the bone itself.
TEST(Skins, PositionsAndNormalsAreTheWeightedBones) {
    const scenes::Scene s = scenes::load_scene(kSkinnedSphere);
    ASSERT_EQ(s.objects.size(), 1u);
    ASSERT_EQ(s.objects[0].bones.size(), 2u);
    const double c = std::cos(3.141592653589793 / 6), sn = std::sin(3.141592653589793 / 6);
    const hlsl::double3x3 turn(c, sn, 0, -sn, c, 0, 0, 0, 1), squash(2, 0, 0, 0, 0.5, 0, 0, 0, 1);  // columns
    const hlsl::double3x3 bone1 = turn * squash, bone1_it = glm::transpose(glm::inverse(bone1));
    const Mesh& mesh = *s.objects[0].mesh;
    scenes::RenderOptions wrong;
    wrong.quality.normal_matrix = NormalMatrix::world;
    double widest = 0;
    for (std::size_t v = 0; v < mesh.vertex_count(); v += 7) {
        const hlsl::double3 p(mesh.positions[v]), n(mesh.normals[v]);
        const double w1 = (p.y + 1) / 2, w0 = 1 - w1;
        const hlsl::double3 position = w0 * p + w1 * (bone1 * p), normal = w0 * n + w1 * (bone1_it * n);
        const scenes::VertexExplanation e = scenes::explain_vertex(s, {}, "0", v);
        EXPECT_LT(glm::length(input_of(e, "POSITION") - position), 1e-6) << "vertex " << v;
        EXPECT_LT(glm::length(input_of(e, "NORMAL") - normal), 1e-6) << "vertex " << v;
        const hlsl::double3 by_bone = input_of(scenes::explain_vertex(s, wrong, "0", v), "NORMAL");
        EXPECT_LT(glm::length(by_bone - (w0 * n + w1 * (bone1 * n))), 1e-6) << "vertex " << v;
        const double cos_angle = glm::dot(glm::normalize(by_bone), glm::normalize(normal));
        widest = std::max(widest, std::acos(std::clamp(cos_angle, -1.0, 1.0)) * 180 / 3.141592653589793);
    }
    EXPECT_GT(widest, 20);  // the wrong normals are visibly wrong where bone 1 weighs
    const scenes::Bounds b = scenes::object_bounds(s.objects[0]);  // skinned, and not moved by 10
    EXPECT_LT(b.max.x, 2.5);
    EXPECT_GT(b.min.x, -2.5);
}

// RiggedSimple at a keyframe of its animation: every vertex is where the joint chain, computed here
// from the file's nodes and the keyframe's values, puts it.
TEST(Skins, RiggedSimpleFollowsItsJointChain) {
    const std::filesystem::path file = shared_dir() / "models/RiggedSimple/RiggedSimple.gltf";
    if (!std::filesystem::exists(file)) GTEST_SKIP() << "SKIPPED: " << file << " is missing";
    tinygltf::Model m;
    tinygltf::TinyGLTF loader;
    std::string err, warn;
    ASSERT_TRUE(loader.LoadASCIIFromFile(&m, &err, &warn, file.string())) << err;
    // The chain: Z_UP -> Armature -> Bone -> Bone.001 (animated), each a matrix but the last.
    const tinygltf::Animation& anim = m.animations[0];
    const std::size_t key = 20;
    const double t = floats_of(m, anim.samplers[0].input)[key];
    auto keyed = [&](const char* path) {
        for (const auto& ch : anim.channels)
            if (ch.target_path == path) {
                const std::vector<double> out = floats_of(m, anim.samplers[std::size_t(ch.sampler)].output);
                const std::size_t n = std::string(path) == "rotation" ? 4 : 3;
                return std::vector<double>(out.begin() + std::ptrdiff_t(key * n),
                                           out.begin() + std::ptrdiff_t(key * n + n));
            }
        return std::vector<double>{};
    };
    const std::vector<double> tr = keyed("translation"), ro = keyed("rotation"), sc = keyed("scale");
    ASSERT_EQ(ro.size(), 4u);
    auto matrix_of = [&](int node) { return glm::make_mat4(m.nodes[std::size_t(node)].matrix.data()); };
    const hlsl::double4x4 bone = matrix_of(0) * matrix_of(1) * matrix_of(3);
    const glm::dquat q(ro[3], ro[0], ro[1], ro[2]);
    const hlsl::double4x4 bone001 = bone * glm::translate(hlsl::double4x4(1.0), {tr[0], tr[1], tr[2]}) *
                                    glm::mat4_cast(glm::normalize(q)) *
                                    glm::scale(hlsl::double4x4(1.0), {sc[0], sc[1], sc[2]});
    const std::vector<double> ibm = floats_of(m, m.skins[0].inverseBindMatrices);
    const hlsl::double4x4 joints[2] = {bone * glm::make_mat4(&ibm[0]), bone001 * glm::make_mat4(&ibm[16])};
    const tinygltf::Primitive& prim = m.meshes[0].primitives[0];
    const std::vector<float3> positions = vec3s_of(m, prim.attributes.at("POSITION"));
    const std::vector<double> weights = floats_of(m, prim.attributes.at("WEIGHTS_0"));
    // JOINTS_0: four unsigned shorts per vertex, 8 bytes apart.
    const tinygltf::Accessor& ja = m.accessors[std::size_t(prim.attributes.at("JOINTS_0"))];
    const tinygltf::BufferView& jv = m.bufferViews[std::size_t(ja.bufferView)];
    ASSERT_EQ(ja.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
    auto joint = [&](std::size_t v, int k) {
        std::uint16_t j;
        std::memcpy(&j, m.buffers[0].data.data() + jv.byteOffset + ja.byteOffset + v * 8 + 2 * std::size_t(k),
                    2);
        return j;
    };
    const scenes::Scene s = scenes::load_scene(file, -1, {}, {"0", t});
    double moved = 0;
    for (std::size_t v = 0; v < positions.size(); ++v) {
        const hlsl::double4 p(hlsl::double3(positions[v]), 1.0);
        hlsl::double4 sum(0.0);
        for (int k = 0; k < 4; ++k) {
            ASSERT_LT(joint(v, k), 2);
            sum += weights[4 * v + std::size_t(k)] * (joints[joint(v, k)] * p);
        }
        const hlsl::double3 expected(sum);
        const hlsl::double3 got = input_of(scenes::explain_vertex(s, {}, "0", v), "POSITION");
        EXPECT_LT(glm::length(got - expected), 1e-5 * std::max(1.0, glm::length(expected))) << "vertex " << v;
        moved = std::max(moved, glm::length(expected - hlsl::double3(bone * p)));
    }
    EXPECT_GT(moved, 0.5);  // the keyframe bends the cylinder
}

// A program that skins the vertex itself, line for line the input assembler's blending and then
// lambert_wit: declares BLENDINDICES, BLENDWEIGHT and the palette globals.
struct SkinnedLambert {
    static constexpr const char* name = "skinned_lambert";
    struct In {
        float4 POSITION;
        float3 NORMAL;
        hlsl::uint4 BLENDINDICES;
        float4 BLENDWEIGHT;
    };
    struct Globals {
        float4x4 g_WVP, g_WIT;
        float4x4 g_Bones[4], g_BonesIT[4];
        float3 g_LightDir;
        float4 g_LightDiffuse, g_LightAmbient, g_MatDiffuse, g_MatAmbient, g_MatEmissive;
    };
    struct Out {
        float4 SV_Position;
        float4 COLOR0;
    };
    Out operator()(const In& in, const Globals& g) const {
        using hlsl::mul, hlsl::normalize;
        float3 P(0.0f), N(0.0f);
        for (int k = 0; k < 4; ++k) {
            P += in.BLENDWEIGHT[k] * float3(mul(in.POSITION, g.g_Bones[in.BLENDINDICES[k]]));
            N += in.BLENDWEIGHT[k] * mul(in.NORMAL, hlsl::float3x3(g.g_BonesIT[in.BLENDINDICES[k]]));
        }
        Out out;
        out.SV_Position = mul(float4(P, 1.0f), g.g_WVP);
        const float3 n = normalize(mul(N, hlsl::float3x3(g.g_WIT)));
        const float diffuse = hlsl::max(0, glm::dot(n, -g.g_LightDir));
        out.COLOR0 = hlsl::saturate(g.g_MatEmissive + g.g_LightAmbient * g.g_MatAmbient +
                                    g.g_LightDiffuse * g.g_MatDiffuse * diffuse);
        return out;
    }
};
struct TooFewBones {
    float4x4 g_WVP, g_Bones[1];
};

TEST(Skins, AProgramThatSkinsItselfDrawsWhatTheInputAssemblerDoes) {
    const scenes::Scene s = scenes::load_scene(kSkinnedSphere);
    const Program own = make_program<SkinnedLambert>();
    scenes::RenderOptions o;
    o.threads = 2;
    const RenderTarget by_input_assembler = scenes::render_scene(s, o).target;
    o.program_override = &own;
    const RenderTarget by_program = scenes::render_scene(s, o).target;
    EXPECT_EQ(by_program.color_u8(), by_input_assembler.color_u8());
    o.quality.normal_matrix = NormalMatrix::world;  // the knob reaches g_BonesIT too
    const RenderTarget wrong = scenes::render_scene(s, o).target;
    EXPECT_NE(wrong.color_u8(), by_program.color_u8());
    o.quality.normal_matrix = NormalMatrix::inverse_transpose_double;
    o.quality.shading = Shading::per_pixel;  // its inputs are not the skinned ones: refused
    EXPECT_THROW(scenes::render_scene(s, o), std::invalid_argument);
    // A palette smaller than the skin is an error naming it.
    ObjectState state;
    state.bones.assign(2, hlsl::double4x4(1.0));
    try {
        (void)make_globals<TooFewBones>(state, {nullptr, nullptr, "object \"x\"", "too_few"});
        ADD_FAILURE() << "no error";
    } catch (const GlobalsError& e) {
        EXPECT_NE(
            std::string(e.what()).find("declares float4x4[1] g_Bones but there are 2 bones in the skin"),
            std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace softvs::test
