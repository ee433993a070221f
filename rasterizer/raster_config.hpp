// raster_config.hpp — precision knobs of the rasterizer, chosen per draw and compiled in.
//
// A RasterConfig is a template argument of setup and of the scanline loop (a C++20 class-type
// template parameter), so a knob costs nothing where it is not used: the default configuration runs
// exactly the code it would run if the knob did not exist. Only the configurations listed in
// kRasterConfigs are compiled; anything else is refused when the draw is made.
#pragma once

#include <string>

namespace softvs {

struct RasterConfig {
    int subpixel_bits = 8;  // 4, 8 (D3D11's), 12 or 16: the snapping grid of setup (fixed_point.hpp)
    bool affine = false;    // interpolate perspective varyings linearly in screen space (wrong on purpose:
                            // the PS1 look; it shows what perspective correction buys)
    constexpr bool operator==(const RasterConfig&) const = default;
};

inline constexpr RasterConfig kRasterConfigs[] = {{8, false}, {4, false}, {12, false}, {16, false}, {8, true}};

inline std::string to_string(const RasterConfig& c) {
    return "subpixel " + std::to_string(c.subpixel_bits) + (c.affine ? ", affine" : "");
}

}  // namespace softvs
