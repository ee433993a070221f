// draw.hpp — one draw call through the whole pipeline:
//
//   1 vertex stage   program(In, Globals) once per vertex, in parallel    (stage1_vertex.hpp)
//   2 assembly/clip  triangles from indices, clipped in clip space        (stage2_clip.hpp)
//   3 setup          divide, viewport, snap, cull, per-triangle constants (stage3_setup.hpp)
//   4 binning        set-up triangles into row bands, in order            (stage4_bin.hpp)
//   5 scanline       one thread per band, triangles in submission order   (stage5_scanline.hpp)
//
// Stages 2-4 run in parallel over chunks of triangles, stage 5 over bands; the image is
// bit-identical for any thread count because every band (hence every pixel) has one owner that
// sees its triangles in submission order.
#pragma once

#include <stdexcept>
#include <variant>
#include <vector>

#include "program.hpp"
#include "stage1_vertex.hpp"
#include "stage2_clip.hpp"
#include "stage3_setup.hpp"
#include "stage4_bin.hpp"
#include "stage5_scanline.hpp"
#include "stats.hpp"
#include "target.hpp"
#include "thread_pool.hpp"

namespace softvs {

struct RasterState {
    CullMode cull = CullMode::counter_clockwise;  // D3D9's default
    DepthTest depth_test = DepthTest::less;
    bool depth_write = true;
    Blend blend = Blend::replace;
};

namespace detail {
template <typename Indices>
std::uint32_t index_at(const Indices& ib, std::size_t i) {
    if constexpr (std::is_same_v<Indices, std::monostate>)
        return std::uint32_t(i);
    else
        return ib[i];
}

template <OutputSignature Out, DepthTest kDepth, Blend kBlend, ColorFormat kFormat>
void raster_bands(const std::vector<BinnedChunk<OutputLayout<Out>::varying_floats>>& chunks, bool depth_write,
                  RenderTarget& target, ThreadPool& pool, std::vector<PipelineStats>& per_worker) {
    const int bands = band_count(target.height());
    pool.parallel_for(std::size_t(bands), [&](std::size_t band, unsigned worker) {
        const int y0 = int(band) * kBandRows, y1 = std::min(target.height(), y0 + kBandRows);
        for (const auto& chunk : chunks)
            for (std::uint32_t i : chunk.bands[band]) {
                const auto& t = chunk.triangles[i];
                rasterize_rows<Out, kDepth, kBlend, kFormat>(t, std::max(y0, t.row_begin),
                                                             std::min(y1, t.row_end), depth_write, target,
                                                             per_worker[worker]);
            }
    });
}
}  // namespace detail

// Clears the target band by band, each band by the thread that will own it while drawing (the
// clear is a full pass over memory; on a 1080p target it costs more than a small scene's draws).
inline void clear(RenderTarget& target, hlsl::float4 color, float depth, ThreadPool& pool) {
    pool.parallel_for(std::size_t(band_count(target.height())), [&](std::size_t band, unsigned) {
        const int y0 = int(band) * kBandRows;
        target.clear_rows(y0, std::min(target.height(), y0 + kBandRows), color, depth);
    });
}

// Draws `mesh` with `program`. Throws std::invalid_argument for a mesh the program cannot read or
// whose indices are out of range; nothing is drawn then.
template <VertexProgram P>
PipelineStats draw(const P& program, const typename P::Globals& globals, const Mesh& mesh,
                   const RasterState& state, RenderTarget& target, ThreadPool& pool) {
    using Out = typename P::Out;
    using Layout = OutputLayout<Out>;
    constexpr std::size_t N = Layout::floats, V = Layout::varying_floats;
    if (std::string e = validate(mesh); !e.empty()) throw std::invalid_argument(e);
    check_inputs<typename P::In>(mesh);

    std::vector<PipelineStats> per_worker(pool.size());

    // 1 vertex stage
    std::vector<ClipVertex<N>> shaded;
    run_vertex_stage(program, globals, mesh, shaded, pool);
    per_worker[0].vertices_shaded = shaded.size();

    // 2-4 assembly, clipping, setup, binning: in parallel over chunks of consecutive triangles.
    // Enough chunks to keep every thread busy, few enough that bin lists stay long. The chunking
    // only groups triangles; reading chunks in order restores submission order for any size.
    const std::size_t triangles = mesh.triangle_count();
    const std::size_t chunk_size = std::clamp<std::size_t>(triangles / (8 * pool.size()), 256, 4096);
    const Viewport vp{target.width(), target.height()};
    const GuardBand guard = GuardBand::for_viewport(vp.width, vp.height);
    std::vector<BinnedChunk<V>> chunks((triangles + chunk_size - 1) / chunk_size);
    pool.parallel_for(chunks.size(), [&](std::size_t c, unsigned worker) {
        PipelineStats& st = per_worker[worker];
        BinnedChunk<V>& chunk = chunks[c];
        chunk.bands.resize(band_count(vp.height));
        std::visit(
            [&](const auto& ib) {
                const std::size_t end = std::min(triangles, (c + 1) * chunk_size);
                SetupTriangle<V> t;
                ClipPolygon<N> poly;
                for (std::size_t tri = c * chunk_size; tri < end; ++tri) {
                    ++st.triangles_in;
                    const auto& a = shaded[detail::index_at(ib, 3 * tri)];
                    const auto& b = shaded[detail::index_at(ib, 3 * tri + 1)];
                    const auto& d = shaded[detail::index_at(ib, 3 * tri + 2)];
                    const std::uint32_t ca = outcode(a.data(), guard), cb = outcode(b.data(), guard),
                                        cc = outcode(d.data(), guard);
                    if (ca & cb & cc) {
                        ++st.triangles_outside;
                        continue;
                    }
                    auto emit = [&](const ClipVertex<N>& p, const ClipVertex<N>& q, const ClipVertex<N>& r) {
                        switch (setup_triangle(p, q, r, vp, state.cull, t)) {
                            case SetupResult::drawn:
                                ++st.triangles_drawn, chunk.add(t);
                                break;
                            case SetupResult::culled:
                                ++st.triangles_culled;
                                break;
                            case SetupResult::outside:
                                ++st.triangles_outside;
                                break;
                        }
                    };
                    if ((ca | cb | cc) == 0) {
                        emit(a, b, d);
                        continue;
                    }
                    ++st.triangles_clipped;
                    clip_triangle<Layout>(a, b, d, ca | cb | cc, guard, poly);
                    for (int k = 1; k + 1 < poly.count; ++k) emit(poly.v[0], poly.v[k], poly.v[k + 1]);
                }
            },
            mesh.indices);
    });

    // 5 scanline, one instantiation per raster state (chosen once per draw, not per pixel).
    auto run = [&]<DepthTest kDepth, Blend kBlend>() {
        if (target.format() == ColorFormat::rgba32f)
            detail::raster_bands<Out, kDepth, kBlend, ColorFormat::rgba32f>(chunks, state.depth_write, target,
                                                                            pool, per_worker);
        else
            detail::raster_bands<Out, kDepth, kBlend, ColorFormat::rgba8>(chunks, state.depth_write, target,
                                                                          pool, per_worker);
    };
    if (state.depth_test == DepthTest::less)
        state.blend == Blend::add ? run.template operator()<DepthTest::less, Blend::add>()
                                  : run.template operator()<DepthTest::less, Blend::replace>();
    else
        state.blend == Blend::add ? run.template operator()<DepthTest::always, Blend::add>()
                                  : run.template operator()<DepthTest::always, Blend::replace>();

    PipelineStats total;
    for (const PipelineStats& s : per_worker) total += s;
    return total;
}

}  // namespace softvs
