// registry_entry.hpp — how a program becomes a registry entry. Included only by the one-line
// vertex_programs/entry_*.cpp files: each instantiates the pipeline for one program, so the
// pipeline's templates compile in parallel, one translation unit per program.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "per_pixel.hpp"
#include "registry.hpp"
#include "vertex_color.hpp"

namespace softvs::programs {

template <typename Out>
std::vector<std::string> describe_outputs() {
    std::vector<std::string> d{"float4 SV_Position"};
    Out o{};
    int index = 0;
    reflect::for_each_member(o, [&](auto& m) {
        using M = std::remove_cvref_t<decltype(m)>;
        if (index++ == 0) return;
        using T = softvs::detail::member_traits<M>;
        const char* q = T::interp == Interpolation::perspective     ? "perspective"
                        : T::interp == Interpolation::noperspective ? "noperspective"
                                                                    : "nointerpolation";
        d.push_back("float" + (T::floats > 1 ? std::to_string(T::floats) : std::string()) + " varying " +
                    std::to_string(index - 1) + " (" + q + ")");
    });
    return d;
}

// One draw of program P (already in its arithmetic), Gouraud or per pixel, with the raster
// configurations kConfigs compiled in besides the default. Only the lesson's float per-vertex path
// gets every depth test and blend (the rasterization tests draw through it with additive blending);
// the others are compiled for what scenes draw (Frame::draw's kAllStates), which halves build time.
template <VertexProgram P, const auto& kConfigs, bool kAllStatesPerVertex>
void add_draw(Frame& frame, const ObjectState& s, const Mesh& m, const RasterState& r, Shading shading) {
    const auto globals = make_globals<typename P::Globals>(s);
    if (shading == Shading::per_pixel)
        frame.draw<PerPixel<P>, kConfigs, false>(PerPixel<P>{}, globals, m, r);
    else
        frame.draw<P, kConfigs, kAllStatesPerVertex>(P{}, globals, m, r);
}

// The entry of a program template POf<A> (A: hlsl::Float, Double or FastRsqrt). What is compiled:
//   float (the lesson's):  every raster configuration, per vertex and per pixel, and vertex colours
//                          through WithVertexColor<P> (default configuration only: the precision
//                          knobs are studied on the lesson's programs as written);
//   double:                the default and the reference's configurations, per vertex and per pixel;
//   fast rsqrt:            the default configuration, per vertex and per pixel.
template <typename Out>
constexpr std::size_t shaded_vertex_bytes() {
    return sizeof(ClipVertex<OutputLayout<Out>::floats>);
}
template <typename Out>
constexpr std::size_t set_up_triangle_bytes() {
    constexpr std::size_t V = OutputLayout<Out>::varying_floats;
    return std::max(sizeof(SetupTriangle<V, false>), sizeof(SetupTriangle<V, true>));
}

template <template <typename> typename POf>
ProgramEntry entry() {
    using P = POf<hlsl::Float>;
    using Gouraud = typename P::Out;
    using PerPixelOut = typename PerPixel<P>::Out;
    return {P::name,
            P::summary,
            declared_inputs<typename P::In>(),
            declared_globals<typename P::Globals>(),
            describe_outputs<typename P::Out>(),
            std::max(shaded_vertex_bytes<Gouraud>(), shaded_vertex_bytes<PerPixelOut>()),
            std::max(set_up_triangle_bytes<Gouraud>(), set_up_triangle_bytes<PerPixelOut>()),
            [](Frame& frame, const ObjectState& s, const Mesh& m, const RasterState& r, Shading shading,
               Arithmetic arithmetic) {
                constexpr bool reads_color = requires(typename P::In in) { in.COLOR0; };
                if (!reads_color && !m.colors.empty()) {
                    if (shading == Shading::per_pixel || arithmetic != Arithmetic::float32)
                        throw std::invalid_argument(
                            "vertex-coloured meshes are compiled for per-vertex shading in float arithmetic "
                            "only");
                    frame.draw<WithVertexColor<P>, kDefaultRasterOnly, false>(
                        WithVertexColor<P>{}, make_globals<typename P::Globals>(s), m, r);
                    return;
                }
                switch (arithmetic) {
                    case Arithmetic::float32:
                        add_draw<P, kRasterConfigs, true>(frame, s, m, r, shading);
                        break;
                    case Arithmetic::float64:
                        add_draw<POf<hlsl::Double>, kReferenceRasterConfigs, false>(frame, s, m, r, shading);
                        break;
                    case Arithmetic::fast_rsqrt:
                        add_draw<POf<hlsl::FastRsqrt>, kDefaultRasterOnly, false>(frame, s, m, r, shading);
                        break;
                }
            }};
}

}  // namespace softvs::programs
