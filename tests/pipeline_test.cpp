// pipeline_test — the pipeline as a whole: bit-identical output for any thread count, depth test,
// culling and the mirror flip, index formats, once-per-vertex shading, statistics, input checks,
// and the float environment of the workers.
#include <xmmintrin.h>

#include <array>
#include <limits>
#include <numbers>

#include "scenes/procedural.hpp"
#include "scenes/render.hpp"
#include "test_util.hpp"
#include "vertex_programs/lambert_wit.hpp"
#include "vertex_programs/registry.hpp"

namespace softvs::test {
namespace {

// A scene with everything at once: several objects and programs, a mirrored one, one crossing the
// near plane (clipped), one partly off screen, overlapping in depth.
const char* kBusyScene = R"({
  "image": {"width": 203, "height": 157, "background": [0.1, 0.2, 0.3, 1]},
  "camera": {"eye": [0, 0.5, -3], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_degrees": 70, "near": 0.5, "far": 20},
  "light": {"direction": [-1, -1, 1], "diffuse": [1, 1, 1], "ambient": [0.2, 0.2, 0.2]},
  "objects": [
    {"mesh": {"type": "uv_sphere", "segments": [40, 20]}, "program": "lambert_wit",
     "transform": {"scale": [1, 0.4, 2], "rotate": {"axis": [1, 1, 0], "degrees": 30}}},
    {"mesh": {"type": "torus", "segments": [48, 24]}, "program": "half_lambert",
     "transform": {"scale": [-1, 1, 1], "translate": [1.2, 0.3, 0.5]}},
    {"mesh": {"type": "cube"}, "program": "normals", "transform": {"scale": [2, 2, 2], "translate": [-0.8, -0.5, -2.6]}},
    {"mesh": {"type": "plane", "segments": 8}, "program": "lambert_world",
     "transform": {"scale": [10, 1, 10], "translate": [0, -1, 0]}},
    {"mesh": {"type": "uv_sphere", "segments": [16, 8]}, "program": "ambient_emissive",
     "transform": {"translate": [3, 1.5, 1]}}
  ]
})";

std::uint64_t render_hash(const scenes::Scene& scene, unsigned threads, ColorFormat format,
                          PipelineStats* stats = nullptr) {
    scenes::RenderOptions opt;
    opt.threads = threads;
    opt.format = format;
    const scenes::RenderResult r = scenes::render_scene(scene, opt);
    if (stats) *stats = r.stats;
    return image_hash(r.target);
}

// Every pixel has one owner thread that replays its triangles in submission order: the bytes of
// colour and depth must not depend on the number of threads.
TEST(Determinism, ImageIsBitIdenticalForThreads1_2_3_8) {
    const scenes::Scene busy = scenes::parse_scene(kBusyScene, "busy");
    const scenes::Scene sphere = scenes::load_scene(source_dir() / "scenes/lpbench_sphere.json");
    for (const scenes::Scene* scene : {&busy, &sphere})
        for (ColorFormat format : {ColorFormat::rgba8, ColorFormat::rgba32f}) {
            PipelineStats one;
            const std::uint64_t reference = render_hash(*scene, 1, format, &one);
            for (unsigned threads : {2u, 3u, 8u}) {
                PipelineStats st;
                EXPECT_EQ(render_hash(*scene, threads, format, &st), reference)
                    << scene->source << " threads " << threads;
                EXPECT_EQ(st.fragments_written, one.fragments_written);
            }
            // ...and from run to run.
            EXPECT_EQ(render_hash(*scene, 2, format), reference);
        }
}

// A frame drawn again into the same target, reusing the frame's buffers, gives the same bytes and
// the same statistics.
TEST(Determinism, RepeatedFramesReuseBuffersAndMatch) {
    const scenes::Scene busy = scenes::parse_scene(kBusyScene, "busy");
    scenes::RenderOptions one, three;
    one.threads = three.threads = 2;
    three.repeat = 3;
    const scenes::RenderResult a = scenes::render_scene(busy, one), b = scenes::render_scene(busy, three);
    EXPECT_EQ(b.frame_ms.size(), 3u);
    EXPECT_EQ(image_hash(a.target), image_hash(b.target));
    EXPECT_EQ(a.stats.fragments_written, b.stats.fragments_written);
    EXPECT_EQ(a.stats.triangles_drawn, b.stats.triangles_drawn);
}

TEST(Determinism, BusySceneExercisesClippingAndCulling) {
    const scenes::Scene busy = scenes::parse_scene(kBusyScene, "busy");
    PipelineStats st;
    render_hash(busy, 2, ColorFormat::rgba8, &st);
    EXPECT_GT(st.triangles_clipped, 0u);
    EXPECT_GT(st.triangles_culled, 0u);
    EXPECT_GT(st.triangles_outside, 0u);
    EXPECT_GT(st.fragments_tested, st.fragments_written);  // some fragments lost the depth test
}

// A clip-space quad over the middle of the target, at depth z, of one colour.
void quad(float z, float4 color, Mesh& m) {
    if (!std::holds_alternative<std::vector<std::uint32_t>>(m.indices))
        m.indices = std::vector<std::uint32_t>{};
    const auto base = std::uint32_t(m.positions.size());
    for (auto [x, y] : {std::pair{-0.5f, -0.5f}, {0.5f, -0.5f}, {0.5f, 0.5f}, {-0.5f, 0.5f}}) {
        m.positions.emplace_back(x, y, z);
        m.colors.push_back(color);
    }
    auto& ib = std::get<std::vector<std::uint32_t>>(m.indices);
    ib.insert(ib.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

// Two overlapping quads at different depths: the nearer one wins whatever the order; at equal depth
// LESS keeps the first.
TEST(DepthTest, NearerWinsInEitherOrderAndTiesKeepTheFirst) {
    const float4 red{1, 0, 0, 1}, green{0, 1, 0, 1};
    for (bool near_first : {true, false}) {
        Mesh m;
        m.indices = std::vector<std::uint32_t>{};
        if (near_first)
            quad(0.25f, red, m), quad(0.75f, green, m);
        else
            quad(0.75f, green, m), quad(0.25f, red, m);
        RenderTarget t(16, 16, ColorFormat::rgba32f);
        t.clear({0, 0, 0, 1});
        DrawState s;
        s.cull = CullMode::none;
        draw_clip_space(m, t, s);
        EXPECT_EQ(t.pixel(8, 8), red);
        EXPECT_EQ(t.depth()[8 * 16 + 8], 0.25f);
        EXPECT_EQ(t.pixel(0, 0), float4(0, 0, 0, 1));  // outside both
        EXPECT_EQ(t.depth()[0], 1.0f);                 // cleared to 1
    }
    Mesh tie;
    tie.indices = std::vector<std::uint32_t>{};
    quad(0.5f, green, tie), quad(0.5f, red, tie);
    RenderTarget t(16, 16, ColorFormat::rgba32f);
    t.clear({0, 0, 0, 1});
    DrawState s;
    s.cull = CullMode::none;
    draw_clip_space(tie, t, s);
    EXPECT_EQ(t.pixel(8, 8), green);
}

// Source-over (glTF BLEND): rgb = c a + stored (1 - a), alpha = a + stored (1 - a). Colour
// (1, 0.5, 0, 0.25) over (0, 0, 1, 0.5) is (0.25, 0.125, 0.75, 0.625) exactly in float; an 8-bit
// target reads its stored (0, 0, 255, 128) as q / 255 and rounds once: 63.75, 31.875, 191.25 and
// 255 (0.25 + 128/255 * 0.75) = 159.75 become (64, 32, 191, 160).
TEST(Blend, SourceOverWeighsColourByTheFragmentsAlpha) {
    Mesh m;
    quad(0.5f, {1, 0.5f, 0, 0.25f}, m);
    DrawState s;
    s.cull = CullMode::none, s.blend = Blend::over;
    RenderTarget f(16, 16, ColorFormat::rgba32f), q(16, 16, ColorFormat::rgba8);
    for (RenderTarget* t : {&f, &q}) {
        t->clear({0, 0, 1, 0.5f});
        draw_clip_space(m, *t, s);
    }
    EXPECT_EQ(f.pixel(8, 8), float4(0.25f, 0.125f, 0.75f, 0.625f));
    const std::uint8_t* p = q.color_u8_row(8) + 4 * 8;
    EXPECT_EQ((std::array<int, 4>{p[0], p[1], p[2], p[3]}), (std::array<int, 4>{64, 32, 191, 160}));
    EXPECT_EQ(f.pixel(0, 0), float4(0, 0, 1, 0.5f));  // outside: untouched
}

// The alpha test (glTF MASK) runs before the depth write: a fragment below the cutoff, or with a
// NaN alpha, leaves no depth, so a farther quad drawn after it shows; one at or above the cutoff is
// written opaque, alpha 1, and hides the farther one.
TEST(AlphaTest, DiscardsBelowTheCutoffBeforeTheDepthWrite) {
    const float4 green{0, 1, 0, 1};
    for (float alpha : {0.25f, 0.5f, 0.75f, std::numeric_limits<float>::quiet_NaN()}) {
        Mesh near, far;
        quad(0.25f, {1, 0, 0, alpha}, near);
        quad(0.75f, green, far);
        RenderTarget t(16, 16, ColorFormat::rgba32f);
        t.clear({0, 0, 0, 0});
        DrawState s;
        s.cull = CullMode::none;
        DrawState masked = s;
        masked.alpha_test = true, masked.alpha_cutoff = 0.5f;
        draw_clip_space(near, t, masked);
        draw_clip_space(far, t, s);
        const bool kept = alpha >= 0.5f;
        EXPECT_EQ(t.pixel(8, 8), kept ? float4(1, 0, 0, 1) : green) << alpha;
        EXPECT_EQ(t.depth()[8 * 16 + 8], kept ? 0.25f : 0.75f) << alpha;
    }
}

// D3DCULL_CW culls what the viewer sees clockwise; a mirrored world flips which winding is culled.
TEST(Culling, WindingAsSeenOnScreenAndTheMirrorFlip) {
    // In pixel coordinates (y down), (0,0) -> (16,0) -> (0,16) runs clockwise on screen.
    const Mesh cw = pixel_mesh({{0, 0}, {16, 0}, {0, 16}}, 16, 16);
    const Mesh ccw = pixel_mesh({{0, 0}, {0, 16}, {16, 0}}, 16, 16);
    auto drawn = [](const Mesh& m, CullMode c) {
        RenderTarget t(16, 16, ColorFormat::rgba32f);
        t.clear({0, 0, 0, 0});
        DrawState s = counting_state();
        s.cull = c;
        return draw_clip_space(m, t, s).triangles_drawn;
    };
    EXPECT_EQ(drawn(cw, CullMode::clockwise), 0u);
    EXPECT_EQ(drawn(cw, CullMode::counter_clockwise), 1u);
    EXPECT_EQ(drawn(ccw, CullMode::clockwise), 1u);
    EXPECT_EQ(drawn(ccw, CullMode::counter_clockwise), 0u);
    EXPECT_EQ(drawn(cw, CullMode::none), 1u);

    scenes::Scene scene;
    scenes::Camera camera;  // right-handed by default
    scenes::Object plain, mirror, double_sided;
    mirror.world = scaling(-1, 1, 1);
    double_sided.double_sided = true;
    EXPECT_EQ(scenes::cull_mode(scene, camera, plain), CullMode::clockwise);  // right-handed: CCW is front
    EXPECT_EQ(scenes::cull_mode(scene, camera, mirror), CullMode::counter_clockwise);
    EXPECT_EQ(scenes::cull_mode(scene, camera, double_sided), CullMode::none);
    camera.right_handed = false;
    EXPECT_EQ(scenes::cull_mode(scene, camera, plain), CullMode::counter_clockwise);  // D3D9's default
    scene.cull = scenes::Cull::front;
    EXPECT_EQ(scenes::cull_mode(scene, camera, plain), CullMode::clockwise);
    scene.cull = scenes::Cull::none;
    EXPECT_EQ(scenes::cull_mode(scene, camera, mirror), CullMode::none);
}

// A mirrored sphere keeps its outside faces: the same number of fragments as the plain one, and the
// mirror image of it (x -> -x about a camera on the axis).
TEST(Culling, MirroredObjectShowsItsOutsideFaces) {
    const char* json = R"({"image": {"width": 64, "height": 64},
      "camera": {"eye": [0, 0, -4], "target": [0, 0, 0], "up": [0, 1, 0]},
      "objects": [{"mesh": {"type": "uv_sphere", "segments": [32, 16]}, "program": "normals",
                   "transform": {"scale": [SX, 1, 1]}}]})";
    auto load = [&](const char* sx) {
        std::string text = json;
        text.replace(text.find("SX"), 2, sx);
        return scenes::parse_scene(text, "mirror");
    };
    scenes::RenderOptions opt;
    opt.format = ColorFormat::rgba32f;
    const scenes::RenderResult plain = scenes::render_scene(load("1"), opt),
                               mirror = scenes::render_scene(load("-1"), opt);
    EXPECT_EQ(plain.stats.triangles_culled, mirror.stats.triangles_culled);
    EXPECT_GT(mirror.stats.fragments_written, 400u);
    // The world normal's x flips sign under the mirror, so red becomes 1 - red at the mirrored pixel.
    double worst = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const float4 a = plain.target.pixel(x, y), b = mirror.target.pixel(63 - x, y);
            if (a == float4(0, 0, 0, 1) || b == float4(0, 0, 0, 1)) continue;
            worst = std::max({worst, std::fabs(double(a.r) - (1.0 - b.r)), std::fabs(double(a.g) - b.g),
                              std::fabs(double(a.b) - b.b)});
        }
    EXPECT_LT(worst, 0.1);  // pixel-centre sampling is not mirror-symmetric, the normals are
}

// u16, u32 and no indices draw the same image; every vertex is shaded once however often it is used.
TEST(IndexBuffers, AllFormatsDrawTheSameAndShadeEachVertexOnce) {
    const Mesh sphere = scenes::make_uv_sphere(24, 12);
    const auto& u32 = std::get<std::vector<std::uint32_t>>(sphere.indices);
    Mesh m16 = sphere, flat;
    m16.indices = std::vector<std::uint16_t>(u32.begin(), u32.end());
    for (std::uint32_t i : u32)
        flat.positions.push_back(sphere.positions[i]), flat.normals.push_back(sphere.normals[i]);

    const Program* p = programs::find("lambert_wit");
    ASSERT_NE(p, nullptr);
    ObjectState s;
    s.view = look_at_lh({0, 0, -3}, {0, 0, 0}, {0, 1, 0});
    s.proj = perspective_fov_lh(1.0, 1.0, 0.1, 10);
    DrawState r;
    auto run = [&](const Mesh& m, PipelineStats& st) {
        RenderTarget t(48, 48, ColorFormat::rgba8);
        t.clear({0, 0, 0, 1});
        ThreadPool pool(2);
        st = p->draw(s, m, r, t, pool);
        return image_hash(t);
    };
    PipelineStats a, b, c;
    const std::uint64_t h32 = run(sphere, a), h16 = run(m16, b), hflat = run(flat, c);
    EXPECT_EQ(h32, h16);
    EXPECT_EQ(h32, hflat);
    EXPECT_EQ(a.vertices_shaded, sphere.vertex_count());  // 24 * 13, not 3 per triangle
    EXPECT_EQ(c.vertices_shaded, u32.size());
    EXPECT_EQ(a.triangles_in, u32.size() / 3);
    EXPECT_EQ(a.triangles_in, a.triangles_culled + a.triangles_drawn + a.triangles_outside);
    EXPECT_EQ(a.fragments_written, c.fragments_written);
}

TEST(Validation, BadMeshesAreRejectedBeforeDrawing) {
    Mesh m = pixel_mesh({{0, 0}, {8, 0}, {0, 8}}, 16, 16);
    m.indices = std::vector<std::uint16_t>{0, 1, 3};
    RenderTarget t(16, 16, ColorFormat::rgba32f);
    t.clear({0, 0, 0, 0});
    EXPECT_THROW(draw_clip_space(m, t, counting_state()), std::invalid_argument);
    m.indices = std::vector<std::uint16_t>{0, 1};
    EXPECT_THROW(draw_clip_space(m, t, counting_state()), std::invalid_argument);
    m.indices = std::monostate{};
    m.colors.pop_back();  // a stream shorter than POSITION
    EXPECT_THROW(draw_clip_space(m, t, counting_state()), std::invalid_argument);
    EXPECT_EQ(count_pixels_with(t, 0.0f), 16 * 16);  // nothing was drawn

    Mesh no_normals = scenes::make_cube();
    no_normals.normals.clear();
    ThreadPool pool(1);
    EXPECT_THROW(programs::find("lambert_wit")->draw(ObjectState{}, no_normals, DrawState{}, t, pool),
                 std::invalid_argument);
    EXPECT_NO_THROW(
        programs::find("ambient_emissive")->draw(ObjectState{}, no_normals, DrawState{}, t, pool));
}

// Why: in a mesh with no vertices every index is past the end; setup (and its triage kernel, which
// reads a vertex for each index in range) must refuse the draw without reading any.
TEST(Validation, IndicesIntoAMeshWithoutVerticesAreRejected) {
    Mesh m;  // no streams at all: a program that reads POSITION alone draws it
    std::vector<std::uint32_t> indices;
    for (std::uint32_t k = 0; k < 300; ++k) indices.insert(indices.end(), {k, k + 1, k + 2});
    m.indices = indices;
    RenderTarget t(16, 16, ColorFormat::rgba32f);
    t.clear({0, 0, 0, 0});
    ThreadPool pool(2);
    EXPECT_THROW(programs::find("ambient_emissive")->draw(ObjectState{}, m, DrawState{}, t, pool),
                 std::invalid_argument);
    EXPECT_EQ(count_pixels_with(t, 0.0f), 16 * 16);
}

// Indices are checked in setup's parallel pass: a draw found bad there is dropped whole, counts and
// all, and the frame's other draws are as if it had never been made.
TEST(Validation, ADrawWithABadIndexLeavesTheFrameAsItWas) {
    const programs::LambertWit program;
    const auto globals = make_globals<programs::LambertWit::Globals>(ObjectState{});
    const Mesh good = scenes::make_cube(0.8);
    Mesh bad = good;
    std::get<std::vector<std::uint32_t>>(bad.indices).back() = std::uint32_t(bad.vertex_count());
    DrawState state;
    state.cull = CullMode::none;
    ThreadPool pool(2);
    RenderTarget with_bad(32, 32, ColorFormat::rgba8), without(32, 32, ColorFormat::rgba8);
    Frame a(with_bad, pool), b(without, pool);
    a.clear({0, 0, 0, 1}), b.clear({0, 0, 0, 1});
    a.draw(program, globals, good, state);
    EXPECT_THROW(a.draw(program, globals, bad, state), std::invalid_argument);
    a.draw(program, globals, good, state);
    b.draw(program, globals, good, state);
    b.draw(program, globals, good, state);
    const PipelineStats sa = a.finish(), sb = b.finish();
    EXPECT_EQ(sa.triangles_in, sb.triangles_in);
    EXPECT_EQ(sa.vertices_shaded, sb.vertices_shaded);
    EXPECT_EQ(sa.fragments_written, sb.fragments_written);
    EXPECT_GT(sb.fragments_written, 0u);
    EXPECT_EQ(with_bad.color_u8(), without.color_u8());
}

// Outputs a product that is subnormal in float: 1e-20 * 1e-20 = 1e-40 (below FLT_MIN = 1.2e-38).
struct Subnormal {
    static constexpr const char* name = "test_subnormal";
    struct In {
        float4 POSITION;
        float4 COLOR0;
    };
    struct Globals {};
    struct Out {
        float4 SV_Position;
        float4 COLOR0;
    };
    Out operator()(const In& in, const Globals&) const {
        volatile float tiny = 1e-20f;  // not constant-folded: computed in the worker
        return {in.POSITION, float4(tiny * tiny * in.COLOR0.r, 1, 0, 1)};
    }
};

// FTZ/DAZ are set in every worker (the vertex stage runs on all of them), and the caller's own
// float environment is left as it was.
TEST(FloatEnvironment, WorkersFlushDenormalsAndTheCallerIsRestored) {
    std::vector<float2> tris;
    for (int k = 0; k < 4000; ++k) tris.insert(tris.end(), {{0, 0}, {16, 0}, {0, 16}});  // many vertex chunks
    const Mesh m = pixel_mesh(tris, 16, 16);
    const unsigned before = _mm_getcsr();
    for (Denormals mode : {Denormals::flush, Denormals::keep}) {
        RenderTarget t(16, 16, ColorFormat::rgba32f);
        t.clear({0, 0, 0, 0});
        ThreadPool pool(3, mode);
        draw(Subnormal{}, {}, m, counting_state(), t, pool);  // adds up all 4000 triangles' values
        if (mode == Denormals::flush)
            EXPECT_EQ(t.pixel(2, 2).r, 0.0f);
        else
            EXPECT_GT(t.pixel(2, 2).r, 0.0f);
        EXPECT_EQ(_mm_getcsr(), before);
    }
}

}  // namespace
}  // namespace softvs::test
