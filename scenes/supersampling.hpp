// supersampling.hpp — more than one sample per pixel: where the samples are, and how they are
// resolved into the image (render.cpp draws the frame once per sample position).
#pragma once

#include <utility>
#include <vector>

#include "rasterizer/target.hpp"

namespace softvs::scenes {

enum class SamplePattern { ordered, rotated };

// The sample positions of a pattern, in pixels relative to the pixel centre. Throws
// std::invalid_argument for a count other than 1, 4, 16 or 64.
std::vector<std::pair<double, double>> sample_offsets(int samples, SamplePattern pattern);

// The box filter: the mean of `count` samples summed in `sum` (RGBA, double), into `out` in its
// format (an 8-bit one encoded to sRGB when `srgb`); depth from the last sample's target.
void resolve_box(const std::vector<double>& sum, int count, const RenderTarget& last, RenderTarget& out,
                 bool srgb = false);

}  // namespace softvs::scenes
