// llvmpipe_parity_test — softvs against Mesa's llvmpipe on the exactly specified lpbench scenes
// (../shared/anchors/llvmpipe/README.md): scenes/lpbench_sphere.json with each lighting program,
// compared with llvmpipe's own float readback (images/sphere_640x480_*.f32.gz), and the fill test
// scenes/lpbench_quads16.json against images/quads16_640x360_wit.png; and the quads' vertices
// against the README's formula.
//
// The comparison follows the anchor's method: softvs renders RGBA8, converted as k/255; a pixel
// "differs" when an RGB channel is off by more than 0.5/255 (f32diff's threshold). Bounds:
//   - interior pixels (the pixel and its 8 neighbours covered in both images) within 1/255;
//   - at most 0.1% of all pixels differ; PSNR over RGB at least 60 dB.
// Two conformant rasterizers (llvmpipe and softpipe) differ by about this much (RESULTS.md).
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "scenes/procedural.hpp"
#include "scenes/render.hpp"
#include "test_util.hpp"
#include "tools/image_io.hpp"

namespace softvs::test {
namespace {

std::vector<float> read_f32_gz(const std::filesystem::path& file) {
    std::vector<float> v;
    gzFile f = gzopen(file.string().c_str(), "rb");
    if (!f) return v;
    float buf[4096];
    for (int n; (n = gzread(f, buf, sizeof buf)) > 0;) v.insert(v.end(), buf, buf + n / int(sizeof(float)));
    gzclose(f);
    return v;
}

// softvs's RGBA8 image against llvmpipe's (RGBA floats, top row first), with the bounds above.
// `min_interior`: how many interior pixels the scene has at least (the comparison must mean something).
void expect_parity(const std::string& what, const RenderTarget& target, const std::vector<float>& ref,
                   long min_interior) {
    const int W = target.width(), H = target.height();
    ASSERT_EQ(ref.size(), std::size_t(W) * H * 4) << what;
    auto ours = [&](int x, int y, int c) {
        return target.color_u8()[(std::size_t(y) * W + x) * 4 + c] / 255.0;
    };
    auto theirs = [&](int x, int y, int c) { return double(ref[(std::size_t(y) * W + x) * 4 + c]); };
    auto covered = [&](int x, int y) {
        if (x < 0 || y < 0 || x >= W || y >= H) return false;
        bool a = false, b = false;
        for (int c = 0; c < 3; ++c) a |= ours(x, y, c) > 0, b |= theirs(x, y, c) > 0;
        return a && b;
    };
    long differing = 0, interior = 0;
    double max_all = 0, max_interior = 0, sq = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            double d = 0;
            for (int c = 0; c < 3; ++c) {
                const double e = std::fabs(ours(x, y, c) - theirs(x, y, c));
                d = std::max(d, e), sq += e * e;
            }
            differing += d > 0.5 / 255;
            max_all = std::max(max_all, d);
            bool inside = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) inside = inside && covered(x + dx, y + dy);
            if (inside) ++interior, max_interior = std::max(max_interior, d);
        }
    const double psnr = sq > 0 ? 10 * std::log10(1.0 / (sq / (3.0 * W * H))) : INFINITY;
    const double fraction = double(differing) / (double(W) * H);
    std::printf(
        "parity %-13s vs llvmpipe: %ld of %d px differ (%.4f%%), max %.2f/255, interior (%ld px) max "
        "%.2f/255, PSNR %.1f dB\n",
        what.c_str(), differing, W * H, 100 * fraction, max_all * 255, interior, max_interior * 255, psnr);
    ::testing::Test::RecordProperty("differing_pixels", int(differing));
    EXPECT_GT(interior, min_interior) << what;
    EXPECT_LE(max_interior, 1.0 / 255 + 1e-6) << what;
    EXPECT_LE(fraction, 0.001) << what;
    EXPECT_GE(psnr, 60.0) << what;
}

std::filesystem::path reference(const std::string& name) {
    return shared_dir() / "anchors/llvmpipe/images" / name;
}

struct Case {
    const char* program;
    const char* reference;  // images/sphere_640x480_<reference>.f32.gz
};
void PrintTo(const Case& c, std::ostream* os) {
    *os << c.program << " against llvmpipe's sphere_640x480_" << c.reference;
}
class LlvmpipeParity : public ::testing::TestWithParam<Case> {};

TEST_P(LlvmpipeParity, SphereMatchesLlvmpipe) {
    const std::filesystem::path ref_file =
        reference("sphere_640x480_" + std::string(GetParam().reference) + ".f32.gz");
    if (!std::filesystem::exists(ref_file))
        GTEST_SKIP() << "SKIPPED LOUDLY: " << ref_file
                     << " is missing; set -DSOFTVS_SHARED_DIR to the shared/ folder";
    scenes::RenderOptions opt;
    opt.program = GetParam().program;
    const scenes::RenderResult r =
        scenes::render_scene(scenes::load_scene(source_dir() / "scenes/lpbench_sphere.json"), opt);
    ASSERT_EQ(r.target.width(), 640);
    ASSERT_EQ(r.target.height(), 480);
    expect_parity(GetParam().program, r.target, read_f32_gz(ref_file), 20000);
}

INSTANTIATE_TEST_SUITE_P(Lighting, LlvmpipeParity,
                         ::testing::Values(Case{"lambert_world", "wrong"}, Case{"lambert_wit", "wit"},
                                           Case{"half_lambert", "halflambert"}),
                         [](const ::testing::TestParamInfo<Case>& p) { return test_name(p.param.program); });

// The fill test against llvmpipe's image, at the reference's size (as `--size 640x360` renders it;
// the scene is 1920x1080, the same aspect).
TEST(LpbenchQuads, Quads16MatchesLlvmpipe) {
    const std::filesystem::path ref_file = reference("quads16_640x360_wit.png");
    if (!std::filesystem::exists(ref_file))
        GTEST_SKIP() << "SKIPPED LOUDLY: " << ref_file
                     << " is missing; set -DSOFTVS_SHARED_DIR to the shared/ folder";
    const ImageFile ref = read_image(ref_file);
    ASSERT_EQ(ref.channels, 4);
    scenes::RenderOptions opt;
    opt.width = 640, opt.height = 360;
    const scenes::RenderResult r =
        scenes::render_scene(scenes::load_scene(source_dir() / "scenes/lpbench_quads16.json"), opt);
    expect_parity("quads16", r.target, ref.pixels, 200000);  // 95% x 95% of 640x360 is 207,936 px
}

// The README's "Quads K", computed here on its own: quad k at z = 0.1k with hh = 0.95 (D + 0.1k)
// tan(fov/2), hw = hh W/H, corners (1,-1), (-1,-1), (-1,1), (1,1), normals normalize(0.5x, 0.5y, -1),
// triangles (0,1,2), (0,2,3); back to front draws quad K-1 first.
void expect_readme_quads(const Mesh& m, int K, double D, double fov_degrees, double aspect, bool b2f) {
    ASSERT_EQ(m.positions.size(), std::size_t(4 * K));
    ASSERT_EQ(m.normals.size(), std::size_t(4 * K));
    const double t = std::tan(fov_degrees * std::numbers::pi / 180 / 2);
    const int corners[4][2] = {{1, -1}, {-1, -1}, {-1, 1}, {1, 1}};
    for (int k = 0; k < K; ++k)
        for (int c = 0; c < 4; ++c) {
            const double hh = 0.95 * (D + 0.1 * k) * t, hw = hh * aspect, x = corners[c][0],
                         y = corners[c][1];
            const double len = std::sqrt(0.25 * x * x + 0.25 * y * y + 1);
            const float3 p = m.positions[std::size_t(4 * k + c)], n = m.normals[std::size_t(4 * k + c)];
            EXPECT_FLOAT_EQ(p.x, float(x * hw)) << "quad " << k << " corner " << c;
            EXPECT_FLOAT_EQ(p.y, float(y * hh)) << "quad " << k << " corner " << c;
            EXPECT_FLOAT_EQ(p.z, float(0.1 * k)) << "quad " << k << " corner " << c;
            EXPECT_FLOAT_EQ(n.x, float(0.5 * x / len));
            EXPECT_FLOAT_EQ(n.y, float(0.5 * y / len));
            EXPECT_FLOAT_EQ(n.z, float(-1 / len));
        }
    const auto* indices = std::get_if<std::vector<std::uint32_t>>(&m.indices);
    ASSERT_NE(indices, nullptr);
    ASSERT_EQ(indices->size(), std::size_t(6 * K));
    for (int n = 0; n < K; ++n) {
        const std::uint32_t b = std::uint32_t(4 * (b2f ? K - 1 - n : n));
        const std::vector<std::uint32_t> two(indices->begin() + 6 * n, indices->begin() + 6 * n + 6);
        EXPECT_EQ(two, (std::vector<std::uint32_t>{b, b + 1, b + 2, b, b + 2, b + 3})) << "draw " << n;
    }
}

TEST(LpbenchQuads, VerticesFollowTheAnchorsFormula) {
    const scenes::Scene scene = scenes::load_scene(source_dir() / "scenes/lpbench_quads16.json");
    ASSERT_EQ(scene.objects.size(), 1u);
    const scenes::Object& quads = scene.objects[0];
    EXPECT_EQ(quads.world, hlsl::double4x4(1.0));
    expect_readme_quads(*quads.mesh, 16, 4, 60, 1920.0 / 1080, true);
    // Made again for the aspect rendered: --size 640x480 gets lpbench's --size 640x480 quads.
    expect_readme_quads(*scenes::mesh_for(quads, 640.0 / 480), 16, 4, 60, 640.0 / 480, true);
    EXPECT_EQ(scenes::mesh_for(quads, 1920.0 / 1080), quads.mesh);  // the scene's aspect: the same mesh
    // Every parameter, front to back.
    const scenes::Scene f2b = scenes::parse_scene(
        R"({ "image": { "width": 300, "height": 200 }, "objects": [ { "mesh": { "type": "quads", "layers": 3,
             "order": "f2b", "distance": 2.5, "fov_y_degrees": 45 } } ] })",
        "f2b.json");
    expect_readme_quads(*f2b.objects[0].mesh, 3, 2.5, 45, 1.5, false);
}

// Every layer covers the centred 95% x 95% of the image it is drawn into, whatever its aspect.
TEST(LpbenchQuads, FollowTheRenderedAspect) {
    const scenes::Scene scene = scenes::load_scene(source_dir() / "scenes/lpbench_quads16.json");
    for (const auto& [w, h] : {std::pair{400, 100}, {100, 400}, {640, 480}, {1920, 1080}}) {
        scenes::RenderOptions opt;
        opt.width = w, opt.height = h, opt.threads = 2;
        const scenes::RenderResult r = scenes::render_scene(scene, opt);
        int x0 = w, x1 = -1, y0 = h, y1 = -1;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                if (r.target.color_u8()[(std::size_t(y) * w + x) * 4] > 0)
                    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
        EXPECT_NEAR(x1 - x0 + 1, 0.95 * w, 1.0) << w << "x" << h;
        EXPECT_NEAR(y1 - y0 + 1, 0.95 * h, 1.0) << w << "x" << h;
        EXPECT_NEAR(x0 + x1 + 1, w, 1.0) << w << "x" << h << ": centred";
        EXPECT_NEAR(y0 + y1 + 1, h, 1.0) << w << "x" << h << ": centred";
        EXPECT_EQ(r.stats.triangles_in, 32u);
    }
}

}  // namespace
}  // namespace softvs::test
