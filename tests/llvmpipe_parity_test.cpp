// llvmpipe_parity_test — softvs against Mesa's llvmpipe on the exactly specified lpbench scene
// (../shared/anchors/llvmpipe/README.md): scenes/lpbench_sphere.json with each lighting program,
// compared with llvmpipe's own float readback (images/sphere_640x480_*.f32.gz).
//
// The comparison follows the anchor's method: softvs renders RGBA8, converted as k/255; a pixel
// "differs" when an RGB channel is off by more than 0.5/255 (f32diff's threshold). Bounds:
//   - interior pixels (the pixel and its 8 neighbours covered in both images) within 1/255;
//   - at most 0.1% of all pixels differ; PSNR over RGB at least 60 dB.
// Two conformant rasterizers (llvmpipe and softpipe) differ by about this much (RESULTS.md).
#include <zlib.h>

#include <cmath>
#include <cstdio>

#include "scenes/render.hpp"
#include "test_util.hpp"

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
        shared_dir() / "anchors/llvmpipe/images" /
        ("sphere_640x480_" + std::string(GetParam().reference) + ".f32.gz");
    if (!std::filesystem::exists(ref_file))
        GTEST_SKIP() << "SKIPPED LOUDLY: " << ref_file
                     << " is missing; set -DSOFTVS_SHARED_DIR to the shared/ folder";
    const std::vector<float> ref = read_f32_gz(ref_file);
    constexpr int W = 640, H = 480;
    ASSERT_EQ(ref.size(), std::size_t(W) * H * 4) << ref_file;

    scenes::RenderOptions opt;
    opt.program = GetParam().program;
    const scenes::RenderResult r =
        scenes::render_scene(scenes::load_scene(source_dir() / "scenes/lpbench_sphere.json"), opt);
    ASSERT_EQ(r.target.width(), W);
    ASSERT_EQ(r.target.height(), H);

    auto ours = [&](int x, int y, int c) {
        return r.target.color_u8()[(std::size_t(y) * W + x) * 4 + c] / 255.0;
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
        "%.2f/255, "
        "PSNR %.1f dB\n",
        GetParam().program, differing, W * H, 100 * fraction, max_all * 255, interior, max_interior * 255,
        psnr);
    RecordProperty("differing_pixels", int(differing));
    EXPECT_GT(interior, 20000);
    EXPECT_LE(max_interior, 1.0 / 255 + 1e-6);
    EXPECT_LE(fraction, 0.001);
    EXPECT_GE(psnr, 60.0);
}

INSTANTIATE_TEST_SUITE_P(Lighting, LlvmpipeParity,
                         ::testing::Values(Case{"lambert_world", "wrong"}, Case{"lambert_wit", "wit"},
                                           Case{"half_lambert", "halflambert"}),
                         [](const ::testing::TestParamInfo<Case>& p) { return test_name(p.param.program); });

}  // namespace
}  // namespace softvs::test
