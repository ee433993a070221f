// span_kernel_test.cpp — the span kernels give the scalar fragment code's bytes, on every
// instruction set: random triangles and spans, colours outside [0, 1] and NaN, depth ties and NaN,
// tails of every length, triangles too large for the kernel's doubles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "rasterizer/draw.hpp"
#include "rasterizer/float_env.hpp"
#include "rasterizer/span_kernel.hpp"
#include "rasterizer/stage3_setup.hpp"
#include "rasterizer/stage5_scanline.hpp"
#include "vertex_programs/lambert_wit.hpp"

namespace {

using namespace softvs;
using Program = programs::LambertWit;
using Vertex = ClipVertex<OutputLayout<Program::Out>::floats>;
using Triangle = SetupTriangle<OutputLayout<Program::Out>::varying_floats>;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A colour channel: mostly in [0, 1], sometimes outside it, sometimes NaN or an exact 0 or 1.
float random_channel(std::mt19937& rng) {
    std::uniform_int_distribution<int> kind(0, 9);
    std::uniform_real_distribution<float> u(0, 1), wide(-2, 3);
    switch (kind(rng)) {
        case 0:
            return wide(rng);
        case 1:
            return 1.0f;
        case 2:
            return 0.0f;
        case 3:
            return kind(rng) == 0 ? kNaN : -0.0f;
        default:
            return u(rng);
    }
}

// A depth buffer row: cleared, random, ties with what will be drawn, and NaN.
void fill_depth(std::mt19937& rng, std::vector<float>& depth) {
    std::uniform_real_distribution<float> u(0, 1);
    std::uniform_int_distribution<int> kind(0, 19);
    for (float& d : depth) {
        const int k = kind(rng);
        d = k < 10 ? 1.0f : k == 10 ? kNaN : u(rng);
    }
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(SpanKernel, EveryInstructionSetWritesTheSameBytes) {
    ScopedFloatEnvironment env;
    std::mt19937 rng(20261216);
    std::uniform_real_distribution<double> area(1, 1e15);
    std::uniform_real_distribution<float> u(0, 1);
    std::uniform_int_distribution<int> length(1, 70), step(-4000, 4000);
    const span::Kernels reference = span::kernels_for(span::Isa::sse2);
    int compared = 0;
    for (span::Isa isa : {span::Isa::avx2, span::Isa::avx512}) {
        if (!span::supported(isa)) {
            std::printf("SKIPPED: this CPU has no %s\n", std::string(span::to_string(isa)).c_str());
            continue;
        }
        const span::Kernels k = span::kernels_for(isa);
        for (int trial = 0; trial < 4000; ++trial) {
            const double a2 = std::floor(area(rng));
            span::GouraudTriangle g{float(1 / a2),
                                    u(rng),
                                    u(rng) - 0.5f,
                                    u(rng) - 0.5f,
                                    {1, u(rng), trial % 7 == 0 ? 1e-35f : u(rng)},
                                    {},
                                    {},
                                    {}};
            for (int ch = 0; ch < 4; ++ch)
                g.c0[ch] = random_channel(rng), g.dc1[ch] = random_channel(rng) - g.c0[ch],
                g.dc2[ch] = random_channel(rng) - g.c0[ch];
            if (trial % 2) g.dc1[3] = g.dc2[3] = 0;  // constant alpha
            span::SpanStart s{};
            for (int i = 0; i < 3; ++i) s.e[i] = std::floor(a2 * u(rng)), s.step[i] = double(256 * step(rng));
            const int n = length(rng);
            std::vector<float> depth_a(std::size_t(n) + 3), color_fa(4 * depth_a.size());
            fill_depth(rng, depth_a);
            std::vector<float> depth_b = depth_a, color_fb = color_fa, depth_c = depth_a, depth_d = depth_a;
            std::vector<std::uint8_t> color_a(4 * depth_a.size(), 7), color_b = color_a;
            const auto wa = reference.rgba8(g, s, n, depth_a.data(), color_a.data());
            const auto wb = k.rgba8(g, s, n, depth_b.data(), color_b.data());
            ASSERT_EQ(wa, wb) << span::to_string(isa) << " trial " << trial;
            ASSERT_EQ(color_a, color_b) << span::to_string(isa) << " trial " << trial;
            ASSERT_TRUE(same_bits(depth_a, depth_b)) << span::to_string(isa) << " trial " << trial;
            const auto wc = reference.rgba32f(g, s, n, depth_c.data(), color_fa.data());
            const auto wd = k.rgba32f(g, s, n, depth_d.data(), color_fb.data());
            ASSERT_EQ(wc, wd);
            ASSERT_TRUE(same_bits(color_fa, color_fb)) << span::to_string(isa) << " trial " << trial;
            ASSERT_TRUE(same_bits(depth_c, depth_d));
            ++compared;
        }
    }
    if (compared == 0) GTEST_SKIP() << "only SSE2 on this CPU: nothing to compare it with";
}

// A random clip-space triangle: mostly on screen, some reaching far into the guard band (area2 past
// 2^53, where the scalar loop runs), with random w for perspective.
Vertex random_vertex(std::mt19937& rng, double reach) {
    std::uniform_real_distribution<float> xy(float(-reach), float(reach)), z(0, 1), w(0.5f, 4);
    const float ww = w(rng);
    Vertex v{};
    v[0] = xy(rng) * ww, v[1] = xy(rng) * ww, v[2] = z(rng) * ww, v[3] = ww;
    for (std::size_t ch = 4; ch < v.size(); ++ch) v[ch] = random_channel(rng);
    return v;
}

// Where the random triangles lie. wide: anywhere, many of them walked (larger than the box kernel
// takes). boxed: around a random point, within 0.3 of it in x/w and y/w, most of them for the box
// kernel (span_kernel.hpp), some at the viewport's edges; large_boxed: the same within 0.7, up to 90
// px wide and tall in a 256 × 256 image, and a tenth of them exactly the box kernel's largest
// (kMaxBoxSide; SSE2's kernels walk them).
// small: the same within about 4 x 2.5 px, most of them small triangles (stage5_scanline.hpp's
// cover_small_rgba8), a third with their vertices on the half-pixel grid, where edges pass through
// pixel centres (the top-left rule decides).
// sliver: up to 2.5 px wide and about 600,000 px tall (within the guard band), one edge vertical
// through a column of pixel centres, drawn over 1 to 6 of its rows: small triangles whose edge
// functions are far beyond a float's integers but for 0 on that edge (cover_small_rgba8 computes them
// in doubles, exact below 2^53; a centre on the edge is covered on a left edge only).
// In all but wide, half of the triangles are drawn over some of their rows only, as a band draws a
// triangle that crosses it (box_rgba8 and cover_small_rgba8 start from the first row drawn).
enum class Spread { wide, boxed, large_boxed, small, sliver };

template <ColorFormat F>
void expect_kernel_matches_scalar(std::uint32_t seed, Spread spread, int width, int height) {
    ScopedFloatEnvironment env;
    // Odd sizes: spans end at every lane position. A width under 16 is narrower than a step of the
    // widest kernels, which then take the rows span by span.
    const int kW = width, kH = height;
    std::mt19937 rng(seed);
    const Program program;
    const Program::Globals globals{};
    const Viewport vp{kW, kH};
    int drawn = 0, huge = 0, in_box = 0, small = 0, walked = 0, largest = 0;
    std::uniform_real_distribution<float> centre(-1.1f, 1.1f);
    for (int trial = 0; trial < 1500; ++trial) {
        const double reach = trial % 10 == 0 ? 4e4 : trial % 3 == 0 ? 0.3 : 1.5;
        Vertex a = random_vertex(rng, reach), b = random_vertex(rng, reach), c = random_vertex(rng, reach);
        if (spread != Spread::wide) {  // around a random centre (see Spread)
            const double r = spread == Spread::boxed ? 0.15 : spread == Spread::large_boxed ? 0.35 : 0.04;
            a = random_vertex(rng, r), b = random_vertex(rng, r), c = random_vertex(rng, r);
            const float cx = centre(rng), cy = centre(rng);
            for (Vertex* v : {&a, &b, &c}) (*v)[0] += cx * (*v)[3], (*v)[1] += cy * (*v)[3];
        }
        if (spread == Spread::sliver) {  // a vertical edge on a column of centres, y/w within +-2e4
            // of the height: E is 0 on that column and far beyond a float's integers around it
            std::uniform_int_distribution<int> column(0, kW - 1), side(-5, 5), power(-1, 1);
            std::uniform_real_distribution<float> far(-2e4f, 2e4f);
            const double edge = column(rng) + 0.5, xs[3] = {edge, edge, edge + 0.5 * side(rng)};
            int k = 0;
            for (Vertex* v : {&a, &b, &c}) {
                const float w = std::ldexp(1.0f, power(rng));
                (*v)[0] = float(2 * xs[k++] / kW - 1) * w, (*v)[1] = far(rng) * w, (*v)[2] = 0.5f * w,
                (*v)[3] = w;
            }
        }
        if (spread == Spread::large_boxed && trial % 10 == 0) {  // the largest box: legs of kMaxBoxSide px
            // on pixel centres, exact in a power-of-two image: kMaxBoxSide + 1 columns and rows, every
            // step the kernel's arrays hold (the last column itself is never covered: it is the
            // triangle's right boundary)
            std::uniform_int_distribution<int> corner(0, kW - span::kMaxBoxSide - 1), power(-1, 1),
                flip(0, 1);
            const int x0 = corner(rng), y0 = corner(rng), side = span::kMaxBoxSide;
            const int xs[3] = {x0, x0 + side, x0}, ys[3] = {y0, y0, y0 + side};
            const bool mirrored = flip(rng) == 1;
            Vertex* v[3] = {&a, &b, &c};
            for (int k = 0; k < 3; ++k) {
                const float w = std::ldexp(1.0f, power(rng));
                const double x = (mirrored ? 2 * x0 + side - xs[k] : xs[k]) + 0.5, y = ys[k] + 0.5;
                (*v[k])[0] = float(2 * x / kW - 1) * w, (*v[k])[1] = float(1 - 2 * y / kH) * w,
                (*v[k])[3] = w;
            }
        }
        if (spread == Spread::small && trial % 3 == 0) {  // on the half-pixel grid: edges through centres
            std::uniform_int_distribution<int> px(0, 2 * kW), py(0, 2 * kH), offset(-5, 5), power(-1, 1);
            const int x0 = px(rng), y0 = py(rng);
            for (Vertex* v : {&a, &b, &c}) {
                const float w = std::ldexp(1.0f, power(rng));  // exact products and quotients
                const double x = 0.5 * (x0 + offset(rng)), y = 0.5 * (y0 + offset(rng));
                (*v)[0] = float(2 * x / kW - 1) * w, (*v)[1] = float(1 - 2 * y / kH) * w, (*v)[3] = w;
            }
        }
        Triangle t;
        if (setup_triangle(a, b, c, vp, CullMode::none, t) != SetupResult::drawn) continue;
        ++drawn;
        const detail::FixedEdges edges(t.X.fixed, t.Y.fixed);
        const bool boxed = detail::fits_box_kernel(edges, t.Y.fixed, vp.grid, span::kernels().box_side);
        in_box += boxed;
        largest += boxed && std::int64_t(edges.x_max) - edges.x_min == std::int64_t(span::kMaxBoxSide)
                                                                           << vp.grid.bits;
        int row_begin = t.row_begin, row_end = t.row_end;
        if (spread == Spread::sliver) {
            if (t.row_end <= t.row_begin) continue;  // no row of the viewport
            row_begin = std::uniform_int_distribution<int>(t.row_begin, t.row_end - 1)(rng);
            row_end = std::min(t.row_end, row_begin + std::uniform_int_distribution<int>(1, 6)(rng));
        } else if (spread != Spread::wide && trial % 2 == 1 && t.row_end - t.row_begin >= 2) {
            row_begin = std::uniform_int_distribution<int>(t.row_begin, t.row_end - 1)(rng);
            row_end = std::uniform_int_distribution<int>(row_begin + 1, t.row_end)(rng);
        }
        const bool is_small = detail::small_triangle(edges, vp.grid, row_begin, row_end);
        small += is_small;
        const bool exact =
            detail::signed_area2<std::int32_t, std::int64_t>(t.X.fixed, t.Y.fixed) < span::kMaxExactArea2;
        huge += !exact;
        walked += exact && !boxed && !is_small;
        RenderTarget kernel(kW, kH, F), scalar(kW, kH, F);
        std::vector<float> depth(std::size_t(kW) * kH);
        fill_depth(rng, depth);
        std::memcpy(kernel.depth_row(0), depth.data(), depth.size() * sizeof(float));
        std::memcpy(scalar.depth_row(0), depth.data(), depth.size() * sizeof(float));
        PipelineStats sk, ss;
        rasterize_rows(pixel_stage_of(program, globals), DefaultPixels<F>{}, t, vp, row_begin, row_end,
                       kernel, sk);
        rasterize_rows(pixel_stage_of(program, globals), AnyPixels{.format = F}, t, vp, row_begin, row_end,
                       scalar, ss);
        ASSERT_EQ(sk.fragments_tested, ss.fragments_tested) << "trial " << trial;
        ASSERT_EQ(sk.fragments_written, ss.fragments_written) << "trial " << trial;
        ASSERT_TRUE(same_bits(kernel.depth(), scalar.depth())) << "trial " << trial;
        if constexpr (F == ColorFormat::rgba8)
            ASSERT_EQ(kernel.color_u8(), scalar.color_u8()) << "trial " << trial;
        else
            ASSERT_TRUE(same_bits(kernel.color_f32(), scalar.color_f32())) << "trial " << trial;
    }
    EXPECT_GT(drawn, 1000);
    if (spread == Spread::boxed)
        EXPECT_GT(in_box, 1000);
    else if (spread == Spread::large_boxed) {
        if (span::kernels().box_side == span::kMaxBoxSide) {  // else walked, and compared
            EXPECT_GT(in_box, 1000);
            EXPECT_GT(largest, 100);  // boxes of kMaxBoxSide + 1 columns
        }
    } else if (spread == Spread::small)
        EXPECT_GT(small, 1000);
    else if (spread == Spread::sliver)
        EXPECT_GT(small, 500);
    else {
        EXPECT_GT(huge, 10);     // the scalar fallback ran too
        EXPECT_GT(walked, 100);  // and the walk's kernels
    }
}

// Under the kernels this process chose: ctest runs these once more per instruction set, with
// SOFTVS_SPAN_ISA naming it (skipped when the CPU lacks it).
bool chosen_isa_runs_here() {
    const char* name = std::getenv("SOFTVS_SPAN_ISA");
    for (span::Isa isa : {span::Isa::sse2, span::Isa::avx2, span::Isa::avx512})
        if (name && span::to_string(isa) == name && !span::supported(isa)) return false;
    std::printf("span kernels: %s\n", std::string(span::to_string(span::kernels().isa)).c_str());
    return true;
}
TEST(SpanKernel, EqualsTheScalarFragmentCodeRgba8) {
    if (!chosen_isa_runs_here()) GTEST_SKIP() << "SKIPPED: this CPU lacks " << std::getenv("SOFTVS_SPAN_ISA");
    expect_kernel_matches_scalar<ColorFormat::rgba8>(1, Spread::wide, 197, 121);
}
TEST(SpanKernel, EqualsTheScalarFragmentCodeOnNarrowImages) {
    if (!chosen_isa_runs_here()) GTEST_SKIP() << "SKIPPED: this CPU lacks " << std::getenv("SOFTVS_SPAN_ISA");
    expect_kernel_matches_scalar<ColorFormat::rgba8>(5, Spread::wide, 7, 121);
}
TEST(SpanKernel, EqualsTheScalarFragmentCodeInBoxes) {
    if (!chosen_isa_runs_here()) GTEST_SKIP() << "SKIPPED: this CPU lacks " << std::getenv("SOFTVS_SPAN_ISA");
    expect_kernel_matches_scalar<ColorFormat::rgba8>(3, Spread::boxed, 97, 61);
}
TEST(SpanKernel, EqualsTheScalarFragmentCodeInLargeBoxes) {
    if (!chosen_isa_runs_here()) GTEST_SKIP() << "SKIPPED: this CPU lacks " << std::getenv("SOFTVS_SPAN_ISA");
    expect_kernel_matches_scalar<ColorFormat::rgba8>(6, Spread::large_boxed, 256, 256);
}
TEST(SpanKernel, SmallTrianglesEqualTheScalarFragmentCode) {
    expect_kernel_matches_scalar<ColorFormat::rgba8>(4, Spread::small, 97, 61);
}
TEST(SpanKernel, SmallSliversEqualTheScalarFragmentCode) {
    if (!chosen_isa_runs_here()) GTEST_SKIP() << "SKIPPED: this CPU lacks " << std::getenv("SOFTVS_SPAN_ISA");
    expect_kernel_matches_scalar<ColorFormat::rgba8>(8, Spread::sliver, 97, 61);
}
TEST(SpanKernel, EqualsTheScalarFragmentCodeRgba32f) {
    if (!chosen_isa_runs_here()) GTEST_SKIP() << "SKIPPED: this CPU lacks " << std::getenv("SOFTVS_SPAN_ISA");
    expect_kernel_matches_scalar<ColorFormat::rgba32f>(2, Spread::wide, 197, 121);
}

// Deferred shading (band_target.hpp) against immediate shading: a frame of overlapping large,
// medium and tiny triangles in three draws — deferred, one that writes colour itself (additive
// blend: it must come after the deferred colours before it), deferred again — through Frame, and
// the same triangles set up and rasterized one by one straight into a target, which shades every
// fragment as it passes. Same colour bytes and depth bits, in both colour formats, 1 and 3 threads.
Mesh random_mesh(std::mt19937& rng, int triangles) {
    std::uniform_real_distribution<float> u(-1, 1), depth(-6, -1.5f), size(0, 1);
    Mesh mesh;
    for (int k = 0; k < triangles; ++k) {
        // Large, small (a box of a few pixels: set up per pixel, written at once) and medium; the
        // small ones in front, so that they overwrite pixels that deferred triangles hold.
        const int kind = k % 4;
        const float scale = kind == 0 ? 3.0f : kind == 1 ? 0.04f : 0.4f;
        const hlsl::float3 centre(2 * u(rng), 2 * u(rng), kind == 1 ? -1.6f : depth(rng));
        for (int v = 0; v < 3; ++v) {
            mesh.positions.push_back(centre + scale * hlsl::float3(u(rng), u(rng), 0.3f * u(rng)));
            mesh.normals.push_back(
                glm::normalize(hlsl::float3(u(rng), u(rng), u(rng)) + hlsl::float3(0, 0, 1.5f)));
        }
    }
    return mesh;
}

struct FrameAndImmediate {
    PipelineStats framed, immediate;
};

// Three draws of random meshes (triangles[d] each; the middle one additive) through Frame with a
// clear, and straight into a cleared target: returns both stats after checking the bytes are equal.
template <ColorFormat F>
FrameAndImmediate expect_frame_matches_immediate(unsigned threads, const int (&triangles)[3],
                                                 float clear_depth = 1.0f) {
    constexpr int kW = 211, kH = 97;  // several bands, an odd width
    std::mt19937 rng(threads);
    const Mesh meshes[3] = {random_mesh(rng, triangles[0]), random_mesh(rng, triangles[1]),
                            random_mesh(rng, triangles[2])};
    ObjectState state;
    state.proj = hlsl::perspective_fov_rh(1.0, double(kW) / kH, 0.5, 20);
    state.light_dir = glm::normalize(hlsl::double3(-1, -1, -1));
    state.mat_diffuse = {0.9, 0.6, 0.3, 1}, state.light_ambient = {0.2, 0.2, 0.2, 1};
    const Program program;
    const Program::Globals globals = make_globals<Program::Globals>(state);
    DrawState deferred, additive;
    deferred.cull = additive.cull = CullMode::none;
    additive.blend = Blend::add;
    const hlsl::float4 background(0.1f, 0.2f, 0.3f, 1);

    RenderTarget framed(kW, kH, F);
    ThreadPool pool(threads);
    Frame frame(framed, pool);
    frame.clear(background, clear_depth);
    for (int d = 0; d < 3; ++d)
        if (triangles[d] > 0) frame.draw(program, globals, meshes[d], d == 1 ? additive : deferred);
    FrameAndImmediate stats{frame.finish(), {}};

    RenderTarget immediate(kW, kH, F);
    immediate.clear(background, clear_depth);
    const Viewport vp{kW, kH};
    for (int d = 0; d < 3; ++d) {
        std::vector<Vertex> shaded;
        run_vertex_stage(program, globals, meshes[d], shaded, pool);
        for (std::size_t i = 0; i + 2 < shaded.size(); i += 3) {
            Triangle t;
            if (setup_triangle(shaded[i], shaded[i + 1], shaded[i + 2], vp, CullMode::none, t) !=
                SetupResult::drawn)
                continue;
            if (d == 1)
                rasterize_rows(pixel_stage_of(program, globals), AnyPixels{.blend = Blend::add, .format = F},
                               t, vp, t.row_begin, t.row_end, immediate, stats.immediate);
            else
                rasterize_rows(pixel_stage_of(program, globals), DefaultPixels<F>{}, t, vp, t.row_begin,
                               t.row_end, immediate, stats.immediate);
        }
    }
    EXPECT_EQ(stats.framed.fragments_tested, stats.immediate.fragments_tested);
    EXPECT_EQ(stats.framed.fragments_written, stats.immediate.fragments_written);
    EXPECT_TRUE(same_bits(framed.depth(), immediate.depth()));
    if constexpr (F == ColorFormat::rgba8)
        EXPECT_EQ(framed.color_u8(), immediate.color_u8());
    else
        EXPECT_TRUE(same_bits(framed.color_f32(), immediate.color_f32()));
    return stats;
}

template <ColorFormat F>
void expect_deferred_matches_immediate(unsigned threads) {
    const FrameAndImmediate stats = expect_frame_matches_immediate<F>(threads, {120, 40, 120});
    EXPECT_LT(stats.framed.colors_computed, stats.immediate.colors_computed);  // overdrawn colours skipped
    EXPECT_GT(stats.immediate.fragments_written, 211u * 97u);                  // there is overdraw to skip
}

TEST(DeferredShading, GivesTheImmediateBytesRgba8) {
    expect_deferred_matches_immediate<ColorFormat::rgba8>(1);
    expect_deferred_matches_immediate<ColorFormat::rgba8>(3);
}
TEST(DeferredShading, GivesTheImmediateBytesRgba32f) {
    expect_deferred_matches_immediate<ColorFormat::rgba32f>(1);
    expect_deferred_matches_immediate<ColorFormat::rgba32f>(3);
}

// The band's lazy clear (band_target.hpp): pixels are cleared where something first draws, and the
// rest of each row is written as the clear values. A frame with a few triangles (most rows
// untouched or touched in part) and one with none give the bytes of a target cleared in full.
TEST(LazyClear, GivesTheBytesOfAFullClear) {
    const float depth = 0.9999f;  // not 1: untouched depth must be the clear value, not a default
    for (unsigned threads : {1u, 3u}) {
        const FrameAndImmediate few =
            expect_frame_matches_immediate<ColorFormat::rgba8>(threads, {2, 1, 2}, depth);
        EXPECT_GT(few.immediate.fragments_written, 0u);
        expect_frame_matches_immediate<ColorFormat::rgba32f>(threads, {2, 1, 2}, depth);
        const FrameAndImmediate none =
            expect_frame_matches_immediate<ColorFormat::rgba8>(threads, {0, 0, 0}, depth);
        EXPECT_EQ(none.immediate.fragments_tested, 0u);
        expect_frame_matches_immediate<ColorFormat::rgba32f>(threads, {0, 0, 0}, depth);
    }
}

}  // namespace
