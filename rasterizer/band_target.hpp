// band_target.hpp — the rows of one band, where a worker rasterizes them.
//
// A frame's draws go through a band one after another (stage4_bin.hpp). Each worker keeps the band's
// colour and depth in its own buffer, small enough to stay in its L2 (32 rows of 1920 px: 480 KiB),
// and the target's memory is touched once per frame: the frame's clear is done in the buffer (it
// never reaches memory as a pass of its own), the colour is streamed to the target at the end of the
// band without being read first (non-temporal stores), and the depth only if the target keeps it.
// On a 1080p frame that is 8 MiB of memory traffic instead of 64 (clear: 16 written and read for
// ownership, then read back and written again by the draws).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "hlsl.hpp"
#include "target.hpp"

namespace softvs {

struct ClearValues {
    hlsl::float4 color;
    float depth = 1.0f;
};

class BandTarget {
  public:
    // Rows [y0, y1) of `target`: cleared when `clear` is set, else the target's own (its depth, or
    // the clear depth 1 when it keeps none).
    void begin(const RenderTarget& target, int y0, int y1, const std::optional<ClearValues>& clear);
    // Writes the rows back: colour always, depth if the target keeps it.
    void end(RenderTarget& target) const;

    // The RenderTarget interface the scanline stage writes through (rows in the target's numbering).
    int width() const { return width_; }
    ColorFormat format() const { return format_; }
    float* depth_row(int y) { return depth_.data() + std::size_t(y - y0_) * std::size_t(width_); }
    std::uint8_t* color_u8_row(int y) {
        return color_u8_.data() + std::size_t(y - y0_) * std::size_t(width_) * 4;
    }
    float* color_f32_row(int y) { return color_f32_.data() + std::size_t(y - y0_) * std::size_t(width_) * 4; }

  private:
    int width_ = 0, y0_ = 0, y1_ = 0;
    ColorFormat format_ = ColorFormat::rgba8;
    std::vector<float> depth_, color_f32_;  // kept from band to band: no allocation per band
    std::vector<std::uint8_t> color_u8_;
};

}  // namespace softvs
