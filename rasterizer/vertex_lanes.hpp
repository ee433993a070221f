// vertex_lanes.hpp — a program's structs between one vertex and hlsl::LanesN's N (hlsl_lanes.hpp):
// its globals broadcast to every lane, N vertices' inputs gathered lane by lane, and the lanes'
// outputs stored into N vertices' floats. The structs of P = Of<Float> and of Of<LanesN<N>> have the
// same members in the same order (reflect.hpp reads them), float where P has float. Everything here
// is inlined into the vertex stage's loop (stage1_vertex.hpp), whatever instruction set it is
// compiled for.
#pragma once

#include <array>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

#include <glm/gtc/type_ptr.hpp>

#include "hlsl_lanes.hpp"
#include "mesh.hpp"
#include "reflect.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"  // as in hlsl_lanes.hpp: raw vectors between inlined functions
namespace softvs::lanes {

using hlsl::FloatLanesN;
using hlsl::is_float_lanes;

template <typename T>
inline constexpr bool is_glm_vec_or_mat = false;
template <glm::length_t N, typename T>
inline constexpr bool is_glm_vec_or_mat<glm::vec<N, T>> = true;
template <glm::length_t C, glm::length_t R, typename T>
inline constexpr bool is_glm_vec_or_mat<glm::mat<C, R, T>> = true;

// Calls f(member of a, member of b) for each pair of members of two aggregates with as many members.
template <typename A, typename B, typename F>
[[gnu::always_inline]] inline void for_each_member_pair(A& a, B& b, F&& f) {
    auto ta = reflect::tie_members(a);
    auto tb = reflect::tie_members(b);
    static_assert(std::tuple_size_v<decltype(ta)> == std::tuple_size_v<decltype(tb)>);
    [&]<std::size_t... I>(std::index_sequence<I...>) { (f(std::get<I>(ta), std::get<I>(tb)), ...); }
    (std::make_index_sequence<std::tuple_size_v<decltype(ta)>>{});
}

// A uniform value in every lane: floats broadcast, anything of the same type (an int) copied.
template <typename S, typename L>
[[gnu::always_inline]] inline void broadcast(const S& s, L& l) {
    if constexpr (std::is_same_v<S, L>) {
        l = s;
    } else if constexpr (std::is_same_v<S, float> && is_float_lanes<L>) {
        l = L(s);
    } else if constexpr (is_glm_vec_or_mat<S>) {
        for (glm::length_t i = 0; i < S::length(); ++i) broadcast(s[i], l[i]);
    } else if constexpr (std::is_array_v<S>) {
        for (std::size_t i = 0; i < std::extent_v<S>; ++i) broadcast(s[i], l[i]);
    } else {
        static_assert(std::is_aggregate_v<S>, "a global of a type the lanes do not know");
        for_each_member_pair(s, l, [](const auto& sm, auto& lm) { broadcast(sm, lm); });
    }
}

// The four floats at each of N addresses (a float4, or a float3 and the float after it) as the lanes
// of four FloatLanesN, and back: 4x4 transposes, shuffles only.
template <int N>
[[gnu::always_inline]] inline std::array<FloatLanesN<N>, 4> transpose_in(const float* const (&rows)[N]) {
    std::array<hlsl::Four, N / 4> column[4];
    for (int q = 0; q < N / 4; ++q) {
        __m128 r0 = _mm_loadu_ps(rows[4 * q]), r1 = _mm_loadu_ps(rows[4 * q + 1]),
               r2 = _mm_loadu_ps(rows[4 * q + 2]), r3 = _mm_loadu_ps(rows[4 * q + 3]);
        _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
        column[0][q] = r0, column[1][q] = r1, column[2][q] = r2, column[3][q] = r3;
    }
    return {hlsl::from_fours<N>(column[0]), hlsl::from_fours<N>(column[1]), hlsl::from_fours<N>(column[2]),
            hlsl::from_fours<N>(column[3])};
}
template <int N>
[[gnu::always_inline]] inline void transpose_out(const glm::vec<4, FloatLanesN<N>>& v,
                                                 float* const (&rows)[N]) {
    const auto x = hlsl::fours<N>(v.x.vector()), y = hlsl::fours<N>(v.y.vector()),
               z = hlsl::fours<N>(v.z.vector()), w = hlsl::fours<N>(v.w.vector());
    for (int q = 0; q < N / 4; ++q) {
        __m128 r0 = x[q], r1 = y[q], r2 = z[q], r3 = w[q];
        _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
        _mm_storeu_ps(rows[4 * q], r0), _mm_storeu_ps(rows[4 * q + 1], r1);
        _mm_storeu_ps(rows[4 * q + 2], r2), _mm_storeu_ps(rows[4 * q + 3], r3);
    }
}

// Lane k of `l` from s[k] (the inputs: floats, float vectors and matrices only, per vertex).
template <int N, typename S, typename L>
[[gnu::always_inline]] inline void gather(const S* const (&s)[N], L& l) {
    if constexpr (std::is_same_v<S, float> && std::is_same_v<L, FloatLanesN<N>>) {
        [&]<int... K>(std::integer_sequence<int, K...>) { l = L(typename L::Vector{*s[K]...}); }
        (std::make_integer_sequence<int, N>{});
    } else if constexpr (std::is_same_v<S, glm::vec<4, float>>) {
        static_assert(sizeof(S) == 4 * sizeof(float));  // x, y, z, w contiguous
        const float* rows[N];
        for (int k = 0; k < N; ++k) rows[k] = glm::value_ptr(*s[k]);
        const auto c = transpose_in<N>(rows);
        l = L(c[0], c[1], c[2], c[3]);
    } else {
        static_assert(is_glm_vec_or_mat<S>, "an input the lanes cannot hold: floats, vectors, matrices");
        for (glm::length_t i = 0; i < S::length(); ++i) {
            const std::remove_cvref_t<decltype((*s[0])[i])>* si[N];
            for (int k = 0; k < N; ++k) si[k] = &(*s[k])[i];
            gather<N>(si, l[i]);
        }
    }
}

// Calls f(member I of l, {&member I of s[0], ..., &member I of s[N - 1]}) for each member I of the
// lanes' struct l and of the N structs s[0 .. N - 1].
template <int N, typename L, typename S, typename F>
[[gnu::always_inline]] inline void for_each_member_of_lanes(L& l, S* s, F&& f) {
    auto tl = reflect::tie_members(l);
    [&]<std::size_t... I>(std::index_sequence<I...>) {
        auto one = [&]<std::size_t M>(std::integral_constant<std::size_t, M>) {
            decltype(&std::get<M>(reflect::tie_members(s[0]))) members[N];
            for (int k = 0; k < N; ++k) members[k] = &std::get<M>(reflect::tie_members(s[k]));
            f(std::get<M>(tl), members);
        };
        (one(std::integral_constant<std::size_t, I>{}), ...);
    }
    (std::make_index_sequence<std::tuple_size_v<decltype(tl)>>{});
}

// The lanes' In from N vertices' In, member by member.
template <int N, typename LaneIn, typename In>
[[gnu::always_inline]] inline LaneIn gather_inputs(const In* in) {
    LaneIn l{};
    for_each_member_of_lanes<N>(l, in, [](auto& lane, const auto& members) { gather<N>(members, lane); });
    return l;
}

// The lanes' Out into N vertices' floats (OutputLayout's, for an Out of floats: its members' floats
// in order), each member straight from its lanes: a float4 by 4x4 transposes, any other member lane
// by lane.
template <int N, std::size_t F, typename M>
[[gnu::always_inline]] inline void scatter_member(const M& m, std::array<float, F>* out, std::size_t& at) {
    if constexpr (std::is_same_v<M, FloatLanesN<N>>) {
        for (int k = 0; k < N; ++k) out[k][at] = m[k];
        at += 1;
    } else if constexpr (std::is_same_v<M, glm::vec<4, FloatLanesN<N>>>) {
        float* rows[N];
        for (int k = 0; k < N; ++k) rows[k] = out[k].data() + at;
        transpose_out<N>(m, rows);
        at += 4;
    } else {
        static_assert(is_glm_vec_or_mat<M>, "an output the lanes cannot hold: floats, vectors, matrices");
        if constexpr (is_glm_vec_or_mat<M>)
            for (glm::length_t c = 0; c < M::length(); ++c) scatter_member<N>(m[c], out, at);
    }
}
template <int N, std::size_t F, typename LaneOut>
[[gnu::always_inline]] inline void scatter_to_floats(const LaneOut& l, std::array<float, F>* out) {
    std::size_t at = 0;
    std::apply([&](const auto&... m) { (scatter_member<N>(m, out, at), ...); }, reflect::tie_members(l));
}

// The lanes' In for vertices first .. first + live - 1 (live <= N) read straight from the mesh's
// streams, when nothing deforms them: fetch_vertex's conversions lane by lane (a stream's element
// truncated to the member's length; POSITION's w 1 when it has one), the unused lanes repeating
// vertex `first`.
//
// With N live vertices in a stream of 3 or 4 floats, each read as 16 bytes (a float3's takes the
// next vertex's first float, unused, so the last of them must have a next one), the stream's
// members are made into lanes by 4x4 transposes: the same floats, a shuffle for each insert.
template <int N, typename LaneIn>
[[gnu::always_inline]] inline LaneIn fetch_inputs(const Mesh& m, std::size_t first, std::size_t live) {
    std::size_t index[N];
    for (std::size_t k = 0; k < std::size_t(N); ++k) index[k] = first + (k < live ? k : 0);
    const bool whole = live == std::size_t(N);
    // POSITION alone may be one longer than its stream (w = 1); any other member is truncated.
    auto from = [&](const auto& stream, auto& member, auto position) {
        using S = typename std::remove_cvref_t<decltype(stream)>::value_type;
        using L = std::remove_cvref_t<decltype(member)>;
        static_assert(
            is_glm_vec_or_mat<L> && L::length() <= S::length() + (decltype(position)::value ? 1 : 0),
            "an input the lanes cannot hold: a float vector no longer than its stream");
        using F = FloatLanesN<N>;
        if constexpr ((S::length() == 3 || S::length() == 4) &&
                      std::is_same_v<typename S::value_type, float> &&
                      sizeof(S) == S::length() * sizeof(float))
            if (whole && first + N + (S::length() == 3 ? 1 : 0) <= stream.size()) {
                const float* rows[N];
                for (int k = 0; k < N; ++k) rows[k] = glm::value_ptr(stream[first + k]);
                const auto column = transpose_in<N>(rows);
                for (glm::length_t c = 0; c < L::length(); ++c)
                    member[c] = c < S::length() ? column[c] : F(1.0f);
                return;
            }
        for (glm::length_t c = 0; c < L::length(); ++c)
            member[c] = c < S::length() ? [&]<int... K>(std::integer_sequence<int, K...>) {
                return F(typename F::Vector{stream[index[K]][c]...});
            }
        (std::make_integer_sequence<int, N>{}) : F(1.0f);
    };
    LaneIn in{};
    if constexpr (requires { in.POSITION; }) from(m.positions, in.POSITION, std::true_type{});
    if constexpr (requires { in.NORMAL; }) from(m.normals, in.NORMAL, std::false_type{});
    if constexpr (requires { in.COLOR0; }) from(m.colors, in.COLOR0, std::false_type{});
    if constexpr (requires { in.TEXCOORD0; }) from(m.texcoords, in.TEXCOORD0, std::false_type{});
    if constexpr (requires { in.TEXCOORD1; }) from(m.texcoords1, in.TEXCOORD1, std::false_type{});
    return in;
}

}  // namespace softvs::lanes
#pragma GCC diagnostic pop
