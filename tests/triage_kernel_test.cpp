// triage_kernel_test.cpp — the triage kernels (AVX2's, AVX-512's) decide each triangle as setup does: random
// index lists over window vertices of every kind (tiny triangles about the pixel centres, ties on them,
// degenerate and huge ones up to the guard band, vertices outside a plane or not valid, indices past
// the end), under every grid, culling and a few viewports, for every count and start of a call.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "rasterizer/coverage.hpp"
#include "rasterizer/span_kernel.hpp"
#include "rasterizer/stage3_setup.hpp"

namespace {

using namespace softvs;
using span::Triage;

// The class setup gives triangle (ia, ib, ic): what the kernel must give.
Triage expected_class(const std::vector<WindowVertex>& windows, std::uint32_t ia, std::uint32_t ib,
                      std::uint32_t ic, const Viewport& vp, CullMode cull) {
    if (ia >= windows.size() || ib >= windows.size() || ic >= windows.size()) return Triage::setup;
    const WindowVertex &a = windows[ia], &b = windows[ib], &c = windows[ic];
    if (a.X == kUnreadyX || b.X == kUnreadyX || c.X == kUnreadyX) return Triage::setup;
    const ClipVertex<4> none{};
    SetupTriangle<0> t;
    const SetupResult r = setup_triangle(none, none, none, a, b, c, vp, cull, t, CullMode::none, true);
    if (r == SetupResult::culled) return Triage::culled;
    EXPECT_EQ(r, SetupResult::drawn);
    if (t.row_begin >= t.row_end) return Triage::nothing;
    return detail::fixed_area2(a, b, c) > 0 ? Triage::clockwise : Triage::counter_clockwise;
}

// A ready window vertex (valid, inside every plane) at (X, Y).
WindowVertex ready_at(std::int64_t X, std::int64_t Y) {
    WindowVertex v{};
    v.X = std::int32_t(X), v.Y = std::int32_t(Y), v.z = 0.5f, v.w = 1.0f, v.valid = true;
    return v;
}

// Window vertices of every kind for the grid of `bits` and a width x height viewport: most in small
// clusters about pixel centres (so that triangles of three neighbours are a pixel or less, their
// boxes of one or two centres), some on the centres exactly, some far off or huge, some not ready.
std::vector<WindowVertex> random_windows(std::mt19937& rng, const fixed::Grid& grid, int width, int height,
                                         std::size_t count) {
    const std::int64_t one = grid.one, guard = std::int64_t(grid.guard_window) * one;
    std::uniform_int_distribution<int> kind(0, 19), px(-2, width + 1), py(-2, height + 1);
    std::uniform_int_distribution<std::int64_t> sub(-10 * one, 10 * one), tiny(-one, one), far(-guard, guard);
    std::vector<WindowVertex> windows;
    std::int64_t cx = 0, cy = 0;  // the current cluster's centre
    for (std::size_t i = 0; i < count; ++i) {
        if (i % 6 == 0) cx = px(rng) * one + grid.half, cy = py(rng) * one + grid.half;
        switch (kind(rng)) {
            case 0:  // far off, up to the guard band
                windows.push_back(ready_at(far(rng), far(rng)));
                break;
            case 1:  // exactly on a pixel centre
                windows.push_back(ready_at(cx, cy));
                break;
            case 2:  // a few pixels off
                windows.push_back(ready_at(cx + sub(rng), cy + sub(rng)));
                break;
            case 3: {  // outside a plane, or not valid (as the vertex stage writes them)
                WindowVertex v = ready_at(cx, cy);
                v.X = kUnreadyX, v.code = std::uint8_t(1 + kind(rng) % 64), v.valid = kind(rng) % 2;
                windows.push_back(v);
                break;
            }
            default:  // within a pixel of the cluster's centre
                windows.push_back(ready_at(cx + tiny(rng), cy + tiny(rng)));
        }
    }
    return windows;
}

// Index triples: mostly neighbours (small triangles), some anywhere, some repeated (degenerate),
// some past the last vertex.
std::vector<std::uint32_t> random_indices(std::mt19937& rng, std::uint32_t vertices, std::size_t triangles) {
    std::uniform_int_distribution<int> kind(0, 15);
    std::uniform_int_distribution<std::uint32_t> any(0, vertices - 1), near(0, 5),
        past(vertices, vertices + 3);
    std::vector<std::uint32_t> indices;
    for (std::size_t t = 0; t < triangles; ++t) {
        const std::uint32_t base = any(rng) / 6 * 6;
        for (int v = 0; v < 3; ++v) {
            const int k = kind(rng);
            std::uint32_t i = k == 0   ? any(rng)
                              : k == 1 ? past(rng)
                                       : std::min(vertices - 1, base + near(rng));
            if (k == 2 && v > 0) i = indices.back();  // a repeated vertex: zero area
            indices.push_back(i);
        }
    }
    return indices;
}

// The triage kernels of the instruction sets this CPU has (AVX2's and AVX-512's; SSE2 has none).
std::vector<span::Kernels> triage_kernels() {
    std::vector<span::Kernels> out;
    for (const span::Isa isa : {span::Isa::sse2, span::Isa::avx2, span::Isa::avx512}) {
        if (!span::supported(isa)) {
            std::printf("SKIPPED: this CPU has no %s\n", std::string(span::to_string(isa)).c_str());
            continue;
        }
        const span::Kernels k = span::kernels_for(isa);
        EXPECT_EQ(k.triage == nullptr, isa == span::Isa::sse2) << span::to_string(isa);
        if (k.triage) out.push_back(k);
    }
    return out;
}
#define SOFTVS_NEEDS_TRIAGE_KERNELS(kernels) \
    if (kernels.empty()) GTEST_SKIP() << "SKIPPED: this CPU has neither AVX2 nor AVX-512"

// Why: the kernel's classes stand for setup's own decisions, so each triangle's must be the one
// setup reaches (or `setup`, for setup to decide); all five classes must occur, every grid, every
// culling.
TEST(TriageKernel, GivesSetupsDecisionForEveryTriangle) {
    const auto kernels = triage_kernels();
    SOFTVS_NEEDS_TRIAGE_KERNELS(kernels);
    std::mt19937 rng(7);
    std::array<std::size_t, 5> seen{};
    for (const int bits : {4, 8, 12, 16})
        for (const auto& [width, height] : {std::pair{640, 480}, {1, 1}, {33, 17}})
            for (const CullMode cull : {CullMode::none, CullMode::clockwise, CullMode::counter_clockwise}) {
                const Viewport vp{width, height, 0, 0, fixed::Grid::with_bits(bits), false};
                const auto windows = random_windows(rng, vp.grid, width, height, 600);
                const auto indices = random_indices(rng, std::uint32_t(windows.size()), 2000);
                const span::TriageParams p{indices.data(),
                                           windows.data(),
                                           std::uint32_t(windows.size()),
                                           cull == CullMode::clockwise,
                                           cull == CullMode::counter_clockwise,
                                           bits,
                                           width,
                                           height};
                for (const span::Kernels& k : kernels) {
                    std::vector<Triage> classes(indices.size() / 3);
                    k.triage(p, 0, classes.size(), classes.data());
                    for (std::size_t t = 0; t < classes.size(); ++t) {
                        const Triage want = expected_class(windows, indices[3 * t], indices[3 * t + 1],
                                                           indices[3 * t + 2], vp, cull);
                        ASSERT_EQ(int(classes[t]), int(want))
                            << span::to_string(k.isa) << ", triangle " << t << ", " << bits << " bits, "
                            << width << "x" << height << ", cull " << int(cull);
                        ++seen[std::size_t(want)];
                    }
                }
            }
    for (std::size_t k = 0; k < seen.size(); ++k) EXPECT_GT(seen[k], 100u) << "class " << k;
}

// Why: coverage.hpp's kTinyExtent is copied into the kernel. A sliver reaching into the viewport's
// left edge has a box of one centre, (0.5, 10.5) px, which it passes above without covering it:
// setup's centre test drops it when it is less than kTinyExtent px wide, and sets it up (the test
// answers "covers" for anything wider) when it is exactly that wide; so must the kernel.
TEST(TriageKernel, TheCentreTestStopsAtTheTinyExtent) {
    const auto kernels = triage_kernels();
    SOFTVS_NEEDS_TRIAGE_KERNELS(kernels);
    const Viewport vp{640, 480};
    const std::int64_t one = vp.grid.one, extent = detail::kTinyExtent * one;
    for (const std::int64_t width : {extent - 1, extent}) {
        // From (0.6 px - width, 10.3 px) to (0.6, 10.7) and (0.6, 10.65): at x = 0.5 it spans
        // y = 10.65 .. 10.7, below the centre.
        const std::int64_t right = one * 6 / 10;
        const std::vector<WindowVertex> windows = {ready_at(right - width, one * 103 / 10),
                                                   ready_at(right, one * 107 / 10),
                                                   ready_at(right, one * 1065 / 100)};
        const std::vector<std::uint32_t> indices = {0, 1, 2, 0, 2, 1};  // both windings
        const span::TriageParams p{indices.data(), windows.data(), 3,        false,
                                   false,          vp.grid.bits,   vp.width, vp.height};
        for (const span::Kernels& k : kernels) {
            Triage classes[2];
            k.triage(p, 0, 2, classes);
            for (int t = 0; t < 2; ++t) {
                const Triage want = expected_class(windows, indices[3 * t], indices[3 * t + 1],
                                                   indices[3 * t + 2], vp, CullMode::none);
                EXPECT_EQ(want == Triage::nothing, width < extent)
                    << "the sliver is not the case it is meant to be";
                EXPECT_EQ(int(classes[t]), int(want))
                    << span::to_string(k.isa) << ", width " << width << ", triangle " << t;
            }
        }
    }
}

// Why: setup calls the kernel for blocks of any length from any triangle on; it must read and
// write those triangles only (the classes past them are left as they were).
TEST(TriageKernel, DecidesExactlyTheTrianglesAsked) {
    const auto kernels = triage_kernels();
    SOFTVS_NEEDS_TRIAGE_KERNELS(kernels);
    std::mt19937 rng(3);
    const Viewport vp{64, 48};
    const auto windows = random_windows(rng, vp.grid, vp.width, vp.height, 120);
    const auto indices = random_indices(rng, std::uint32_t(windows.size()), 100);
    const span::TriageParams p{indices.data(), windows.data(), std::uint32_t(windows.size()),
                               false,          true,           vp.grid.bits,
                               vp.width,       vp.height};
    for (std::size_t first = 0; first < 40; first += 13)
        for (std::size_t count = 1; count <= 40; ++count) {
            // The index list ends right after the last triangle asked for (AddressSanitizer sees a
            // scalar read past it; AVX-512's masked loads do not read there).
            const std::vector<std::uint32_t> exact(indices.begin(), indices.begin() + 3 * (first + count));
            span::TriageParams q = p;
            q.indices = exact.data();
            for (const span::Kernels& kernel : kernels) {
                std::vector<Triage> classes(count + 20, Triage(0xee));
                kernel.triage(q, first, count, classes.data());
                for (std::size_t k = 0; k < count; ++k) {
                    const std::size_t t = first + k;
                    ASSERT_EQ(int(classes[k]),
                              int(expected_class(windows, indices[3 * t], indices[3 * t + 1],
                                                 indices[3 * t + 2], vp, CullMode::counter_clockwise)))
                        << span::to_string(kernel.isa) << ", first " << first << ", count " << count
                        << ", triangle " << k;
                }
                for (std::size_t k = count; k < classes.size(); ++k) ASSERT_EQ(int(classes[k]), 0xee);
            }
        }
}

}  // namespace
