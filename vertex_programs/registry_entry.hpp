// registry_entry.hpp — how a program becomes a registry entry. Included only by the one-line
// vertex_programs/entry_*.cpp files: each instantiates the pipeline for one program, so the
// pipeline's templates compile in parallel, one translation unit per program.
#pragma once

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

// Meshes with vertex colours run through WithVertexColor<P>, compiled for the default raster
// configuration only (the precision knobs are studied on the lesson's programs as written).
template <VertexProgram P>
ProgramEntry entry() {
    return {P::name,
            P::summary,
            declared_inputs<typename P::In>(),
            declared_globals<typename P::Globals>(),
            describe_outputs<typename P::Out>(),
            [](Frame& frame, const ObjectState& s, const Mesh& m, const RasterState& r, Shading shading) {
                const auto globals = make_globals<typename P::Globals>(s);
                constexpr bool reads_color = requires(typename P::In in) { in.COLOR0; };
                const bool vertex_colors = !reads_color && !m.colors.empty();
                if (vertex_colors && shading == Shading::per_pixel)
                    throw std::invalid_argument("per-pixel shading of vertex-coloured meshes is not compiled in");
                if (vertex_colors)
                    frame.draw<WithVertexColor<P>, false>(WithVertexColor<P>{}, globals, m, r);
                else if (shading == Shading::per_pixel)
                    frame.draw(PerPixel<P>{}, globals, m, r);
                else
                    frame.draw(P{}, globals, m, r);
            }};
}

}  // namespace softvs::programs
