// hlsl_lanes.hpp — a vertex program's arithmetic over four vertices at once (hlsl::Lanes).
//
// A GPU runs a vertex shader over a warp of vertices, each lane doing what the program says. Here
// `real` is FloatLanes, four floats in one SSE register (the x86-64 baseline, so the programs' units
// need no per-instruction-set builds), and a program written over an arithmetic (hlsl.hpp) reads
// the same: `mul`, `normalize`, `dot`, `max(0, x)` and `saturate` do, in each lane, the IEEE float
// operations the scalar hlsl::Float does for that vertex, in the same order (GLM's templates are
// the same code for both). So the outputs are the same bits, and the vertex stage (stage1_vertex.hpp)
// may run a program in lanes instead of once per vertex. (A NaN is a NaN: which of two NaNs an
// operation returns follows the order of its operands, which the compiler picks for a commutative
// one, in scalar code too; no comparison and no saturate tells NaNs apart. And a compiler may fold
// an operation with a literal that makes it an identity, x * 1 or x - 0, into x, here or there:
// the two differ only for a subnormal x, which the operation would have flushed to zero.)
//
// What keeps that true is what does not compile: FloatLanes has no comparison and no conversion to
// bool, so a program that branches on a vertex's values (`if`, `?:`, GLM's clamp) cannot run in
// lanes; and only floats and integers mix with it, because a scalar program's `x * 0.3` is computed
// in double, which lanes of float would not reproduce. A program opts in with
// `static constexpr bool vertex_lanes = true;` once it compiles and is known to keep to this.
#pragma once

#include <concepts>
#include <cstdint>
#include <limits>
#include <type_traits>

#include <xmmintrin.h>

#include "hlsl.hpp"

namespace softvs::hlsl {

inline constexpr int kVertexLanes = 4;

struct FloatLanes {
    using Vector = float __attribute__((vector_size(4 * kVertexLanes)));
    using Mask = std::int32_t __attribute__((vector_size(4 * kVertexLanes)));  // -1 or 0 per lane
    Vector v;

    FloatLanes() = default;
    constexpr FloatLanes(float s) : v{s, s, s, s} {}  // a uniform: the same in every lane
    template <typename U>
    requires std::is_arithmetic_v<U> &&(!std::is_same_v<U, float>)constexpr explicit FloatLanes(U s)
        : FloatLanes(float(s)) {}
    constexpr explicit FloatLanes(Vector lanes) : v(lanes) {}

    float operator[](int lane) const { return v[lane]; }

    friend FloatLanes operator-(FloatLanes a) { return FloatLanes(-a.v); }
    friend FloatLanes operator+(FloatLanes a, FloatLanes b) { return FloatLanes(a.v + b.v); }
    friend FloatLanes operator-(FloatLanes a, FloatLanes b) { return FloatLanes(a.v - b.v); }
    friend FloatLanes operator*(FloatLanes a, FloatLanes b) { return FloatLanes(a.v * b.v); }
    friend FloatLanes operator/(FloatLanes a, FloatLanes b) { return FloatLanes(a.v / b.v); }
    FloatLanes& operator+=(FloatLanes b) { return v = v + b.v, *this; }
    FloatLanes& operator-=(FloatLanes b) { return v = v - b.v, *this; }
    FloatLanes& operator*=(FloatLanes b) { return v = v * b.v, *this; }
    FloatLanes& operator/=(FloatLanes b) { return v = v / b.v, *this; }
};

// Lanes with a double (or long double): deleted, see the top of this file.
template <typename U>
concept NotFloatFloating = std::floating_point<U> && !std::is_same_v<U, float>;
#define SOFTVS_LANES_NO_DOUBLE(op)                  \
    template <NotFloatFloating U>                   \
    FloatLanes operator op(FloatLanes, U) = delete; \
    template <NotFloatFloating U>                   \
    FloatLanes operator op(U, FloatLanes) = delete; \
    template <NotFloatFloating U>                   \
    FloatLanes& operator op##=(FloatLanes&, U) = delete;
SOFTVS_LANES_NO_DOUBLE(+)
SOFTVS_LANES_NO_DOUBLE(-)
SOFTVS_LANES_NO_DOUBLE(*)
SOFTVS_LANES_NO_DOUBLE(/)
#undef SOFTVS_LANES_NO_DOUBLE

// Per lane: `when` ? a : b.
inline FloatLanes select(FloatLanes::Mask when, FloatLanes a, FloatLanes b) {
    using Mask = FloatLanes::Mask;
    return FloatLanes(FloatLanes::Vector((when & Mask(a.v)) | (~when & Mask(b.v))));
}

inline FloatLanes sqrt(FloatLanes x) { return FloatLanes(_mm_sqrt_ps(x.v)); }  // sqrtps: IEEE, as sqrtss

// hlsl.hpp's max, min and saturate, lane by lane: the same comparisons, so NaN goes the same way.
inline FloatLanes max(FloatLanes a, FloatLanes b) { return select(a.v < b.v, b, a); }
inline FloatLanes min(FloatLanes a, FloatLanes b) { return select(b.v < a.v, b, a); }
// With a uniform: a float or an integer, converted to float as in the scalar code's common type; a
// double is refused (the scalar max(x, 0.3) is a double: see the top of this file).
template <typename A, typename B>
concept LanesAndScalar = (std::is_same_v<A, FloatLanes> && std::is_arithmetic_v<B>) ||
                         (std::is_arithmetic_v<A> && std::is_same_v<B, FloatLanes>);
template <typename A, typename B>
concept LanesAndUniform = LanesAndScalar<A, B> && !NotFloatFloating<A> && !NotFloatFloating<B>;
template <typename A, typename B>
concept LanesAndDouble = LanesAndScalar<A, B> &&(NotFloatFloating<A> || NotFloatFloating<B>);
template <typename A, typename B>
inline FloatLanes max(A a, B b) requires LanesAndUniform<A, B> {
    return max(FloatLanes(a), FloatLanes(b));
}
template <typename A, typename B>
inline FloatLanes min(A a, B b) requires LanesAndUniform<A, B> {
    return min(FloatLanes(a), FloatLanes(b));
}
template <typename A, typename B>
FloatLanes max(A, B) requires LanesAndDouble<A, B>
= delete;
template <typename A, typename B>
FloatLanes min(A, B) requires LanesAndDouble<A, B>
= delete;
inline FloatLanes saturate(FloatLanes x) {
    const FloatLanes zero(0.0f), one(1.0f);
    return select(x.v > zero.v, select(x.v < one.v, x, one), zero);
}

// GLM's float vectors run its generic templates, the code FloatLanes' vectors run, only while its
// aligned (SIMD) types are not the default.
static_assert(!glm::detail::is_aligned<glm::defaultp>::value);

struct Lanes {  // hlsl::Float over kVertexLanes vertices
    using real = FloatLanes;
    using Observer = NoObserver;
    template <glm::length_t N>
    static glm::vec<N, real> normalize(const glm::vec<N, real>& v) {
        return v * (real(1.0f) / sqrt(glm::dot(v, v)));  // hlsl::normalize's operations
    }
};

// The program P = Of<hlsl::Float> in lanes, when it opts in (see the top of this file) and has no
// state of its own (the lane form is default-constructed; a program's inputs are its globals).
template <typename P>
struct LanesOf {};
template <template <typename> class Of>
struct LanesOf<Of<Float>> {
    using type = Of<Lanes>;
};
template <typename P>
concept RunsInLanes = requires {
    typename LanesOf<P>::type;
    requires P::vertex_lanes;
}
&&std::is_empty_v<P>;

}  // namespace softvs::hlsl

// GLM's dot, cross and normalize check that their scalar is an IEEE floating-point type: each lane is.
template <>
struct std::numeric_limits<softvs::hlsl::FloatLanes> : std::numeric_limits<float> {};
