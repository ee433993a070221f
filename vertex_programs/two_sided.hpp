// two_sided.hpp — two-sided lighting for a per-vertex program, without changing a line of it.
//
// glTF's doubleSided material is drawn from both sides, and a back face is lit with its normal
// reversed. Per vertex, as OpenGL's two-sided lighting did it, that is a second colour per vertex:
// TwoSided<P> runs P on the vertex as it is (COLOR0, the front face's) and again with NORMAL negated
// (BCOLOR0, the back face's). Setup picks one per triangle by the same exact facing test that culls
// (stage3_setup.hpp): a triangle of the draw's back-face winding (DrawState::back_faces) takes
// BCOLOR0's values as its COLOR0. The span kernel interpolates COLOR0 alone, so the second colour
// costs a second program call per vertex and nothing per pixel.
#pragma once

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
    struct Out {
        hlsl::float4 SV_Position;
        hlsl::float4 COLOR0;   // lit from the front
        hlsl::float4 BCOLOR0;  // lit from behind: the normal reversed
        static constexpr std::size_t back_face_floats = 4;
    };

    P program;
    Out operator()(const In& in, const Globals& g) const {
        const auto front = program(in, g);
        In reversed = in;
        reversed.NORMAL = -in.NORMAL;
        const auto back = program(reversed, g);
        return {hlsl::float4(front.SV_Position), hlsl::float4(front.COLOR0), hlsl::float4(back.COLOR0)};
    }
};

}  // namespace softvs::programs
