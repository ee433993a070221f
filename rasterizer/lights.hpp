// lights.hpp — punctual lights (glTF's KHR_lights_punctual) as a program's light arrays.
//
// D3D9 kept up to 8 lights in its constant registers; a program here declares arrays of the size it
// wants and reads them by index, as an HLSL shader reads c-register arrays:
//   int    g_LightCount;
//   float4 g_LightPosition[N];   // xyz world position, w = 1; w = 0 for a directional light
//   float4 g_LightDirection[N];  // xyz the direction the light travels (directional, spot), unit
//   float4 g_LightColor[N];      // rgb colour x intensity, a = 1
//   float4 g_LightFalloff[N];    // x = range (0: none), y = spot scale, z = spot offset
// with glTF's falloff: a point or spot light lights as intensity / d^2 times the range window
// saturate(1 - (d / range)^4) (the extension's recommended form), and a spot's cone as
// saturate(cos(angle) * scale + offset)^2 with
// scale = 1 / max(0.001, cos(inner) - cos(outer)) and offset = -cos(outer) * scale (so 1 inside the
// inner cone, 0 outside the outer one); a point or directional light has scale 0 and offset 1.
// vertex_programs/lambert_lights.hpp is the program that reads them.
#pragma once

#include <algorithm>
#include <cmath>

#include "hlsl.hpp"

namespace softvs {

enum class LightType { directional, point, spot };

struct PunctualLight {
    LightType type = LightType::directional;
    hlsl::double3 position{0, 0, 0};   // world space (point, spot)
    hlsl::double3 direction{0, 0, 1};  // the direction the light travels, unit length (directional, spot)
    hlsl::double3 color{1, 1, 1};      // colour times intensity
    double range = 0;                  // 0: no range window
    double inner_cone = 0, outer_cone = 0.7853981633974483;  // radians, spot only (glTF's defaults)
};

// The values of one light's array elements, in double (rounded once to the program's type).
inline hlsl::double4 light_position(const PunctualLight& l) {
    return l.type == LightType::directional ? hlsl::double4(0.0) : hlsl::double4(l.position, 1.0);
}
inline hlsl::double4 light_direction(const PunctualLight& l) { return hlsl::double4(l.direction, 0.0); }
inline hlsl::double4 light_color(const PunctualLight& l) { return hlsl::double4(l.color, 1.0); }
inline hlsl::double4 light_falloff(const PunctualLight& l) {
    if (l.type != LightType::spot) return {l.range, 0.0, 1.0, 0.0};
    const double scale = 1.0 / std::max(0.001, std::cos(l.inner_cone) - std::cos(l.outer_cone));
    return {l.range, scale, -std::cos(l.outer_cone) * scale, 0.0};
}

}  // namespace softvs
