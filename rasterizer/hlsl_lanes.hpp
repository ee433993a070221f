// hlsl_lanes.hpp — a vertex program's arithmetic over several vertices at once (hlsl::LanesN).
//
// A GPU runs a vertex shader over a warp of vertices, each lane doing what the program says. Here
// `real` is FloatLanesN<N>, N floats, one per vertex: 4 in an SSE register (the x86-64 baseline) or
// 8 in an AVX one where the CPU has AVX2 (the vertex stage picks, stage1_vertex.hpp). A program
// written over an arithmetic (hlsl.hpp) reads the same: `mul`, `normalize`, `dot`, `max(0, x)` and
// `saturate` do, in each lane, the IEEE float operations the scalar hlsl::Float does for that
// vertex, in the same order (GLM's templates are the same code for both). So the outputs are the
// same bits, and the vertex stage may run a program in lanes instead of once per vertex. (A NaN is
// a NaN: which of two NaNs an operation returns follows the order of its operands, which the
// compiler picks for a commutative one, in scalar code too; no comparison and no saturate tells NaNs
// apart. And a compiler may fold an operation with a literal that makes it an identity, x * 1 or
// x - 0, into x, here or there: the two differ only for a subnormal x, which the operation would
// have flushed to zero.)
//
// What keeps that true is what does not compile: FloatLanesN has no comparison and no conversion to
// bool, so a program that branches on a vertex's values (`if`, `?:`, GLM's clamp) cannot run in
// lanes; and only floats and integers mix with it, because a scalar program's `x * 0.3` is computed
// in double, which lanes of float would not reproduce. A program opts in with
// `static constexpr bool vertex_lanes = true;` once it compiles and is known to keep to this.
//
// The wide lanes are compiled in the program's own unit, which is built for the baseline: the
// vertex stage's loop has the compilers' target attribute and inlines everything it calls (the
// program, GLM, these operators: GCC's flatten does, Clang's inlines one level), so its vectors
// are AVX registers. Whatever is not inlined (at -O0, or under Clang) is called with the same
// calling convention as the loop's, because a wide FloatLanesN holds an array of floats, not a
// vector: an aggregate of floats wider than 16 bytes is passed in memory under every instruction
// set, where a 32-byte vector would go in a YMM register with AVX and in memory without, and caller
// and callee would disagree. The raw vectors (Vector, Mask, Four) only pass between always-inlined
// functions, and the one function of AVX2's, sqrt, takes and returns FloatLanesN. Measured
// (docs/performance.md, item 33): 8 lanes take the 256x128 sphere's vertex stage from about 180 to
// about 145 us; 16 lanes in AVX-512's registers took about 190, so there are none.
#pragma once

#include <array>
#include <concepts>
#include <cstdint>
#include <limits>
#include <type_traits>

#include <immintrin.h>

#include "hlsl.hpp"

// The raw vectors pass between always-inlined functions only (see above): the compilers' notes
// that an AVX vector's calling convention differs without AVX do not apply.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
namespace softvs::hlsl {

inline constexpr int kVertexLanes = 4;  // the baseline's (SSE); 8 where the CPU has AVX2
// The instruction set of 8 lanes, as the compilers' target attribute names it.
#define SOFTVS_LANES8_TARGET "avx2"

template <int N>
struct LaneStorage {  // wider than SSE: floats, passed in memory under every instruction set
    typedef float Vector __attribute__((vector_size(4 * N)));  // (GCC drops it from a `using`)
    alignas(16) float f[N];  // not 4 * N: GCC notes by-value parameters aligned more than 16
    [[gnu::always_inline]] Vector vector() const {
        Vector v;
        __builtin_memcpy(&v, f, sizeof v);
        return v;
    }
    [[gnu::always_inline]] void set(const Vector& v) { __builtin_memcpy(f, &v, sizeof v); }
};
template <>
struct LaneStorage<4> {  // the baseline's register, as a vector
    using Vector = float __attribute__((vector_size(16)));
    Vector v;
    [[gnu::always_inline]] Vector vector() const { return v; }
    [[gnu::always_inline]] void set(const Vector& x) { v = x; }
};

template <int N>
struct FloatLanesN : LaneStorage<N> {
    static_assert(N == 4 || N == 8);
    using typename LaneStorage<N>::Vector;
    typedef std::int32_t Mask __attribute__((vector_size(4 * N)));  // -1 or 0 per lane

    FloatLanesN() = default;
    [[gnu::always_inline]] FloatLanesN(float s) {  // a uniform: s in every lane (copied: 0 + -0 is +0)
        Vector lanes;
        for (int k = 0; k < N; ++k) lanes[k] = s;
        this->set(lanes);
    }
    template <typename U>
    requires std::is_arithmetic_v<U> &&(!std::is_same_v<U, float>)explicit FloatLanesN(U s)
        : FloatLanesN(float(s)) {}
    [[gnu::always_inline]] explicit FloatLanesN(const Vector& lanes) { this->set(lanes); }

    float operator[](int lane) const { return this->vector()[lane]; }

    [[gnu::always_inline]] friend FloatLanesN operator-(const FloatLanesN& a) {
        return FloatLanesN(-a.vector());
    }
#define SOFTVS_LANES_OP(op)                                                                             \
    [[gnu::always_inline]] friend FloatLanesN operator op(const FloatLanesN& a, const FloatLanesN& b) { \
        return FloatLanesN(a.vector() op b.vector());                                                   \
    }                                                                                                   \
    [[gnu::always_inline]] FloatLanesN& operator op##=(const FloatLanesN& b) { return *this = *this op b; }
    SOFTVS_LANES_OP(+)
    SOFTVS_LANES_OP(-)
    SOFTVS_LANES_OP(*)
    SOFTVS_LANES_OP(/)
#undef SOFTVS_LANES_OP
};
using FloatLanes = FloatLanesN<kVertexLanes>;

template <typename T>
inline constexpr bool is_float_lanes = false;
template <int N>
inline constexpr bool is_float_lanes<FloatLanesN<N>> = true;

// Lanes with a double (or long double): deleted, see the top of this file.
template <typename U>
concept NotFloatFloating = std::floating_point<U> && !std::is_same_v<U, float>;
#define SOFTVS_LANES_NO_DOUBLE(op)                          \
    template <int N, NotFloatFloating U>                    \
    FloatLanesN<N> operator op(FloatLanesN<N>, U) = delete; \
    template <int N, NotFloatFloating U>                    \
    FloatLanesN<N> operator op(U, FloatLanesN<N>) = delete; \
    template <int N, NotFloatFloating U>                    \
    FloatLanesN<N>& operator op##=(FloatLanesN<N>&, U) = delete;
SOFTVS_LANES_NO_DOUBLE(+)
SOFTVS_LANES_NO_DOUBLE(-)
SOFTVS_LANES_NO_DOUBLE(*)
SOFTVS_LANES_NO_DOUBLE(/)
#undef SOFTVS_LANES_NO_DOUBLE

// Per lane: `when` ? a : b.
template <int N>
[[gnu::always_inline]] inline FloatLanesN<N> select(const typename FloatLanesN<N>::Mask& when,
                                                    const FloatLanesN<N>& a, const FloatLanesN<N>& b) {
    using L = FloatLanesN<N>;
    using Mask = typename L::Mask;
    return L(typename L::Vector((when & Mask(a.vector())) | (~when & Mask(b.vector()))));
}

// The lanes in SSE registers of four, and back: how the wide lanes use SSE's 4x4 transposes
// (vertex_lanes.hpp), which GCC's and Clang's vector types have no operator for.
using Four = float __attribute__((vector_size(16)));  // __m128 without its may_alias
template <int N>
[[gnu::always_inline]] inline std::array<Four, N / 4> fours(const typename FloatLanesN<N>::Vector& v) {
    if constexpr (N == 4)
        return {v};
    else
        return {__builtin_shufflevector(v, v, 0, 1, 2, 3), __builtin_shufflevector(v, v, 4, 5, 6, 7)};
}
template <int N>
[[gnu::always_inline]] inline FloatLanesN<N> from_fours(const std::array<Four, N / 4>& q) {
    using L = FloatLanesN<N>;
    if constexpr (N == 4)
        return L(q[0]);
    else
        return L(__builtin_shufflevector(q[0], q[1], 0, 1, 2, 3, 4, 5, 6, 7));
}

// sqrtps: IEEE, as sqrtss. Eight lanes' is one AVX instruction (as two SSE ones, in fours, the
// 8-lane vertex stage took longer than the 4-lane one: docs/performance.md, item 33), so it is a
// function of AVX2's, inlined into the vertex stage's loop compiled for it, and called from
// baseline code (a program's copy that was not inlined) only on a CPU that has it: only that loop
// runs 8 lanes. It takes and returns FloatLanesN, whose calling convention is the same under every
// instruction set.
[[gnu::always_inline]] inline FloatLanesN<4> sqrt(const FloatLanesN<4>& x) {
    return FloatLanesN<4>(_mm_sqrt_ps(x.vector()));
}
[[gnu::target(SOFTVS_LANES8_TARGET)]] inline FloatLanesN<8> sqrt(const FloatLanesN<8>& x) {
    __m256 v;  // from the floats, not by vector(): no call here may return a YMM vector (Clang refuses)
    __builtin_memcpy(&v, x.f, sizeof v);
    const __m256 root = _mm256_sqrt_ps(v);
    FloatLanesN<8> r;
    __builtin_memcpy(r.f, &root, sizeof root);
    return r;
}

// hlsl.hpp's max, min and saturate, lane by lane: the same comparisons, so NaN goes the same way.
template <int N>
[[gnu::always_inline]] inline FloatLanesN<N> max(const FloatLanesN<N>& a, const FloatLanesN<N>& b) {
    return select<N>(a.vector() < b.vector(), b, a);
}
template <int N>
[[gnu::always_inline]] inline FloatLanesN<N> min(const FloatLanesN<N>& a, const FloatLanesN<N>& b) {
    return select<N>(b.vector() < a.vector(), b, a);
}
// With a uniform: a float or an integer, converted to float as in the scalar code's common type; a
// double is refused (the scalar max(x, 0.3) is a double: see the top of this file).
template <typename A, typename B>
concept LanesAndScalar = (is_float_lanes<A> && std::is_arithmetic_v<B>) ||
                         (std::is_arithmetic_v<A> && is_float_lanes<B>);
template <typename A, typename B>
concept LanesAndUniform = LanesAndScalar<A, B> && !NotFloatFloating<A> && !NotFloatFloating<B>;
template <typename A, typename B>
concept LanesAndDouble = LanesAndScalar<A, B> &&(NotFloatFloating<A> || NotFloatFloating<B>);
template <typename A, typename B>
using LanesOfPair = std::conditional_t<is_float_lanes<A>, A, B>;
template <typename A, typename B>
[[gnu::always_inline]] inline LanesOfPair<A, B> max(A a, B b) requires LanesAndUniform<A, B> {
    using L = LanesOfPair<A, B>;
    return max(L(a), L(b));
}
template <typename A, typename B>
[[gnu::always_inline]] inline LanesOfPair<A, B> min(A a, B b) requires LanesAndUniform<A, B> {
    using L = LanesOfPair<A, B>;
    return min(L(a), L(b));
}
template <typename A, typename B>
LanesOfPair<A, B> max(A, B) requires LanesAndDouble<A, B>
= delete;
template <typename A, typename B>
LanesOfPair<A, B> min(A, B) requires LanesAndDouble<A, B>
= delete;
template <int N>
[[gnu::always_inline]] inline FloatLanesN<N> saturate(const FloatLanesN<N>& x) {
    const FloatLanesN<N> zero(0.0f), one(1.0f);
    return select<N>(x.vector() > zero.vector(), select<N>(x.vector() < one.vector(), x, one), zero);
}

// GLM's float vectors run its generic templates, the code FloatLanesN's vectors run, only while its
// aligned (SIMD) types are not the default.
static_assert(!glm::detail::is_aligned<glm::defaultp>::value);

template <int N>
struct LanesN {  // hlsl::Float over N vertices
    using real = FloatLanesN<N>;
    using Observer = NoObserver;
    template <glm::length_t L>
    static glm::vec<L, real> normalize(const glm::vec<L, real>& v) {
        return v * (real(1.0f) / sqrt(glm::dot(v, v)));  // hlsl::normalize's operations
    }
};
using Lanes = LanesN<kVertexLanes>;

// The program P = Of<hlsl::Float> in N lanes, when it opts in (see the top of this file) and has
// no state of its own (the lane form is default-constructed; a program's inputs are its globals).
template <typename P, int N = kVertexLanes>
struct LanesOf {};
template <template <typename> class Of, int N>
struct LanesOf<Of<Float>, N> {
    using type = Of<LanesN<N>>;
};
template <typename P>
concept RunsInLanes = requires {
    typename LanesOf<P>::type;
    requires P::vertex_lanes;
}
&&std::is_empty_v<P>;

}  // namespace softvs::hlsl
#pragma GCC diagnostic pop

// GLM's dot, cross and normalize check that their scalar is an IEEE floating-point type: each lane is.
template <int N>
struct std::numeric_limits<softvs::hlsl::FloatLanesN<N>> : std::numeric_limits<float> {};

namespace softvs::hlsl {

// f(), with everything it calls inlined into one function compiled for N lanes' registers: SSE
// for 4 (the baseline), AVX2 for 8 (the top of this file says why that is safe in a unit built for
// the baseline). Call it only where the CPU has that instruction set. Under GCC the function is
// optimised as at -O3 whatever the unit's level: at -O2, GCC left the lanes' loops over their 8
// floats rolled, and 8 lanes took 421 us where 4 took 278 (`BM_VertexStage` 256x128 built at -O2;
// with the attribute, 163 us). Clang's `flatten` inlines one level, and at -O0 nothing is inlined,
// so there the vertex stage runs 4 lanes unless asked for 8 (kLanesInlineDeeply, stage1_vertex.hpp).
#if defined(__clang__) || !defined(__OPTIMIZE__)
#define SOFTVS_LANES_OPTIMIZE
inline constexpr bool kLanesInlineDeeply = false;
#else
#define SOFTVS_LANES_OPTIMIZE __attribute__((optimize("O3")))
inline constexpr bool kLanesInlineDeeply = true;
#endif
namespace detail {
template <typename F>
[[gnu::flatten]] SOFTVS_LANES_OPTIMIZE void compiled_for_sse(F& f) {
    f();
}
template <typename F>
[[gnu::flatten, gnu::target(SOFTVS_LANES8_TARGET)]] SOFTVS_LANES_OPTIMIZE void compiled_for_avx2(F& f) {
    f();
}
}  // namespace detail
#undef SOFTVS_LANES_OPTIMIZE
template <int N, typename F>
void compiled_for_lanes(F&& f) {
    static_assert(N == 4 || N == 8);
    if constexpr (N == 4)
        detail::compiled_for_sse(f);
    else
        detail::compiled_for_avx2(f);
}

}  // namespace softvs::hlsl
