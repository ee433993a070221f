// explain.hpp — one vertex or one pixel of a scene through every stage, in the lesson's terms
// (`softvs explain`).
//
// Everything here comes from the code that renders: the object's draw as render_scene makes it
// (scene_draws), the program run once on that vertex as the vertex stage runs it, with its own
// observe() calls recorded (rasterizer/observe.hpp), then the vertex stage's outcode and window
// functions on its output. What explain adds is the lesson's comparison, computed in double beside
// the program's values: the normal by World and by g_WIT, and a surface tangent that stays
// perpendicular to one of them and not the other. docs/explain.md describes every field.
#pragma once

#include <cstdint>
#include <string>

#include "rasterizer/pixel_trace.hpp"
#include "render.hpp"

namespace softvs::scenes {

struct VertexExplanation {
    std::string scene, object, program, arithmetic;
    std::size_t object_index = 0, vertex = 0;
    // The CPU side: the object's world matrix, its inverse, and g_WIT as the program gets it (the
    // transpose of that inverse, or what the normal-matrix knob makes it); each in double, HLSL rows.
    hlsl::double4x4 world{1.0}, world_inverse{1.0}, wit{1.0}, wvp{1.0};
    std::vector<std::pair<std::string, hlsl::double4x4>> world_from;  // Object::world_from
    VertexTrace trace;  // inputs, globals, the program's observed values, outputs
    // The lesson: the object-space normal by World and by g_WIT, each normalised (double), the angle
    // between them, and a tangent of the surface at the vertex (an edge of a triangle that uses it,
    // made perpendicular to the normal) taken to world space by World: its dot products with the two
    // normals. Only for a program that reads NORMAL.
    bool has_normal = false;
    hlsl::double3 normal{0}, normal_by_world{0}, normal_by_wit{0}, tangent{0}, tangent_by_world{0};
    double angle_degrees = 0, tangent_dot_world_normal = 0, tangent_dot_wit_normal = 0;
    bool has_tangent = false;  // false when no triangle uses the vertex
    // After the vertex stage: the clip position it stored, its outcode (0: inside every plane and the
    // guard band), the divide and the viewport, and the position setup snaps to the subpixel grid.
    float clip[4] = {};
    std::uint32_t outcode = 0;
    double ndc[3] = {};
    bool window_valid = false;  // w > 0 and within the grid's range: setup can snap it
    std::int32_t fixed_x = 0, fixed_y = 0;
    int subpixel_bits = 8;
    float window_z = 0;
};

// Vertex `vertex` of object `object` (an index, or a name) of the scene, rendered with `options`
// (program override, size, camera, knobs). Throws SceneError for an unknown object or a vertex past
// its mesh, std::invalid_argument for the per-pixel knob, as render_scene for the rest.
VertexExplanation explain_vertex(const Scene& scene, const RenderOptions& options, const std::string& object,
                                 std::size_t vertex);

std::string to_text(const VertexExplanation& e);
std::string to_json(const VertexExplanation& e);  // keys: docs/explain.md

// One pixel: every triangle whose coverage test ran at its centre, in submission order (the frame
// drawn once more, on one thread, with the pixel state that records it: rasterizer/pixel_trace.hpp),
// and the colour the image has there.
struct PixelExplanation {
    std::string scene;
    int x = 0, y = 0, width = 0, height = 0, subpixel_bits = 8;
    std::vector<std::string> objects;   // by draw
    std::vector<std::string> varyings;  // the names of each draw's varyings, by draw (", "-joined)
    std::vector<PixelEvent> events;
    // Of the events: for each, the one whose fragment held the pixel when it was tested, and the one
    // the image's pixel came from (-1: the clear).
    std::vector<int> held_by;
    int kept = -1;
    hlsl::float4 clear{0.0f};  // the background
    float clear_depth = 1;
    hlsl::float4 color{0.0f};  // the image's pixel, as stored (8-bit values / 255)
    std::uint8_t rgba8[4] = {};
};

// Throws std::invalid_argument for a pixel outside the image, supersampling or float edges (one
// fixed-point sample per pixel is traced), as render_scene for the rest.
PixelExplanation explain_pixel(const Scene& scene, const RenderOptions& options, int x, int y);
std::string to_text(const PixelExplanation& e);
std::string to_json(const PixelExplanation& e);

}  // namespace softvs::scenes
