// tradeoff.hpp — speed against accuracy, measured: each configuration of the knobs is rendered,
// timed, and compared with a reference render of the same scene.
//
// Two errors are kept apart:
//   - implementation error: a configuration against the reference of the *same shading model*
//     (per-vertex configurations against the per-vertex reference, per-pixel ones against the
//     per-pixel reference): what precision and sampling cost;
//   - model error: Gouraud (per-vertex) against the same program per pixel, both at reference
//     precision: what per-vertex lighting itself costs, which only finer tessellation reduces.
// The reference is the closest softvs gets to the exact image of the scene's model: the vertex
// stage in double, g_WIT in double, 64 samples per pixel (8 x 8 n-rooks, a pattern none of the
// judged configurations uses), 16 subpixel bits (12 above 4096 px), float colour; per-pixel
// evaluation (or per-vertex, to judge per-vertex configurations).
// Error figures come from OpenImageIO's ImageBufAlgo::compare, on RGB.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "scenes/render.hpp"

namespace softvs::tradeoff {

struct Config {
    std::string name;  // short, for tables and plot labels
    scenes::Quality quality;
    ColorFormat color = ColorFormat::rgba32f;  // rgba8: the 8-bit colour buffer knob
};

// The configurations studied by default: the lesson's pipeline, then each knob moved on its own.
std::vector<Config> standard_configs();
// The configurations whose names (comma separated) are listed; throws std::invalid_argument with
// the known names for an unknown one.
std::vector<Config> select(const std::string& names);
// The reference, in the given shading model.
Config reference(programs::Shading shading, int width, int height);

struct Errors {
    double max_abs = 0, rmse = 0, psnr = 0;
    long pixels_over_1_255 = 0;  // pixels with some RGB channel off by more than 1/255
};
// Both float RGBA, same size; pixels_over_1_255 counts pixels off by more than `threshold`.
Errors compare(const RenderTarget& a, const RenderTarget& b, float threshold = 1.0f / 255);

struct Row {
    Config config;
    double median_ms = 0;  // of `runs` timed frames after a warm-up
    Errors error;          // implementation error, against the reference of the same shading model
    Errors vs_default;     // against the default configuration: what the knob changes (pixels: any change)
};

struct Study {
    std::vector<Row> rows;
    Errors model_error;  // per-vertex reference against per-pixel reference
    double reference_ms = 0;
    int reference_subpixel_bits = 16;  // 12 for images above 4096 px (fixed_point.hpp)
};

// Renders every configuration `runs` times (after one warm-up frame) and both references. Throws
// std::invalid_argument, before any work, for a scene with vertex-coloured meshes (the reference's
// double and per-pixel variants are not compiled for them).
// progress(i, n) is called before configuration i of n.
Study run(const scenes::Scene& scene, const scenes::RenderOptions& base, const std::vector<Config>& configs,
          int runs, const std::function<void(std::size_t, std::size_t)>& progress = {});

std::string markdown(const Study& s);
std::string csv(const Study& s);
// Time (x, log) against RMSE (y, log), each point labelled, the Pareto front (nothing both faster
// and more accurate) joined and marked. Written through OpenImageIO as PNG.
RenderTarget plot(const Study& s, const std::string& title);

// Gouraud's model error as the mesh gets finer: a uv sphere of (u, v) segments replaces every
// object's mesh; per-vertex against per-pixel, both at the default precision, and the times of both.
struct TessellationRow {
    int u = 0, v = 0;
    std::size_t triangles = 0;
    double per_vertex_ms = 0, per_pixel_ms = 0;
    Errors model_error;
};
std::vector<TessellationRow> tessellation_sweep(const scenes::Scene& scene, const scenes::RenderOptions& base,
                                                const std::vector<std::pair<int, int>>& segments, int runs);
std::string markdown(const std::vector<TessellationRow>& rows);

}  // namespace softvs::tradeoff
