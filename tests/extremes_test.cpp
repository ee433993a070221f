// extremes_test — numerical stability at the extremes. Every case renders or computes
// something and asserts a bound; docs/extremes.md lists each case with what softvs does and why.
// All are labelled `extremes`: `ctest --preset release -L extremes`.
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

#include "scene_util.hpp"
#include "vertex_programs/half_lambert.hpp"
#include "vertex_programs/lambert_wit.hpp"
#include "vertex_programs/registry.hpp"

namespace softvs::test {
namespace {

std::string num(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}
std::string vec(double x, double y, double z) { return "[" + num(x) + ", " + num(y) + ", " + num(z) + "]"; }

// A number as part of a test name: powers of ten as 1e8 and 1e_minus8, others as %g with '.' -> 'p'
// and '-' -> "minus" (a name has only [A-Za-z0-9_]).
std::string name_of(double v) {
    const double e = v > 0 ? std::round(std::log10(v)) : 0;
    std::string t;
    if (v > 0 && std::fabs(v / std::pow(10.0, e) - 1) < 1e-12 && std::fabs(e) >= 2) {
        t = "1e" + std::string(e < 0 ? "_minus" : "") + std::to_string(int(std::fabs(e)));
    } else {
        char b[40];
        std::snprintf(b, sizeof b, "%g", v);
        for (const char ch : std::string(b)) t += ch == '.' ? "p" : ch == '-' ? "minus" : std::string(1, ch);
    }
    return test_name(t);
}

// The lesson's sphere material and light; `object` is the rest of one object's JSON.
std::string scene_json(
    int w, int h, const std::string& camera, const std::string& objects,
    const std::string& light =
        R"({ "direction": [-1, -1, 1], "diffuse": [1, 1, 1], "ambient": [0.2, 0.2, 0.2] })") {
    return R"({ "image": { "width": )" + std::to_string(w) + R"(, "height": )" + std::to_string(h) +
           R"(, "background": [0, 0, 0, 1] }, "camera": )" + camera + R"(, "light": )" + light +
           R"(, "objects": [ )" + objects + " ] }";
}
std::string camera(double3 eye, double3 target, double3 up, double near, double far, double fov = 60) {
    return R"({ "eye": )" + vec(eye.x, eye.y, eye.z) + R"(, "target": )" + vec(target.x, target.y, target.z) +
           R"(, "up": )" + vec(up.x, up.y, up.z) + R"(, "fov_y_degrees": )" + num(fov) + R"(, "near": )" +
           num(near) + R"(, "far": )" + num(far) + R"(, "handedness": "right" })";
}
std::string sphere(const std::string& transform, const std::string& program = "lambert_wit", int u = 64,
                   int v = 32) {
    return R"({ "mesh": { "type": "uv_sphere", "segments": [)" + std::to_string(u) + ", " +
           std::to_string(v) + R"(] }, "transform": )" + transform + R"(, "program": ")" + program +
           R"(", "material": { "ambient": [0.8, 0.5, 0.3], "diffuse": [0.8, 0.5, 0.3], "emissive": [0.05, 0.05, 0.05] } })";
}
scenes::Scene parse(const std::string& json) { return scenes::parse_scene(json, "extremes.json"); }

// The unit sphere from (0, 0, -4) scaled by s, with the camera scaled with it: the same picture.
scenes::Scene scaled_sphere(double s) {
    return parse(scene_json(160, 120, camera({0, 0, -4 * s}, {0, 0, 0}, {0, 1, 0}, 0.1 * s, 100 * s),
                            sphere(R"({ "scale": )" + vec(s, s, s) + " }")));
}

// The scene's camera and its first object's state, as scenes::render computes them.
ObjectState first_object_state(const scenes::Scene& s) {
    const scenes::Camera cam = scenes::choose_camera(s, "", double(s.width) / s.height);
    return scenes::object_state(s, cam, s.objects[0], s.width, s.height);
}

// The first object's coverage: drawn with ambient_emissive in red, additively, with culling off
// (counting_state), so each pixel's red is how many times it was written.
RenderTarget count_coverage(const scenes::Scene& s) {
    ObjectState red = first_object_state(s);
    red.light_ambient = {1, 0, 0, 1}, red.mat_ambient = {1, 1, 1, 1}, red.mat_emissive = {0, 0, 0, 0};
    RenderTarget t(s.width, s.height, ColorFormat::rgba32f);
    t.clear({0, 0, 0, 0});
    ThreadPool pool(2);
    programs::find("ambient_emissive")->draw(red, *s.objects[0].mesh, counting_state(), t, pool);
    return t;
}

// ---- transforms and normals ------------------------------------------------------------------------

// World scale 1e-8 ... 1e8, and 1e-20 / 1e20 past float's square range: lit exactly like the unit
// sphere. Bound: every pixel within 1e-6 (positions scale by powers of ten, not two, so the snapped
// vertices can move by a 1/256 px step; the lighting must not move at all). Before g_WIT was made
// scale-free (normal_matrix.hpp) 1e20 rendered white and 1e-20 lost its diffuse light.
class UniformScale : public ::testing::TestWithParam<double> {};
TEST_P(UniformScale, LitLikeTheUnitSphere) {
    static const RenderTarget unit = render_with(scaled_sphere(1));
    const RenderTarget img = render_with(scaled_sphere(GetParam()));
    EXPECT_EQ(non_finite_pixels(img), 0);
    const Diff d = diff(img, unit);
    EXPECT_EQ(d.over_1_255, 0) << "max " << d.max_abs;
    EXPECT_LE(d.max_abs, 1e-6);
}
INSTANTIATE_TEST_SUITE_P(Extremes, UniformScale, ::testing::Values(1e-8, 1e-4, 1e4, 1e8, 1e-20, 1e20),
                         [](const ::testing::TestParamInfo<double>& p) {
                             return "scale_" + name_of(p.param);
                         });

// Where float breaks and double fixes: g_WIT inverted in float at scale 1e-20 (det 1e-60 underflows,
// the inverse is Inf) loses the lighting; the default (double, scale-free) does not.
TEST(ExtremesScale, FloatInverseBreaksWhereDoubleHolds) {
    scenes::Quality f;
    f.normal_matrix = NormalMatrix::inverse_transpose_float;
    const RenderTarget unit = render_with(scaled_sphere(1));
    EXPECT_LE(diff(render_with(scaled_sphere(1e-4), f), unit).max_abs, 1e-5);  // float still fine at 1e-4
    EXPECT_GT(diff(render_with(scaled_sphere(1e-20), f), unit).max_abs, 0.3);  // broken
    EXPECT_LE(diff(render_with(scaled_sphere(1e-20)), unit).max_abs, 1e-6);    // double: fine
}

// At double's own extremes the scene format's camera limits (1e-30 .. 1e30) stop a matched camera,
// but g_WIT must still be a uniform scale (the normals are perfectly defined): at 1e-155 the
// cofactors are subnormal (1e-310) and det is 0, at 1e-300 they are 0, at 1e150 det overflows and
// at 1e300 the cofactors do. The world is made scale-free before inverting and g_WIT after, so every
// case gives c I with c in [1, 2). (Before, 1e-155 gave NaN, 1e-300 zero and 1e300 Inf.)
TEST(ExtremesScale, NormalMatrixStaysAUniformScaleAtDoubleExtremes) {
    for (NormalMatrix method : {NormalMatrix::inverse_transpose_double, NormalMatrix::cofactor_sign})
        for (double s : {1e-155, 1e-300, 1e150, 1e300}) {
            const double4x4 m = normal_matrix(scaling(s, s, s), method);
            EXPECT_GE(m[0][0], 1.0) << s;
            EXPECT_LT(m[0][0], 2.0) << s;
            for (int c = 0; c < 3; ++c)
                for (int r = 0; r < 3; ++r) EXPECT_EQ(m[c][r], c == r ? m[0][0] : 0.0) << s;
        }
}

// A sphere squashed by 1:r along y, seen from above at 45 degrees, in float and in double arithmetic.
scenes::Scene squashed(double r) {
    return parse(scene_json(160, 120, camera({0, 3, -3}, {0, 0, 0}, {0, 1, 0}, 0.1, 100),
                            sphere(R"({ "scale": )" + vec(1, 1 / r, 1) + " }", "lambert_wit", 128, 64)));
}
// Non-uniform ratios 1e2, 1e4, 1e8 : 1. The float vertex stage agrees with the double one within
// 1e-4 (the normal's direction comes out of g_WIT in double either way). At 1e8 : 1 the sphere is a
// disc and its top lit like a plane facing +y: emissive + ambient + diffuse (1/sqrt 3), to 1/255.
class NonUniformScale : public ::testing::TestWithParam<double> {};
TEST_P(NonUniformScale, FloatMatchesDoubleArithmetic) {
    scenes::Quality dbl;
    dbl.arithmetic = Arithmetic::float64;
    const scenes::Scene s = squashed(GetParam());
    const RenderTarget f = render_with(s), d = render_with(s, dbl);
    EXPECT_EQ(non_finite_pixels(f), 0);
    EXPECT_LE(diff(f, d).max_abs, 1e-4);
    if (GetParam() >= 1e8) {
        const double cos = 1 / std::sqrt(3.0);
        const double3 expected = double3(0.05) + double3(0.8, 0.5, 0.3) * (0.2 + cos);
        for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(f.pixel(80, 60)[ch], expected[ch], 1.0 / 255);
    }
}
INSTANTIATE_TEST_SUITE_P(Extremes, NonUniformScale, ::testing::Values(1e2, 1e4, 1e8),
                         [](const ::testing::TestParamInfo<double>& p) {
                             return "ratio_" + name_of(p.param);
                         });

// A singular world (y scaled by 0) and a near-singular one (det 1e-30): no NaN, and the flattened
// disc lit as a plane facing +y (the cofactor fallback for det = 0; for det = 1e-30 the inverse
// exists, 1e30 entries, which scale-free g_WIT keeps in float's range: before, |n g_WIT|^2
// overflowed and the disc had no diffuse light).
class SingularWorld : public ::testing::TestWithParam<double> {};
TEST_P(SingularWorld, FlattenedSurfaceLitAsAPlane) {
    const scenes::Scene s = parse(scene_json(160, 120, camera({0, 3, -3}, {0, 0, 0}, {0, 1, 0}, 0.1, 100),
                                             sphere(R"({ "scale": )" + vec(1, GetParam(), 1) + " }")));
    const RenderTarget img = render_with(s);
    EXPECT_EQ(non_finite_pixels(img), 0);
    const double3 expected = double3(0.05) + double3(0.8, 0.5, 0.3) * (0.2 + 1 / std::sqrt(3.0));
    long lit = 0;
    for (int y = 40; y < 80; ++y)
        for (int x = 50; x < 110; ++x) {
            const float4 p = img.pixel(x, y);
            if (p.r == 0) continue;  // background
            ++lit;
            for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(p[ch], expected[ch], 1.0 / 255) << x << "," << y;
        }
    EXPECT_GT(lit, 1000);
}
INSTANTIATE_TEST_SUITE_P(Extremes, SingularWorld, ::testing::Values(0.0, 1e-30),
                         [](const ::testing::TestParamInfo<double>& p) {
                             return "y_scale_" + name_of(p.param);
                         });

// Mirrors on 1, 2 and 3 axes: the lesson's squashed, rotated sphere with world W M (M the mirror),
// lit by L M and seen by a camera at E M with up U M, whose handedness flips when det M < 0, is the
// mirror image of the whole scene through a mirrored eye: the same picture. That holds only if the
// cull winding flips with det(World) < 0 and g_WIT keeps the normals outward. Bound: every pixel
// within 1/255, and at most 0.5% of the pixels differ at all (the mirrored view matrix is the same
// up to double rounding, so a snapped vertex can move by one 1/256 px step).
class Mirror : public ::testing::TestWithParam<double3> {};
TEST_P(Mirror, MirroredSceneThroughAMirroredEyeLooksTheSame) {
    auto img = [](double3 m) {
        const double4x4 world =
            mul(mul(scaling(1, 0.4, 2), rotation_axis({1, 1, 0}, 0.5)), scaling(m.x, m.y, m.z));
        std::string matrix = "[";
        for (int r = 0; r < 4; ++r) {  // HLSL rows = glm columns
            matrix += r ? ", [" : "[";
            for (int c = 0; c < 4; ++c) matrix += (c ? ", " : "") + num(world[r][c]);
            matrix += "]";
        }
        matrix += "]";
        const bool mirrored = m.x * m.y * m.z < 0;
        const std::string cam = R"({ "eye": )" + vec(0, 0, -4 * m.z) + R"(, "target": [0, 0, 0], "up": )" +
                                vec(0, m.y, 0) +
                                R"(, "fov_y_degrees": 60, "near": 0.1, "far": 100, "handedness": ")" +
                                (mirrored ? "left" : "right") + R"(" })";
        const std::string light = R"({ "direction": )" + vec(-m.x, -m.y, m.z) +
                                  R"(, "diffuse": [1, 1, 1], "ambient": [0.2, 0.2, 0.2] })";
        return render_with(
            parse(scene_json(160, 120, cam, sphere(R"({ "matrix": )" + matrix + " }"), light)));
    };
    const RenderTarget a = img(GetParam()), b = img({1, 1, 1});
    EXPECT_EQ(non_finite_pixels(a), 0);
    const Diff d = diff(a, b);
    EXPECT_EQ(d.over_1_255, 0) << "max " << d.max_abs;
    EXPECT_LE(d.differing, 160 * 120 / 200);
    long lit = 0;
    for (int y = 0; y < 120; ++y)
        for (int x = 0; x < 160; ++x) lit += a.pixel(x, y).r > 0.3f;
    EXPECT_GT(lit, 400) << "the lit side faces the light: normals outward";
}
INSTANTIATE_TEST_SUITE_P(Extremes, Mirror,
                         ::testing::Values(double3(-1, 1, 1), double3(-1, -1, 1), double3(-1, -1, -1)),
                         [](const ::testing::TestParamInfo<double3>& p) {  // the mirrored axes
                             std::string axes;
                             for (int i = 0; i < 3; ++i)
                                 if (p.param[i] < 0) axes += "xyz"[i];
                             return "mirror_" + (axes.empty() ? std::string("none") : axes);
                         });

// Mirrored in x, an asymmetric object (the lesson's squashed, rotated sphere) with the light mirrored
// too is the unmirrored image flipped left to right. Pixel centres are symmetric (even width); the
// top-left rule is not, so silhouette pixels may differ: interior pixels only, within 1/255.
TEST(ExtremesMirror, MirrorInXIsTheImageFlipped) {
    // Mirroring x after the rotation: world = R(30) S(1, 0.4, 2) M is not a TRS; it is the TRS
    // S(-1, 0.4, 2) R(-30), since M R_y(30) M = R_y(-30). The light (-1, -1, 1) mirrors to (1, -1, 1).
    auto img = [](double sx, double degrees, double lx) {
        return render_with(parse(
            scene_json(160, 120, camera({0, 0, -4}, {0, 0, 0}, {0, 1, 0}, 0.1, 100),
                       sphere(R"({ "scale": )" + vec(sx, 0.4, 2) +
                              R"(, "rotate": { "axis": [0, 1, 0], "degrees": )" + num(degrees) + " } }"),
                       R"({ "direction": )" + vec(lx, -1, 1) +
                           R"(, "diffuse": [1, 1, 1], "ambient": [0.2, 0.2, 0.2] })")));
    };
    const RenderTarget a = img(-1, -30, 1), b = img(1, 30, -1);
    long compared = 0;
    for (int y = 1; y + 1 < 120; ++y)
        for (int x = 1; x + 1 < 160; ++x) {
            // Right-handed camera from -z: screen x is world -x, so world x -> -x is a left-right flip.
            bool interior = true;
            for (int j = -1; j <= 1; ++j)
                for (int i = -1; i <= 1; ++i)
                    interior &= b.pixel(x + i, y + j).r > 0 && a.pixel(159 - x - i, y + j).r > 0;
            if (!interior) continue;
            ++compared;
            for (int ch = 0; ch < 3; ++ch)
                EXPECT_NEAR(a.pixel(159 - x, y)[ch], b.pixel(x, y)[ch], 1.0 / 255) << x << "," << y;
        }
    EXPECT_GT(compared, 1000);
}

// Zero-length and NaN normals in the input: defined output, no NaN pixels. normalize(0) is NaN as on
// a GPU; Lambert's max(0, NaN) is 0 (IEEE maxNum, as HLSL's max on D3D10+ hardware), so the vertex
// gets emissive + ambient; Half-Lambert's (NaN * 0.5 + 0.5)^2 stays NaN and saturate(NaN) is 0.
TEST(ExtremesNormals, ZeroAndNaNNormalsGiveDefinedColours) {
    Mesh m;
    m.positions = {{-0.5f, -0.5f, 0.5f}, {0.5f, -0.5f, 0.5f}, {0.0f, 0.5f, 0.5f}};
    for (float bad : {0.0f, std::numeric_limits<float>::quiet_NaN()}) {
        m.normals.assign(3, float3(bad));
        ObjectState s;
        s.light_dir = double3(0, 0, 1);
        s.mat_emissive = {0.1, 0.1, 0.1, 0}, s.light_ambient = {0.5, 0.5, 0.5, 1},
        s.mat_ambient = {0.4, 0.4, 0.4, 1};
        DrawState r;
        r.cull = CullMode::none;
        for (const char* program : {"lambert_wit", "half_lambert"}) {
            RenderTarget t(32, 32, ColorFormat::rgba32f);
            t.clear({-1, -1, -1, -1});
            ThreadPool pool(1);
            programs::find(program)->draw(s, m, r, t, pool);
            EXPECT_EQ(non_finite_pixels(t), 0) << program;
            const float4 c = t.pixel(16, 16);
            if (std::string(program) == "lambert_wit") {
                EXPECT_FLOAT_EQ(c.r, 0.1f + 0.5f * 0.4f) << "emissive + ambient";
                EXPECT_FLOAT_EQ(c.a, 1.0f);
            } else {
                EXPECT_EQ(c, float4(0)) << "saturate(NaN) = 0";
            }
        }
    }
}

// Translation 1e5 and 1e7 with the camera 4 units from the object. softvs composes World * View *
// Proj in double on the CPU and rounds g_WVP once: the huge translations cancel in double (the
// camera-relative path), so the image is the untranslated one within 1/255. A program that
// transforms by g_World and then g_ViewProj in float rounds the world position to float first
// (ulp 1 at 1e7): the sphere jitters by whole pixels. Both are measured; only the first is a bound.
struct WorldThenViewProj {
    static constexpr const char* name = "test_world_then_viewproj";
    struct In {
        float4 POSITION;
    };
    struct Globals {
        float4x4 g_World, g_ViewProj;
    };
    struct Out {
        float4 SV_Position;
        float4 COLOR0;
    };
    Out operator()(const In& in, const Globals& g) const {
        return {mul(mul(in.POSITION, g.g_World), g.g_ViewProj), float4(1)};
    }
};
TEST(ExtremesTranslation, CameraRelativeDoubleCompositionHoldsFloatJitters) {
    auto scene_at = [](double t) {
        return parse(scene_json(160, 120, camera({t, 0, -4}, {t, 0, 0}, {0, 1, 0}, 0.1, 100),
                                sphere(R"({ "translate": )" + vec(t, 0, 0) + " }")));
    };
    const RenderTarget origin = render_with(scene_at(0));
    auto silhouette = [](const scenes::Scene& sc) {  // the float two-step transform, white on black
        const ObjectState s = first_object_state(sc);
        RenderTarget t(160, 120, ColorFormat::rgba32f);
        t.clear({0, 0, 0, 1});
        DrawState r;
        r.cull = CullMode::none;
        ThreadPool pool(1);
        draw(WorldThenViewProj{}, make_globals<WorldThenViewProj::Globals>(s), *sc.objects[0].mesh, r, t,
             pool);
        return t;
    };
    const RenderTarget float_origin = silhouette(scene_at(0));
    for (double t : {1e5, 1e7}) {
        const Diff d = diff(render_with(scene_at(t)), origin);
        std::cout << "translation " << t << ": g_WVP in double: max " << d.max_abs << ", " << d.over_1_255
                  << " px over 1/255; ";
        EXPECT_EQ(d.over_1_255, 0) << t;
        const Diff f = diff(silhouette(scene_at(t)), float_origin);
        std::cout << "float World then ViewProj: " << f.differing << " px of the silhouette moved\n";
        if (t >= 1e7) {
            EXPECT_GT(f.differing, 100) << "float should visibly jitter at 1e7";
        }
    }
}

// ---- clipping and rasterization ----------------------------------------------------------------------

// The pipeline's coverage of triangles given in window pixels (x right, y down), counted in an
// additive float target.
RenderTarget coverage(const std::vector<float2>& tris, int w, int h) {
    RenderTarget t(w, h, ColorFormat::rgba32f);
    t.clear({0, 0, 0, 0});
    draw_clip_space(pixel_mesh(tris, w, h), t, counting_state(), 2);
    return t;
}

// An independent reference rasterizer: snap to 1/256 px (round half to even), orient, and test each
// pixel centre against the three exact edge functions with the top-left rule (on an edge counts
// when the edge is a left edge, or a horizontal top edge). Returns, per pixel, how many triangles
// cover it.
std::vector<int> reference_coverage(const std::vector<float2>& tris, int w, int h) {
    std::vector<int> count(std::size_t(w) * std::size_t(h), 0);
    for (std::size_t k = 0; k + 2 < tris.size(); k += 3) {
        std::int64_t X[3], Y[3];
        for (int i = 0; i < 3; ++i) {
            // pixel_mesh's clip-space round trip is exact for power-of-two sizes (test_util.hpp).
            X[i] = std::int64_t(std::nearbyint(double(tris[k + std::size_t(i)].x) * 256));
            Y[i] = std::int64_t(std::nearbyint(double(tris[k + std::size_t(i)].y) * 256));
        }
        const std::int64_t area = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
        if (area == 0) continue;
        if (area < 0) std::swap(X[1], X[2]), std::swap(Y[1], Y[2]);
        for (int py = 0; py < h; ++py)
            for (int px = 0; px < w; ++px) {
                const std::int64_t cx = 256 * px + 128, cy = 256 * py + 128;
                bool inside = true;
                for (int i = 0; i < 3 && inside; ++i) {
                    const int a = (i + 1) % 3, b = (i + 2) % 3;
                    const std::int64_t ex = X[b] - X[a], ey = Y[b] - Y[a];
                    const std::int64_t e = ex * (cy - Y[a]) - ey * (cx - X[a]);
                    inside = e > 0 || (e == 0 && (ey < 0 || (ey == 0 && ex > 0)));
                }
                count[std::size_t(py) * std::size_t(w) + std::size_t(px)] += inside;
            }
    }
    return count;
}

long coverage_mismatches(const RenderTarget& t, const std::vector<int>& expected) {
    long bad = 0;
    for (int y = 0; y < t.height(); ++y)
        for (int x = 0; x < t.width(); ++x)
            bad +=
                t.pixel(x, y).r != float(expected[std::size_t(y) * std::size_t(t.width()) + std::size_t(x)]);
    return bad;
}

// Triangles with vertices 1e6 px off screen (inside the guard band, rasterized without clipping):
// the on-screen pixels are exactly those of the reference rasterizer. No overflow: |X| <= 2^30 in
// fixed point keeps every edge product below 2^62 (fixed_point.hpp).
TEST(ExtremesRaster, MillionPixelVerticesCoverExactlyByTheRule) {
    const std::vector<float2> tris = {{-1e6f, -1e6f}, {1e6f, 10.3f},  {20.7f, 1e6f},
                                      {1e6f, -1e6f},  {40.2f, 50.9f}, {-1e6f, 30.1f},
                                      {3.5f, 3.5f},   {-1e6f, 60.5f}, {1e6f, 61.25f}};
    const RenderTarget t = coverage(tris, 64, 64);
    EXPECT_EQ(coverage_mismatches(t, reference_coverage(tris, 64, 64)), 0);
}

// Vertices at +-1e30 clip units: far outside the guard band, so clipped in clip space (float); the
// clipped vertices land within float rounding of the true edge, so only pixels whose centre lies
// within that distance of an edge may differ from a triangle pre-clipped to the screen exactly.
// Bound: the clipped edge is within 1e-3 px of the true one here, and pixels within 1e-3 px of an
// edge are excluded from the comparison; all others must match the reference exactly.
TEST(ExtremesRaster, HugeClipCoordinatesClipToTheSameEdges) {
    // In clip space: x/w, y/w span the view; one vertex at 1e30 units along a direction.
    Mesh m;
    m.positions = {{-0.8f, -0.7f, 0.5f}, {0.6f, -0.2f, 0.5f}, {0.0f, 0.0f, 0.5f}};
    m.colors.assign(3, float4(1, 0, 0, 1));
    // Vertex 2 far away along (1, 3) in window space: clip (1e30, -3e30) with w = 1.
    m.positions[2] = {1e30f, -3e30f, 0.5f};
    RenderTarget t(64, 64, ColorFormat::rgba32f);
    t.clear({0, 0, 0, 0});
    const PipelineStats st = draw_clip_space(m, t, counting_state());
    EXPECT_EQ(st.triangles_clipped, 1u);
    EXPECT_EQ(non_finite_pixels(t), 0);
    // The true triangle in window pixels: (x/w+1)*32, (1-y/w)*32; the far vertex only gives a direction.
    const double ax = (1 - 0.8) * 32, ay = (1 + 0.7) * 32, bx = (1 + 0.6) * 32, by = (1 + 0.2) * 32;
    const double dx = 1, dy = 3;  // window direction of the far vertex: +x, +y down (clip y -3e30)
    long compared = 0, bad = 0;
    for (int py = 0; py < 64; ++py)
        for (int px = 0; px < 64; ++px) {
            const double cx = px + 0.5, cy = py + 0.5;
            // Signed distances to the three boundary lines: a-b, and the rays from a and b along d.
            auto side = [](double x0, double y0, double ex, double ey, double x, double y) {
                return (ex * (y - y0) - ey * (x - x0)) / std::hypot(ex, ey);
            };
            const double s0 = side(ax, ay, bx - ax, by - ay, cx, cy), s1 = side(bx, by, dx, dy, cx, cy),
                         s2 = side(ax, ay, dx, dy, cx, cy);
            if (std::fabs(s0) < 1e-3 || std::fabs(s1) < 1e-3 || std::fabs(s2) < 1e-3) continue;
            ++compared;
            // Inside: on the same side of a-b as the far direction, between the two rays.
            const double ref = side(ax, ay, bx - ax, by - ay, ax + dx, ay + dy);
            const bool inside = (s0 > 0) == (ref > 0) && (s1 > 0) != (s2 > 0);
            bad += (t.pixel(px, py).r == 1.0f) != inside;
        }
    EXPECT_GT(compared, 4000);
    EXPECT_EQ(bad, 0);
}

// Slivers (area far below a pixel), sub-pixel triangles, zero-area and duplicate-vertex triangles:
// coverage exactly by the rule (the reference rasterizer), nothing for zero area, and no NaN.
TEST(ExtremesRaster, SliversAndDegenerateTrianglesFollowTheRule) {
    std::mt19937 rng(20261213);
    std::uniform_real_distribution<float> pos(0, 64), tiny(-0.02f, 0.02f), small(-0.7f, 0.7f);
    std::vector<float2> tris;
    for (int k = 0; k < 400; ++k) {  // slivers: long and thinner than 1/50 px
        const float2 a(pos(rng), pos(rng)), b(pos(rng), pos(rng));
        tris.insert(tris.end(), {a, b, (a + b) * 0.5f + float2(tiny(rng), tiny(rng))});
    }
    for (int k = 0; k < 400; ++k) {  // sub-pixel triangles
        const float2 a(pos(rng), pos(rng));
        tris.insert(tris.end(), {a, a + float2(small(rng), small(rng)), a + float2(small(rng), small(rng))});
    }
    for (int k = 0; k < 100; ++k) {  // zero area (collinear) and duplicate vertices
        const float2 a(pos(rng), pos(rng)), b(pos(rng), pos(rng));
        tris.insert(tris.end(), {a, b, a});
        tris.insert(tris.end(), {a, a, a});
        tris.insert(tris.end(), {float2(8, 8), float2(16, 16), float2(40, 40)});
    }
    const RenderTarget t = coverage(tris, 64, 64);
    EXPECT_EQ(non_finite_pixels(t), 0);
    EXPECT_EQ(coverage_mismatches(t, reference_coverage(tris, 64, 64)), 0);
}

// Random convex fans (thousands of triangles, seeds fixed and listed): each covers its polygon's
// pixels exactly once, exactly as the reference rasterizer says.
TEST(ExtremesRaster, RandomFansCoverEachPixelExactlyOnce) {
    for (unsigned seed : {1u, 7u, 42u, 1998u, 20261213u}) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> angle(0, 1), radius(20, 90), centre(20, 44);
        const double cx = centre(rng), cy = centre(rng);
        std::vector<double> a(800);
        for (double& v : a) v = angle(rng);
        std::sort(a.begin(), a.end());
        const double r = radius(rng);
        std::vector<float2> tris;
        for (std::size_t k = 0; k < a.size(); ++k) {  // a circle's fan: convex, vertices at random angles
            const double t0 = 2 * std::numbers::pi * a[k], t1 = 2 * std::numbers::pi * a[(k + 1) % a.size()];
            tris.insert(tris.end(), {float2(float(cx), float(cy)),
                                     float2(float(cx + r * std::cos(t0)), float(cy + r * std::sin(t0))),
                                     float2(float(cx + r * std::cos(t1)), float(cy + r * std::sin(t1)))});
        }
        const RenderTarget t = coverage(tris, 64, 64);
        long twice = 0;
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x) twice += t.pixel(x, y).r > 1;
        EXPECT_EQ(twice, 0) << "seed " << seed;
        EXPECT_EQ(coverage_mismatches(t, reference_coverage(tris, 64, 64)), 0) << "seed " << seed;
    }
}

// A tessellated ground plane (200 x 200, 64 x 64 quads) seen horizontally from 1e-3 above it, so
// that it crosses the near plane at a grazing angle, with near 1e-2 / far 1e3 and near 1e-6 / far
// 1e6. For each pixel centre the expected coverage follows from its ray: the ground is hit at view
// depth h / (|y_ndc| tan 30 deg), which must lie between near and the plane's edge. Away from those
// boundaries (neighbours with a different expectation), every pixel is covered exactly as expected:
// no cracks along the clipped edges, no pixel twice, no spikes, no NaN.
class GrazingGround : public ::testing::TestWithParam<std::pair<double, double>> {};
TEST_P(GrazingGround, NoCracksNoSpikes) {
    // Named variables, not a structured binding: the lambdas below capture them (Clang 14 cannot
    // capture a binding).
    const double near = GetParam().first, far = GetParam().second;
    constexpr int W = 128, H = 96;
    constexpr double h = 1e-3;
    const scenes::Scene s = parse(scene_json(
        W, H, camera({0, h, 0}, {0, h, 10}, {0, 1, 0}, near, far),
        R"({ "mesh": { "type": "plane", "size": 200, "segments": 64 }, "program": "ambient_emissive" })"));
    const RenderTarget t = count_coverage(s);
    EXPECT_EQ(non_finite_pixels(t), 0);
    const double tan_half = std::tan(std::numbers::pi / 6), aspect = double(W) / H;
    auto expected = [&](int px, int py) {
        const double xn = (px + 0.5) / (W / 2.0) - 1, yn = 1 - (py + 0.5) / (H / 2.0);
        if (yn >= 0) return false;
        const double z = h / (-yn * tan_half);  // view depth of the ground hit
        return z >= near && z <= std::min(far, 100.0) && std::fabs(xn * tan_half * aspect * z) <= 100;
    };
    long compared = 0, wrong = 0, twice = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            twice += t.pixel(x, y).r > 1;
            const bool e = expected(x, y);
            bool boundary = false;
            for (int j = -1; j <= 1; ++j)
                for (int i = -1; i <= 1; ++i)
                    if (x + i >= 0 && x + i < W && y + j >= 0 && y + j < H)
                        boundary |= expected(x + i, y + j) != e;
            if (boundary) continue;
            ++compared;
            wrong += (t.pixel(x, y).r == 1.0f) != e;
        }
    EXPECT_EQ(twice, 0);
    EXPECT_EQ(wrong, 0) << "of " << compared;
    EXPECT_GT(compared, W * H / 2);
}
INSTANTIATE_TEST_SUITE_P(Extremes, GrazingGround,
                         ::testing::Values(std::pair{1e-2, 1e3}, std::pair{1e-6, 1e6}),
                         [](const ::testing::TestParamInfo<std::pair<double, double>>& p) {
                             return "near_" + name_of(p.param.first) + "_far_" + name_of(p.param.second);
                         });

// Position by g_WVP, colour passed through.
struct WvpColor {
    static constexpr const char* name = "test_wvp_color";
    struct In {
        float4 POSITION;
        float4 COLOR0;
    };
    struct Globals {
        float4x4 g_WVP;
    };
    struct Out {
        float4 SV_Position;
        float4 COLOR0;
    };
    Out operator()(const In& in, const Globals& g) const { return {mul(in.POSITION, g.g_WVP), in.COLOR0}; }
};

// A vertex exactly at the eye (w = 0, view depth 0). Every triangle through the eye is seen edge-on
// (its plane contains the eye), so it may cover at most the pixels along one line; the near plane
// clips it with no division by w = 0, nothing is NaN, and the neighbouring triangle that shares
// its far edge draws exactly as it does alone.
TEST(ExtremesClip, VertexAtTheEye) {
    ObjectState st;  // view space: world = view = identity, the camera at the origin looking along +z
    st.proj = perspective_fov_lh(std::numbers::pi / 2, 1.0, 0.01, 100.0);
    auto draw_mesh = [&](std::vector<float3> positions) {
        Mesh m;
        m.positions = std::move(positions);
        m.colors.assign(m.positions.size(), float4(1));
        RenderTarget t(64, 64, ColorFormat::rgba32f);
        t.clear({0, 0, 0, 0});
        ThreadPool pool(1);
        const PipelineStats stats =
            draw(WvpColor{}, make_globals<WvpColor::Globals>(st), m, counting_state(), t, pool);
        return std::pair{std::move(t), stats};
    };
    const float3 eye(0, 0, 0), a(-1, -0.5f, 2), b(1, -0.5f, 2), c(0, 1, 3);
    const auto [both, stats] = draw_mesh({eye, a, b, a, b, c});
    const auto [alone, alone_stats] = draw_mesh({a, b, c});
    EXPECT_EQ(stats.triangles_clipped, 1u);
    EXPECT_EQ(non_finite_pixels(both), 0);
    long extra = 0, covered = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const float d = both.pixel(x, y).r - alone.pixel(x, y).r;
            EXPECT_GE(d, 0.0f);
            extra += d > 0, covered += alone.pixel(x, y).r > 0;
        }
    EXPECT_GT(covered, 200);
    EXPECT_LE(extra, 64) << "an edge-on triangle covers at most a line";
}

// The camera inside a closed mesh (a 64 x 32 sphere of radius 1e3 around the eye, near 1e-6, far
// 1e6): every view ray leaves the sphere exactly once, so with culling off every pixel is covered
// exactly once, through triangles that all cross the view's side planes (clipped or guard-banded).
TEST(ExtremesClip, CameraInsideASphereCoversEveryPixelOnce) {
    const scenes::Scene s =
        parse(scene_json(96, 64, camera({0, 0, 0}, {0.3, 0.2, 1}, {0, 1, 0}, 1e-6, 1e6),
                         sphere(R"({ "scale": [1000, 1000, 1000] })", "ambient_emissive")));
    const RenderTarget t = count_coverage(s);
    EXPECT_EQ(non_finite_pixels(t), 0);
    EXPECT_EQ(count_pixels_with(t, 1.0f), 96 * 64);
}

// Render targets of extreme shapes and the largest size the limits allow: nothing is NaN, and the
// pixel at (w/2, h/2) is the sphere exactly when its centre's ray meets the sphere (angular radius
// asin(1/4) = 14.48 degrees seen from 4 units; on a 2-row image no pixel centre is that close to the
// axis, and the sphere, correctly, covers nothing).
class TargetSize : public ::testing::TestWithParam<std::pair<int, int>> {};
TEST_P(TargetSize, RendersWithoutNaN) {
    const auto [w, h] = GetParam();
    const scenes::Scene s = scaled_sphere(1);
    const RenderTarget img = render_with(s, {}, "", ColorFormat::rgba8, w, h);
    ASSERT_EQ(img.width(), w);
    ASSERT_EQ(img.height(), h);
    long bad = 0;
    for (int y = 0; y < h; y += std::max(1, h / 512))
        for (int x = 0; x < w; x += std::max(1, w / 512))
            bad += !std::isfinite(img.depth()[std::size_t(y) * std::size_t(w) + std::size_t(x)]);
    EXPECT_EQ(bad, 0);
    const double t = std::tan(std::numbers::pi / 6), xn = (w / 2 + 0.5) / (w / 2.0) - 1,
                 yn = 1 - (h / 2 + 0.5) / (h / 2.0);
    const double angle = std::atan(std::hypot(xn * t * double(w) / h, yn * t)), edge = std::asin(0.25);
    if (angle < edge - 0.01) {
        EXPECT_GT(img.pixel(w / 2, h / 2).r, 0.1f) << "the sphere covers this pixel";
    } else if (angle > edge + 0.01) {
        EXPECT_EQ(img.pixel(w / 2, h / 2).r, 0.0f) << "the sphere misses this pixel";
    }
}
INSTANTIATE_TEST_SUITE_P(Extremes, TargetSize,
                         ::testing::Values(std::pair{1, 1}, std::pair{3, 2}, std::pair{127, 127},
                                           std::pair{20001, 2}, std::pair{2, 20001},
                                           std::pair{RenderTarget::kMaxSide,
                                                     int(RenderTarget::kMaxPixels / RenderTarget::kMaxSide)}),
                         [](const ::testing::TestParamInfo<std::pair<int, int>>& p) {
                             return std::to_string(p.param.first) + "x" + std::to_string(p.param.second);
                         });

// ---- depth and interpolation -------------------------------------------------------------------------

// Two parallel planes 1e-4 apart at distance 1000, far/near = 1e6 (near 0.01, far 1e4), drawn in
// both orders: z-fighting measured for forward float depth and reversed-Z. The separation is
// 1.2e-4 (1000.0001 in float) in 1000: 1.2e-7 relative, one or two float ulps. Forward depth
// cannot resolve it anywhere; reversed-Z resolves most of it (the remaining pixels are where the
// vertex stage's own float rounding of z_clip is as large as the separation). Use reversed-Z.
TEST(ExtremesDepth, ZFightingForwardAgainstReversed) {
    auto plane = [](const char* z, const char* rgb) {
        return std::string(
                   R"({ "mesh": { "type": "plane", "size": 400, "segments": 8 }, "program": "ambient_emissive",
          "transform": { "rotate": { "axis": [1, 0, 0], "degrees": -60 }, "translate": [0, 0, )") +
               z + R"(] }, "material": { "ambient": )" + rgb + R"(, "diffuse": [0, 0, 0] } })";
    };
    const std::string red = plane("1000", "[1, 0, 0]"), green = plane("1000.0001", "[0, 1, 0]");
    auto wrong = [&](bool reversed) {
        scenes::Quality q;
        q.reversed_z = reversed;
        long n = 0;
        for (bool red_first : {true, false}) {
            const scenes::Scene s = parse(
                scene_json(64, 64, camera({0, 0, 0}, {0, 0, 1}, {0, 1, 0}, 0.01, 1e4, 10),
                           red_first ? red + ", " + green : green + ", " + red,
                           R"({ "direction": [0, 0, 1], "diffuse": [0, 0, 0], "ambient": [1, 1, 1] })"));
            const RenderTarget t = render_with(s, q);
            for (int y = 0; y < 64; ++y)
                for (int x = 0; x < 64; ++x) n += t.pixel(x, y).g > 0.5f;
        }
        return n;
    };
    const long forward = wrong(false), reversed = wrong(true);
    std::cout << "z-fighting at 1000 with 1e-4 separation, far/near 1e6: forward " << forward
              << " of 8192 px wrong, "
              << "reversed-Z " << reversed << "\n";
    EXPECT_GT(forward, 4096 * 9 / 10);  // forward: every pixel of one draw order at least
    EXPECT_LT(reversed, forward / 4);
}

// Colour (saturated) and view depth as varyings; the pixel stage writes depth into alpha.
struct ColorAndX {
    static constexpr const char* name = "test_color_and_x";
    struct In {
        float4 POSITION;
        float4 COLOR0;
    };
    struct Globals {
        float4x4 g_WVP;
    };
    struct Out {
        float4 SV_Position;
        float4 COLOR0;
        float4 TEXCOORD0;
    };
    Out operator()(const In& in, const Globals& g) const {
        return {mul(in.POSITION, g.g_WVP), saturate(in.COLOR0), float4(in.POSITION.z, 0, 0, 0)};
    }
    float4 pixel(const Out& o, const Globals&) const {
        return float4(o.COLOR0.r, o.COLOR0.g, o.COLOR0.b, o.TEXCOORD0.x);
    }
};

// Perspective interpolation across a triangle whose w runs from 1e-3 to 1e3: the interpolated view
// depth matches the exact perspective-correct value over the snapped triangle within 1e-6 relative
// (a few float ulps), and a colour interpolated between 0 and 1 stays in [0, 1].
TEST(ExtremesInterpolation, ExtremeWRatios) {
    // A triangle in view space (world = view = identity) from depth 1e-3 to depth 1e3, spanning most
    // of a 90 degree view; TEXCOORD0.x carries the view depth z as a perspective varying.
    Mesh m;
    m.positions = {
        {-0.9e-3f * 0.5f, -0.9e-3f, 1e-3f}, {0.9e3f * 0.5f, -0.9e3f, 1e3f}, {0.9e3f * 0.5f, 0.9e3f, 1e3f}};
    m.colors = {float4(0, 0, 0, 1), float4(1, 1, 1, 1), float4(1, 0, 1, 1)};
    ObjectState st;
    st.proj = perspective_fov_lh(std::numbers::pi / 2, 1.0, 1e-4, 1e4);
    RenderTarget t(64, 64, ColorFormat::rgba32f);
    t.clear({-1, -1, -1, -1});
    DrawState r;
    r.cull = CullMode::none;
    ThreadPool pool(1);
    draw(ColorAndX{}, make_globals<ColorAndX::Globals>(st), m, r, t, pool);
    // The snapped window positions, from clip coordinates computed in double.
    double X[3], Y[3], w[3];
    for (int i = 0; i < 3; ++i) {
        const double4 clip = mul(double4(double3(m.positions[std::size_t(i)]), 1), st.proj);
        w[i] = clip.w;
        X[i] = std::nearbyint((clip.x / clip.w + 1) * 32 * 256) / 256;
        Y[i] = std::nearbyint((1 - clip.y / clip.w) * 32 * 256) / 256;
    }
    // Twice the signed area, in the orientation the weights below use.
    const double area2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
    long covered = 0;
    double worst = 0;
    for (int py = 0; py < 64; ++py)
        for (int px = 0; px < 64; ++px) {
            const float4 p = t.pixel(px, py);
            if (p.a == -1) continue;
            ++covered;
            for (int ch = 0; ch < 3; ++ch) {
                EXPECT_GE(p[ch], 0.0f);
                EXPECT_LE(p[ch], 1.0f);
            }
            // The exact value of the rasterizer's model: perspective-correct interpolation over the
            // *snapped* triangle (snapping to 1/256 px legitimately moves it, D3D11 15.16.2; where
            // 1/z changes by 17 per pixel, a 1/512 px move is a large relative change of z).
            const double cx = px + 0.5, cy = py + 0.5;
            // l1 = cross(P - v0, v2 - v0) / area2, l2 = cross(v1 - v0, P - v0) / area2.
            const double l1 = ((cx - X[0]) * (Y[2] - Y[0]) - (cy - Y[0]) * (X[2] - X[0])) / area2;
            const double l2 = ((X[1] - X[0]) * (cy - Y[0]) - (Y[1] - Y[0]) * (cx - X[0])) / area2;
            const double l0 = 1 - l1 - l2;
            const double z = 1 / (l0 / w[0] + l1 / w[1] + l2 / w[2]);  // view depth = w here
            worst = std::max(worst, std::fabs(p.a - z) / z);
        }
    EXPECT_GT(covered, 100);
    std::cout << "w ratio 1e6 across a triangle: worst relative error of interpolated z " << worst << " over "
              << covered << " px\n";
    EXPECT_LT(worst, 1e-6);  // measured 1.8e-7: a few float ulps
}

// ---- lighting numbers ----------------------------------------------------------------------------

// N.L at exactly -1, 0, 1 and at +-1 ulp around 0 (the smallest normal float, and the smallest
// subnormal, which FTZ/DAZ make 0), for Lambert and Half-Lambert, through the programs themselves.
TEST(ExtremesLighting, CosineAtMinusOneZeroOneAndOneUlpAroundZero) {
    ScopedFloatEnvironment env(Denormals::flush);  // as every pipeline thread runs
    auto run = [](auto program, float cosine) {
        using P = decltype(program);
        typename P::In in{};
        in.POSITION = float4(0, 0, 0, 1);
        // -L = (1, 0, 0); N = (c, sqrt(1 - c^2), 0) is unit length, so N.(-L) = c after normalize.
        in.NORMAL = float3(cosine, std::sqrt(1.0f - cosine * cosine), 0);
        ObjectState s;
        s.light_dir = double3(-1, 0, 0);
        s.mat_diffuse = {1, 1, 1, 1}, s.light_diffuse = {1, 1, 1, 1};
        s.light_ambient = {0, 0, 0, 1}, s.mat_emissive = {0, 0, 0, 0};
        return program(in, make_globals<typename P::Globals>(s)).COLOR0.r;
    };
    const programs::LambertWit lambert;
    const programs::HalfLambert half;
    EXPECT_EQ(run(lambert, 1), 1.0f);
    EXPECT_EQ(run(lambert, 0), 0.0f);
    EXPECT_EQ(run(lambert, -1), 0.0f);
    EXPECT_EQ(run(half, 1), 1.0f);
    EXPECT_EQ(run(half, 0), 0.25f);
    EXPECT_EQ(run(half, -1), 0.0f);
    EXPECT_EQ(run(lambert, FLT_MIN), FLT_MIN);  // +1 normal ulp: passes through
    EXPECT_EQ(run(lambert, -FLT_MIN), 0.0f);
    EXPECT_EQ(run(half, FLT_MIN), 0.25f);  // 0.25 + FLT_MIN/2 rounds to 0.25
    EXPECT_EQ(run(half, -FLT_MIN), 0.25f);
    const float sub = std::numeric_limits<float>::denorm_min();
    EXPECT_EQ(run(lambert, sub), 0.0f);  // subnormal: flushed (DAZ), exactly the N.L = 0 case
    EXPECT_EQ(run(half, -sub), 0.25f);
}

// A grazing light: N.L from 1e-2 down to 1e-9 and past zero; the Lambert factor is continuous and
// monotonic, never negative, and exactly 0 from the first negative cosine.
TEST(ExtremesLighting, GrazingLightIsContinuousAndNeverNegative) {
    ScopedFloatEnvironment env(Denormals::flush);
    programs::LambertWit p;
    ObjectState s;
    s.light_dir = double3(-1, 0, 0);
    s.light_ambient = {0, 0, 0, 1}, s.mat_emissive = {0, 0, 0, 0};
    const auto g = make_globals<programs::LambertWit::Globals>(s);
    float previous = 1;
    for (double c = 1e-2; c > -1e-6; c -= (c > 1e-8 ? c * 0.25 : 1e-9)) {
        programs::LambertWit::In in{float4(0, 0, 0, 1), float3(float(c), float(std::sqrt(1 - c * c)), 0)};
        const float v = p(in, g).COLOR0.r;
        EXPECT_GE(v, 0.0f);
        EXPECT_LE(v, previous);
        EXPECT_NEAR(v, std::max(0.0, c), 1e-7 + 1e-6 * std::fabs(c));
        previous = v;
    }
}

// emissive + ambient + diffuse > 1 saturates to exactly 1 in the vertex program, and stays exactly
// 1 (255) through interpolation, in float and in 8-bit targets.
TEST(ExtremesLighting, OverbrightSaturatesToExactlyOne) {
    const scenes::Scene s =
        parse(scene_json(64, 64, camera({0, 0, -4}, {0, 0, 0}, {0, 1, 0}, 0.1, 100),
                         R"({ "mesh": { "type": "uv_sphere", "segments": [32, 16] }, "program": "lambert_wit",
             "material": { "ambient": [1, 1, 1], "diffuse": [1, 1, 1], "emissive": [0.9, 0.9, 0.9] } })"));
    const RenderTarget f = render_with(s), b = render_with(s, {}, "", ColorFormat::rgba8);
    EXPECT_EQ(f.pixel(32, 32), float4(1, 1, 1, 1));
    EXPECT_EQ(b.color_u8()[(32 * 64 + 32) * 4], 255);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            for (int ch = 0; ch < 4; ++ch) EXPECT_LE(f.pixel(x, y)[ch], 1.0f);
}

// The light direction: zero length is an error at load time naming the field; a valid direction
// with tiny or huge components (whose squares leave double's range) is normalised correctly.
// (NaN cannot be written in JSON: the parser reports it as a syntax error.)
TEST(ExtremesLighting, LightDirectionZeroIsAnErrorTinyAndHugeAreFine) {
    auto with_light = [](const std::string& dir) {
        return scene_json(8, 8, camera({0, 0, -4}, {0, 0, 0}, {0, 1, 0}, 0.1, 100), sphere("{}"),
                          R"({ "direction": )" + dir + " }");
    };
    try {
        parse(with_light("[0, 0, 0]"));
        ADD_FAILURE() << "a zero light direction must be refused";
    } catch (const scenes::SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("light.direction"), std::string::npos) << e.what();
    }
    EXPECT_THROW(parse(with_light("[NaN, 0, 1]")), scenes::SceneError);
    for (const char* d : {"[1e-200, -1e-200, 1e-200]", "[1e200, -1e200, 1e200]", "[1e-320, 0, 0]"}) {
        const scenes::Scene s = parse(with_light(d));
        EXPECT_NEAR(glm::length(s.light.direction), 1.0, 1e-15) << d;
    }
}

// Denormals: a scene whose material numbers are subnormal in float (1e-39) renders the same 8-bit
// image with FTZ/DAZ on (the documented mode: every worker flushes) and off; the float images
// differ only by amounts below 1e-38. The cost of keeping denormals is measured by bench_stages
// (BM_Frame_Denormals), not here.
TEST(ExtremesDenormals, SameImageWithAndWithoutFlushing) {
    const scenes::Scene s =
        parse(scene_json(64, 64, camera({0, 0, -4}, {0, 0, 0}, {0, 1, 0}, 0.1, 100),
                         R"({ "mesh": { "type": "uv_sphere", "segments": [32, 16] }, "program": "lambert_wit",
             "material": { "ambient": [1e-39, 1e-39, 0.5], "diffuse": [1e-39, 0.5, 1e-39], "emissive": [0, 0, 0] } })"));
    auto render = [&](Denormals d, ColorFormat f) {
        scenes::RenderOptions o;
        o.format = f;
        o.denormals = d;
        o.threads = 2;
        return std::move(scenes::render_scene(s, o).target);
    };
    const RenderTarget a8 = render(Denormals::flush, ColorFormat::rgba8),
                       b8 = render(Denormals::keep, ColorFormat::rgba8);
    EXPECT_EQ(image_hash(a8), image_hash(b8));
    const Diff d =
        diff(render(Denormals::flush, ColorFormat::rgba32f), render(Denormals::keep, ColorFormat::rgba32f));
    EXPECT_LT(d.max_abs, 1e-38);
}

}  // namespace
}  // namespace softvs::test
