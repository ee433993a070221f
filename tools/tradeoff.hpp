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
// The study is in tradeoff_study.cpp, its plot in tradeoff_plot.cpp.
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
Config reference(Shading shading, int width, int height);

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

// ---- the plot (tradeoff_plot.cpp) ------------------------------------------------------------------

// A box in image pixels, [x0, x1) x [y0, y1).
struct Box {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
// Whether two boxes share a pixel, or come closer than `gap` pixels.
bool overlap(const Box& a, const Box& b, int gap = 0);

// Where each label goes: for label i of size sizes[i] (w, h), the free box nearest to anchors[i]
// inside `area`, free meaning clear (by 1 px) of every label placed before it and of every box in
// `keep_clear` (the markers). Greedy, in order; the search covers the whole area, so labels never
// overlap while the area has room (if it has none, a label may cover a marker but not a label).
std::vector<Box> place_labels(const std::vector<std::pair<int, int>>& anchors,
                              const std::vector<std::pair<int, int>>& sizes, const Box& area,
                              const std::vector<Box>& keep_clear);

// One point drawn: the study's figure and where it lands.
struct PlotPoint {
    double ms = 0, value = 0;  // value 0 in the change panel: drawn on its "identical" floor
    int x = 0, y = 0;
};
struct Panel {
    Box frame;                        // the axes
    double log_min = 0, log_max = 0;  // the y axis, log10
    int floor_y = -1;                 // the change panel's "identical" row (-1: the error panel has none)
    std::vector<PlotPoint> points;    // one per row: RMSE vs reference / max abs change vs default
    std::vector<PlotPoint> rmse;      // the change panel's second figure per row: RMSE change vs default
    std::vector<Box> markers;         // every marker drawn, for the labels to keep clear of
    std::vector<Box> labels;          // one per row: the box its number is written in
};
// The whole chart, computed before anything is drawn so that tests can check it: the error panel
// (time against RMSE vs the reference), the change panel (time against each configuration's change
// against the default configuration's image) and the key, number -> configuration.
struct PlotLayout {
    int width = 0, height = 0;
    Panel error, change;
    std::vector<bool> on_front;  // per row: on the error panel's Pareto front
    std::vector<Box> key;        // per row: its key entry, "n  name"
};
PlotLayout plot_layout(const Study& s);
// Both panels, time on a shared log x axis; every point numbered (a leader line when the number had
// to move away), the numbers listed in the key; the Pareto front (nothing both faster and more
// accurate) joined and marked red. Throws ImageError without its font (fonts-dejavu-core).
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
