// view_legend.hpp — a debug view's scale written under it (`softvs render --view`): the colour
// ramp, and what its two ends stand for, on a strip added below the image (the view's own pixels
// are left as they are).
#pragma once

#include "scenes/views.hpp"

namespace softvs::cli {

inline constexpr int kLegendHeight = 36;  // px added below the image

// The view with its legend below: the same format, kLegendHeight rows taller. Throws ImageError
// when OpenImageIO's module or the font is missing.
RenderTarget with_legend(const RenderTarget& view, const scenes::ViewScale& scale);

}  // namespace softvs::cli
