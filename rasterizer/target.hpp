// target.hpp — the framebuffer a draw writes: a colour buffer and a depth buffer.
//
// Colour is stored either as float RGBA (for EXR output and for tests that need unquantised values)
// or as RGBA8 UNORM (for 8-bit outputs: a quarter of the memory traffic). The conversion to 8 bits
// is D3D's UNORM rule: saturate, scale by 255, round to nearest (llvmpipe does the same).
// Depth is float, z in [0, 1], cleared to 1, tested with LESS (or not tested, for counting tests).
// Rows are stored top row first; pixel (x, y) has its centre at (x + 0.5, y + 0.5).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "hlsl.hpp"
#include "rounding.hpp"

namespace softvs {

enum class ColorFormat { rgba32f, rgba8 };

inline std::uint8_t to_unorm8(float c) {
    // saturate first (NaN -> 0), then round half to even in the current (nearest) rounding mode.
    return static_cast<std::uint8_t>(round_to_int(hlsl::saturate(c) * 255.0f));
}

class RenderTarget {
  public:
    // Limits checked before any allocation: each side at most kMaxSide (it keeps window coordinates
    // far inside the fixed-point range, see fixed_point.hpp), and at most kMaxPixels in all.
    static constexpr int kMaxSide = 32768;
    static constexpr long long kMaxPixels = 1ll << 27;  // 128 Mpx: 2.5 GiB as float colour + depth

    // A new target is cleared: colour (0, 0, 0, 0), depth 1. Without keep_depth it has no depth
    // buffer of its own: a frame's depth then lives only in the workers' band buffers
    // (band_target.hpp), for a render whose depth nobody reads (a quarter less memory traffic).
    RenderTarget(int width, int height, ColorFormat format, bool keep_depth = true);

    int width() const { return width_; }
    int height() const { return height_; }
    ColorFormat format() const { return format_; }
    bool keeps_depth() const { return !depth_.empty(); }

    void clear(hlsl::float4 color, float depth = 1.0f) { clear_rows(0, height_, color, depth); }
    void clear_rows(int y0, int y1, hlsl::float4 color, float depth);  // rows [y0, y1)

    float* depth_row(int y) { return depth_.data() + std::size_t(y) * width_; }
    float* color_f32_row(int y) { return color_f32_.data() + std::size_t(y) * width_ * 4; }
    std::uint8_t* color_u8_row(int y) { return color_u8_.data() + std::size_t(y) * width_ * 4; }
    const std::vector<float>& depth() const { return depth_; }
    const std::vector<float>& color_f32() const { return color_f32_; }
    const std::vector<std::uint8_t>& color_u8() const { return color_u8_; }

    // The colour at (x, y) as float RGBA, whatever the storage format.
    hlsl::float4 pixel(int x, int y) const;

  private:
    int width_, height_;
    ColorFormat format_;
    std::vector<float> color_f32_;
    std::vector<std::uint8_t> color_u8_;
    std::vector<float> depth_;
};

}  // namespace softvs
