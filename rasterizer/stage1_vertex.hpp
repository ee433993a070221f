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
#include <utility>
#include <vector>

#include "program.hpp"
#include "span_kernel.hpp"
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
// Vertices assembled ahead of the program (shade_in_lanes says why): a choice, not tuned; a
// multiple of the widest lanes.
inline constexpr std::size_t kVertexBatch = 16;
static_assert(kVertexBatch % 8 == 0);  // 8: the widest lanes

template <VertexProgram P, int N>
using LaneGlobals = typename hlsl::LanesOf<P, N>::type::Globals;
// A program that runs in N lanes (hlsl_lanes.hpp) gets its globals broadcast once per draw.
template <VertexProgram P, int N>
LaneGlobals<P, N> globals_in_lanes(const typename P::Globals& globals) {
    LaneGlobals<P, N> lane_globals;
    lanes::broadcast(globals, lane_globals);
    return lane_globals;
}

// The program over vertices 0 .. count - 1 of a batch, N at once: inputs(k, live) gives the lanes'
// In for vertices k .. k + live - 1 (the last N may be fewer: the other lanes' outputs are
// dropped), and done(k, lane_out, live) gets their outputs as the program gave them. Inlined, with
// all it calls, into code compiled for N lanes (hlsl::compiled_for_lanes).
template <VertexProgram P, int N, typename Inputs, typename Done>
inline void run_in_lanes(std::size_t count, Inputs&& inputs, const LaneGlobals<P, N>& globals, Done&& done) {
    using LaneProgram = typename hlsl::LanesOf<P, N>::type;
    for (std::size_t k = 0; k < count; k += N) {
        const std::size_t live = std::min(std::size_t(N), count - k);
        done(k, LaneProgram{}(inputs(k, live), globals), live);
    }
}

// run_in_lanes over in[0, count), assembled by fetch_vertex (which deforms), gathered N at a time;
// the last N's unused lanes run copies of in[0].
template <VertexProgram P, int N, typename Done>
inline void run_in_lanes(typename P::In (&in)[kVertexBatch], std::size_t count,
                         const LaneGlobals<P, N>& globals, Done&& done) {
    using LaneIn = typename hlsl::LanesOf<P, N>::type::In;
    for (std::size_t k = count; k % N != 0; ++k) in[k] = in[0];
    run_in_lanes<P, N>(
        count, [&](std::size_t k, std::size_t) { return lanes::gather_inputs<N, LaneIn>(in + k); }, globals,
        done);
}

template <typename P>
using ShadedVertex = ClipVertex<OutputLayout<typename P::Out>::floats>;

// Vertices [begin, end) of the mesh in N lanes: input assembly a batch at a time, then the program
// over the batch (the program loads its inputs a vector at a time, and loading them right after
// input assembly stored them a float at a time would wait for those stores to reach the cache: the
// CPU forwards a load from one store, not from several; a batch later, they have), the outputs'
// stores and `after`.
template <VertexProgram P, int N, typename After>
inline void shade_in_lanes(const LaneGlobals<P, N>& lane_globals, const Mesh& mesh, ShadedVertex<P>* out,
                           std::size_t begin, std::size_t end, const After& after,
                           const VertexDeform& deform) {
    using LaneIn = typename hlsl::LanesOf<P, N>::type::In;
    // A program in lanes is of floats (hlsl::Float's), so its Out is OutputLayout's floats as they are.
    static_assert(OutputLayout<typename P::Out>::is_float_array);
    typename P::In in[kVertexBatch];
    for (std::size_t first = begin; first < end; first += kVertexBatch) {
        const std::size_t count = std::min(kVertexBatch, end - first);
        auto done = [&](std::size_t k, const auto& lane_out, std::size_t live) {
            const std::size_t i = first + k;
            if (live == std::size_t(N)) {
                lanes::scatter_to_floats<N>(lane_out, out + i);
            } else {  // the last vertices: past them are the next chunk's, or the end of `out`
                ShadedVertex<P> tail[N];
                lanes::scatter_to_floats<N>(lane_out, tail);
                std::copy_n(tail, live, out + i);
            }
            if constexpr (requires { after.lanes(i, live, lane_out.SV_Position); })
                after.lanes(i, live, lane_out.SV_Position);
            else
                for (std::size_t j = 0; j < live; ++j) after(i + j, out[i + j]);
        };
        if (deform == VertexDeform{}) {  // the streams as they are, N vertices at a time
            auto inputs = [&](std::size_t k, std::size_t live) {
                return lanes::fetch_inputs<N, LaneIn>(mesh, first + k, live);
            };
            run_in_lanes<P, N>(count, inputs, lane_globals, done);
        } else {
            for (std::size_t k = 0; k < count; ++k)
                in[k] = fetch_vertex<typename P::In>(mesh, first + k, deform);
            run_in_lanes<P, N>(in, count, lane_globals, done);
        }
    }
}

// Vertices [begin, end) one at a time, for a program that does not run in lanes.
template <VertexProgram P, typename After>
void shade_one_at_a_time(const P& program, const typename P::Globals& globals, const Mesh& mesh,
                         ShadedVertex<P>* out, std::size_t begin, std::size_t end, const After& after,
                         const VertexDeform& deform) {
    typename P::In in[kVertexBatch];
    for (std::size_t first = begin; first < end; first += kVertexBatch) {
        const std::size_t count = std::min(kVertexBatch, end - first);
        for (std::size_t k = 0; k < count; ++k) in[k] = fetch_vertex<typename P::In>(mesh, first + k, deform);
        for (std::size_t k = 0, i = first; k < count; ++k, ++i) {
            const ShadedVertex<P> v = OutputLayout<typename P::Out>::to_floats(program(in[k], globals));
            out[i] = v;
            after(i, v);
        }
    }
}

// The vertex stage, in chunks of vertices in parallel; a program that runs in lanes runs in
// `lanes` of them (4, or 8 where the CPU has AVX2; by default vertex_lanes()'s, 4 under Clang or -O0).
template <VertexProgram P, typename After = NothingAfter>
void run_vertex_stage(const P& program, const typename P::Globals& globals, const Mesh& mesh,
                      std::vector<ShadedVertex<P>>& out, ThreadPool& pool, const After& after = {},
                      const VertexDeform& deform = {}, int lanes = 0) {
    const std::size_t n = mesh.vertex_count();
    const std::size_t chunk_size = std::clamp<std::size_t>(n / (4 * pool.size()), 256, 4096);
    const std::size_t chunks = (n + chunk_size - 1) / chunk_size;
    out.resize(n);
    auto begin = [&](std::size_t chunk) { return chunk * chunk_size; };
    auto end = [&](std::size_t chunk) { return std::min(n, (chunk + 1) * chunk_size); };
    if constexpr (hlsl::RunsInLanes<P>) {
        auto in_lanes = [&]<int N>(std::integral_constant<int, N>) {
            // On whole cache lines: a choice, not measured.
            alignas(64) const LaneGlobals<P, N> lane_globals = globals_in_lanes<P, N>(globals);
            pool.parallel_for(chunks, [&](std::size_t chunk, unsigned) {
                hlsl::compiled_for_lanes<N>([&] {
                    shade_in_lanes<P, N>(lane_globals, mesh, out.data(), begin(chunk), end(chunk), after,
                                         deform);
                });
            });
        };
        // Under Clang or at -O0, 8 lanes would run the program as baseline code (hlsl_lanes.hpp).
        if (vertex_lanes(lanes, hlsl::kLanesInlineDeeply ? 8 : 4) == 8)
            in_lanes(std::integral_constant<int, 8>{});
        else
            in_lanes(std::integral_constant<int, 4>{});
    } else {
        pool.parallel_for(chunks, [&](std::size_t chunk, unsigned) {
            shade_one_at_a_time(program, globals, mesh, out.data(), begin(chunk), end(chunk), after, deform);
        });
    }
}

}  // namespace softvs
