// Tests of blinn_phong.hpp, written against the installed softvs only (softvs::testing, and
// softvs::oiio to read images back with OpenImageIO): where its highlight is, that its images do not
// depend on the thread count, a golden image, a mirrored twin, a float EXR saved and read back, and
// the same scene file through a softvs command line with the program in it (softvs_add_cli).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <OpenImageIO/imagebufalgo.h>
#include <softvs/oiio.hpp>
#include <softvs/testing.hpp>

namespace lighting {
namespace {

namespace fs = std::filesystem;
using namespace softvs::hlsl;
using softvs::Image;
using softvs::RenderOptions;
using softvs::Scene;
using softvs::testing::Flip;
using softvs::testing::Region;

const fs::path kScenes = LIGHTING_SCENES_DIR;
const fs::path kGolden = LIGHTING_GOLDEN_DIR;
const fs::path kOutput = LIGHTING_OUTPUT_DIR;

Scene load(const char* scene_file) { return softvs::load_scene(kScenes / scene_file); }

// ---- the highlight, analytically ------------------------------------------------------------------

// A float3 user global as the scene file gives it.
double3 scene_float3(const Scene& scene, const char* name) {
    const softvs::GlobalValue* v = scene.globals.find(name);
    if (!v || v->numbers.size() != 3) throw std::invalid_argument(std::string("no float3 ") + name);
    return {v->numbers[0], v->numbers[1], v->numbers[2]};
}

// The point of the plane y = 0 that mirrors `light` into `eye`, where N = H and N.H = 1: the ray from
// the eye to the light's mirror image below the plane crosses the plane there.
double3 mirror_point(const double3& eye, const double3& light) {
    const double3 light_image(light.x, -light.y, light.z);
    const double t = eye.y / (eye.y - light_image.y);
    return eye + (light_image - eye) * t;
}

// Where world point p lands in the image, in pixels (x right, y down; pixel (i, j) covers
// [i, i + 1) x [j, j + 1), its centre at +0.5), through the view and projection the render uses.
glm::dvec2 to_pixels(const Scene& scene, const double3& p) {
    const double aspect = double(scene.width) / scene.height;
    const softvs::scenes::Camera camera = softvs::scenes::choose_camera(scene, "", aspect);
    const softvs::ObjectState state =
        softvs::scenes::object_state(scene, camera, scene.objects[0], scene.width, scene.height);
    const double4 clip = mul(mul(double4(p, 1), state.view), state.proj);
    const glm::dvec2 ndc = glm::dvec2(clip) / clip.w;
    return {(ndc.x + 1) / 2 * scene.width, (1 - ndc.y) / 2 * scene.height};
}

// The pixel with the largest r + g + b, and the first such pixel in reading order on a tie.
std::pair<int, int> brightest_pixel(const Image& image) {
    std::pair<int, int> best{-1, -1};
    float best_sum = -1;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            const float4 c = image.pixel(x, y);
            if (c.r + c.g + c.b > best_sum) best_sum = c.r + c.g + c.b, best = {x, y};
        }
    return best;
}

// The plane is black: the only light in the image is the highlight. Shaded per pixel, the program
// runs at every pixel centre on the interpolated position and normal, so the highlight's peak is
// where the analysis puts it, to the pixel. (Per vertex it would move to the vertex nearest the
// peak, up to a triangle away.) The image is float so that 8-bit rounding leaves no tie at the top.
TEST(BlinnPhong, TheHighlightPeaksWhereThePlaneMirrorsTheLightIntoTheEye) {
    const Scene scene = load("highlight_plane.json");
    const double3 peak = mirror_point(scene.cameras.at(0).eye, scene_float3(scene, "g_LightPos"));
    const glm::dvec2 at = to_pixels(scene, peak);
    // The scene places the peak near its pixel's centre, so that no other pixel's centre comes close.
    ASSERT_LT(glm::length(at - (glm::floor(at) + 0.5)), 0.25) << "peak at pixel " << at.x << ", " << at.y;

    RenderOptions options;
    options.format = softvs::ColorFormat::rgba32f;
    options.quality.shading = softvs::Shading::per_pixel;
    const Image image = softvs::render(scene, options);
    EXPECT_EQ(brightest_pixel(image), std::pair(int(std::floor(at.x)), int(std::floor(at.y))));
}

// ---- images --------------------------------------------------------------------------------------

// How many bytes two images differ in (all of them when their sizes differ).
std::size_t differing_bytes(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) {
    if (a.size() != b.size()) return std::max(a.size(), b.size());
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
    return n;
}

RenderOptions with_threads(unsigned threads) {
    RenderOptions options;
    options.threads = threads;
    return options;
}

TEST(BlinnPhong, TheImageIsTheSameForOneAndEightThreads) {
    const Scene scene = load("blinn_phong_sphere.json");
    const Image one = softvs::render(scene, with_threads(1));
    const Image eight = softvs::render(scene, with_threads(8));
    EXPECT_EQ(differing_bytes(one.rgba8_pixels(), eight.rgba8_pixels()), 0u);
}

// Tolerance 1/255, one 8-bit step: the golden is the reviewed look of the sphere, and an image that
// rounds one channel the other way (std::pow's last bit in another C library) still looks the same.
TEST(BlinnPhong, TheSphereMatchesItsGolden) {
    const Image image = softvs::render(load("blinn_phong_sphere.json"));
    EXPECT_IMAGE_NEAR(image, kGolden / "blinn_phong_sphere.png", 1.0 / 255);
}

// The right sphere is the left one mirrored (det(World) < 0), and the eye and the light are on the
// mirror plane: it must be lit like its twin, which needs g_WIT to keep its normals outward and the
// cull winding to flip. The halves are equal to the byte here; the tolerance, 2/255, allows for a
// vertex that snaps to the 1/256-pixel grid the other way than its mirror image (x and width - x do
// not round alike), which moves the interpolated colours nearby by a step or two.
TEST(BlinnPhong, TheMirroredTwinIsLitLikeItsTwin) {
    const Image image = softvs::render(load("mirrored_twins.json"));
    const Region left{0, 0, image.width() / 2, image.height()};
    const Region right{image.width() / 2, 0, image.width() / 2, image.height()};
    EXPECT_REGIONS_NEAR(image, left, right, Flip::horizontal, 2.0 / 255);
}

// An EXR goes through softvs's OpenImageIO module, which this program finds in the installed prefix
// (the package gives it a RUNPATH there); OpenImageIO reads back the floats softvs::image_buf holds.
TEST(BlinnPhong, SavesAFloatExrThroughTheModule) {
    RenderOptions options;
    options.format = softvs::ColorFormat::rgba32f;
    const Image image = softvs::render(load("blinn_phong_sphere.json"), options);
    const fs::path file = kOutput / "blinn_phong_sphere.exr";
    fs::remove(file);
    softvs::save(image, file);
    OIIO::ImageBuf read(file.string());
    ASSERT_TRUE(read.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << read.geterror();
    const OIIO::ImageBuf expected = softvs::image_buf(image);
    const OIIO::ImageBufAlgo::CompareResults r = OIIO::ImageBufAlgo::compare(read, expected, 0.0f, 0.0f);
    EXPECT_EQ(r.nfail, 0u) << "largest difference " << r.maxerror;
}

// ---- the command line with the program in it -------------------------------------------------------

struct CliRun {
    int exit_code = -1;
    std::string output;  // stdout
};

// Runs the lighting-softvs command line (softvs_add_cli) with `arguments`.
CliRun run_cli(const std::string& arguments) {
    const std::string command = std::string("'") + LIGHTING_CLI + "' " + arguments;
    CliRun run;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) return run;
    char buffer[4096];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) run.output.append(buffer, n);
    const int status = ::pclose(pipe);
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return run;
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// One program's entry in `softvs programs`: its "name — summary" line and the indented lines under it.
std::string program_entry(const std::string& listing, const std::string& name) {
    const std::size_t begin = listing.find(name + " — ");
    if (begin == std::string::npos || (begin > 0 && listing[begin - 1] != '\n')) return "";
    std::size_t end = listing.find('\n', begin);
    while (end != std::string::npos && listing.compare(end + 1, 2, "  ") == 0)
        end = listing.find('\n', end + 1);
    return listing.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

TEST(LightingCli, ListsBlinnPhongWithItsUserGlobals) {
    const CliRun run = run_cli("programs");
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const std::string entry = program_entry(run.output, "blinn_phong");
    for (const char* global : {"float3 g_LightPos", "float4 g_SpecularColor", "float g_SpecularPower"})
        EXPECT_NE(entry.find(global), std::string::npos) << global << " is missing from:\n" << run.output;
}

// An image file as 8-bit RGBA, top row first, as Image::rgba8_pixels holds it.
std::vector<std::uint8_t> read_rgba8(const fs::path& file) {
    OIIO::ImageBuf buf(file.string());
    if (!buf.read(0, 0, true, OIIO::TypeDesc::UINT8)) return {};
    const OIIO::ImageSpec& spec = buf.spec();
    std::vector<std::uint8_t> pixels(std::size_t(spec.width) * spec.height * 4);
    buf.get_pixels(OIIO::ROI(0, spec.width, 0, spec.height, 0, 1, 0, 4), OIIO::TypeDesc::UINT8,
                   pixels.data());
    return pixels;
}

TEST(LightingCli, RendersTheSceneFileAsTheLibraryDoes) {
    const fs::path scene_file = kScenes / "blinn_phong_sphere.json";
    const fs::path out = kOutput / "cli_blinn_phong_sphere.png";
    fs::remove(out);
    const CliRun run = run_cli("render " + quoted(scene_file) + " -o " + quoted(out) + " --quiet");
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const Image in_process = softvs::render(softvs::load_scene(scene_file));
    EXPECT_EQ(differing_bytes(read_rgba8(out), in_process.rgba8_pixels()), 0u);
}

}  // namespace
}  // namespace lighting
