#include "target.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace softvs {

RenderTarget::RenderTarget(int width, int height, ColorFormat format, bool keep_depth)
    : width_(width), height_(height), format_(format) {
    if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide ||
        static_cast<long long>(width) * height > kMaxPixels)
        throw std::invalid_argument("image size " + std::to_string(width) + "x" + std::to_string(height) +
                                    " is outside 1.." + std::to_string(kMaxSide) + " per side and " +
                                    std::to_string(kMaxPixels) + " pixels in all");
    const std::size_t n = std::size_t(width) * height;
    if (format == ColorFormat::rgba32f)
        color_f32_.resize(n * 4);
    else
        color_u8_.resize(n * 4);
    if (keep_depth) depth_.assign(n, 1.0f);
}

void RenderTarget::clear_rows(int y0, int y1, hlsl::float4 color, float depth) {
    if (y0 >= y1) return;
    const std::size_t row = std::size_t(width_);
    if (keeps_depth()) std::fill(depth_.begin() + y0 * row, depth_.begin() + y1 * row, depth);
    // Fill row y0 pixel by pixel, then copy it: a memcpy streams at memory speed, a per-channel loop
    // does not (the clear of a 1080p target is a large share of a light frame).
    auto fill = [&](auto* data, const auto(&px)[4]) {
        auto* first = data + y0 * row * 4;
        for (std::size_t x = 0; x < row; ++x) std::copy(px, px + 4, first + 4 * x);
        for (int y = y0 + 1; y < y1; ++y) std::copy(first, first + 4 * row, data + y * row * 4);
    };
    if (format_ == ColorFormat::rgba32f) {
        const float px[4] = {color.r, color.g, color.b, color.a};
        fill(color_f32_.data(), px);
    } else {
        const std::uint8_t px[4] = {to_unorm8(color.r), to_unorm8(color.g), to_unorm8(color.b),
                                    to_unorm8(color.a)};
        fill(color_u8_.data(), px);
    }
}

hlsl::float4 RenderTarget::pixel(int x, int y) const {
    const std::size_t i = (std::size_t(y) * width_ + x) * 4;
    if (format_ == ColorFormat::rgba32f)
        return {color_f32_[i], color_f32_[i + 1], color_f32_[i + 2], color_f32_[i + 3]};
    return hlsl::float4(color_u8_[i], color_u8_[i + 1], color_u8_[i + 2], color_u8_[i + 3]) / 255.0f;
}

}  // namespace softvs
