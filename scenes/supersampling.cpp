#include "supersampling.hpp"

#include <algorithm>
#include <stdexcept>

#include "rasterizer/texture.hpp"

namespace softvs::scenes {

std::vector<std::pair<double, double>> sample_offsets(int samples, SamplePattern pattern) {
    if (samples == 1) return {{0.0, 0.0}};
    if (samples != 4 && samples != 16 && samples != 64)
        throw std::invalid_argument("samples per pixel must be 1, 4, 16 or 64");
    std::vector<std::pair<double, double>> s;
    if (pattern == SamplePattern::ordered) {
        const int n = samples == 4 ? 2 : samples == 16 ? 4 : 8;  // an n x n grid of points, evenly spaced
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) s.emplace_back((i + 0.5) / n - 0.5, (j + 0.5) / n - 0.5);
        return s;
    }
    if (samples == 64) {
        // The reference's pattern (tools/tradeoff.hpp): one sample in each cell of an 8 x 8 grid and
        // each of the 64 rows and columns of the 64 x 64 grid ("n-rooks"), so near-horizontal and
        // near-vertical edges get 64 coverage levels. Different from every pattern it judges.
        for (int j = 0; j < 8; ++j)
            for (int i = 0; i < 8; ++i)
                s.emplace_back((i + (j + 0.5) / 8) / 8 - 0.5, (j + (i + 0.5) / 8) / 8 - 0.5);
        return s;
    }
    // D3D11's standard sample patterns (in 1/16 px), rotated grids: no two samples share a row or a
    // column, so near-horizontal and near-vertical edges get 4 or 16 coverage levels.
    static constexpr int kRotated4[4][2] = {{-2, -6}, {6, -2}, {-6, 2}, {2, 6}};
    static constexpr int kRotated16[16][2] = {{1, 1},  {-1, -3}, {-3, 2}, {4, -1}, {-5, -2}, {2, 5},
                                              {5, 3},  {3, -5},  {-2, 6}, {0, -7}, {-4, -6}, {-6, 4},
                                              {-8, 0}, {7, -4},  {6, 7},  {-7, -8}};
    for (int k = 0; k < samples; ++k) {
        const int* o = samples == 4 ? kRotated4[k] : kRotated16[k];
        s.emplace_back(o[0] / 16.0, o[1] / 16.0);
    }
    return s;
}

// The box filter: the mean of the samples, into the output's format; depth from the last sample.
// The sum is kept in double: up to 64 float samples of one magnitude add exactly (24 + 6 bits < 53),
// so a pixel whose samples all agree resolves to exactly that value, and the mean is rounded to
// float once.
void resolve_box(const std::vector<double>& sum, int count, const RenderTarget& last, RenderTarget& out,
                 bool srgb) {
    const int w = out.width();
    for (int y = 0; y < out.height(); ++y) {
        const double* src = sum.data() + std::size_t(y) * w * 4;
        if (out.format() == ColorFormat::rgba32f) {
            float* dst = out.color_f32_row(y);
            for (int i = 0; i < w * 4; ++i) dst[i] = float(src[i] / count);
        } else {
            std::uint8_t* dst = out.color_u8_row(y);
            for (int i = 0; i < w * 4; ++i) {
                const float c = float(src[i] / count);
                dst[i] = to_unorm8(srgb && i % 4 != 3 ? linear_to_srgb(hlsl::saturate(c)) : c);
            }
        }
    }
    if (out.keeps_depth()) std::copy(last.depth().begin(), last.depth().end(), out.depth_row(0));
}

}  // namespace softvs::scenes
