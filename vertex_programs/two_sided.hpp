// two_sided.hpp — two-sided lighting for a per-vertex program, without changing a line of it.
//
// glTF's doubleSided material is drawn from both sides, and a back face is lit with its normal
// reversed. Per vertex, as OpenGL's two-sided lighting did it, that is a second colour per vertex:
// TwoSided<P> runs P on the vertex as it is (COLOR0, the front face's) and again with NORMAL negated
// (BCOLOR0, the back face's). Setup picks one per triangle by the same exact facing test that culls
// (stage3_setup.hpp): a triangle of the draw's back-face winding (DrawState::back_faces) takes
// BCOLOR0's values as its COLOR0. The span kernel interpolates COLOR0 alone, so there the second
// colour costs a second program call per vertex, four more floats per vertex and set-up triangle,
// and nothing per pixel (the scalar path of other pixel states interpolates it too).
#pragma once

#include <utility>

#include "rasterizer/program.hpp"

namespace softvs::programs {

// What two-sided lighting needs of a program: a normal to reverse, and a colour for the only varying
// (a program with more varyings, or a pixel stage, would need them twice; it is drawn one-sided).
template <typename P>
concept TwoSidedLightable = VertexProgram<P> && requires(typename P::In in, typename P::Out out) {
    in.NORMAL;
    hlsl::float4(out.COLOR0);
} && OutputLayout<typename P::Out>::varying_floats == 4 &&
    !requires(const P& p, const typename P::Out& o, const typename P::Globals& g) {
    p.pixel(o, g);
};

template <TwoSidedLightable P>
struct TwoSided {
    static constexpr const char* name = P::name;
    using In = typename P::In;
    using Globals = typename P::Globals;
    using Position = decltype(std::declval<typename P::Out>().SV_Position);
    using Color = decltype(std::declval<typename P::Out>().COLOR0);  // with its interpolation qualifier
    struct Out {
        Position SV_Position;
        Color COLOR0;   // lit from the front
        Color BCOLOR0;  // lit from behind: the normal reversed
        static constexpr std::size_t back_face_floats = 4;
    };

    P program;
    Out operator()(const In& in, const Globals& g) const {
        const auto front = program(in, g);
        In reversed = in;
        reversed.NORMAL = -in.NORMAL;
        return {front.SV_Position, front.COLOR0, program(reversed, g).COLOR0};
    }
};

}  // namespace softvs::programs
