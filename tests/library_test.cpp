// The public API as a user meets it: their own program in their own file, rendered in-process, with
// user globals from C++ and from the scene file; and every combination of knobs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include <softvs/oiio.hpp>
#include <softvs/softvs.hpp>

#include "rasterizer/texture.hpp"
#include "test_util.hpp"
#include "tools/image_io.hpp"
#include "user_programs.hpp"

namespace softvs::test {
namespace {

using namespace softvs::hlsl;

SOFTVS_REGISTER_PROGRAM(BlinnPhong);

// A program whose colour is picked from an array global by an integer global.
struct Palette {
    static constexpr const char* name = "palette";
    struct In {
        float4 POSITION;
    };
    struct Globals {
        float4x4 g_WVP;
        float4 g_Colors[3];
        int g_Index;
    };
    struct Out {
        float4 SV_Position;
        float4 COLOR0;
    };
    Out operator()(const In& in, const Globals& g) const {
        return {mul(in.POSITION, g.g_WVP), g.g_Colors[g.g_Index]};
    }
};

Scene sphere() { return load_scene(source_dir() / "scenes/lpbench_sphere.json"); }

RenderOptions small(unsigned threads = 2) {
    RenderOptions o;
    o.width = 64, o.height = 48, o.threads = threads;
    return o;
}

bool same_bytes(const Image& a, const Image& b) {
    return a.width() == b.width() && a.height() == b.height() &&
           std::equal(a.rgba8_pixels().begin(), a.rgba8_pixels().end(), b.rgba8_pixels().begin()) &&
           std::equal(a.float_pixels().begin(), a.float_pixels().end(), b.float_pixels().begin());
}

TEST(Library, UserProgramRendersInProcessWithGlobalsFromCpp) {
    Scene s = sphere();
    give_blinn_phong_globals(s.globals);
    const Image image = render(s, BlinnPhong{}, small());
    ASSERT_EQ(image.width(), 64);
    int lit = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) lit += image.pixel(x, y).r > 0.1f;
    EXPECT_GT(lit, 40) << "the sphere is drawn and lit";
    EXPECT_EQ(image.pixel(0, 0), hlsl::float4(0, 0, 0, 1)) << "the background";
    // The same bytes for any thread count.
    EXPECT_TRUE(same_bytes(image, render(s, BlinnPhong{}, small(1))));
    EXPECT_TRUE(same_bytes(image, render(s, BlinnPhong{}, small(7))));
}

TEST(Library, PerObjectValuesComeBeforeTheScenes) {
    Scene s = sphere();
    give_blinn_phong_globals(s.globals);
    s.globals.set("g_SpecularColor", float4(0, 0, 0, 1));
    const Image matte = render(s, BlinnPhong{}, small());
    s.objects[0].globals.set("g_SpecularColor", float4(1, 1, 1, 1));
    const Image shiny = render(s, BlinnPhong{}, small());
    float matte_max = 0, shiny_max = 0;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x)
            matte_max = std::max(matte_max, matte.pixel(x, y).b),
            shiny_max = std::max(shiny_max, shiny.pixel(x, y).b);
    EXPECT_GT(shiny_max, matte_max) << "the object's specular colour replaces the scene's";
}

TEST(Library, AMissingUserGlobalIsAnErrorThatNamesIt) {
    Scene s = sphere();
    s.globals.set("g_LightPos", float3(1, 1, 1));
    s.globals.set("g_SpecularColor", float4(1));
    try {
        render(s, BlinnPhong{}, small());
        FAIL() << "rendered with g_SpecularPower unset";
    } catch (const GlobalsError& e) {
        EXPECT_NE(std::string(e.what()).find("float g_SpecularPower"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("blinn_phong"), std::string::npos) << e.what();
    }
}

TEST(Library, AGlobalOfTheWrongShapeIsRefused) {
    Scene s = sphere();
    give_blinn_phong_globals(s.globals);
    s.globals.set("g_LightPos", float4(1, 2, 3, 1));
    try {
        render(s, BlinnPhong{}, small());
        FAIL() << "a float4 was taken for a float3";
    } catch (const GlobalsError& e) {
        EXPECT_NE(std::string(e.what()).find(
                      "declares float3 g_LightPos (an array of 3 numbers), got an array of 4"),
                  std::string::npos)
            << e.what();
    }
}

TEST(Library, AGlobalNoProgramReadsIsRefused) {
    Scene s = sphere();
    give_blinn_phong_globals(s.globals);
    s.globals.set("g_SpecularPowr", 8.0f);
    EXPECT_THROW(render(s, BlinnPhong{}, small()), GlobalsError);
    Scene t = sphere();
    give_blinn_phong_globals(t.objects[0].globals);
    EXPECT_NO_THROW(render(t, BlinnPhong{}, small()));
    EXPECT_THROW(render(t, small()), GlobalsError) << "lambert_wit declares none of them";
}

// The scene file's "globals", scene-wide and per object, give the same image as C++.
TEST(Library, SceneFileGlobalsEqualTheSameValuesFromCpp) {
    const std::string text = R"({
  "image": {"width": 64, "height": 48},
  "camera": {"eye": [0, 0, -4], "target": [0, 0, 0], "handedness": "right"},
  "globals": {"g_LightPos": [-3, 3, -5], "g_SpecularColor": [0.6, 0.6, 0.6, 1]},
  "objects": [{"mesh": {"type": "uv_sphere", "segments": [32, 16]}, "program": "blinn_phong",
               "globals": {"g_SpecularPower": 64}}]
})";
    const Scene from_file = scenes::parse_scene(text, "globals.json");
    Scene from_cpp = scenes::parse_scene(R"({
  "image": {"width": 64, "height": 48},
  "camera": {"eye": [0, 0, -4], "target": [0, 0, 0], "handedness": "right"},
  "objects": [{"mesh": {"type": "uv_sphere", "segments": [32, 16]}}]
})",
                                         "plain.json");
    give_blinn_phong_globals(from_cpp.globals);
    const Image a = render(from_file), b = render(from_cpp, BlinnPhong{});
    EXPECT_TRUE(same_bytes(a, b));
}

TEST(Library, SceneFileGlobalErrorsSayFileLineAndColumn) {
    const std::string wrong_shape = R"({
  "globals": {"g_LightPos": [1, 2], "g_SpecularColor": [1, 1, 1, 1], "g_SpecularPower": 8},
  "objects": [{"mesh": {"type": "uv_sphere"}, "program": "blinn_phong"}]
})";
    const Scene s = scenes::parse_scene(wrong_shape, "shape.json");
    try {
        render(s, small());
        FAIL();
    } catch (const GlobalsError& e) {
        EXPECT_NE(std::string(e.what()).find(
                      "shape.json:2:29: globals.g_LightPos: the program blinn_phong declares "
                      "float3 g_LightPos"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_THROW(scenes::parse_scene(R"({"globals": {"g_WVP": 1}, "objects": []})", "known.json"),
                 SceneError);
    EXPECT_THROW(scenes::parse_scene(R"({"globals": {"g_X": [[1, 2], [3]]}, "objects": []})", "ragged.json"),
                 SceneError);
    EXPECT_THROW(scenes::parse_scene(R"({"globals": {"g_X": "red"}, "objects": []})", "text.json"),
                 SceneError);
}

TEST(Library, ArrayAndIntegerGlobals) {
    const Scene s = scenes::parse_scene(R"({
  "image": {"width": 16, "height": 16},
  "camera": {"eye": [0, 0, -4], "target": [0, 0, 0], "handedness": "right"},
  "globals": {"g_Colors": [[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1]], "g_Index": 1},
  "objects": [{"mesh": {"type": "uv_sphere"}}]
})",
                                        "palette.json");
    const Image image = render(s, Palette{});
    EXPECT_EQ(image.pixel(8, 8), hlsl::float4(0, 1, 0, 1));
}

TEST(Library, SavesAndViewsAsAnImageBuf) {
    Scene s = sphere();
    give_blinn_phong_globals(s.globals);
    const Image image = render(s, BlinnPhong{}, small());
    const auto file = output_dir() / "library_blinn_phong.png";
    save(image, file);
    const ImageFile back = read_image(file);
    ASSERT_EQ(back.width, 64);
    const std::size_t blue = (24 * 64 + 32) * 4 + 2;
    EXPECT_EQ(to_unorm8(back.pixels[blue]), image.rgba8_pixels()[blue]);
    const OIIO::ImageBuf buf = image_buf(image);
    float px[4];
    buf.getpixel(32, 24, px, 4);
    EXPECT_EQ(to_unorm8(px[2]), image.rgba8_pixels()[blue]);
}

// ---- every combination of knobs ------------------------------------------------------------------
struct Knob {
    const char* name;
    std::vector<std::function<void(RenderOptions&)>> values;  // the non-default values
};
std::vector<Knob> knobs() {
    auto q = [](auto f) { return [f](RenderOptions& o) { f(o.quality); }; };
    return {
        {"arithmetic", {q([](Quality& k) { k.arithmetic = Arithmetic::float64; }), q([](Quality& k) {
                            k.arithmetic = Arithmetic::fast_rsqrt;
                        })}},
        {"shading", {q([](Quality& k) { k.shading = Shading::per_pixel; })}},
        {"subpixel", {q([](Quality& k) { k.raster.subpixel_bits = 4; }), q([](Quality& k) {
                          k.raster.subpixel_bits = 16;
                      })}},
        {"edges", {q([](Quality& k) { k.raster.float_edges = true; })}},
        {"interpolation", {q([](Quality& k) { k.raster.affine = true; })}},
        {"normal_matrix",
         {q([](Quality& k) { k.normal_matrix = NormalMatrix::inverse_transpose_float; }),
          q([](Quality& k) { k.normal_matrix = NormalMatrix::cofactor_sign; }),
          q([](Quality& k) { k.normal_matrix = NormalMatrix::world; })}},
        {"samples", {q([](Quality& k) { k.samples = 4; }), q([](Quality& k) {
                         k.samples = 4, k.pattern = scenes::SamplePattern::rotated;
                     })}},
        {"depth", {q([](Quality& k) { k.reversed_z = true; })}},
        {"srgb", {q([](Quality& k) { k.srgb = true; })}},
        {"program", {[](RenderOptions& o) { o.program = "half_lambert"; }}},
    };
}

// A combination renders, is the same for 1 and 3 threads, and its 8-bit image is its float image
// rounded (the colour buffer's format is independent of every other knob), encoded to sRGB first
// with the sRGB knob.
void expect_renders(const Scene& scene, RenderOptions o, const std::string& what) {
    o.width = 40, o.height = 30;
    o.format = ColorFormat::rgba32f, o.threads = 1;
    const RenderTarget f = scenes::render_scene(scene, o).target;
    o.threads = 3;
    const RenderTarget f3 = scenes::render_scene(scene, o).target;
    o.format = ColorFormat::rgba8;
    const RenderTarget u = scenes::render_scene(scene, o).target;
    ASSERT_EQ(f.color_f32(), f3.color_f32()) << what;
    int lit = 0;
    for (std::size_t i = 0; i < f.color_f32().size(); ++i) {
        ASSERT_FALSE(std::isnan(f.color_f32()[i])) << what;
        const float c = f.color_f32()[i];
        const float stored = o.quality.srgb && i % 4 != 3 ? linear_to_srgb(hlsl::saturate(c)) : c;
        ASSERT_EQ(u.color_u8()[i], to_unorm8(stored)) << what << " at float " << i;
        lit += f.color_f32()[i] > 0.05f;
    }
    EXPECT_GT(lit, 100) << what;
}

TEST(Knobs, EveryPairOfKnobsRenders) {
    Scene coloured = sphere();
    auto mesh = std::make_shared<Mesh>(*coloured.objects[0].mesh);
    mesh->colors.assign(mesh->vertex_count(), hlsl::float4(1, 0.5f, 0.25f, 1));
    coloured.objects[0].mesh = mesh;
    const std::vector<Knob> all = knobs();
    int pairs = 0;
    for (const Scene* scene : {&coloured})
        for (std::size_t a = 0; a < all.size(); ++a)
            for (std::size_t b = a + 1; b < all.size(); ++b)
                for (std::size_t i = 0; i < all[a].values.size(); ++i)
                    for (std::size_t j = 0; j < all[b].values.size(); ++j) {
                        RenderOptions o;
                        all[a].values[i](o), all[b].values[j](o);
                        expect_renders(*scene, o,
                                       std::string(all[a].name) + "#" + std::to_string(i) + " + " +
                                           all[b].name + "#" + std::to_string(j));
                        ++pairs;
                    }
    EXPECT_GT(pairs, 80);
}

// Where two knobs are independent the pair gives what the one gives alone: on one convex, back-face
// culled object no two fragments compete for a pixel, so the depth knob (forward or reversed-Z)
// cannot change any image, whatever else is set.
TEST(Knobs, ReversedZChangesNoImageOfAConvexObjectWithAnyOtherKnob) {
    const Scene s = sphere();
    for (const Knob& k : knobs()) {
        if (std::string(k.name) == "depth") continue;
        for (std::size_t i = 0; i < k.values.size(); ++i) {
            RenderOptions o;
            o.width = 40, o.height = 30, o.format = ColorFormat::rgba32f;
            k.values[i](o);
            const RenderTarget forward = scenes::render_scene(s, o).target;
            o.quality.reversed_z = true;
            const RenderTarget reversed = scenes::render_scene(s, o).target;
            EXPECT_EQ(forward.color_f32(), reversed.color_f32()) << k.name << "#" << i;
        }
    }
}

TEST(Knobs, RandomFullCombinationsRender) {
    const Scene s = sphere();
    const std::vector<Knob> all = knobs();
    std::mt19937 random(20261216);
    for (int n = 0; n < 12; ++n) {
        RenderOptions o;
        std::string what;
        for (const Knob& k : all) {
            const std::size_t pick = random() % (k.values.size() + 1);  // 0: the default
            if (pick > 0)
                k.values[pick - 1](o), what += std::string(k.name) + "#" + std::to_string(pick - 1) + " ";
        }
        expect_renders(s, o, what);
    }
}

TEST(Library, TheRegisteredUserProgramIsFoundByName) {
    const Program* p = programs::find("blinn_phong");
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(p->user_globals,
              (std::vector<std::string>{"g_LightPos", "g_SpecularColor", "g_SpecularPower"}));
    EXPECT_FALSE(p->any_arithmetic);
    Scene s = sphere();
    give_blinn_phong_globals(s.globals);
    RenderOptions o = small();
    o.quality.arithmetic = Arithmetic::float64;
    EXPECT_THROW(render(s, BlinnPhong{}, o), std::invalid_argument) << "a plain struct has one arithmetic";
}

}  // namespace
}  // namespace softvs::test
