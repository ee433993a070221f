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
#include "vertex_lanes.hpp"

namespace softvs {

// Shades every vertex of `mesh` into `out`, then calls after(i, out[i]) for each, in the same
// parallel pass, while the vertex is in cache (draw.hpp computes what setup needs of it there); or,
// for a program run in lanes, after.lanes(i, n, position) for vertices i .. i + n - 1 when `after`
// has that form, with their SV_Position in lanes.
struct NothingAfter {
    template <typename V>
    void operator()(std::size_t, const V&) const {}
};
// Vertices assembled ahead of the program (run_vertex_stage says why): a choice, not tuned; a
// multiple of the lanes.
inline constexpr std::size_t kVertexBatch = 16;
static_assert(kVertexBatch % hlsl::kVertexLanes == 0);

// A program that runs in lanes (hlsl_lanes.hpp) gets its globals broadcast once per draw; any other
// program reads its own.
template <VertexProgram P>
auto globals_in_lanes(const typename P::Globals& globals) {
    if constexpr (hlsl::RunsInLanes<P>) {
        typename hlsl::LanesOf<P>::type::Globals lane_globals;
        lanes::broadcast(globals, lane_globals);
        return lane_globals;
    } else {
        return nullptr;
    }
}

// The program over vertices 0 .. count - 1 of a batch, four at once: inputs(k, live) gives the lanes'
// In for vertices k .. k + live - 1 (the last four may be fewer: the other lanes' outputs are
// dropped), and done(k, outs, lane_out, live) gets their outputs per vertex and as the program gave them.
template <VertexProgram P, typename Inputs, typename Done>
[[gnu::flatten]] void run_in_lanes(std::size_t count, Inputs&& inputs,
                                   const typename hlsl::LanesOf<P>::type::Globals& globals, Done&& done) {
    using LaneProgram = typename hlsl::LanesOf<P>::type;
    constexpr std::size_t kLanes = hlsl::kVertexLanes;
    for (std::size_t k = 0; k < count; k += kLanes) {
        const std::size_t live = std::min(kLanes, count - k);
        const auto lane_out = LaneProgram{}(inputs(k, live), globals);
        done(k, lanes::scatter_outputs<typename P::Out>(lane_out), lane_out, live);
    }
}

// run_in_lanes over in[0, count), assembled by fetch_vertex (which deforms), gathered four at a time;
// the last four's unused lanes run copies of in[0].
template <VertexProgram P, typename Done>
void run_in_lanes(typename P::In (&in)[kVertexBatch], std::size_t count,
                  const typename hlsl::LanesOf<P>::type::Globals& globals, Done&& done) {
    using LaneIn = typename hlsl::LanesOf<P>::type::In;
    for (std::size_t k = count; k % hlsl::kVertexLanes != 0; ++k) in[k] = in[0];
    run_in_lanes<P>(
        count, [&](std::size_t k, std::size_t) { return lanes::gather_inputs<LaneIn>(in + k); }, globals,
        done);
}

template <VertexProgram P, typename After = NothingAfter>
void run_vertex_stage(const P& program, const typename P::Globals& globals, const Mesh& mesh,
                      std::vector<ClipVertex<OutputLayout<typename P::Out>::floats>>& out, ThreadPool& pool,
                      const After& after = {}, const VertexDeform& deform = {}) {
    const std::size_t n = mesh.vertex_count();
    const std::size_t chunk_size = std::clamp<std::size_t>(n / (4 * pool.size()), 256, 4096);
    out.resize(n);
    [[maybe_unused]] const auto lane_globals = globals_in_lanes<P>(globals);
    using Floats = ClipVertex<OutputLayout<typename P::Out>::floats>;
    pool.parallel_for((n + chunk_size - 1) / chunk_size, [&](std::size_t chunk, unsigned) {
        const std::size_t end = std::min(n, (chunk + 1) * chunk_size);
        // Input assembly for a batch of vertices, then the program over the batch: the program (a
        // call) loads its inputs a vector at a time, and loading them right after input assembly
        // stored them a float at a time would wait for those stores to reach the cache (the CPU
        // forwards a load from one store, not from several); a batch later, they have.
        typename P::In in[kVertexBatch];
        for (std::size_t first = chunk * chunk_size; first < end; first += kVertexBatch) {
            const std::size_t count = std::min(kVertexBatch, end - first);
            [[maybe_unused]] auto done = [&](std::size_t k, const auto& outs, const auto& lane_out,
                                             std::size_t live) {
                const std::size_t i = first + k;
                Floats v[hlsl::kVertexLanes];
                for (std::size_t j = 0; j < live; ++j)
                    out[i + j] = v[j] = OutputLayout<typename P::Out>::to_floats(outs[j]);
                if constexpr (requires { after.lanes(i, live, lane_out.SV_Position); })
                    after.lanes(i, live, lane_out.SV_Position);
                else
                    for (std::size_t j = 0; j < live; ++j) after(i + j, v[j]);
            };
            if constexpr (hlsl::RunsInLanes<P>) {
                if (deform == VertexDeform{}) {  // the streams as they are, four vertices at a time
                    using LaneIn = typename hlsl::LanesOf<P>::type::In;
                    auto inputs = [&](std::size_t k, std::size_t live) {
                        return lanes::fetch_inputs<LaneIn>(mesh, first + k, live);
                    };
                    run_in_lanes<P>(count, inputs, lane_globals, done);
                    continue;
                }
            }
            for (std::size_t k = 0; k < count; ++k)
                in[k] = fetch_vertex<typename P::In>(mesh, first + k, deform);
            if constexpr (hlsl::RunsInLanes<P>) {
                run_in_lanes<P>(in, count, lane_globals, done);
            } else {
                for (std::size_t k = 0, i = first; k < count; ++k, ++i) {
                    const Floats v = OutputLayout<typename P::Out>::to_floats(program(in[k], globals));
                    out[i] = v;
                    after(i, v);
                }
            }
        }
    });
}

}  // namespace softvs
