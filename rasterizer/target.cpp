#include "target.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace softvs {

RenderTarget::RenderTarget(int width, int height, ColorFormat format)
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
    depth_.resize(n);
}

void RenderTarget::clear(hlsl::float4 color, float depth) {
    std::fill(depth_.begin(), depth_.end(), depth);
    if (format_ == ColorFormat::rgba32f) {
        for (std::size_t i = 0; i < color_f32_.size(); i += 4)
            for (int c = 0; c < 4; ++c) color_f32_[i + c] = color[c];
    } else {
        const std::uint8_t q[4] = {to_unorm8(color.r), to_unorm8(color.g), to_unorm8(color.b),
                                   to_unorm8(color.a)};
        for (std::size_t i = 0; i < color_u8_.size(); i += 4)
            for (int c = 0; c < 4; ++c) color_u8_[i + c] = q[c];
    }
}

hlsl::float4 RenderTarget::pixel(int x, int y) const {
    const std::size_t i = (std::size_t(y) * width_ + x) * 4;
    if (format_ == ColorFormat::rgba32f)
        return {color_f32_[i], color_f32_[i + 1], color_f32_[i + 2], color_f32_[i + 3]};
    return hlsl::float4(color_u8_[i], color_u8_[i + 1], color_u8_[i + 2], color_u8_[i + 3]) / 255.0f;
}

}  // namespace softvs
