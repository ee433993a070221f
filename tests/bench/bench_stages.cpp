// bench_stages.cpp — Google Benchmark microbenchmarks of the pipeline, one stage at a time, then the
// whole frame. The workload is the lpbench scene (scenes/lpbench_sphere.json): a UV sphere drawn
// with lambert_wit, world = S(1, 0.4, 2) * R(30 deg about (1,1,0)), camera at (0,0,-4), RH, 60 deg fov.
//
//   BM_VertexStage    stage 1: run_vertex_stage of LambertWit over the sphere, in 4 and 8 lanes
//                     (8 where the CPU has AVX2).                                    items = vertices
//   BM_ClipTrivial    stage 2: the three outcodes of each sphere triangle, all inside (the common
//                     case: what every triangle pays), read through the index buffer. items = triangles
//   BM_ClipNear       stage 2: clip_triangle of hand-made triangles with one vertex behind the near
//                     plane (two inside, one with z < 0: a quad out).             items = triangles
//   BM_Setup          stage 3: setup_triangle of the shaded sphere's triangles, 640x480, CullMode::
//                     clockwise (the lpbench cull: about half are back faces).      items = triangles
//   BM_Bin            stage 4: BinnedChunk::add of the set-up (drawn) triangles, reset every
//                     iteration.                                                    items = triangles
//   BM_Raster         stage 5: rasterize_rows of the set-up sphere triangles into a 640x480 RGBA8
//                     target, depth LESS; the depth clear is not timed (paused once per iteration,
//                     see BM_Clear for its cost).  items = fragments written; "triangles" = triangles/s
//   BM_RasterFill     stage 5 at full speed: a screen-filling quad (two triangles) at 1920x1080 RGBA8,
//                     depth LESS: interpolation + depth test + colour write per pixel. items = pixels
//   BM_Clear          RenderTarget::clear_rows of a whole 1920x1080 RGBA8 target, one thread.
//                     items = pixels, bytes = 8 per pixel (4 colour + 4 depth)
//   BM_Write          write_color of a 640x480 RGBA8 frame to a PNG in /tmp; includes libpng's
//                     PNG (zlib) compression and the atomic rename.                 items = pixels
//   BM_Interpolate<K> a 1920x1080 quad through the whole pipeline with K = 4, 8, 16, 32 varying
//                     floats: the interpolator's cost per varying float.    items = pixels x K
//   BM_Frame_Specialised, BM_Frame_AnyPixelState, BM_Frame_Generic: what modelling only what the
//                     scene requires is worth (see the comment above them, at the end).
//   BM_Frame_Denormals the lpbench frame with subnormal colours, FTZ/DAZ on (keep:0) and off (keep:1).
//   BM_FrameEndToEnd  the whole lpbench sphere frame through Frame: clear, draw, finish, at 640x480
//                     and 1920x1080 with ThreadPool(1) and ThreadPool(2); wall-clock time.
//                     items = triangles submitted; "fragments" = fragments written/s
//   BM_FrameClearOnly a cleared frame with no draw at 640x480, 1920x1080 and 3840x2160, one and two
//                     threads: the colour writes every frame makes (the floor under (a), (d), (e)).
//                     bytes = 4 per pixel; wall-clock time
//
// Stage benchmarks run on one thread, with the float environment every pipeline thread runs in
// (ScopedFloatEnvironment: FTZ/DAZ), and with their inputs computed once, outside the timing.
//
// Build and run (Release; the build directory is configured by CMake as usual):
//   cmake --build build --target bench_stages -j2
//   build/bin/bench_stages --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// One stage only: --benchmark_filter=BM_Raster
#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <utility>
#include <variant>
#include <vector>

#include "rasterizer/draw.hpp"
#include "rasterizer/draw_state.hpp"
#include "rasterizer/float_env.hpp"
#include "rasterizer/hlsl.hpp"
#include "rasterizer/program.hpp"
#include "rasterizer/span_kernel.hpp"
#include "rasterizer/stage1_vertex.hpp"
#include "rasterizer/stage2_clip.hpp"
#include "rasterizer/stage3_setup.hpp"
#include "rasterizer/stage4_bin.hpp"
#include "rasterizer/stage5_scanline.hpp"
#include "rasterizer/target.hpp"
#include "rasterizer/thread_pool.hpp"
#include "scenes/procedural.hpp"
#include "tools/image_io.hpp"
#include "vertex_programs/lambert_wit.hpp"

namespace {

using namespace softvs;
using Program = programs::LambertWit;
using Out = Program::Out;
using Layout = OutputLayout<Out>;
using Vertex = ClipVertex<Layout::floats>;               // x, y, z, w, COLOR0
using Triangle = SetupTriangle<Layout::varying_floats>;  // what setup hands to binning and scanline

constexpr int kWidth = 640, kHeight = 480;       // the lpbench image
constexpr CullMode kCull = CullMode::clockwise;  // lpbench's "back" with a right-handed camera
const hlsl::float4 kBackground{0, 0, 0, 1};

// ---- the stage entry points ------------------------------------------------------------------------
// These benchmarks measure the default configuration: 8 subpixel bits, perspective-correct (D3D11's
// rules), and the default pixel state compiled in (stage6_output_merger.hpp).
GuardBand guard_band(int width, int height) {
    return GuardBand::for_viewport(width, height, fixed::Grid{}.guard_window);
}
SetupResult setup(const Vertex& a, const Vertex& b, const Vertex& c, const Viewport& vp, CullMode cull,
                  Triangle& t) {
    return setup_triangle(a, b, c, vp, cull, t);
}
template <DepthTest kDepth>
void raster_all(const std::vector<Triangle>& triangles, RenderTarget& target, PipelineStats& stats) {
    const Program program;
    const Program::Globals globals{};  // read only by a pixel stage, which LambertWit does not have
    const Viewport vp{target.width(), target.height()};
    for (const Triangle& t : triangles) {
        if constexpr (kDepth == DepthTest::less)
            rasterize_rows(pixel_stage_of(program, globals), DefaultPixels<ColorFormat::rgba8>{}, t, vp,
                           t.row_begin, t.row_end, target, stats);
        else
            rasterize_rows(pixel_stage_of(program, globals), AnyPixels{kDepth}, t, vp, t.row_begin, t.row_end,
                           target, stats);
    }
}

// The lpbench object's state for a width x height image (the aspect ratio follows the image).
ObjectState lpbench_state(int width, int height) {
    constexpr double kDegree = std::numbers::pi / 180;
    ObjectState s;
    s.world = hlsl::mul(hlsl::scaling(1, 0.4, 2), hlsl::rotation_axis({1, 1, 0}, 30 * kDegree));
    s.view = hlsl::look_at_rh({0, 0, -4}, {0, 0, 0}, {0, 1, 0});
    s.proj = hlsl::perspective_fov_rh(60 * kDegree, double(width) / height, 0.1, 100);
    s.eye = {0, 0, -4};
    s.light_dir = glm::normalize(hlsl::double3(-1, -1, 1));
    s.light_diffuse = {1, 1, 1, 1};
    s.light_ambient = {0.2, 0.2, 0.2, 1};
    s.mat_diffuse = s.mat_ambient = {0.8, 0.5, 0.3, 1};
    s.mat_emissive = {0.05, 0.05, 0.05, 0};
    return s;
}

// The sphere u x v after each stage at 640x480, computed once per size and kept for the whole run.
struct SphereData {
    Mesh mesh;
    Program::Globals globals;
    std::vector<std::uint32_t> indices;                // 3 per triangle, whatever the index type
    std::vector<Vertex> shaded;                        // stage 1's output
    std::vector<std::array<std::uint32_t, 3>> inside;  // triangles with all three outcodes 0
    std::vector<Triangle> drawn;                       // stage 3's output (not culled), in order
};

const SphereData& sphere(int u, int v) {
    static std::map<std::pair<int, int>, std::unique_ptr<SphereData>> cache;
    auto& slot = cache[{u, v}];
    if (slot) return *slot;
    slot = std::make_unique<SphereData>();
    SphereData& d = *slot;
    d.mesh = scenes::make_uv_sphere(u, v);
    d.globals = make_globals<Program::Globals>(lpbench_state(kWidth, kHeight));
    std::visit(
        [&](const auto& ib) {
            for (std::size_t i = 0; i < d.mesh.index_count(); ++i)
                d.indices.push_back(detail::index_at(ib, i));
        },
        d.mesh.indices);
    ThreadPool pool(1);
    run_vertex_stage(Program{}, d.globals, d.mesh, d.shaded, pool);

    ScopedFloatEnvironment env(Denormals::flush);
    const GuardBand guard = guard_band(kWidth, kHeight);
    Triangle t;
    for (std::size_t i = 0; i + 2 < d.indices.size(); i += 3) {
        const std::array<std::uint32_t, 3> tri = {d.indices[i], d.indices[i + 1], d.indices[i + 2]};
        if (outcode(d.shaded[tri[0]].data(), guard) | outcode(d.shaded[tri[1]].data(), guard) |
            outcode(d.shaded[tri[2]].data(), guard))
            continue;
        d.inside.push_back(tri);
        if (setup(d.shaded[tri[0]], d.shaded[tri[1]], d.shaded[tri[2]], {kWidth, kHeight}, kCull, t) ==
            SetupResult::drawn)
            d.drawn.push_back(t);
    }
    return d;
}

const SphereData& sphere_for(const benchmark::State& state) {
    return sphere(int(state.range(0)), int(state.range(1)));
}

void sphere_args(benchmark::internal::Benchmark* b) {
    b->ArgNames({"u", "v"})->Args({64, 32})->Args({256, 128})->Unit(benchmark::kMicrosecond);
}

// ---- stage 1: vertex stage -------------------------------------------------------------------------

void BM_VertexStage(benchmark::State& state) {
    const SphereData& d = sphere_for(state);
    const int lanes = int(state.range(2));
    if (lanes == 8 && !span::supported(span::Isa::avx2)) return state.SkipWithError("8 lanes need AVX2");
    ThreadPool pool(1);
    std::vector<Vertex> out;
    for (auto _ : state) {
        run_vertex_stage(Program{}, d.globals, d.mesh, out, pool, {}, {}, lanes);
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(d.mesh.vertex_count()));
}
BENCHMARK(BM_VertexStage)
    ->ArgNames({"u", "v", "lanes"})
    ->ArgsProduct({{64}, {32}, {4, 8}})
    ->ArgsProduct({{256}, {128}, {4, 8}})
    ->Unit(benchmark::kMicrosecond);

// ---- stage 2: clipping -----------------------------------------------------------------------------

void BM_ClipTrivial(benchmark::State& state) {
    const SphereData& d = sphere_for(state);
    if (d.inside.size() * 3 != d.indices.size())
        return state.SkipWithError("some sphere triangle needs clipping");
    ScopedFloatEnvironment env(Denormals::flush);
    const GuardBand guard = guard_band(kWidth, kHeight);
    for (auto _ : state) {
        std::uint32_t any = 0;
        for (std::size_t i = 0; i < d.indices.size(); i += 3) {
            const std::uint32_t ca = outcode(d.shaded[d.indices[i]].data(), guard);
            const std::uint32_t cb = outcode(d.shaded[d.indices[i + 1]].data(), guard);
            const std::uint32_t cc = outcode(d.shaded[d.indices[i + 2]].data(), guard);
            any |= (ca & cb & cc) | ca | cb | cc;  // both tests the pipeline makes
        }
        benchmark::DoNotOptimize(any);
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(d.indices.size() / 3));
}
BENCHMARK(BM_ClipTrivial)->Apply(sphere_args);

void BM_ClipNear(benchmark::State& state) {
    // A fixed set of varied triangles (not one triangle again and again): two vertices inside the
    // view volume, the third behind the near plane (z < 0 < w).
    constexpr int kCount = 1024;
    std::vector<std::array<Vertex, 3>> triangles;
    std::uint32_t seed = 12345;
    auto uniform = [&] {  // in [0, 1)
        seed = seed * 1664525u + 1013904223u;
        return float(seed >> 8) / float(1u << 24);
    };
    for (int i = 0; i < kCount; ++i) {
        const float w0 = 1 + uniform(), w1 = 1 + uniform(), w2 = 0.5f + uniform();
        triangles.push_back(
            {Vertex{(uniform() - 0.5f) * w0, (uniform() - 0.5f) * w0, 0.5f * w0, w0, 1, 0, 0, 1},
             Vertex{(uniform() - 0.5f) * w1, (uniform() - 0.5f) * w1, 0.5f * w1, w1, 0, 1, 0, 1},
             Vertex{(uniform() - 0.5f) * w2, (uniform() - 0.5f) * w2, -0.1f - uniform(), w2, 0, 0, 1, 1}});
    }
    ScopedFloatEnvironment env(Denormals::flush);
    const GuardBand guard = guard_band(kWidth, kHeight);
    std::vector<std::uint32_t> planes;
    for (const auto& t : triangles) {
        planes.push_back(outcode(t[0].data(), guard) | outcode(t[1].data(), guard) |
                         outcode(t[2].data(), guard));
        if (planes.back() != kPlaneNear) return state.SkipWithError("a hand-made triangle is not near-only");
    }
    ClipPolygon<Layout::floats> poly;
    std::int64_t vertices_out = 0;
    for (auto _ : state) {
        for (std::size_t i = 0; i < triangles.size(); ++i) {
            const auto& t = triangles[i];
            clip_triangle<Layout>(t[0], t[1], t[2], planes[i], guard, poly);
            vertices_out += poly.count;
            benchmark::DoNotOptimize(poly);
        }
    }
    if (vertices_out != state.iterations() * kCount * 4) state.SkipWithError("clipping did not give quads");
    state.SetItemsProcessed(state.iterations() * kCount);
}
BENCHMARK(BM_ClipNear)->Unit(benchmark::kMicrosecond);

// ---- stage 3: setup --------------------------------------------------------------------------------

void BM_Setup(benchmark::State& state) {
    const SphereData& d = sphere_for(state);
    ScopedFloatEnvironment env(Denormals::flush);
    const Viewport vp{kWidth, kHeight};
    Triangle t;
    std::int64_t drawn = 0;
    for (auto _ : state) {
        for (const auto& tri : d.inside) {
            drawn += setup(d.shaded[tri[0]], d.shaded[tri[1]], d.shaded[tri[2]], vp, kCull, t) ==
                     SetupResult::drawn;
            benchmark::DoNotOptimize(t);
        }
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(d.inside.size()));
    state.counters["drawn"] = double(drawn) / double(state.iterations());  // per pass, the rest culled
}
BENCHMARK(BM_Setup)->Apply(sphere_args);

// ---- stage 4: binning ------------------------------------------------------------------------------

void BM_Bin(benchmark::State& state) {
    const SphereData& d = sphere_for(state);
    BinnedChunk<Layout::varying_floats> chunk;
    for (auto _ : state) {
        chunk.reset(band_count(kHeight));
        for (const Triangle& t : d.drawn) chunk.add(t);
        benchmark::DoNotOptimize(chunk.triangles.data());
        benchmark::DoNotOptimize(chunk.bands.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(d.drawn.size()));
}
BENCHMARK(BM_Bin)->Apply(sphere_args);

// ---- stage 5: scanline -----------------------------------------------------------------------------

void BM_Raster(benchmark::State& state) {
    const SphereData& d = sphere_for(state);
    ScopedFloatEnvironment env(Denormals::flush);
    RenderTarget target(kWidth, kHeight, ColorFormat::rgba8);
    std::uint64_t fragments = 0;
    for (auto _ : state) {
        state.PauseTiming();  // once per iteration, around a clear that BM_Clear measures on its own
        target.clear_rows(0, kHeight, kBackground, 1.0f);
        state.ResumeTiming();
        PipelineStats stats;
        raster_all<DepthTest::less>(d.drawn, target, stats);
        fragments += stats.fragments_written;
        benchmark::DoNotOptimize(target.color_u8_row(0));
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(std::int64_t(fragments));
    state.counters["triangles"] =
        benchmark::Counter(double(state.iterations()) * double(d.drawn.size()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Raster)->Apply(sphere_args);

void BM_RasterFill(benchmark::State& state) {
    constexpr int kW = 1920, kH = 1080;
    ScopedFloatEnvironment env(Denormals::flush);
    // The corners of the screen, top-left clockwise, each with its own colour; w varies so that the
    // perspective-correct weights are not trivially screen-linear.
    const Vertex tl{-1, 1, 0.5f, 1, 1, 0, 0, 1}, tr{2, 2, 1, 2, 0, 1, 0, 1};
    const Vertex br{1, -1, 0.5f, 1, 0, 0, 1, 1}, bl{-2, -2, 1, 2, 1, 1, 1, 1};
    std::vector<Triangle> quad(2);
    if (setup(tl, tr, br, {kW, kH}, CullMode::none, quad[0]) != SetupResult::drawn ||
        setup(tl, br, bl, {kW, kH}, CullMode::none, quad[1]) != SetupResult::drawn)
        return state.SkipWithError("the quad was not set up");
    RenderTarget target(kW, kH, ColorFormat::rgba8);
    std::uint64_t fragments = 0;
    for (auto _ : state) {
        state.PauseTiming();
        target.clear_rows(0, kH, kBackground, 1.0f);
        state.ResumeTiming();
        PipelineStats stats;
        raster_all<DepthTest::less>(quad, target, stats);
        fragments += stats.fragments_written;
        benchmark::DoNotOptimize(target.color_u8_row(0));
        benchmark::ClobberMemory();
    }
    if (fragments != std::uint64_t(state.iterations()) * kW * kH)
        return state.SkipWithError("the quad did not cover every pixel exactly once");
    state.SetItemsProcessed(std::int64_t(fragments));
}
BENCHMARK(BM_RasterFill)->Unit(benchmark::kMicrosecond);

// ---- the target: clear and write -------------------------------------------------------------------

void BM_Clear(benchmark::State& state) {
    constexpr int kW = 1920, kH = 1080;
    RenderTarget target(kW, kH, ColorFormat::rgba8);
    for (auto _ : state) {
        target.clear_rows(0, kH, kBackground, 1.0f);
        benchmark::DoNotOptimize(target.depth_row(0));
        benchmark::DoNotOptimize(target.color_u8_row(0));
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * kW * kH);
    state.SetBytesProcessed(state.iterations() * kW * kH * 8);
}
BENCHMARK(BM_Clear)->Unit(benchmark::kMicrosecond);

void BM_Write(benchmark::State& state) {
    const SphereData& d = sphere(64, 32);
    RenderTarget target(kWidth, kHeight, ColorFormat::rgba8);
    ThreadPool pool(1);
    target.clear(kBackground, 1.0f);
    DrawState raster;
    raster.cull = kCull;
    draw(Program{}, d.globals, d.mesh, raster, target, pool);  // a real frame: PNG size depends on it
    const std::filesystem::path file = std::filesystem::path("/tmp") / "softvs_bench_write.png";
    for (auto _ : state) write_color(file, target);
    std::error_code ignore;
    std::filesystem::remove(file, ignore);
    state.SetItemsProcessed(state.iterations() * kWidth * kHeight);
}
BENCHMARK(BM_Write)->Unit(benchmark::kMicrosecond);

// ---- the whole frame -------------------------------------------------------------------------------

void BM_FrameEndToEnd(benchmark::State& state) {
    const int width = int(state.range(0)), height = int(state.range(1));
    const Mesh mesh = scenes::make_uv_sphere(64, 32);
    const Program::Globals globals = make_globals<Program::Globals>(lpbench_state(width, height));
    // No depth kept, as `softvs bench` and lpbench (whose depth buffer is never read back): only the
    // colour reaches memory.
    RenderTarget target(width, height, ColorFormat::rgba8, false);
    ThreadPool pool(unsigned(state.range(2)));
    Frame frame(target, pool);  // kept across frames, as scenes::render does: buffers are reused
    DrawState raster;
    raster.cull = kCull;
    std::uint64_t fragments = 0;
    for (auto _ : state) {
        frame.clear(kBackground, 1.0f);
        frame.draw(Program{}, globals, mesh, raster);
        fragments += frame.finish().fragments_written;
        benchmark::DoNotOptimize(target.color_u8_row(0));
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(mesh.triangle_count()));
    state.counters["fragments"] = benchmark::Counter(double(fragments), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FrameEndToEnd)
    ->ArgNames({"w", "h", "threads"})
    ->ArgsProduct({{640}, {480}, {1, 2}})
    ->ArgsProduct({{1920}, {1080}, {1, 2}})
    ->UseRealTime()  // the pool's second thread is not in the main thread's CPU time
    ->Unit(benchmark::kMicrosecond);

// The floor under every frame of that size: a cleared frame with no draw, whose colour still reaches
// every pixel of the target (as a frame's untouched pixels do). Its bytes per second are
// the rate at which this machine takes the colour writes that no frame avoids.
void BM_FrameClearOnly(benchmark::State& state) {
    const int width = int(state.range(0)), height = int(state.range(1));
    RenderTarget target(width, height, ColorFormat::rgba8, false);  // colour only, as BM_FrameEndToEnd
    ThreadPool pool(unsigned(state.range(2)));
    Frame frame(target, pool);
    for (auto _ : state) {
        frame.clear(kBackground, 1.0f);
        frame.finish();
        benchmark::DoNotOptimize(target.color_u8_row(0));
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(state.iterations() * std::int64_t(width) * height * 4);
}
BENCHMARK(BM_FrameClearOnly)
    ->ArgNames({"w", "h", "threads"})
    ->ArgsProduct({{640}, {480}, {1, 2}})
    ->ArgsProduct({{1920}, {1080}, {1, 2}})
    ->ArgsProduct({{3840}, {2160}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// ---- interpolation ------------------------------------------------------------------------------
// BM_Interpolate/K: a screen-filling quad at 1920x1080 (float target, one thread, the whole
// pipeline) with K perspective-correct varying floats, read by a pixel stage. The slope of time
// against K is the interpolator's cost per varying float per pixel. items = pixels x K.
template <std::size_t K>
struct VaryingFloats {
    static constexpr const char* name = "bench_varyings";
    struct In {
        hlsl::float4 POSITION;
    };
    struct Globals {};
    struct Out {
        hlsl::float4 SV_Position;
        std::array<float, K> V;
    };
    Out operator()(const In& in, const Globals&) const {
        Out o{in.POSITION, {}};
        for (std::size_t k = 0; k < K; ++k) o.V[k] = in.POSITION.x * float(k + 1);
        return o;
    }
    hlsl::float4 pixel(const Out& o, const Globals&) const {
        float sum = 0;
        for (float v : o.V) sum += v;  // every varying is read
        return {sum, 0, 0, 1};
    }
};
template <std::size_t K>
void BM_Interpolate(benchmark::State& state) {
    constexpr int kW = 1920, kH = 1080;
    Mesh quad;
    quad.positions = {{-1, -1, 0.5f}, {1, -1, 0.5f}, {1, 1, 0.5f}, {-1, 1, 0.5f}};
    quad.indices = std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3};
    RenderTarget target(kW, kH, ColorFormat::rgba32f);
    ThreadPool pool(1);
    Frame frame(target, pool);
    DrawState raster;
    raster.cull = CullMode::none;
    raster.depth_test = DepthTest::always;
    for (auto _ : state) {
        frame.draw(VaryingFloats<K>{}, {}, quad, raster);
        benchmark::DoNotOptimize(frame.finish());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * kW * kH * std::int64_t(K));
}
BENCHMARK(BM_Interpolate<4>)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Interpolate<8>)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Interpolate<16>)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Interpolate<32>)->Unit(benchmark::kMicrosecond);

// ---- what modelling only what a scene requires buys ------------------------------------------------
//
// softvs fills only the globals a program declares, fetches only the streams it reads, interpolates
// only the outputs it writes, and compiles the default pixel state in. These three frames of the
// lpbench sphere (640x480, one thread) measure what that is worth:
//   BM_Frame_Specialised     LambertWit in the default state (DefaultPixels: no per-pixel state test);
//   BM_Frame_AnyPixelState   the same frame through AnyPixels, every state a runtime value (additive
//                            blending onto black: the same image, through the general path);
//   BM_Frame_Generic         Generic<LambertWit>: what a one-size-fits-all engine does, D3D9-style:
//                            every stream fetched (position, normal, colour, texcoord), every global
//                            filled (g_WIT's inverse included), and a fixed output block of six float4
//                            registers (oD0, oD1, oT0..oT3) interpolated at every pixel.
template <VertexProgram P>
struct Generic {
    static constexpr const char* name = "generic";
    struct In {
        hlsl::float4 POSITION;
        hlsl::float3 NORMAL;
        hlsl::float4 COLOR0;
        hlsl::float2 TEXCOORD0;
    };
    struct Globals {
        hlsl::float4x4 g_World, g_View, g_Proj, g_WorldView, g_ViewProj, g_WVP, g_WIT;
        hlsl::float3 g_LightDir;
        hlsl::float4 g_LightDiffuse, g_LightAmbient, g_MatDiffuse, g_MatAmbient, g_MatEmissive;
        hlsl::float3 g_EyePos;
    };
    struct Out {
        hlsl::float4 SV_Position;
        hlsl::float4 COLOR0, COLOR1, TEXCOORD0, TEXCOORD1, TEXCOORD2, TEXCOORD3;
    };
    Out operator()(const In& in, const Globals& g) const {
        typename P::In pin;
        pin.POSITION = in.POSITION;
        pin.NORMAL = in.NORMAL;
        typename P::Globals pg = make_globals<typename P::Globals>({});
        pg.g_WVP = g.g_WVP, pg.g_WIT = g.g_WIT, pg.g_LightDir = g.g_LightDir;
        pg.g_LightDiffuse = g.g_LightDiffuse, pg.g_LightAmbient = g.g_LightAmbient;
        pg.g_MatDiffuse = g.g_MatDiffuse, pg.g_MatAmbient = g.g_MatAmbient,
        pg.g_MatEmissive = g.g_MatEmissive;
        const typename P::Out o = P{}(pin, pg);
        const hlsl::float4 t(in.TEXCOORD0, 0, 1);
        return {o.SV_Position, o.COLOR0, in.COLOR0, t, t, t, t};  // the unused registers still written
    }
};

template <typename Draw>
void frame_benchmark(benchmark::State& state, const Draw& draw_once) {
    Mesh mesh = scenes::make_uv_sphere(64, 32);
    mesh.colors.assign(mesh.vertex_count(), hlsl::float4(1));
    mesh.texcoords.assign(mesh.vertex_count(), hlsl::float2(0.5f));
    const ObjectState s = lpbench_state(kWidth, kHeight);
    RenderTarget target(kWidth, kHeight, ColorFormat::rgba8);
    ThreadPool pool(1);
    Frame frame(target, pool);
    DrawState raster;
    raster.cull = kCull;
    for (auto _ : state) {
        frame.clear(kBackground, 1.0f);
        draw_once(frame, s, mesh, raster);
        benchmark::DoNotOptimize(frame.finish());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(mesh.triangle_count()));
}
void BM_Frame_Specialised(benchmark::State& state) {
    frame_benchmark(state, [](Frame& f, const ObjectState& s, const Mesh& m, const DrawState& r) {
        f.draw(Program{}, make_globals<Program::Globals>(s), m, r);
    });
}
void BM_Frame_AnyPixelState(benchmark::State& state) {
    frame_benchmark(state, [](Frame& f, const ObjectState& s, const Mesh& m, const DrawState& r) {
        DrawState additive = r;
        additive.blend = Blend::add;
        f.draw(Program{}, make_globals<Program::Globals>(s), m, additive);
    });
}
void BM_Frame_Generic(benchmark::State& state) {
    using G = Generic<Program>;
    frame_benchmark(state, [](Frame& f, const ObjectState& s, const Mesh& m, const DrawState& r) {
        f.draw(G{}, make_globals<G::Globals>(s), m, r);
    });
}
// Denormals: the lpbench frame with a material of 1e-39 (subnormal in float), so that the lighting
// and every interpolated colour are subnormal, with FTZ/DAZ on (the default in every worker) and
// off. The images agree in 8 bits (extremes_test); this is what keeping denormals costs.
void BM_Frame_Denormals(benchmark::State& state) {
    const Denormals mode = state.range(0) ? Denormals::keep : Denormals::flush;
    const Mesh mesh = scenes::make_uv_sphere(64, 32);
    ObjectState s = lpbench_state(kWidth, kHeight);
    s.mat_diffuse = {1e-39, 1e-39, 1e-39, 1}, s.mat_ambient = {1e-39, 1e-39, 1e-39, 1},
    s.mat_emissive = {0, 0, 0, 0};
    RenderTarget target(kWidth, kHeight, ColorFormat::rgba32f);
    ThreadPool pool(1, mode);
    ScopedFloatEnvironment env(mode);  // the calling thread takes part in the work too
    Frame frame(target, pool);
    DrawState raster;
    raster.cull = kCull;
    for (auto _ : state) {
        frame.clear(kBackground, 1.0f);
        frame.draw(Program{}, make_globals<Program::Globals>(s), mesh, raster);
        benchmark::DoNotOptimize(frame.finish());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(mesh.triangle_count()));
}
BENCHMARK(BM_Frame_Denormals)->ArgName("keep")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_Frame_Specialised)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Frame_AnyPixelState)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Frame_Generic)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
