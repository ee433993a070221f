// registry.hpp — the programs softvs ships, by name, behind one type-erased draw function each.
// This is the only place where the pipeline templates are instantiated for the shipped programs.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "rasterizer/draw.hpp"

namespace softvs::programs {

enum class Shading { per_vertex, per_pixel };
// The vertex stage's arithmetic (hlsl.hpp): the program compiled with hlsl::Float (the lesson's),
// hlsl::Double, or hlsl::FastRsqrt.
enum class Arithmetic { float32, float64, fast_rsqrt };

struct ProgramEntry {
    std::string name, summary;
    std::vector<std::string> inputs;   // the In semantics it reads
    std::vector<std::string> globals;  // the globals it declares (the only ones computed for it)
    std::vector<std::string> outputs;  // SV_Position and its varyings, with interpolation
    // The most one shaded vertex and one set-up triangle of a draw with it take (its Out type's
    // layout, per vertex or per pixel): what memory estimates multiply the mesh by.
    std::size_t shaded_vertex_bytes = 0, set_up_triangle_bytes = 0;
    // Adds a draw of the mesh with this program to a frame (stages 1-4 now, 5 at Frame::finish),
    // lit per vertex (Gouraud, the lesson) or per pixel (the program run on interpolated inputs),
    // with the vertex stage in the given arithmetic. Throws std::invalid_argument for a combination
    // that is not compiled in (raster_config.hpp lists which are).
    void (*add_to)(Frame&, const ObjectState&, const Mesh&, const RasterState&, Shading, Arithmetic);

    // One draw on its own, rasterized at once.
    PipelineStats draw(const ObjectState& s, const Mesh& m, const RasterState& r, RenderTarget& t,
                       ThreadPool& pool, Shading shading = Shading::per_vertex,
                       Arithmetic arithmetic = Arithmetic::float32) const {
        Frame frame(t, pool);
        add_to(frame, s, m, r, shading, arithmetic);
        return frame.finish();
    }
};

const std::vector<ProgramEntry>& all();
const ProgramEntry* find(std::string_view name);  // nullptr when unknown
std::string names();                              // "a, b, c" for messages

}  // namespace softvs::programs
