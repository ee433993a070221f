// The testing kit (softvs/testing.hpp) itself: each assertion passes when it should and fails, with
// the files and the message it promises, when it should not.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include <softvs/testing.hpp>

#include "test_util.hpp"
#include "user_programs.hpp"

namespace softvs::test {
namespace {

namespace fs = std::filesystem;
using softvs::testing::Flip;
using softvs::testing::Region;

// Two spheres, the second the first mirrored in x (scale -1) and placed symmetrically, under a
// light travelling along the view axis: the right half of the image is the left half mirrored.
Scene twins() {
    return scenes::parse_scene(R"({
  "image": {"width": 64, "height": 32},
  "camera": {"eye": [0, 0, -6], "target": [0, 0, 0], "handedness": "right", "fov_y_degrees": 40},
  "light": {"direction": [0, 0, 1]},
  "objects": [
    {"mesh": {"type": "uv_sphere", "segments": [24, 12]}, "transform": {"scale": [0.8, 1, 1], "translate": [-1.2, 0, 0]}},
    {"mesh": {"type": "uv_sphere", "segments": [24, 12]}, "transform": {"scale": [-0.8, 1, 1], "translate": [1.2, 0, 0]}}
  ]
})",
                               "twins.json");
}

Image twins_image() {
    RenderOptions o;
    o.threads = 2;
    return render(twins(), o);
}

fs::path fresh_dir(const std::string& name) {
    const fs::path d = output_dir() / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

struct Environment {  // sets a variable for one test
    std::string name;
    Environment(std::string n, const std::string& value) : name(std::move(n)) {
        ::setenv(name.c_str(), value.c_str(), 1);
    }
    ~Environment() { ::unsetenv(name.c_str()); }
};

TEST(TestingKit, ImageNearPassesOnItsOwnGoldenAndFailsOnAnother) {
    const fs::path dir = fresh_dir("kit_golden");
    const Environment out("SOFTVS_TEST_OUTPUT", (dir / "out").string());
    const Image image = twins_image();
    save(image, dir / "twins.png");
    EXPECT_IMAGE_NEAR(image, dir / "twins.png", 0.0);

    RenderOptions o;
    o.program = "half_lambert";
    const Image other = render(twins(), o);
    EXPECT_NONFATAL_FAILURE(EXPECT_IMAGE_NEAR(other, dir / "twins.png", 1.0 / 255), "worst pixels");
    EXPECT_TRUE(fs::exists(dir / "out/twins.actual.png"));
    EXPECT_TRUE(fs::exists(dir / "out/twins.expected.png"));
    EXPECT_TRUE(fs::exists(dir / "out/twins.difference.png"));
    const softvs::testing::ImageComparison c =
        softvs::testing::compare_with_golden(other, dir / "twins.png", 1.0 / 255);
    EXPECT_FALSE(c.passed);
    ASSERT_FALSE(c.worst.empty());
    EXPECT_GE(c.worst.front().difference, c.worst.back().difference);
    EXPECT_GT(c.max_difference, 1.0 / 255);
}

TEST(TestingKit, AMissingGoldenFailsAndUpdatingWritesIt) {
    const fs::path dir = fresh_dir("kit_update");
    const Environment out("SOFTVS_TEST_OUTPUT", (dir / "out").string());
    const Image image = twins_image();
    EXPECT_NONFATAL_FAILURE(EXPECT_IMAGE_NEAR(image, dir / "new.png", 0.0), "does not exist");
    EXPECT_TRUE(fs::exists(dir / "out/new.actual.png"));
    {
        const Environment update("SOFTVS_UPDATE_GOLDEN", "1");
        EXPECT_IMAGE_NEAR(image, dir / "new.png", 0.0);
    }
    ASSERT_TRUE(fs::exists(dir / "new.png"));
    EXPECT_IMAGE_NEAR(image, dir / "new.png", 0.0);
}

TEST(TestingKit, PixelNear) {
    const Image image = twins_image();
    EXPECT_PIXEL_NEAR(image, 0, 0, hlsl::float4(0, 0, 0, 1), 0.0);  // the scene's background
    EXPECT_NONFATAL_FAILURE(EXPECT_PIXEL_NEAR(image, 0, 0, hlsl::float4(1, 0, 0, 1), 0.5),
                            "expected (1, 0, 0, 1)");
    EXPECT_NONFATAL_FAILURE(EXPECT_PIXEL_NEAR(image, 64, 0, hlsl::float4(0), 1.0), "outside");
}

// The lesson's mirror rule (the cull winding flips with det(World) < 0) makes a mirrored twin look
// like its twin; drawing it with the unflipped winding would show its inside.
TEST(TestingKit, TheMirroredTwinIsLitLikeItsTwin) {
    const Image image = twins_image();
    const Region left{0, 0, 32, 32}, right{32, 0, 32, 32};
    EXPECT_REGIONS_NEAR(image, left, right, Flip::horizontal, 2.0 / 255);
    EXPECT_NONFATAL_FAILURE(EXPECT_REGIONS_NEAR(image, left, right, Flip::vertical, 2.0 / 255), "differ");
}

// What a suite of lighting tests is: the same user program rendered in-process again and again
// (256x256, on 1 to 4 threads), each render against the one reviewed golden, exactly. The suite's
// wall time is the figure README.md quotes for a test render.
class HundredRenders : public ::testing::TestWithParam<int> {
  protected:
    static void SetUpTestSuite() {
        scene_ = new Scene(load_scene(source_dir() / "scenes/lpbench_sphere.json"));
        give_blinn_phong_globals(scene_->globals);
        scene_->objects[0].material.diffuse = {0.7, 0.45, 0.25};
    }
    static void TearDownTestSuite() { delete scene_; }
    static Scene* scene_;
};
Scene* HundredRenders::scene_ = nullptr;

TEST_P(HundredRenders, EqualsTheGolden) {
    RenderOptions o;
    o.width = o.height = 256;
    o.threads = unsigned(1 + GetParam() % 4);
    EXPECT_IMAGE_NEAR(render(*scene_, BlinnPhong{}, o), source_dir() / "tests/golden/blinn_phong_256.png",
                      0.0);
}
INSTANTIATE_TEST_SUITE_P(Suite, HundredRenders, ::testing::Range(0, 100),
                         [](const ::testing::TestParamInfo<int>& i) {
                             return "render_" + std::to_string(i.param);
                         });

}  // namespace
}  // namespace softvs::test
