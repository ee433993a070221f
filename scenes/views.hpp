// views.hpp — debug views (`softvs render --view`): what the pipeline computes, as pictures.
//
// Every view draws through the pipeline the image is drawn with. The scene's program runs on every
// vertex as the render runs it (its trace, dispatch.hpp: the same variant, arithmetic and globals,
// so the same clip positions to the bit) and a pass-through program hands those clip positions to the
// rasterizer again, each triangle with colours of its own. So a view's pixels are the render's
// pixels, with other colours:
//
//   normals     the normal the program observes as "N", as 0.5 + 0.5 N (per vertex, Gouraud)
//   ndotl       the program's "N.L": grey for N.L >= 0, blue for N.L < 0 (the side Half-Lambert lights)
//   gwit-error  the angle between the normal by World and by g_WIT, per vertex, as a heat map
//   depth       the depth buffer, nearest white to farthest dark grey; the clear depth black
//   overdraw    the fragments each pixel received (depth test off), as a heat map
//   triangles   each triangle a colour of its own
//   wireframe   the edges between the triangles that own pixels (hidden edges are not drawn)
//   clipped     the triangles the clipper cuts (orange), the others grey
//   culled      what culling removes (red) where it would be seen, what it keeps grey
//   value:NAME  any value the program observes as NAME: a scalar as ndotl, a vector as a colour
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "render.hpp"

namespace softvs::scenes {

enum class View { normals, ndotl, gwit_error, depth, overdraw, triangles, wireframe, clipped, culled, value };

// A view's name, or "value:NAME" (View::value; value_name gives NAME).
std::optional<View> parse_view(std::string_view name);
std::string value_name(std::string_view view);
std::vector<std::string> view_names();  // the nine named views, then "value:NAME"

// The heat map of overdraw and gwit-error: black, red, yellow, white for t = 0, 1/3, 2/3, 1.
hlsl::float3 heat(double t);

// What a view's colours stand for, to write beside the picture: the quantity, its values at the
// two ends of the colour ramp, and the ramp's colour at t in [0, 1].
struct ViewScale {
    std::string quantity;
    double low = 0, high = 0;
    hlsl::float3 (*color)(double t) = nullptr;
};

struct ViewImage {
    RenderTarget image;              // in options.format
    std::optional<ViewScale> scale;  // ndotl, gwit-error, depth, overdraw
};

// The view of the scene as options would render it. Views draw one sample per pixel with
// per-vertex shading: throws std::invalid_argument for options.quality.samples > 1 or per-pixel
// shading; LimitError when the render and the view's traced vertices and view meshes would need
// more than options.max_memory; SceneError for a program that observes no "N" (normals), "N.L"
// (ndotl) or `value` (View::value), naming it; and what render_scene throws.
ViewImage render_view(const Scene& scene, const RenderOptions& options, View view,
                      const std::string& value = "");

// Paints the wireframe view's edge pixels over `image`, an image of the same scene and options.
void overlay_wireframe(const Scene& scene, const RenderOptions& options, RenderTarget& image);

}  // namespace softvs::scenes
