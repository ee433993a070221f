// raster_rules_test — the rules a rasterizer must get exactly right: shared edges covered once,
// the top-left rule on exact pixel centres, the pixel-centre convention, perspective-correct and
// screen-linear interpolation against analytic values, and clipping that leaves no cracks.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "scenes/procedural.hpp"
#include "test_util.hpp"

namespace softvs::test {
namespace {

constexpr int kSize = 64;  // a power of two: pixel <-> clip conversions are exact

// Small triangles are covered by testing every pixel centre of their box instead of walking their
// edges (stage5_scanline.hpp); both must cover the same pixels, ties on centres included. Vertices on
// a quarter-pixel grid put many centres exactly on edges and vertices; some reach off the image.
TEST(Coverage, SmallTriangleBoxTestCoversWhatTheWalkCovers) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> quarter(-8, 4 * 12);  // -2 .. 12 px in quarter pixels
    const fixed::Grid grid{};
    constexpr int kWidth = 10, kHeight = 10;
    int compared = 0, covered_total = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        std::int32_t X[3], Y[3];
        for (int i = 0; i < 3; ++i) X[i] = quarter(rng) * 64, Y[i] = quarter(rng) * 64;
        const std::int64_t area2 = softvs::detail::signed_area2<std::int32_t, std::int64_t>(X, Y);
        if (area2 == 0) continue;
        if (area2 < 0) std::swap(X[1], X[2]), std::swap(Y[1], Y[2]);
        const auto y_min = std::min({Y[0], Y[1], Y[2]}), y_max = std::max({Y[0], Y[1], Y[2]});
        const int row_begin = int(std::max<std::int64_t>(0, grid.first_centre_at_or_after(y_min)));
        const int row_end = int(std::min<std::int64_t>(kHeight, grid.first_centre_at_or_after(y_max)));
        const softvs::detail::FixedEdges edges(X, Y);
        std::vector<std::array<std::int64_t, 5>> walked, boxed;  // row, x, E0, E1, E2
        softvs::detail::walk_spans(edges, grid, row_begin, row_end, kWidth,
                                   [&](int row, std::int64_t x0, std::int64_t x1, std::int64_t(&e)[3],
                                       const std::int64_t(&step)[3]) {
                                       for (std::int64_t x = x0; x < x1; ++x) {
                                           walked.push_back({row, x, e[0], e[1], e[2]});
                                           for (int i = 0; i < 3; ++i) e[i] += step[i];
                                       }
                                   });
        softvs::detail::cover_small(edges, grid, row_begin, row_end, kWidth,
                                    [&](int row, std::int64_t x, const std::int64_t(&e)[3]) {
                                        boxed.push_back({row, x, e[0], e[1], e[2]});
                                    });
        ASSERT_EQ(walked, boxed) << "trial " << trial << ": (" << X[0] << "," << Y[0] << ") (" << X[1] << ","
                                 << Y[1] << ") (" << X[2] << "," << Y[2] << ")";
        ++compared, covered_total += int(walked.size());
    }
    EXPECT_GT(compared, 15000);
    EXPECT_GT(covered_total, 100000);  // not a test of empty sets
}

// Setup drops a tiny triangle whose box holds one or two pixel centres when it covers neither
// (stage3_setup.hpp): exactly when the walk covers no pixel of it, and a kept one is set up as without
// the test. Vertices on a quarter-pixel grid (centres on edges and vertices) or anywhere on the
// subpixel grid, within a few pixels, some off the image.
TEST(Coverage, SetupDropsTheTinyTrianglesTheWalkLeavesEmpty) {
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> quarter(-4, 4 * 4), subpixel(-256, 4 * 256);
    const Viewport vp{3, 3};
    const ClipVertex<8> clip{0, 0, 0.5f, 1, 0.25f, 0.5f, 0.75f, 1};
    int dropped = 0, kept_few = 0;
    for (int trial = 0; trial < 50000; ++trial) {
        WindowVertex w[3]{};
        for (WindowVertex& v : w) {
            v.X = trial % 2 ? quarter(rng) * 64 : subpixel(rng),
            v.Y = trial % 2 ? quarter(rng) * 64 : subpixel(rng);
            v.z = 0.5f, v.w = 1, v.valid = true;
        }
        SetupTriangle<4> tested, untested;
        if (setup_triangle(clip, clip, clip, w[0], w[1], w[2], vp, CullMode::none, tested, CullMode::none,
                           true) != SetupResult::drawn)
            continue;
        setup_triangle(clip, clip, clip, w[0], w[1], w[2], vp, CullMode::none, untested, CullMode::none,
                       false);
        int covered = 0;
        if (untested.row_begin < untested.row_end)
            softvs::detail::walk_spans(softvs::detail::FixedEdges(untested.X.fixed, untested.Y.fixed),
                                       vp.grid, untested.row_begin, untested.row_end, vp.width,
                                       [&](int, std::int64_t x0, std::int64_t x1, std::int64_t(&)[3],
                                           const std::int64_t(&)[3]) { covered += int(x1 - x0); });
        const auto [x_min, x_max] = std::minmax({w[0].X, w[1].X, w[2].X});
        const std::int64_t columns =
            std::min<std::int64_t>(vp.width, vp.grid.first_centre_at_or_after(std::int64_t(x_max) + 1)) -
            std::max<std::int64_t>(0, vp.grid.first_centre_at_or_after(x_min));
        const bool few = columns * (untested.row_end - untested.row_begin) <= 2;
        const bool kept = tested.row_begin < tested.row_end;
        const std::string where = "trial " + std::to_string(trial);
        if (covered > 0) {
            ASSERT_TRUE(kept) << where;
            EXPECT_EQ(tested.row_begin, untested.row_begin) << where;
            EXPECT_EQ(tested.row_end, untested.row_end) << where;
            EXPECT_EQ(tested.inv_area2, untested.inv_area2) << where;
            kept_few += few;
        } else if (untested.row_begin < untested.row_end && few) {
            ASSERT_FALSE(kept) << where;
            ++dropped;
        }
    }
    EXPECT_GT(dropped, 2000);
    EXPECT_GT(kept_few, 2000);
}

// A grid of quads over the whole viewport, interior vertices jittered by whole subpixels (fixed
// seed), split along alternating diagonals. Every pixel must be written exactly once.
TEST(Coverage, JitteredGridCoversEveryPixelExactlyOnce) {
    for (unsigned seed : {1u, 2u, 3u}) {
        std::mt19937 rng(seed);
        std::uniform_int_distribution<int> jitter(-300, 300);  // in 1/256 px: up to 1.17 px
        constexpr int n = 8;
        float2 grid[n + 1][n + 1];
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) {
                const bool border_x = i == 0 || i == n, border_y = j == 0 || j == n;
                grid[j][i] = float2(float(i * kSize / n + (border_x ? 0 : jitter(rng) / 256.0)),
                                    float(j * kSize / n + (border_y ? 0 : jitter(rng) / 256.0)));
            }
        std::vector<float2> tris;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const float2 a = grid[j][i], b = grid[j][i + 1], c = grid[j + 1][i], d = grid[j + 1][i + 1];
                if ((i + j) % 2)
                    tris.insert(tris.end(), {a, b, d, a, d, c});
                else
                    tris.insert(tris.end(), {a, b, c, b, d, c});
            }
        RenderTarget t(kSize, kSize, ColorFormat::rgba32f);
        t.clear({0, 0, 0, 0});
        draw_clip_space(pixel_mesh(tris, kSize, kSize), t, counting_state());
        EXPECT_EQ(count_pixels_with(t, 1.0f), kSize * kSize) << "seed " << seed;
    }
}

// Two triangles split along the diagonal through the image centre (the line that cost PortableGL
// pixels, e87e324), both windings, every pixel once.
TEST(Coverage, DiagonalThroughCentreCoversEveryPixelOnce) {
    const float s = kSize;
    for (bool flip : {false, true}) {
        std::vector<float2> tris = flip ? std::vector<float2>{{0, 0}, {s, s}, {s, 0}, {0, 0}, {0, s}, {s, s}}
                                        : std::vector<float2>{{0, s}, {s, 0}, {0, 0}, {0, s}, {s, s}, {s, 0}};
        RenderTarget t(kSize, kSize, ColorFormat::rgba32f);
        t.clear({0, 0, 0, 0});
        draw_clip_space(pixel_mesh(tris, kSize, kSize), t, counting_state());
        EXPECT_EQ(count_pixels_with(t, 1.0f), kSize * kSize);
    }
}

// A fan of many thin triangles around the exact image centre, reaching past the viewport.
TEST(Coverage, FanAroundCentreCoversEveryPixelOnce) {
    const double c = kSize / 2.0, r = kSize * 1.5;
    constexpr int spokes = 360;
    std::vector<float2> tris;
    for (int k = 0; k < spokes; ++k) {
        const double a0 = 2 * std::numbers::pi * k / spokes, a1 = 2 * std::numbers::pi * (k + 1) / spokes;
        tris.push_back(float2(float(c), float(c)));
        tris.push_back(float2(float(c + r * std::cos(a0)), float(c + r * std::sin(a0))));
        tris.push_back(float2(float(c + r * std::cos(a1)), float(c + r * std::sin(a1))));
    }
    RenderTarget t(kSize, kSize, ColorFormat::rgba32f);
    t.clear({0, 0, 0, 0});
    draw_clip_space(pixel_mesh(tris, kSize, kSize), t, counting_state());
    EXPECT_EQ(count_pixels_with(t, 1.0f), kSize * kSize);
}

// Edges through exact pixel centres: the top and left edges own them, the bottom and right do not.
TEST(TopLeftRule, CentresOnEdgesBelongToTopAndLeftEdgesOnly) {
    // Upper-left triangle: top edge y = 1.5 and left edge x = 1.5 run through centres of row 1 and
    // column 1 (inside); its hypotenuse x + y = 7 is a right edge (centres on it are outside).
    // Lower-right triangle: bottom y = 5.5 and right x = 5.5 (outside), hypotenuse now a left edge.
    const std::vector<float2> upper = {{1.5f, 1.5f}, {5.5f, 1.5f}, {1.5f, 5.5f}};
    const std::vector<float2> lower = {{5.5f, 5.5f}, {1.5f, 5.5f}, {5.5f, 1.5f}};
    auto covered = [](const std::vector<float2>& tri) {
        RenderTarget t(kSize, kSize, ColorFormat::rgba32f);
        t.clear({0, 0, 0, 0});
        draw_clip_space(pixel_mesh(tri, kSize, kSize), t, counting_state());
        return t;
    };
    const RenderTarget a = covered(upper), b = covered(lower);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            const bool in_upper = x >= 1 && y >= 1 && x + y < 6;   // centre (x+.5)+(y+.5) < 7
            const bool in_lower = x <= 4 && y <= 4 && x + y >= 6;  // on the hypotenuse: included
            EXPECT_EQ(a.pixel(x, y).r, in_upper ? 1.0f : 0.0f) << "upper, pixel " << x << "," << y;
            EXPECT_EQ(b.pixel(x, y).r, in_lower ? 1.0f : 0.0f) << "lower, pixel " << x << "," << y;
        }
}

// A vertical edge exactly through centres on the right of a triangle, and the same on the left.
TEST(TopLeftRule, VerticalEdgesThroughCentres) {
    // Rectangle from x = 2.5 to x = 6.5 (both through centres), y from 2 to 4 (between centres):
    // columns 2..5 are covered (x = 2.5 left edge in, x = 6.5 right edge out).
    const std::vector<float2> quad = {{2.5f, 2}, {6.5f, 2}, {6.5f, 4}, {2.5f, 2}, {6.5f, 4}, {2.5f, 4}};
    RenderTarget t(kSize, kSize, ColorFormat::rgba32f);
    t.clear({0, 0, 0, 0});
    draw_clip_space(pixel_mesh(quad, kSize, kSize), t, counting_state());
    for (int y = 0; y < 6; ++y)
        for (int x = 0; x < 8; ++x)
            EXPECT_EQ(t.pixel(x, y).r, (x >= 2 && x <= 5 && y >= 2 && y <= 3) ? 1.0f : 0.0f) << x << "," << y;
}

// A quad whose corners sit on whole pixel coordinates covers exactly the pixels inside it: with
// centres at +0.5, corners (2,3)-(6,8) cover columns 2..5 and rows 3..7. (With D3D9's integer
// centres it would cover columns 3..6 and rows 4..8 instead.)
TEST(PixelCentres, PixelAlignedQuadCoversExactlyItsPixels) {
    const std::vector<float2> quad = {{2, 3}, {6, 3}, {6, 8}, {2, 3}, {6, 8}, {2, 8}};
    RenderTarget t(kSize, kSize, ColorFormat::rgba32f);
    t.clear({0, 0, 0, 0});
    const PipelineStats st = draw_clip_space(pixel_mesh(quad, kSize, kSize), t, counting_state());
    EXPECT_EQ(st.fragments_written, 20u);
    for (int y = 0; y < 12; ++y)
        for (int x = 0; x < 10; ++x)
            EXPECT_EQ(t.pixel(x, y).r, (x >= 2 && x < 6 && y >= 3 && y < 8) ? 1.0f : 0.0f) << x << "," << y;
}

// ---- interpolation -------------------------------------------------------------------------------

// A plane z = 1.5 + 0.5 x seen from the origin (left-handed, looking along +z), tilted in depth
// (w from 1 to 3 across it). For each pixel the expected world x is found by intersecting the
// pixel's ray with the plane in double; perspective-correct interpolation must match it to float
// precision, screen-linear must not. The corners project exactly onto the 1/256 px grid, so
// snapping (which legitimately moves attributes, D3D11 §15.16.2) plays no part.
TEST(Interpolation, PerspectiveCorrectMatchesRayPlaneIntersection) {
    const double fov = std::numbers::pi / 2;  // cot(fov/2) = 1
    const double4x4 proj = perspective_fov_lh(fov, 1.0, 0.5, 100.0);
    const Mesh plane = tilted_plane();
    ObjectState s;
    s.proj = proj;
    DrawState r;
    r.cull = CullMode::none;

    auto render = [&](auto program) {
        RenderTarget t(kSize, kSize, ColorFormat::rgba32f);
        t.clear({-100, 0, 0, 0});
        ThreadPool pool(1);
        draw(program, make_globals<typename decltype(program)::Globals>(s), plane, r, t, pool);
        return t;
    };
    const RenderTarget perspective = render(Select<0>{}), screen = render(Select<1>{}),
                       flat = render(Select<2>{});

    double max_err_persp = 0, max_err_affine_as_persp = 0;
    long covered = 0;
    for (int py = 0; py < kSize; ++py)
        for (int px = 0; px < kSize; ++px) {
            if (perspective.pixel(px, py).r == -100) continue;
            ++covered;
            // Ray through the pixel centre: direction (x_ndc, y_ndc, 1) in view space (cot = 1).
            const double xn = (px + 0.5) / kSize * 2 - 1;
            const double t_hit = 1.5 / (1.0 - 0.5 * xn);  // z = t = 1.5 + 0.5 * (t * xn)
            const double expected = t_hit * xn;
            max_err_persp = std::max(max_err_persp, std::fabs(perspective.pixel(px, py).r - expected));
            max_err_affine_as_persp =
                std::max(max_err_affine_as_persp, std::fabs(screen.pixel(px, py).r - expected));
        }
    EXPECT_GT(covered, kSize * kSize / 4);
    EXPECT_LT(max_err_persp, 2e-6) << "perspective-correct interpolation is off the analytic value";
    EXPECT_GT(max_err_affine_as_persp, 0.05) << "the noperspective varying should differ visibly here";

    // noperspective is linear in screen space: along a row it changes by the same amount per pixel.
    const int row = kSize / 2;
    std::vector<float> u;
    for (int px = 0; px < kSize; ++px)
        if (screen.pixel(px, row).r != -100) u.push_back(screen.pixel(px, row).r);
    ASSERT_GT(u.size(), 10u);
    const double step = (u.back() - u.front()) / double(u.size() - 1);
    for (std::size_t i = 0; i < u.size(); ++i) EXPECT_NEAR(u[i], u.front() + step * double(i), 2e-5);

    // Flat takes the provoking (first) vertex of each triangle: both triangles start at vertex 0,
    // x = -1.
    for (int py = 0; py < kSize; ++py)
        for (int px = 0; px < kSize; ++px)
            if (flat.pixel(px, py).r != -100) {
                EXPECT_EQ(flat.pixel(px, py).r, -1.0f);
            }
}

// ---- clipping ------------------------------------------------------------------------------------

// Just the position, and a constant colour.
struct WVP {
    static constexpr const char* name = "test_wvp";
    struct In {
        float4 POSITION;
    };
    struct Globals {
        float4x4 g_WVP;
    };
    struct Out {
        float4 SV_Position;
        float4 COLOR0;
    };
    Out operator()(const In& in, const Globals& g) const { return {mul(in.POSITION, g.g_WVP), {1, 0, 0, 1}}; }
};

// The camera at the centre of a sphere: every ray hits the sphere exactly once, so with no culling
// every pixel must be written exactly once — through triangles that cross the near plane and the
// w = 0 plane and are clipped. A crack or an overlap along a clipped shared edge would show.
TEST(Clipping, CameraInsideSphereCoversEveryPixelOnce) {
    const Mesh sphere = scenes::make_uv_sphere(48, 24);
    for (double yaw : {0.0, 0.3, 1.1}) {
        ObjectState s;
        s.world = rotation_yaw_pitch_roll(yaw, 0.4, 0.2);
        s.view = look_at_rh({0, 0, 0}, {0.3, 0.1, -1}, {0, 1, 0});
        s.proj = perspective_fov_rh(std::numbers::pi / 2, 1.0, 0.05, 10.0);
        RenderTarget t(kSize, kSize, ColorFormat::rgba32f);
        t.clear({0, 0, 0, 0});
        ThreadPool pool(2);
        const PipelineStats st =
            draw(WVP{}, make_globals<WVP::Globals>(s), sphere, counting_state(), t, pool);
        EXPECT_GT(st.triangles_clipped, 0u);
        EXPECT_EQ(count_pixels_with(t, 1.0f), kSize * kSize) << "yaw " << yaw;
    }
}

// A triangle reaching 1e7 px off screen (far past the guard band, so it is clipped) covers the
// pixel centres that are inside it, evaluated analytically in double.
TEST(Clipping, HugeTriangleCoversWhatIsInsideIt) {
    const float2 A(-1e7f, 10.0f), B(1e7f, 50.0f), C(32.0f, -1e7f);
    RenderTarget t(kSize, kSize, ColorFormat::rgba32f);
    t.clear({0, 0, 0, 0});
    const PipelineStats st = draw_clip_space(pixel_mesh({A, B, C}, kSize, kSize), t, counting_state());
    EXPECT_EQ(st.triangles_clipped, 1u);
    auto edge = [](float2 p, float2 q, double x, double y) {
        return (double(q.x) - p.x) * (y - p.y) - (double(q.y) - p.y) * (x - p.x);
    };
    long mismatches = 0, covered = 0;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const double cx = x + 0.5, cy = y + 0.5;
            const double e0 = edge(A, B, cx, cy), e1 = edge(B, C, cx, cy), e2 = edge(C, A, cx, cy);
            const bool expect = (e0 > 0 && e1 > 0 && e2 > 0) || (e0 < 0 && e1 < 0 && e2 < 0);
            covered += t.pixel(x, y).r == 1.0f;
            mismatches += expect != (t.pixel(x, y).r == 1.0f);
        }
    EXPECT_GT(covered, kSize * 10);
    // Clipped vertices are rounded to float 1e7 px away, which can move an edge on screen by a
    // fraction of a subpixel: centres that close to the long edge may go either way (at most one
    // per column).
    EXPECT_LE(mismatches, kSize);
}

// Setup at the very edge of the fixed-point range (|X| = 2^30, fixed_point.hpp): differences of two
// coordinates need 32 bits and must be taken in 64-bit arithmetic (the sanitizer build catches an
// overflow), and twice the area comes out exact.
TEST(Setup, ExactAtTheEdgeOfTheFixedPointRange) {
    const Viewport vp{1024, 1024};
    // x/w = -8193 and 8191 put x_window at -2^22 and +2^22 px: X = -2^30 and 2^30.
    const ClipVertex<8> a{-8193, 1, 0.5f, 1, 0, 0, 0, 1}, b{8191, 1, 0.5f, 1, 0, 0, 0, 1},
        c{0, -1, 0.5f, 1, 0, 0, 0, 1};
    SetupTriangle<4> t;
    ASSERT_EQ(setup_triangle(a, b, c, vp, CullMode::none, t), SetupResult::drawn);
    EXPECT_EQ(t.X.fixed[0], -(1 << 30));
    EXPECT_TRUE(t.X.fixed[1] == (1 << 30) || t.X.fixed[2] == (1 << 30));  // b, wherever orientation put it
    // Base 2^31 (fixed), height 1024 px = 2^18 (fixed): area2 = 2^49, a power of two, so its inverse
    // is exact.
    EXPECT_EQ(t.inv_area2, std::ldexp(1.0f, -49));
}

}  // namespace
}  // namespace softvs::test
