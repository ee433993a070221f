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
    int subpixel_bits = 8;     // 4, 8 (D3D11's), 12 or 16: the snapping grid of setup (fixed_point.hpp)
    bool affine = false;       // interpolate perspective varyings linearly in screen space (wrong on purpose:
                               // the PS1 look; it shows what perspective correction buys)
    bool float_edges = false;  // no snapping: window positions, edge functions and span ends in float,
                               // as a naive rasterizer does (subpixel_bits then only sets the guard band)
    constexpr bool operator==(const RasterConfig&) const = default;
};

inline constexpr RasterConfig kDefaultRaster{};
// Every configuration compiled in for the lesson's programs (Frame::draw refuses any other).
inline constexpr RasterConfig kRasterConfigs[] = {{8, false, false},  {4, false, false}, {12, false, false},
                                                  {16, false, false}, {8, true, false},  {8, false, true}};
inline constexpr RasterConfig kDefaultRasterOnly[] = {kDefaultRaster};
// What the other vertex-stage arithmetics are compiled with: the default and the reference's grid.
inline constexpr RasterConfig kReferenceRasterConfigs[] = {
    {8, false, false}, {16, false, false}, {12, false, false}};

inline std::string to_string(const RasterConfig& c) {
    if (c.float_edges)
        return std::string("float edges") +
               (c.subpixel_bits != 8 ? ", subpixel " + std::to_string(c.subpixel_bits) : "") +
               (c.affine ? ", affine" : "");
    return "subpixel " + std::to_string(c.subpixel_bits) + (c.affine ? ", affine" : "");
}

}  // namespace softvs
