// stage1_vertex.hpp — the vertex stage: run the program once per vertex of the mesh.
//
// Every vertex in the vertex buffer is shaded exactly once, whatever the index buffer says, so a
// vertex shared by six triangles costs one program call (D3D's post-transform cache, made total).
// Chunks of vertices run in parallel; each output slot has one writer, so the result does not
// depend on the thread count. Outputs are stored as flat float arrays (ClipVertex): position then
// varyings, contiguous, which is what clipping and setup read three at a time.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#include "program.hpp"
#include "stage2_clip.hpp"
#include "thread_pool.hpp"

namespace softvs {

// Shades every vertex of `mesh` into `out`, then calls after(i, out[i]) for each (in the same
// parallel pass, while the vertex is in cache: draw.hpp computes what setup needs of it there).
struct NothingAfter {
    template <typename V>
    void operator()(std::size_t, const V&) const {}
};
template <VertexProgram P, typename After = NothingAfter>
void run_vertex_stage(const P& program, const typename P::Globals& globals, const Mesh& mesh,
                      std::vector<ClipVertex<OutputLayout<typename P::Out>::floats>>& out, ThreadPool& pool,
                      const After& after = {}, const VertexDeform& deform = {}) {
    const std::size_t n = mesh.vertex_count();
    const std::size_t chunk_size = std::clamp<std::size_t>(n / (4 * pool.size()), 256, 4096);
    out.resize(n);
    pool.parallel_for((n + chunk_size - 1) / chunk_size, [&](std::size_t chunk, unsigned) {
        const std::size_t end = std::min(n, (chunk + 1) * chunk_size);
        for (std::size_t i = chunk * chunk_size; i < end; ++i) {
            out[i] = OutputLayout<typename P::Out>::to_floats(
                program(fetch_vertex<typename P::In>(mesh, i, deform), globals));
            after(i, out[i]);
        }
    });
}

}  // namespace softvs
