// draw.hpp — draw calls through the whole pipeline:
//
//   1 vertex stage   program(In, Globals) once per vertex, in parallel    (stage1_vertex.hpp)
//   2 assembly/clip  triangles from indices, clipped in clip space        (stage2_clip.hpp)
//   3 setup          divide, viewport, snap, cull, per-triangle constants (stage3_setup.hpp)
//   4 binning        set-up triangles into row bands, in order            (stage4_bin.hpp)
//   5 scanline       one thread per band, triangles in submission order   (stage5_scanline.hpp)
//
// A Frame collects draws: Frame::draw runs stages 1-4 at once (in parallel over chunks of vertices
// and of triangles), Frame::finish runs stage 5 for all of them together, in parallel over bands,
// each band in its worker's band buffer (band_target.hpp) with the frame's clear done there.
// Deferring the scanline stage to the end of the frame is what makes it scale: one small object
// touches a few bands, but a frame of many objects gives every band work. The image is bit-identical
// for any thread count because every band (hence every pixel) has one owner that replays the
// frame's triangles in submission order: draw by draw, chunk by chunk, triangle by triangle.
#pragma once

#include <algorithm>
#include <cstring>
#include <iterator>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>
#include <variant>
#include <vector>

#include "band_target.hpp"
#include "draw_state.hpp"
#include "pixel_stage.hpp"
#include "pixel_trace.hpp"
#include "points_lines.hpp"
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

namespace detail {
template <typename Indices>
std::uint32_t index_at(const Indices& ib, std::size_t i) {
    if constexpr (std::is_same_v<Indices, std::monostate>)
        return std::uint32_t(i);
    else
        return ib[i];
}
// The index buffer's elements, for index_at, or none.
template <typename Indices>
auto index_data(const Indices& ib) {
    if constexpr (std::is_same_v<Indices, std::monostate>)
        return ib;
    else
        return ib.data();
}

// One draw's set-up, binned triangles, waiting for the scanline stage.
struct BinnedDraw {
    virtual ~BinnedDraw() = default;
    virtual void raster_band(int band, BandTarget& target, PipelineStats& stats) const = 0;
};

// R is the draw's pixel stage (pixel_stage.hpp), S its pixel state (stage6_output_merger.hpp):
// compiled constants for the default state, runtime values for any other. Neither names the vertex
// program, so draws of programs with the same output layout share this code.
template <typename R, typename S>
struct BinnedDrawOf : BinnedDraw {
    R stage;
    S pixel_state{};
    Viewport viewport{};
    Topology topology = Topology::triangles;  // points are two triangles each by now (points_lines.hpp)
    std::vector<BinnedChunk<R::Layout::varying_floats>> chunks;

    void raster_band(int band, BandTarget& target, PipelineStats& stats) const override;
};

// (Defined out of the class, so not inline: the common instantiations are compiled once, in the
// library, draw_instances.hpp.)
template <typename R, typename S>
void BinnedDrawOf<R, S>::raster_band(int band, BandTarget& target, PipelineStats& stats) const {
    const int y0 = band * kBandRows, y1 = std::min(viewport.height, y0 + kBandRows);
    // A draw that writes colour itself comes after the deferred colours of earlier draws.
    if constexpr (!span_kernel_runs<R, S>()) stats.colors_computed += target.resolve();
    if constexpr (observes_pixels<S>())
        pixel_state.trace->draw = pixel_state.draw, pixel_state.trace->topology = topology;
    for (const auto& chunk : chunks)
        for (std::uint32_t i : chunk.bands[std::size_t(band)]) {
            if constexpr (observes_pixels<S>()) pixel_state.trace->triangle = chunk.sources[i];
            const auto& t = chunk.triangles[i];
            rasterize_rows(stage, pixel_state, t, viewport, std::max(y0, t.row_begin),
                           std::min(y1, t.row_end), target, stats, topology == Topology::lines);
        }
}

// What setup reads of each vertex besides its outputs, computed once per vertex in the vertex
// stage's pass (stage1_vertex.hpp's `after`), while the vertex is in cache: its outcode and window
// position, four at a time (a window kernel call) for a program run in lanes.
struct OutcodeAndWindow {
    const GuardBand& guard;
    const Viewport& vp;
    WindowVertex* windows;
    template <std::size_t N>
    void operator()(std::size_t i, const ClipVertex<N>& out) const {
        windows[i] = vertex_window(out.data(), guard, vp);
    }
    template <int N>
    void lanes(std::size_t first, std::size_t n, const glm::vec<4, hlsl::FloatLanesN<N>>& position) const {
        static_assert(kClipPlaneCount == 7);  // the window kernel's
        alignas(64) float x[N], y[N], z[N], w[N];
        std::memcpy(x, &position.x, sizeof x), std::memcpy(y, &position.y, sizeof y);
        std::memcpy(z, &position.z, sizeof z), std::memcpy(w, &position.w, sizeof w);
        for (std::size_t k = 0; k < n; k += 4)  // the kernel's four vertices a call
            window_lanes(x + k, y + k, z + k, w + k, int(std::min<std::size_t>(4, n - k)), params,
                         windows + first + k);
    }
    span::WindowParams params = window_params(guard, vp);
    span::WindowLanesKernel window_lanes = span::kernels().window_lanes;  // once per draw, not per call
};

// The vertex stage's output for one draw: each vertex's clip-space outputs, outcode and window
// position. Only that draw's setup reads it, right after, so a frame keeps one per output size for
// all its draws: it stays in cache between the two passes instead of going out to memory per draw.
struct VertexScratchBase {
    virtual ~VertexScratchBase() = default;
};
template <std::size_t N>
struct VertexScratch : VertexScratchBase {
    std::vector<ClipVertex<N>> shaded;
    std::vector<WindowVertex> windows;
};

// Stages 2-4 for one draw, in parallel over chunks of consecutive primitives, for the output layout
// `Layout` (a FloatLayout: what clipping and setup read of it). run returns false when an index is
// past the last vertex (those primitives are skipped). kKeepSources: each kept triangle's
// index-buffer primitive too, for explain --pixel's state only (a template argument, so the other
// states' setup does not even test it). A class, so draw_instances.hpp can compile it once.
template <typename Layout, bool kKeepSources>
struct SetupAndBin {
    static constexpr std::size_t N = Layout::floats, V = Layout::varying_floats;
    // A small triangle that covers no pixel centre is dropped by setup, except for explain --pixel,
    // which reports each triangle's coverage test at its pixel (setup_triangle).
    static constexpr bool kTestCentres = !kKeepSources;
    struct Inputs {  // the vertex stage's outputs and the draw's state
        const std::vector<ClipVertex<N>>& shaded;
        const std::vector<WindowVertex>& windows;
        const GuardBand& guard;
        CullMode cull, back_faces;
        const Viewport& vp;
    };
    static bool run(const std::vector<ClipVertex<N>>& shaded, const std::vector<WindowVertex>& windows,
                    const GuardBand& guard, const Mesh& mesh, CullMode cull, CullMode back_faces,
                    const Viewport& vp, ThreadPool& pool, std::vector<BinnedChunk<V>>& chunks,
                    std::vector<PipelineStats>& per_worker);

    // Primitives [begin, end) of one chunk, by topology; each returns false for an index past the
    // last vertex. The counters are the triangles' for lines and points too (stats.hpp).
    template <typename Indices>
    static bool triangles(const Inputs& in, const Indices& ib, std::size_t begin, std::size_t end,
                          BinnedChunk<V>& chunk, PipelineStats& st);
    template <typename Indices>
    static bool lines(const Inputs& in, const Indices& ib, std::size_t begin, std::size_t end,
                      BinnedChunk<V>& chunk, PipelineStats& st);
    template <typename Indices>
    static bool points(const Inputs& in, const Indices& ib, std::size_t begin, std::size_t end,
                       BinnedChunk<V>& chunk, PipelineStats& st);

    // Triangles [begin, end) of a 32-bit index list, triaged by the kernel (triage_kernel.hpp) in
    // blocks: counted, set up by setup_drawn, or handed to `setup` (the one-triangle path) as it says.
    template <typename Setup>
    static void triaged(span::TriageKernel triage, const Inputs& in, const std::uint32_t* indices,
                        std::size_t begin, std::size_t end, BinnedChunk<V>& chunk, PipelineStats& counts,
                        Setup& setup);
    // Setup of triangle `tri`, which the triage kernel found drawn and covering a centre.
    static void setup_drawn(const Inputs& in, const std::uint32_t* indices, std::size_t tri, bool clockwise,
                            SetupTriangle<V>& t) {
        const std::uint32_t ia = indices[3 * tri], ib = indices[3 * tri + 1], ic = indices[3 * tri + 2];
        const ClipVertex<N>*a = &in.shaded[ia], *b = &in.shaded[ib], *c = &in.shaded[ic];
        const WindowVertex *wa = &in.windows[ia], *wb = &in.windows[ib], *wc = &in.windows[ic];
        const double area2 = double(fixed_area2(*wa, *wb, *wc));
        const bool back = Layout::back_face_floats > 0 && culled(in.back_faces, clockwise);
        // The centre test is passed already; vertex 0 stays the provoking vertex.
        if (clockwise)
            setup_oriented<Layout::back_face_floats>({a, b, c}, {wa, wb, wc}, area2, back, in.vp, t, false);
        else
            setup_oriented<Layout::back_face_floats>({a, c, b}, {wa, wc, wb}, -area2, back, in.vp, t, false);
    }
    // Keeps t (when it covers a row) with its source.
    static void keep(const SetupTriangle<V>& t, std::size_t source, BinnedChunk<V>& chunk) {
        if (chunk.add(t) && kKeepSources) chunk.sources.push_back(std::uint32_t(source));
    }
    // Counts a set-up primitive and keeps it when drawn.
    static void count(SetupResult result, const SetupTriangle<V>& t, std::size_t source,
                      BinnedChunk<V>& chunk, PipelineStats& st) {
        switch (result) {
            case SetupResult::drawn:
                ++st.triangles_drawn;
                keep(t, source, chunk);
                break;
            case SetupResult::culled:
                ++st.triangles_culled;
                break;
            case SetupResult::outside:
                ++st.triangles_outside;
                break;
        }
    }
};

template <typename Layout, bool kKeepSources>
bool SetupAndBin<Layout, kKeepSources>::run(const std::vector<ClipVertex<N>>& shaded,
                                            const std::vector<WindowVertex>& windows, const GuardBand& guard,
                                            const Mesh& mesh, CullMode cull, CullMode back_faces,
                                            const Viewport& vp, ThreadPool& pool,
                                            std::vector<BinnedChunk<V>>& chunks,
                                            std::vector<PipelineStats>& per_worker) {
    // Enough chunks to keep every thread busy, few enough that bin lists stay long. The chunking
    // only groups primitives; reading chunks in order restores submission order for any size.
    const std::size_t primitives = mesh.primitive_count();
    const std::size_t chunk_size = std::clamp<std::size_t>(primitives / (8 * pool.size()), 256, 4096);
    chunks.resize((primitives + chunk_size - 1) / chunk_size);
    std::vector<std::uint8_t> bad_index(chunks.size(), 0);  // per chunk: one writer each
    const Inputs in{shaded, windows, guard, cull, back_faces, vp};
    pool.parallel_for(chunks.size(), [&](std::size_t c, unsigned worker) {
        PipelineStats st;  // local, added to the worker's total once (no shared cache lines)
        BinnedChunk<V>& chunk = chunks[c];
        chunk.reset(band_count(vp.height));
        const std::size_t begin = c * chunk_size, end = std::min(primitives, begin + chunk_size);
        std::visit(
            [&](const auto& ib) {
                const bool ok = mesh.topology == Topology::triangles
                                    ? triangles(in, ib, begin, end, chunk, st)
                                : mesh.topology == Topology::lines ? lines(in, ib, begin, end, chunk, st)
                                                                   : points(in, ib, begin, end, chunk, st);
                if (!ok) bad_index[c] = 1;
            },
            mesh.indices);
        per_worker[worker] += st;
    });
    return std::find(bad_index.begin(), bad_index.end(), 1) == bad_index.end();
}

template <typename Layout, bool kKeepSources>
template <typename Indices>
bool SetupAndBin<Layout, kKeepSources>::triangles(const Inputs& in, const Indices& ib, std::size_t begin,
                                                  std::size_t end, BinnedChunk<V>& chunk, PipelineStats& st) {
    const std::size_t vertices = in.shaded.size();
    // Read once: the compiler cannot keep them in registers itself across the stores to t and chunk.
    const ClipVertex<N>* shaded = in.shaded.data();
    const WindowVertex* windows = in.windows.data();
    const auto indices = detail::index_data(ib);
    const Viewport vp = in.vp;
    const CullMode cull = in.cull, back_faces = in.back_faces;
    bool ok = true;
    SetupTriangle<V> t;
    ClipPolygon<N> poly;
    PipelineStats counts;  // in registers, added to st once: st could be any of the stores' targets
    counts.triangles_in = end - begin;
    auto setup = [&](std::size_t tri) __attribute__((always_inline)) {
        const std::uint32_t ia = detail::index_at(indices, 3 * tri),
                            ibb = detail::index_at(indices, 3 * tri + 1),
                            id = detail::index_at(indices, 3 * tri + 2);
        if (ia >= vertices || ibb >= vertices || id >= vertices) {
            ok = false;
            return;
        }
        const auto &a = shaded[ia], &b = shaded[ibb], &d = shaded[id];
        const std::uint32_t ca = windows[ia].code, cb = windows[ibb].code, cc = windows[id].code;
        if (ca & cb & cc) {
            ++counts.triangles_outside;
            return;
        }
        if ((ca | cb | cc) == 0) {
            count(setup_triangle<Layout::back_face_floats>(a, b, d, windows[ia], windows[ibb], windows[id],
                                                           vp, cull, t, back_faces, kTestCentres),
                  t, tri, chunk, counts);
            return;
        }
        ++counts.triangles_clipped;
        clip_triangle<Layout>(a, b, d, ca | cb | cc, in.guard, poly);
        for (int k = 1; k + 1 < poly.count; ++k)
            count(setup_triangle<Layout::back_face_floats>(poly.v[0], poly.v[k], poly.v[k + 1], vp, cull, t,
                                                           back_faces, kTestCentres),
                  t, tri, chunk, counts);
    };
    if constexpr (kTestCentres && std::is_same_v<Indices, std::vector<std::uint32_t>>) {
        const span::TriageKernel triage = span::kernels().triage;
        if (triage && !vp.float_edges && vertices > 0 && vertices <= span::kMaxTriageVertices) {
            triaged(triage, in, indices, begin, end, chunk, counts, setup);
            st += counts;
            return ok;
        }
    }
    for (std::size_t tri = begin; tri < end; ++tri) setup(tri);
    st += counts;
    return ok;
}

template <typename Layout, bool kKeepSources>
template <typename Setup>
void SetupAndBin<Layout, kKeepSources>::triaged(span::TriageKernel triage, const Inputs& in,
                                                const std::uint32_t* indices, std::size_t begin,
                                                std::size_t end, BinnedChunk<V>& chunk, PipelineStats& counts,
                                                Setup& setup) {
    const Viewport& vp = in.vp;
    const span::TriageParams params{indices,
                                    in.windows.data(),
                                    std::uint32_t(in.windows.size()),
                                    in.cull == CullMode::clockwise,
                                    in.cull == CullMode::counter_clockwise,
                                    vp.grid.bits,
                                    vp.width,
                                    vp.height};
    constexpr std::size_t kBlock = 64;  // triangles a kernel call (256 measured no different)
    span::Triage classes[kBlock];
    SetupTriangle<V> t;
    for (std::size_t block = begin; block < end; block += kBlock) {
        const std::size_t n = std::min(kBlock, end - block);
        triage(params, block, n, classes);
        for (std::size_t k = 0; k < n; ++k) {
            const std::size_t tri = block + k;
            switch (classes[k]) {
                case span::Triage::setup:
                    setup(tri);
                    break;
                case span::Triage::culled:
                    ++counts.triangles_culled;
                    break;
                case span::Triage::nothing:
                    ++counts.triangles_drawn;
                    break;
                case span::Triage::clockwise:
                case span::Triage::counter_clockwise:
                    setup_drawn(in, indices, tri, classes[k] == span::Triage::clockwise, t);
                    ++counts.triangles_drawn;
                    keep(t, tri, chunk);
                    break;
            }
        }
    }
}

template <typename Layout, bool kKeepSources>
template <typename Indices>
bool SetupAndBin<Layout, kKeepSources>::lines(const Inputs& in, const Indices& ib, std::size_t begin,
                                              std::size_t end, BinnedChunk<V>& chunk, PipelineStats& st) {
    const std::size_t vertices = in.shaded.size();
    bool ok = true;
    SetupTriangle<V> t;
    ClipVertex<N> a, b;
    for (std::size_t line = begin; line < end; ++line) {
        ++st.triangles_in;
        const std::uint32_t ia = detail::index_at(ib, 2 * line), ibb = detail::index_at(ib, 2 * line + 1);
        if (ia >= vertices || ibb >= vertices) {
            ok = false;
            continue;
        }
        const std::uint32_t ca = in.windows[ia].code, cb = in.windows[ibb].code;
        if (ca & cb) {
            ++st.triangles_outside;
            continue;
        }
        if ((ca | cb) == 0) {
            count(setup_line(in.shaded[ia], in.shaded[ibb], in.windows[ia], in.windows[ibb], in.vp, t), t,
                  line, chunk, st);
            continue;
        }
        ++st.triangles_clipped;
        if (!clip_line<Layout>(in.shaded[ia], in.shaded[ibb], ca | cb, in.guard, a, b))
            continue;  // clipped to nothing: counted as clipped, as a triangle is
        count(setup_line(a, b, to_window(a.data(), in.vp), to_window(b.data(), in.vp), in.vp, t), t, line,
              chunk, st);
    }
    return ok;
}

template <typename Layout, bool kKeepSources>
template <typename Indices>
bool SetupAndBin<Layout, kKeepSources>::points(const Inputs& in, const Indices& ib, std::size_t begin,
                                               std::size_t end, BinnedChunk<V>& chunk, PipelineStats& st) {
    const std::size_t vertices = in.shaded.size();
    bool ok = true;
    SetupTriangle<V> t[2];
    for (std::size_t point = begin; point < end; ++point) {
        ++st.triangles_in;
        const std::uint32_t ia = detail::index_at(ib, point);
        if (ia >= vertices) {
            ok = false;
            continue;
        }
        if (in.windows[ia].code != 0) {  // a point is not cut: outside any plane, it is discarded
            ++st.triangles_outside;
            continue;
        }
        const SetupResult result = setup_point(in.shaded[ia], in.windows[ia], in.vp, t);
        count(result, t[0], point, chunk, st);  // one point, its second triangle kept with it
        if (result == SetupResult::drawn) keep(t[1], point, chunk);
    }
    return ok;
}
}  // namespace detail

class Frame {
  public:
    Frame(RenderTarget& target, ThreadPool& pool)
        : target_(target), pool_(pool), per_worker_(pool.size()), bands_(pool.size()) {}

    // Clears the target when the frame is finished, band by band, before that band's draws: the
    // clear is done in each worker's band buffer (band_target.hpp), never as a pass over memory.
    void clear(hlsl::float4 color, float depth = 1.0f) { clear_ = ClearValues{color, depth}; }

    // Stages 1-4 of one draw of `mesh` with `program`. Throws std::invalid_argument for a mesh the
    // program cannot read or whose indices are out of range, or a subpixel grid too coarse for the
    // target; nothing of that draw is kept then. The state's arithmetic and shading are the program's
    // business (a program type is one of them; vertex_programs/dispatch.hpp chooses it); the rest is
    // read here, and this is where the pixel state becomes a template argument: compiled constants
    // for the default state, runtime values for any other (stage6_output_merger.hpp).
    template <VertexProgram P>
    void draw(const P& program, const typename P::Globals& globals, const Mesh& mesh,
              const DrawState& state) {
        // The streams here; the indices in setup's parallel pass, which reads them anyway (a serial
        // scan of every index would be a few percent of a large frame, on one thread).
        if (std::string e = validate_streams(mesh); !e.empty()) throw std::invalid_argument(e);
        if (std::string e = validate_morph_weights(mesh, state.deform.morph_weights); !e.empty())
            throw std::invalid_argument(e);
        // Bone indices name palette entries: the input assembler's, or a skinning program's g_Bones.
        if constexpr (skins_itself<typename P::In> && requires { globals.g_Bones; }) {
            if (std::string e = validate_skin(mesh, std::extent_v<decltype(globals.g_Bones)>); !e.empty())
                throw std::invalid_argument(e);
        } else if (state.deform.bones && !skins_itself<typename P::In>) {
            if (std::string e = validate_skin(mesh, state.deform.bones->bones.size()); !e.empty())
                throw std::invalid_argument(e);
        }
        check_inputs<typename P::In>(mesh);
        const Viewport vp{target_.width(),
                          target_.height(),
                          state.sample_dx,
                          state.sample_dy,
                          fixed::Grid::with_bits(state.raster.subpixel_bits),
                          state.raster.float_edges};
        vp.grid.check_viewport(vp.width, vp.height);
        span::kernels();    // chosen here, on the caller's thread: a bad SOFTVS_SPAN_ISA throws here
        if (state.trace) {  // explain --pixel: AnyPixels' behaviour, observed (pixel_trace.hpp)
            ObservedPixels observed;
            static_cast<AnyPixels&>(observed) = any_pixels(state);
            observed.trace = state.trace, observed.draw = used_;
            add<P>(program, globals, observed, mesh, state, vp);
            return;
        }
        if (is_default_pixel_state(state)) {
            if (target_.format() == ColorFormat::rgba8)
                return add<P>(program, globals, DefaultPixels<ColorFormat::rgba8>{}, mesh, state, vp);
            // Into a float target, the default state's constants are compiled in only where the span
            // kernel runs, for which they matter most: any other program (a pixel stage of its own,
            // more varyings) runs under AnyPixels there, one compiled rasterizer fewer.
            if constexpr (detail::span_kernel_runs<PixelStageOf<P>, DefaultPixels<ColorFormat::rgba32f>>())
                return add<P>(program, globals, DefaultPixels<ColorFormat::rgba32f>{}, mesh, state, vp);
        }
        const AnyPixels any = any_pixels(state);
        add<P>(program, globals, any, mesh, state, vp);
    }

    // The clear, if one was asked for, and stage 5 for every draw so far, in parallel over bands;
    // returns what the frame did. The frame can then be used again (its buffers are kept, so the
    // same draws again allocate nothing).
    PipelineStats finish() {
        pool_.parallel_for(std::size_t(band_count(target_.height())), [&](std::size_t band, unsigned worker) {
            PipelineStats st;
            const int y0 = int(band) * kBandRows, y1 = std::min(target_.height(), y0 + kBandRows);
            BandTarget& rows = bands_[worker];
            rows.begin(target_, y0, y1, clear_);
            for (std::size_t k = 0; k < used_; ++k) draws_[k]->raster_band(int(band), rows, st);
            st.colors_computed += rows.resolve();
            rows.end(target_);
            per_worker_[worker] += st;
        });
        used_ = 0;
        clear_.reset();
        PipelineStats total;
        for (PipelineStats& s : per_worker_) total += s, s = {};
        return total;
    }

  private:
    AnyPixels any_pixels(const DrawState& s) const {
        return {s.depth_test,     s.depth_write, s.blend,       s.raster.affine,
                target_.format(), s.alpha_test,  s.alpha_cutoff};
    }

    template <VertexProgram P, typename S>
    void add(const P& program, const typename P::Globals& globals, const S& pixel_state, const Mesh& mesh,
             const DrawState& state, const Viewport& vp) {
        using R = PixelStageOf<P>;
        auto& d = next_draw<detail::BinnedDrawOf<R, S>>();
        try {
            shade_and_bin(d, program, globals, pixel_state, mesh, state, vp);
        } catch (...) {
            --used_;  // a draw that fails (an index past the last vertex, a bad SOFTVS_VERTEX_LANES, ...)
            throw;    // is dropped, its counts too
        }
    }

    // The draw's stages 1-4: its vertices shaded, its triangles set up and binned into d.
    template <typename D, VertexProgram P, typename S>
    void shade_and_bin(D& d, const P& program, const typename P::Globals& globals, const S& pixel_state,
                       const Mesh& mesh, const DrawState& state, const Viewport& vp) {
        using R = PixelStageOf<P>;
        d.stage = pixel_stage_of(program, globals);
        d.pixel_state = pixel_state;
        d.viewport = vp;
        d.topology = mesh.topology;
        const GuardBand guard = GuardBand::for_viewport(vp.width, vp.height, vp.grid.guard_window);
        auto& v = scratch<OutputLayout<typename P::Out>::floats>();
        v.windows.resize(mesh.vertex_count());
        // Each vertex's outcode and window position once, not once per triangle that shares it.
        run_vertex_stage(program, globals, mesh, v.shaded, pool_,
                         detail::OutcodeAndWindow{guard, vp, v.windows.data()}, state.deform);
        std::vector<PipelineStats> stats(pool_.size());
        stats[0].vertices_shaded += v.shaded.size();
        if (!detail::SetupAndBin<typename R::Layout, observes_pixels<S>()>::run(
                v.shaded, v.windows, guard, mesh, state.cull, state.back_faces, vp, pool_, d.chunks, stats))
            throw std::invalid_argument(validate(mesh));
        for (std::size_t w = 0; w < stats.size(); ++w) per_worker_[w] += stats[w];
    }

    // The slot for the next draw: the previous frame's draw in that position when it has the same
    // type (the same pixel stage and pixel state), else a new one.
    template <typename D>
    D& next_draw() {
        if (used_ < draws_.size())
            if (auto* d = dynamic_cast<D*>(draws_[used_].get())) return ++used_, *d;
        auto fresh = std::make_unique<D>();
        D& d = *fresh;
        if (used_ < draws_.size())
            draws_[used_] = std::move(fresh);
        else
            draws_.push_back(std::move(fresh));
        ++used_;
        return d;
    }

    template <std::size_t N>
    detail::VertexScratch<N>& scratch() {
        for (auto& s : scratch_)
            if (auto* v = dynamic_cast<detail::VertexScratch<N>*>(s.get())) return *v;
        scratch_.push_back(std::make_unique<detail::VertexScratch<N>>());
        return static_cast<detail::VertexScratch<N>&>(*scratch_.back());
    }

    RenderTarget& target_;
    ThreadPool& pool_;
    std::vector<PipelineStats> per_worker_;
    std::vector<std::unique_ptr<detail::BinnedDraw>> draws_;  // draws_[0, used_) belong to this frame
    std::vector<std::unique_ptr<detail::VertexScratchBase>> scratch_;  // one per output size
    std::size_t used_ = 0;
    std::vector<BandTarget> bands_;  // one per worker
    std::optional<ClearValues> clear_;
};

// The pixel stages of the shipped programs and wrappers (COLOR0 alone, one- or two-sided, and the
// texture stages' outputs) under every pixel state are compiled once, in the library
// (draw_instances_*.cpp), instead of in every translation unit that draws a program: they do not
// depend on the program, and compiling them with each one more than doubled a shipped program's build.
template <std::size_t kBackFace, std::size_t... I>
FloatLayout<kBackFace, (void(I), Interpolation::perspective)...> perspective_layout(
    std::index_sequence<I...>);
template <std::size_t kFloats, std::size_t kBackFace = 0>
using PerspectiveLayout = decltype(perspective_layout<kBackFace>(std::make_index_sequence<kFloats>()));

using ColorStage = InterpolatedColor<PerspectiveLayout<8>, 4>;              // SV_Position, COLOR0
using TwoSidedColorStage = InterpolatedColor<PerspectiveLayout<12, 4>, 4>;  // and BCOLOR0
using TexturedStage = TexturedPixels<PerspectiveLayout<19>, false>;         // textured.hpp
using TwoSidedTexturedStage = TexturedPixels<PerspectiveLayout<27, 8>, true>;

// EXTERN is `extern` for the declarations here and empty for the definitions.
#define SOFTVS_DRAWS_OF(EXTERN, R)                                                     \
    EXTERN template struct detail::BinnedDrawOf<R, DefaultPixels<ColorFormat::rgba8>>; \
    EXTERN template struct detail::BinnedDrawOf<R, AnyPixels>;                         \
    EXTERN template struct detail::BinnedDrawOf<R, ObservedPixels>;                    \
    EXTERN template struct detail::SetupAndBin<R::Layout, false>;                      \
    EXTERN template struct detail::SetupAndBin<R::Layout, true>
#define SOFTVS_COLOR_DRAWS(EXTERN)                                                                \
    SOFTVS_DRAWS_OF(EXTERN, ColorStage);                                                          \
    SOFTVS_DRAWS_OF(EXTERN, TwoSidedColorStage);                                                  \
    EXTERN template struct detail::BinnedDrawOf<ColorStage, DefaultPixels<ColorFormat::rgba32f>>; \
    EXTERN template struct detail::BinnedDrawOf<TwoSidedColorStage, DefaultPixels<ColorFormat::rgba32f>>
#define SOFTVS_TEXTURED_DRAWS(EXTERN)       \
    SOFTVS_DRAWS_OF(EXTERN, TexturedStage); \
    SOFTVS_DRAWS_OF(EXTERN, TwoSidedTexturedStage)

SOFTVS_COLOR_DRAWS(extern);
SOFTVS_TEXTURED_DRAWS(extern);

// One draw on its own: a frame of one.
template <VertexProgram P>
PipelineStats draw(const P& program, const typename P::Globals& globals, const Mesh& mesh,
                   const DrawState& state, RenderTarget& target, ThreadPool& pool) {
    Frame frame(target, pool);
    frame.draw(program, globals, mesh, state);
    return frame.finish();
}

}  // namespace softvs
