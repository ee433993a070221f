// knobs_test — each speed/accuracy knob changes what it claims, by the amount it should,
// and the trade-off study's reference matches analytic images within a stated bound.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "scene_util.hpp"
#include "scenes/knobs.hpp"
#include "scenes/render.hpp"
#include "tools/tradeoff.hpp"

namespace softvs::test {
namespace {

constexpr int kSize = 64;

// A rectangle in pixel coordinates, drawn with the clip-space pass-through program into a float
// target cleared to 0, with the given raster configuration and sample offset.
RenderTarget draw_rect(double x0, double y0, double x1, double y1, RasterConfig config, double dx = 0,
                       double dy = 0) {
    const std::vector<float2> tris = {{float(x0), float(y0)}, {float(x1), float(y0)}, {float(x1), float(y1)},
                                      {float(x0), float(y0)}, {float(x1), float(y1)}, {float(x0), float(y1)}};
    RenderTarget t(kSize, kSize, ColorFormat::rgba32f);
    t.clear({0, 0, 0, 0});
    DrawState s;
    s.cull = CullMode::none;
    s.raster = config;
    s.sample_dx = dx, s.sample_dy = dy;
    draw_clip_space(pixel_mesh(tris, kSize, kSize), t, s);
    return t;
}

bool column_covered(const RenderTarget& t, int x) { return t.pixel(x, kSize / 2).r == 1.0f; }

// ---- subpixel precision and edge functions --------------------------------------------------------

// A left edge at x = 10.52 px. With 8 subpixel bits it snaps to 2693/256 = 10.5195 px, right of
// column 10's centre (10.5): column 10 is outside. With 4 bits it snaps to 168/16 = 10.5 exactly,
// on the centre, which a left edge owns: column 10 is inside. Float edges do not snap: outside.
TEST(SubpixelBits, FourBitsMoveAnEdgeByWhatTheGridSays) {
    const RenderTarget b8 = draw_rect(10.52, 0, 30, kSize, {8, false, false});
    const RenderTarget b4 = draw_rect(10.52, 0, 30, kSize, {4, false, false});
    const RenderTarget b16 = draw_rect(10.52, 0, 30, kSize, {16, false, false});
    const RenderTarget fe = draw_rect(10.52, 0, 30, kSize, {8, false, true});
    EXPECT_FALSE(column_covered(b8, 10));
    EXPECT_TRUE(column_covered(b4, 10));
    EXPECT_FALSE(column_covered(b16, 10));
    EXPECT_FALSE(column_covered(fe, 10));
    for (const RenderTarget* t : {&b8, &b4, &b16, &fe}) {
        EXPECT_TRUE(column_covered(*t, 11));
        EXPECT_TRUE(column_covered(*t, 29));
        EXPECT_FALSE(column_covered(*t, 30));  // the right edge at 30.0 owns no centre of column 30
    }
    // 10.47 snaps to 10.46875 with 8 bits and 10.4375 with 4, both left of 10.5: inside either way.
    EXPECT_TRUE(column_covered(draw_rect(10.47, 0, 30, kSize, {8, false, false}), 10));
    EXPECT_TRUE(column_covered(draw_rect(10.47, 0, 30, kSize, {4, false, false}), 10));
}

// Float edges follow the same top-left convention: a left edge exactly on a centre owns it, a right
// edge does not; a top edge on a centre row owns it, a bottom edge does not.
TEST(FloatEdges, TopLeftRuleOnExactCentres) {
    const RenderTarget t = draw_rect(10.5, 20.5, 30.5, 40.5, {8, false, true});
    const RenderTarget fixed = draw_rect(10.5, 20.5, 30.5, 40.5, {8, false, false});
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const bool inside = x >= 10 && x < 30 && y >= 20 && y < 40;
            EXPECT_EQ(t.pixel(x, y).r, inside ? 1.0f : 0.0f) << x << "," << y;
            EXPECT_EQ(t.pixel(x, y).r, fixed.pixel(x, y).r) << x << "," << y;
        }
}

// ---- interpolation --------------------------------------------------------------------------------

// The plane z = 1.5 + 0.5 x from the origin (90 degree fov, so x_ndc = x / z): its corners at
// x = -1 and x = 3 project to x_ndc = -1 and +1. Perspective-correct, the world x at a pixel is the
// ray-plane intersection t x_ndc with t = 1.5 / (1 - 0.5 x_ndc); affine (screen-linear) it is
// the straight line between the projected corners, 1 + 2 x_ndc. They differ by
// (1 + 2u) - 1.5u / (1 - 0.5u) (u = x_ndc): 0 at the corners, largest at u = 2 - sqrt(3), where it
// is 1 + (2 - sqrt(3))^2 = 1.0718.
TEST(Affine, DiffersFromPerspectiveOnATiltedPlaneByTheAnalyticAmount) {
    const Mesh plane = tilted_plane();
    ObjectState s;
    s.proj = perspective_fov_lh(std::numbers::pi / 2, 1.0, 0.5, 100.0);
    auto render = [&](bool affine) {
        RenderTarget t(kSize, kSize, ColorFormat::rgba32f);
        t.clear({-100, 0, 0, 0});
        DrawState r;
        r.cull = CullMode::none;
        r.raster.affine = affine;
        ThreadPool pool(1);
        draw(Select<0>{}, make_globals<WorldX::Globals>(s), plane, r, t, pool);  // world x, perspective
        return t;
    };
    const RenderTarget persp = render(false), affine = render(true);
    double max_gap = 0;
    long covered = 0;
    for (int py = 0; py < kSize; ++py)
        for (int px = 0; px < kSize; ++px) {
            if (persp.pixel(px, py).r == -100) continue;
            ++covered;
            const double u = (px + 0.5) / kSize * 2 - 1;
            const double expected_persp = 1.5 * u / (1 - 0.5 * u), expected_affine = 1 + 2 * u;
            EXPECT_NEAR(persp.pixel(px, py).r, expected_persp, 2e-6);
            EXPECT_NEAR(affine.pixel(px, py).r, expected_affine, 2e-5);
            const double gap = affine.pixel(px, py).r - persp.pixel(px, py).r;
            EXPECT_NEAR(gap, expected_affine - expected_persp, 2e-5);
            max_gap = std::max(max_gap, gap);
        }
    EXPECT_EQ(covered, kSize * kSize);
    EXPECT_NEAR(max_gap, 1 + (2 - std::sqrt(3.0)) * (2 - std::sqrt(3.0)), 1e-3);  // pixel centres near u*
}

// ---- supersampling --------------------------------------------------------------------------------

TEST(Supersampling, PatternsAreCentredAndStratified) {
    using scenes::SamplePattern;
    for (int n : {4, 16, 64})
        for (SamplePattern p : {SamplePattern::ordered, SamplePattern::rotated}) {
            const auto s = scenes::sample_offsets(n, p);
            ASSERT_EQ(s.size(), std::size_t(n));
            double mx = 0, my = 0;
            std::set<double> xs, ys;
            for (auto [x, y] : s) {
                EXPECT_TRUE(x >= -0.5 && x < 0.5 && y >= -0.5 && y < 0.5)
                    << x << "," << y;  // D3D11's 16x has -8/16
                mx += x, my += y, xs.insert(x), ys.insert(y);
            }
            EXPECT_NEAR(mx / n, 0, 1.0 / 16) << n;  // D3D11's 16x pattern is not exactly centred
            EXPECT_NEAR(my / n, 0, 1.0 / 16) << n;
            if (p == SamplePattern::rotated && n != 16) {  // n-rooks: no two share a row or a column
                EXPECT_EQ(xs.size(), std::size_t(n));
                EXPECT_EQ(ys.size(), std::size_t(n));
            }
        }
    EXPECT_THROW(scenes::sample_offsets(8, SamplePattern::ordered), std::invalid_argument);
}

// A left edge through the centre line of column 10 (x = 10.5): of the 2 x 2 ordered samples at
// +-0.25 px, the right two are inside, so the box filter gives exactly 0.5 there.
TEST(Supersampling, HalfCoveredPixelResolvesToHalf) {
    const auto offsets = scenes::sample_offsets(4, scenes::SamplePattern::ordered);
    std::vector<float> sum(std::size_t(kSize) * kSize, 0.0f);
    for (auto [dx, dy] : offsets) {
        const RenderTarget t = draw_rect(10.5, 0, 30, kSize, kDefaultRaster, dx, dy);
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x) sum[std::size_t(y) * kSize + std::size_t(x)] += t.pixel(x, y).r;
    }
    for (int y = 0; y < kSize; ++y) {
        EXPECT_EQ(sum[std::size_t(y) * kSize + 9], 0.0f);
        EXPECT_EQ(sum[std::size_t(y) * kSize + 10] / 4, 0.5f);
        EXPECT_EQ(sum[std::size_t(y) * kSize + 11] / 4, 1.0f);
    }
}

// ---- whole scenes through scenes::render ------------------------------------------------------------

scenes::Scene lpbench() { return scenes::load_scene(source_dir() / "scenes/lpbench_sphere.json"); }

// Supersampling smooths the silhouette and leaves the inside alone.
TEST(Supersampling, SixteenSamplesSmoothTheSilhouetteOnly) {
    const scenes::Scene scene = lpbench();
    scenes::Quality q16;
    q16.samples = 16;
    q16.pattern = scenes::SamplePattern::rotated;
    const RenderTarget one = render_with(scene, {}), sixteen = render_with(scene, q16);
    long fractional = 0, interior_off = 0;
    for (int y = 1; y + 1 < one.height(); ++y)
        for (int x = 1; x + 1 < one.width(); ++x) {
            // The sphere's red is at least emissive + ambient = 0.05 + 0.2 * 0.8 = 0.21; the background 0.
            bool all_in = true;  // the pixel and its 8 neighbours covered with 1 sample
            for (int j = -1; j <= 1; ++j)
                for (int i = -1; i <= 1; ++i) all_in &= one.pixel(x + i, y + j).r > 0.1f;
            const double d = std::fabs(sixteen.pixel(x, y).r - one.pixel(x, y).r);
            if (all_in && d > 0.02) ++interior_off;  // Gouraud varies < 0.02 across a pixel here
            const float r = sixteen.pixel(x, y).r;
            if (!all_in && r > 0.01f && r < 0.2f) ++fractional;  // partly covered: between bg and sphere
        }
    EXPECT_EQ(interior_off, 0);
    EXPECT_GT(fractional, 200);  // the silhouette is ~1500 px long
}

// Where every sample agrees, the box filter gives exactly that value: the sum of the samples is kept
// in double (64 floats add exactly). A float sum did not: 16 x 0.3f summed in float is not 16 x 0.3f.
TEST(Supersampling, AgreeingSamplesResolveExactly) {
    const scenes::Scene scene = scenes::parse_scene(R"({
      "image": { "width": 32, "height": 32, "background": [0.3, 0.7, 0.1, 1] },
      "camera": { "eye": [0, 0, -4], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_degrees": 60,
                  "near": 0.1, "far": 100, "handedness": "right" },
      "objects": [ { "mesh": { "type": "cube" }, "program": "ambient_emissive",
                     "material": { "ambient": [0.3, 0.3, 0.3] } } ] })",
                                                    "bg.json");
    const RenderTarget one = render_with(scene, {}, "");
    for (int n : {4, 16, 64}) {
        scenes::Quality q;
        q.samples = n;
        const RenderTarget many = render_with(scene, q, "");
        for (auto [x, y] : {std::pair{0, 0}, {31, 31}, {16, 16}})  // background, background, the cube
            for (int ch = 0; ch < 4; ++ch)
                EXPECT_EQ(many.pixel(x, y)[ch], one.pixel(x, y)[ch]) << n << " samples";
    }
}

TEST(NormalMatrix, EachMethodGivesWhatItClaims) {
    // A rotated, non-uniformly scaled, translated world: (A^-1)^T is not A.
    const double4x4 world =
        mul(mul(scaling(1, 0.4, 2), rotation_axis({1, 1, 0}, 0.5)), translation(3, -2, 7));
    const double3x3 wit(normal_matrix(world, NormalMatrix::inverse_transpose_double));
    const double3x3 wit_f(normal_matrix(world, NormalMatrix::inverse_transpose_float));
    const double3x3 cof(normal_matrix(world, NormalMatrix::cofactor_sign));
    const double3x3 w(normal_matrix(world, NormalMatrix::world));
    const double3x3 a(world);
    const double3x3 expected = glm::transpose(glm::inverse(a));
    // The double methods are scale-free (largest entry in [1, 2), normal_matrix.hpp): here 2.5 is
    // the largest entry of (A^-1)^T, so g_WIT is (A^-1)^T / 2.
    const double det = glm::determinant(a);
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) {
            EXPECT_NEAR(wit[c][r], expected[c][r] / 2, 1e-12);
            EXPECT_NEAR(wit_f[c][r], expected[c][r], 1e-5 * 2.5);  // float: ~1 ulp of entries up to 2.5
            EXPECT_NEAR(cof[c][r], scale_free(expected * det)[c][r], 1e-12);
            EXPECT_EQ(w[c][r], a[c][r]);
        }
    // Normals transformed by each: cofactor and inverse-transpose agree in direction; World does not.
    const double3 n = glm::normalize(double3(1, 2, 3));
    const double3 by_wit = glm::normalize(mul(n, wit)), by_cof = glm::normalize(mul(n, cof)),
                  by_world = glm::normalize(mul(n, w));
    EXPECT_NEAR(glm::length(by_wit - by_cof), 0, 1e-12);
    EXPECT_GT(glm::length(by_wit - by_world), 0.1);
}

// The knobs of the vertex stage change the lpbench sphere by what each costs in precision.
TEST(Knobs, VertexStageKnobsChangeTheImageByTheirPrecision) {
    const scenes::Scene scene = lpbench();
    const RenderTarget base = render_with(scene, {});
    auto with = [&](auto edit) {
        scenes::Quality q;
        edit(q);
        return diff(render_with(scene, q), base);
    };
    const Diff dbl = with([](scenes::Quality& q) { q.arithmetic = Arithmetic::float64; });
    const Diff fast = with([](scenes::Quality& q) { q.arithmetic = Arithmetic::fast_rsqrt; });
    const Diff wit_f =
        with([](scenes::Quality& q) { q.normal_matrix = NormalMatrix::inverse_transpose_float; });
    const Diff world = with([](scenes::Quality& q) { q.normal_matrix = NormalMatrix::world; });
    const Diff cof = with([](scenes::Quality& q) { q.normal_matrix = NormalMatrix::cofactor_sign; });
    // double: float rounding of the lighting, a few ulp of values <= 1.
    EXPECT_GT(dbl.differing, 1000);
    EXPECT_LT(dbl.max_abs, 1e-4);
    // fast rsqrt: |N| off by < 1.8e-3 relative, so the diffuse term (<= 0.8) by < 1.5e-3.
    EXPECT_GT(fast.differing, 1000);
    EXPECT_LT(fast.max_abs, 1.5e-3);
    // g_WIT in float: the normal's direction is off by a few float ulp.
    EXPECT_GT(wit_f.differing, 100);
    EXPECT_LT(wit_f.max_abs, 1e-5);
    EXPECT_LT(cof.max_abs, 1e-5);  // the same direction, normalised in the program
    // The lesson's mistake is visible.
    EXPECT_GT(world.max_abs, 0.3);
    EXPECT_GT(world.differing, 20000);
}

TEST(Knobs, FastRsqrtIsWithinItsStatedError) {
    for (float x = 1e-6f; x < 1e6f; x *= 1.01f) {
        const double exact = 1 / std::sqrt(double(x));
        EXPECT_LT(std::fabs(hlsl::fast_rsqrt(x) - exact) / exact, 1.8e-3) << x;
    }
}

// Reversed-Z against z-fighting: two parallel ground planes 0.01 apart seen at distances around 1000,
// near 0.1 and far 1e4 (far/near = 1e5), tilted so that depth varies across the image. The nearer
// (red) plane is drawn first, so wherever depth cannot tell the two apart the farther (green) one
// can show through. Forward float depth z = f/(f-n) (1 - n/w) separates them by n d / w^2 = 1e-9,
// far below float's ulp near 1 (6e-8): rounding decides, pixel by pixel. Reversed-Z, z = n/w (about
// 1e-4, ulp 7e-12), separates them by the same 1e-9: over 100 ulp.
TEST(ReversedZ, SeparatesPlanesThatForwardDepthCannot) {
    auto plane = [](const char* z, const char* rgb) {
        return std::string(R"({ "mesh": { "type": "plane", "size": 400 }, "program": "ambient_emissive",
          "transform": { "rotate": { "axis": [1, 0, 0], "degrees": -60 }, "translate": [0, 0, )") +
               z + R"(] }, "material": { "ambient": )" + rgb + R"(, "diffuse": [0, 0, 0] } })";
    };
    const std::string red = plane("1000", "[1, 0, 0]"), green = plane("1000.01", "[0, 1, 0]");
    // Both draw orders: a depth buffer that cannot tell the planes apart shows whichever came first
    // (LESS and GREATER fail on ties), so one of the two orders shows it.
    auto scene = [&](bool red_first) {
        return scenes::parse_scene(R"({
          "image": { "width": 64, "height": 64, "background": [0, 0, 0, 1] },
          "camera": { "eye": [0, 0, 0], "target": [0, 0, 1], "up": [0, 1, 0], "fov_y_degrees": 10,
                      "near": 0.1, "far": 10000, "handedness": "left" },
          "light": { "direction": [0, 0, 1], "diffuse": [0, 0, 0], "ambient": [1, 1, 1] },
          "cull": "none", "objects": [ )" +
                                       (red_first ? red + ", " + green : green + ", " + red) + "] }",
                                   "zfight.json");
    };
    auto wrong_pixels = [&](bool reversed) {
        scenes::Quality q;
        q.reversed_z = reversed;
        long wrong = 0;
        for (bool red_first : {true, false}) {
            const RenderTarget t = render_with(scene(red_first), q, "");
            for (int y = 0; y < t.height(); ++y)
                for (int x = 0; x < t.width(); ++x) {
                    EXPECT_TRUE(t.pixel(x, y).r > 0.5f || t.pixel(x, y).g > 0.5f)
                        << "the planes fill the view";
                    wrong += t.pixel(x, y).g > 0.5f;
                }
        }
        return wrong;
    };
    const long forward = wrong_pixels(false), reversed = wrong_pixels(true);
    std::cout << "z-fighting: " << forward << " of 2 x 4096 px wrong with forward depth, " << reversed
              << " with reversed-Z\n";
    EXPECT_GT(forward, 4096 / 2) << "forward float depth cannot separate the planes";
    EXPECT_EQ(reversed, 0) << "reversed-Z separates them";
}

// ---- the reference against analytic images ---------------------------------------------------------

// The unit sphere (256 x 128 segments) at the origin, camera at (0, 0, -4) right-handed, 30 degree
// fov; lambert_wit. The analytic image averages, over the reference's 64 sample positions, the
// Lambert colour where each sample's ray meets the true sphere. Interior pixels (every sample on
// the sphere, away from the silhouette) must match within 1e-3: what is left is the tessellation
// (the interpolated normal of a 256 x 128 sphere is within ~2e-4 of the true one) and float.
TEST(Reference, MatchesAnalyticSphereAndFlatPlane) {
    const std::string json = R"({
      "image": { "width": 96, "height": 96, "background": [0, 0, 0, 1] },
      "camera": { "eye": [0, 0, -4], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_degrees": 30,
                  "near": 0.5, "far": 10, "handedness": "right" },
      "light": { "direction": [-1, -1, 1], "diffuse": [1, 1, 1], "ambient": [0.2, 0.2, 0.2] },
      "objects": [ { "mesh": { "type": "uv_sphere", "segments": [256, 128] }, "program": "lambert_wit",
                     "material": { "ambient": [0.8, 0.5, 0.3], "diffuse": [0.8, 0.5, 0.3],
                                   "emissive": [0.05, 0.05, 0.05] } } ] })";
    const scenes::Scene scene = scenes::parse_scene(json, "sphere.json");
    const tradeoff::Config ref = tradeoff::reference(Shading::per_pixel, 96, 96);
    const RenderTarget img = render_with(scene, ref.quality);
    const auto offsets = scenes::sample_offsets(ref.quality.samples, ref.quality.pattern);
    const double tan_half = std::tan(15.0 * std::numbers::pi / 180);
    const double3 light = glm::normalize(double3(-1, -1, 1));
    const double3 mat(0.8, 0.5, 0.3);
    long interior = 0;
    double max_err = 0;
    for (int py = 0; py < 96; ++py)
        for (int px = 0; px < 96; ++px) {
            double3 sum(0);
            bool all_hit = true;
            for (auto [dx, dy] : offsets) {
                // Right-handed look-at from -z: screen right is world -x (xaxis = up x zaxis).
                const double xn = (px + 0.5 + dx) / 48 - 1, yn = 1 - (py + 0.5 + dy) / 48;
                const double3 eye(0, 0, -4), dir = glm::normalize(double3(-xn * tan_half, yn * tan_half, 1));
                const double b = glm::dot(eye, dir), c = glm::dot(eye, eye) - 1, disc = b * b - c;
                // Away from the silhouette: the ray enters the sphere well inside its outline.
                if (disc < 0.05) {
                    all_hit = false;
                    break;
                }
                const double3 n = eye + dir * (-b - std::sqrt(disc));  // the hit point = its normal
                sum += 0.05 + 0.2 * mat + mat * std::max(0.0, glm::dot(n, -light));
            }
            if (!all_hit) continue;
            ++interior;
            const double3 expected = glm::min(sum / double(offsets.size()), double3(1));
            for (int ch = 0; ch < 3; ++ch)
                max_err = std::max(max_err, std::fabs(img.pixel(px, py)[ch] - expected[ch]));
        }
    std::cout << "reference against the analytic sphere: max error " << max_err << " over " << interior
              << " interior pixels\n";
    EXPECT_GT(interior, 1500);
    EXPECT_LT(max_err, 1e-3);

    // A flat-lit plane facing the camera: every interior pixel is the same analytic colour.
    const std::string plane_json = R"({
      "image": { "width": 64, "height": 64, "background": [0, 0, 0, 1] },
      "camera": { "eye": [0, 3, 0], "target": [0, 0, 0], "up": [0, 0, 1], "fov_y_degrees": 60,
                  "near": 0.5, "far": 10, "handedness": "right" },
      "light": { "direction": [0, -1, 1], "diffuse": [1, 1, 1], "ambient": [0.1, 0.1, 0.1] },
      "objects": [ { "mesh": { "type": "plane", "size": 2, "segments": 4 }, "program": "lambert_wit",
                     "material": { "ambient": [0.5, 0.5, 0.5], "diffuse": [0.5, 0.7, 0.9] } } ] })";
    const RenderTarget plane = render_with(scenes::parse_scene(plane_json, "plane.json"), ref.quality);
    const double cos_l = 1 / std::sqrt(2.0);  // N = +y, light travels (0, -1, 1)/sqrt2
    const double3 expected = 0.1 * 0.5 + double3(0.5, 0.7, 0.9) * cos_l;
    // The plane (2 x 2 at distance 3, 60 degrees) covers the centre 2/(2*3*tan30) = 58% of the image.
    for (int py = 20; py < 44; ++py)
        for (int px = 20; px < 44; ++px)
            for (int ch = 0; ch < 3; ++ch)
                EXPECT_NEAR(plane.pixel(px, py)[ch], expected[ch], 1e-6) << px << "," << py;
}

// The 8-bit colour buffer rounds each channel to the nearest 1/255: within half a step of float.
TEST(Knobs, EightBitColourIsWithinHalfAStepOfFloat) {
    const scenes::Scene scene = lpbench();
    const RenderTarget f = render_with(scene, {}),
                       u8 = render_with(scene, {}, "lambert_wit", ColorFormat::rgba8);
    const Diff d = diff(u8, f);
    EXPECT_LE(d.max_abs, 0.5 / 255 + 1e-7);
    EXPECT_GT(d.differing, 10000);
}

// ---- the trade-off plot ------------------------------------------------------------------------------

// No two boxes of `boxes` share a pixel; none leaves `frame`.
void expect_apart_and_inside(const std::vector<tradeoff::Box>& boxes, const tradeoff::Box& frame,
                             const std::string& what) {
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        const tradeoff::Box& b = boxes[i];
        EXPECT_TRUE(b.x0 >= frame.x0 && b.y0 >= frame.y0 && b.x1 <= frame.x1 && b.y1 <= frame.y1)
            << what << " " << i + 1 << " outside its frame";
        for (std::size_t j = i + 1; j < boxes.size(); ++j)
            EXPECT_FALSE(tradeoff::overlap(b, boxes[j]))
                << what << " " << i + 1 << " and " << j + 1 << " overlap";
    }
}

// The change panel: each configuration against the default configuration's image. The default's own
// change is exactly zero and sits on the "identical" floor; subpixel 4 moves silhouette pixels by
// much; every nonzero change is drawn above the floor, RMSE never above max abs. The numbers at the
// points (the 1-sample configurations crowd one spot on the error panel) overlap no other number,
// no marker and nothing of the key.
TEST(TradeoffPlot, ChangePanelShowsEachKnobAndNoLabelsOverlap) {
    scenes::RenderOptions opt;
    opt.width = 128, opt.height = 96, opt.threads = 2;
    const tradeoff::Study s = tradeoff::run(lpbench(), opt, tradeoff::standard_configs(), 1);
    const tradeoff::PlotLayout l = tradeoff::plot_layout(s);
    ASSERT_EQ(s.rows[0].config.name, "default");
    EXPECT_EQ(s.rows[0].vs_default.max_abs, 0);
    EXPECT_EQ(s.rows[0].vs_default.rmse, 0);
    EXPECT_EQ(l.change.points[0].y, l.change.floor_y);
    EXPECT_EQ(l.change.rmse[0].y, l.change.floor_y);
    const auto sub4 = std::find_if(s.rows.begin(), s.rows.end(),
                                   [](const tradeoff::Row& r) { return r.config.name == "subpixel 4"; });
    ASSERT_NE(sub4, s.rows.end());
    EXPECT_GT(sub4->vs_default.max_abs, 0.1);
    EXPECT_GT(sub4->vs_default.rmse, 0);
    for (std::size_t i = 0; i < s.rows.size(); ++i) {
        const tradeoff::Errors& c = s.rows[i].vs_default;
        const tradeoff::PlotPoint &top = l.change.points[i], &bottom = l.change.rmse[i];
        EXPECT_EQ(top.value, c.max_abs);
        EXPECT_EQ(bottom.value, c.rmse);
        EXPECT_LE(c.rmse, c.max_abs) << s.rows[i].config.name;
        EXPECT_EQ((top.y < l.change.floor_y), (c.max_abs > 0)) << s.rows[i].config.name;
        EXPECT_EQ((bottom.y < l.change.floor_y), (c.rmse > 0)) << s.rows[i].config.name;
        EXPECT_GE(bottom.y, top.y) << s.rows[i].config.name;
    }
    EXPECT_LT(l.change.floor_y, l.change.frame.y1);
    for (const tradeoff::Panel* p : {&l.error, &l.change}) {
        const std::string what = p == &l.error ? "error panel: number" : "change panel: number";
        ASSERT_EQ(p->labels.size(), s.rows.size());
        expect_apart_and_inside(p->labels, p->frame, what);
        for (std::size_t i = 0; i < p->labels.size(); ++i)
            for (const tradeoff::Box& m : p->markers)
                EXPECT_FALSE(tradeoff::overlap(p->labels[i], m))
                    << what << " " << i + 1 << " covers a marker";
    }
    ASSERT_EQ(l.key.size(), s.rows.size());
    expect_apart_and_inside(l.key, {l.error.frame.x1, 0, l.width, l.height}, "key entry");
    EXPECT_EQ(tradeoff::plot(s, "test").height(), l.height);
}

// The placement on its own: forty labels on one point still find forty separate places.
TEST(TradeoffPlot, LabelsOnOnePointAllFindAPlace) {
    const tradeoff::Box area{0, 0, 200, 120};
    const std::vector<std::pair<int, int>> anchors(40, {100, 60}), sizes(40, {17, 12});
    const std::vector<tradeoff::Box> marker = {{96, 56, 105, 65}};
    const std::vector<tradeoff::Box> boxes = tradeoff::place_labels(anchors, sizes, area, marker);
    ASSERT_EQ(boxes.size(), 40u);
    expect_apart_and_inside(boxes, area, "label");
    for (const tradeoff::Box& b : boxes) EXPECT_FALSE(tradeoff::overlap(b, marker[0]));
    EXPECT_GE(boxes[0].x0, 105) << "the first label sits right of its point, beside it";
    EXPECT_LE(boxes[0].x0, 108) << "the first label sits right of its point, beside it";
}

}  // namespace
}  // namespace softvs::test

namespace softvs::test {
namespace {

// The knob table is the one list of names: each value sets what it says and reads back as itself,
// the first value of each knob is the default Quality's, and the command line offers each knob.
TEST(KnobTable, EveryValueRoundTripsAndTheFirstIsTheDefault) {
    for (const scenes::Knob& k : scenes::knob_table()) {
        EXPECT_EQ(k.get(scenes::Quality{}), k.values.front()) << k.name;
        for (const std::string& v : k.values) {
            scenes::Quality q;
            k.set(q, v);
            EXPECT_EQ(k.get(q), v) << k.name;
            EXPECT_EQ(q == scenes::Quality{}, v == k.values.front()) << k.name << "=" << v;
        }
    }
    EXPECT_EQ(scenes::describe_knobs(scenes::Quality{}), "the defaults");
    scenes::Quality q;
    q.samples = 4, q.reversed_z = true;
    EXPECT_EQ(scenes::describe_knobs(q), "samples=4 depth=reversed");
}

}  // namespace
}  // namespace softvs::test
