// scene_util.hpp — whole scenes in tests: render one with chosen knobs, compare two images.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "scenes/render.hpp"
#include "test_util.hpp"

namespace softvs::test {

// Renders the scene into a float target (unless `format` says otherwise) on two threads.
inline RenderTarget render_with(const scenes::Scene& scene, scenes::Quality q = {},
                                const std::string& program = "", ColorFormat format = ColorFormat::rgba32f,
                                int width = 0, int height = 0) {
    scenes::RenderOptions o;
    o.format = format;
    o.quality = q;
    o.program = program;
    o.threads = 2;
    o.width = width, o.height = height;
    return std::move(scenes::render_scene(scene, o).target);
}

struct Diff {
    double max_abs = 0;   // largest RGB difference
    long differing = 0;   // pixels with any RGB difference
    long over_1_255 = 0;  // pixels with an RGB difference above 1/255
};
inline Diff diff(const RenderTarget& a, const RenderTarget& b) {
    Diff d;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const float4 p = a.pixel(x, y), q = b.pixel(x, y);
            double m = 0;
            for (int c = 0; c < 3; ++c) m = std::max(m, double(std::fabs(p[c] - q[c])));
            d.max_abs = std::max(d.max_abs, m);
            d.differing += m > 0;
            d.over_1_255 += m > 1.0 / 255;
        }
    return d;
}

// Pixels whose colour or depth is NaN or infinite.
inline long non_finite_pixels(const RenderTarget& t) {
    long n = 0;
    for (int y = 0; y < t.height(); ++y)
        for (int x = 0; x < t.width(); ++x) {
            const float4 p = t.pixel(x, y);
            n += !(std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) && std::isfinite(p.a) &&
                   std::isfinite(t.depth()[std::size_t(y) * std::size_t(t.width()) + std::size_t(x)]));
        }
    return n;
}

}  // namespace softvs::test
