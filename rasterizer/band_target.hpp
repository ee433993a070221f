// band_target.hpp — the rows of one band, where a worker rasterizes them.
//
// A frame's draws go through a band one after another (stage4_bin.hpp). Each worker keeps the band's
// colour and depth in its own buffer, small enough to stay in its L2 (32 rows of 1920 px: 480 KiB),
// and the target's memory is touched once per frame: the frame's clear is done in the buffer (it
// never reaches memory as a pass of its own), the colour is written to the target at the end of the
// band by the CPU's string instructions (whole cache lines, not read first), and the depth only if the
// target keeps it.
// On a 1080p frame that is 8 MiB of memory traffic instead of 64 (clear: 16 written and read for
// ownership, then read back and written again by the draws). And the clear is lazy: a row's pixels
// are cleared in the buffer when something first draws there (touch), and end() writes the clear
// colour straight to the rest of the row, so a sphere over a quarter of the frame clears and copies
// about a quarter of it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "hlsl.hpp"
#include "span_kernel.hpp"
#include "target.hpp"

namespace softvs {

struct ClearValues {
    hlsl::float4 color;
    float depth = 1.0f;
};

// A triangle whose colour is deferred (see BandTarget): the span kernel's constants and its edge
// functions as planes, E_i(x, row) = c_i + rx_i*x + ry_i*row at pixel centres, exact in int64 (the
// same polynomial as FixedEdges::at, and its bound: fixed_point.hpp).
struct DeferredTriangle {
    span::GouraudTriangle g;
    std::int64_t c[3], rx[3], ry[3];
    bool exact;  // area2 < 2^53: the kernels' doubles hold every E exactly (span_kernel.hpp)
};

// Deferred shading. Under the default state a fragment's colour depends on its triangle and pixel
// only, and the last fragment to pass the depth test is the one the pixel keeps; so for a large
// triangle drawn by the span kernel, stage 5 does the depth test and write and records the triangle's
// id per pixel (once the band is drawn over, see overdrawn()), and resolve() computes each kept pixel's
// colour once, with the same operations the fragment would have used (so the same bytes). Overdrawn fragments
// are depth-tested and written but their colours, which no pixel keeps, are never computed. A draw that
// writes colour itself (small triangles, which are set up per pixel anyway, clear the id of each pixel they
// write; any other pixel state or program resolves first) keeps the order exact.
class BandTarget {
  public:
    static constexpr std::uint32_t kNoTriangle = ~std::uint32_t(0);
    // Rows [y0, y1) of `target`: cleared when `clear` is set, else the target's own (its depth, or
    // the clear depth 1 when it keeps none).
    void begin(const RenderTarget& target, int y0, int y1, const std::optional<ClearValues>& clear);
    // Writes the rows back: colour always, depth if the target keeps it.
    void end(RenderTarget& target) const;

    // Pixels [x0, x1) of row y are about to be read or written: a cleared band clears them now if
    // nothing has touched them in this frame. Each row's touched pixels are one range, widened.
    void touch(int y, int x0, int x1) {
        const Range& r = ready_[std::size_t(y - y0_)];
        if (x0 < r.lo || x1 > r.hi) widen(y, x0, x1);
    }
    // The same for pixels [x0, x1) of each of rows [y_begin, y_end).
    void touch_rows(int y_begin, int y_end, int x0, int x1) {
        const Range* r = ready_.data() + (y_begin - y0_);
        for (int y = y_begin; y < y_end; ++y, ++r)
            if (x0 < r->lo || x1 > r->hi) widen(y, x0, x1);
    }

    // The RenderTarget interface the scanline stage writes through (rows in the target's numbering).
    int width() const { return width_; }
    ColorFormat format() const { return format_; }
    float* depth_row(int y) { return depth_.data() + std::size_t(y - y0_) * std::size_t(width_); }
    std::uint8_t* color_u8_row(int y) {
        return color_u8_.data() + std::size_t(y - y0_) * std::size_t(width_) * 4;
    }
    float* color_f32_row(int y) { return color_f32_.data() + std::size_t(y - y0_) * std::size_t(width_) * 4; }

    // Deferred triangles: their ids (from defer), recorded per pixel (id_row, valid while deferring),
    // and resolved into colour. resolve() returns the pixels it coloured.
    // Between resolves, ids are kNoTriangle outside each row's marked range [lo, hi): resolve scans
    // and resets only what was marked, so a band costs in proportion to what it deferred.
    std::uint32_t defer(const DeferredTriangle& t);
    bool deferring() const { return !deferred_.empty(); }
    // Deferral pays only where pixels are drawn over: a band defers once the fragments written to it
    // in this frame outnumber half its pixels (before that, deferring would only add a pass). Monotone
    // within a frame, so a band that defers keeps deferring; either way the bytes are the same.
    void count_written(std::uint64_t n) { written_ += n; }
    bool overdrawn() const { return 2 * written_ > std::uint64_t(y1_ - y0_) * std::uint64_t(width_); }
    std::uint32_t* id_row(int y) { return ids_.data() + std::size_t(y - y0_) * std::size_t(width_); }
    void mark(int y, int x0, int x1) {
        Range& r = marked_[std::size_t(y - y0_)];
        r.lo = std::min(r.lo, x0), r.hi = std::max(r.hi, x1);
    }
    std::uint64_t resolve();

  private:
    void resolve_run(const DeferredTriangle& t, int row, int x0, int x1);
    void widen(int y, int x0, int x1);
    void clear_pixels(int y, int x0, int x1);

    struct Range {
        int lo = std::numeric_limits<int>::max(), hi = 0;
    };
    std::optional<ClearValues> clear_;     // set: the band was cleared, lazily (ready_)
    std::vector<std::uint8_t> clear_row_;  // a row of the clear colour as the target stores it
    std::vector<Range> ready_;             // per row: the pixels cleared or loaded so far
    std::uint64_t written_ = 0;            // fragments written to the band in this frame
    std::vector<DeferredTriangle> deferred_;
    std::vector<std::uint32_t> ids_;  // kNoTriangle outside the marked ranges
    std::vector<Range> marked_;       // per row
    int width_ = 0, y0_ = 0, y1_ = 0;
    ColorFormat format_ = ColorFormat::rgba8;
    std::vector<float> depth_, color_f32_;  // kept from band to band: no allocation per band
    std::vector<std::uint8_t> color_u8_;
};

}  // namespace softvs
