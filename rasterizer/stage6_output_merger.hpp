// stage6_output_merger.hpp — what happens to a covered sample after interpolation: the depth test,
// the depth write and the colour write (D3D's output-merger stage), and which of that is compiled in.
//
// A PixelState says how fragments are interpolated and merged. Two kinds exist:
//   - DefaultPixels<F>: the state scenes draw with (LESS, depth write, replace, perspective-correct,
//     8 subpixel bits), every field a constant, so the per-pixel and per-row code has no branch on
//     state and the grid's shifts are constants;
//   - AnyPixels: every field a runtime value (depth tests, additive blend, affine interpolation, the
//     grid), tested per fragment and per row; the branches are always predicted, but they and the
//     lost constant folding cost 22 % more instructions on the lpbench frame (callgrind, one frame of
//     bench_stages BM_Frame_AnyPixelState against BM_Frame_Specialised), which is why the default
//     keeps its own instantiation.
// Frame::draw picks DefaultPixels for the default state and AnyPixels for everything else.
#pragma once

#include <algorithm>
#include <cstdint>

#include "draw_state.hpp"
#include "target.hpp"

namespace softvs {

template <ColorFormat F>
struct DefaultPixels {
    static constexpr DepthTest depth_test = DepthTest::less;
    static constexpr bool depth_write = true;
    static constexpr Blend blend = Blend::replace;
    static constexpr bool affine = false;
    static constexpr ColorFormat format = F;
    static constexpr bool default_grid = true;  // 8 subpixel bits, fixed-point edges: constants
};

struct AnyPixels {
    DepthTest depth_test = DepthTest::less;
    bool depth_write = true;
    Blend blend = Blend::replace;
    bool affine = false;
    ColorFormat format = ColorFormat::rgba8;
    static constexpr bool default_grid = false;  // the draw's grid and edge mode (Viewport)
};

inline bool is_default_pixel_state(const DrawState& s) {
    return s.depth_test == DepthTest::less && s.depth_write && s.blend == Blend::replace &&
           s.raster == kDefaultRaster && !s.trace;
}

// The depth test of a fragment at depth z against the stored depth; NaN fails LESS and GREATER.
template <typename S>
inline bool depth_passes(const S& state, float z, float stored) {
    if (state.depth_test == DepthTest::less) return z < stored;
    if (state.depth_test == DepthTest::greater) return z > stored;
    return true;
}

// The colour write: replace, or add (saturating for 8 bits), into the target's format.
template <typename S, typename Target>
inline void write_color(const S& state, Target& target, int row, std::int64_t x, const hlsl::float4& c) {
    if (state.format == ColorFormat::rgba32f) {
        float* dst = target.color_f32_row(row) + 4 * x;
        for (int ch = 0; ch < 4; ++ch) dst[ch] = state.blend == Blend::add ? dst[ch] + c[ch] : c[ch];
    } else {
        std::uint8_t* dst = target.color_u8_row(row) + 4 * x;
        for (int ch = 0; ch < 4; ++ch) {
            const std::uint8_t q = to_unorm8(c[ch]);
            dst[ch] = state.blend == Blend::add ? std::uint8_t(std::min(255, dst[ch] + q)) : q;
        }
    }
}

}  // namespace softvs
