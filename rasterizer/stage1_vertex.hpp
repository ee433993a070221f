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
// Vertices assembled ahead of the program (run_vertex_stage says why): a choice, not tuned.
inline constexpr std::size_t kVertexBatch = 16;
template <VertexProgram P, typename After = NothingAfter>
void run_vertex_stage(const P& program, const typename P::Globals& globals, const Mesh& mesh,
                      std::vector<ClipVertex<OutputLayout<typename P::Out>::floats>>& out, ThreadPool& pool,
                      const After& after = {}, const VertexDeform& deform = {}) {
    const std::size_t n = mesh.vertex_count();
    const std::size_t chunk_size = std::clamp<std::size_t>(n / (4 * pool.size()), 256, 4096);
    out.resize(n);
    pool.parallel_for((n + chunk_size - 1) / chunk_size, [&](std::size_t chunk, unsigned) {
        const std::size_t end = std::min(n, (chunk + 1) * chunk_size);
        // Input assembly for a batch of vertices, then the program over the batch: the program (a
        // call) loads its inputs a vector at a time, and loading them right after input assembly
        // stored them a float at a time would wait for those stores to reach the cache (the CPU
        // forwards a load from one store, not from several); a batch later, they have.
        typename P::In in[kVertexBatch];
        for (std::size_t first = chunk * chunk_size; first < end; first += kVertexBatch) {
            const std::size_t count = std::min(kVertexBatch, end - first);
            for (std::size_t k = 0; k < count; ++k)
                in[k] = fetch_vertex<typename P::In>(mesh, first + k, deform);
            for (std::size_t k = 0, i = first; k < count; ++k, ++i) {
                out[i] = OutputLayout<typename P::Out>::to_floats(program(in[k], globals));
                after(i, out[i]);
            }
        }
    });
}

}  // namespace softvs
