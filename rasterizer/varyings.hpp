// varyings.hpp — interpolation qualifiers and the layout of a program's output signature.
//
// As in HLSL, a plain member of Out is interpolated perspective-correct (HLSL's default `linear`);
// wrap it to choose otherwise:
//     noperspective<float4> SCREEN0;      // HLSL `noperspective`: linear in screen space
//     nointerpolation<float4> COLOR1;     // HLSL `nointerpolation`: flat, from the provoking vertex
// The provoking vertex is the first vertex of the triangle (D3D's rule).
//
// The pipeline treats an Out as a flat array of floats: SV_Position in floats 0..3 (it must be the
// first member, a float4), then the varyings. OutputLayout<Out> is the compile-time map of that
// array: one qualifier per float, so the rasterizer interpolates exactly what the program declares.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "hlsl.hpp"
#include "reflect.hpp"

namespace softvs {

enum class Interpolation : std::uint8_t { perspective, noperspective, flat };

template <typename V>
struct noperspective : V {
    constexpr noperspective() = default;
    constexpr noperspective(const V& v) : V(v) {}
    using V::operator=;
};
template <typename V>
struct nointerpolation : V {
    constexpr nointerpolation() = default;
    constexpr nointerpolation(const V& v) : V(v) {}
    using V::operator=;
};

namespace detail {
template <typename M>
struct member_traits;  // how many floats a member holds and how it is interpolated
template <>
struct member_traits<float> {
    static constexpr std::size_t floats = 1;
    static constexpr Interpolation interp = Interpolation::perspective;
};
template <glm::length_t N>
struct member_traits<glm::vec<N, float>> {
    static constexpr std::size_t floats = N;
    static constexpr Interpolation interp = Interpolation::perspective;
};
template <std::size_t N>
struct member_traits<std::array<float, N>> {  // a block of floats, each interpolated perspective-correct
    static constexpr std::size_t floats = N;
    static constexpr Interpolation interp = Interpolation::perspective;
};
template <typename V>
struct member_traits<noperspective<V>> {
    static constexpr std::size_t floats = member_traits<V>::floats;
    static constexpr Interpolation interp = Interpolation::noperspective;
};
template <typename V>
struct member_traits<nointerpolation<V>> {
    static constexpr std::size_t floats = member_traits<V>::floats;
    static constexpr Interpolation interp = Interpolation::flat;
};
}  // namespace detail

// A struct the pipeline can carry through clipping and interpolation: floats only, no padding.
template <typename S>
concept FloatSignature = std::is_aggregate_v<S> && std::is_trivially_copyable_v<S> &&
                             std::is_standard_layout_v<S> && alignof(S) == alignof(float) &&
                         sizeof(S) % sizeof(float) == 0;

template <FloatSignature S>
struct SignatureLayout {
    static constexpr std::size_t floats = sizeof(S) / sizeof(float);

    // One qualifier per float of S, in memory order.
    static constexpr std::array<Interpolation, floats> interpolation = [] {
        std::array<Interpolation, floats> q{};
        S s{};
        std::size_t at = 0;
        reflect::for_each_member(s, [&](auto& m) {
            using T = detail::member_traits<std::remove_cvref_t<decltype(m)>>;
            for (std::size_t k = 0; k < T::floats; ++k) q[at + k] = T::interp;
            at += T::floats;
        });
        // Every float accounted for means the struct has no padding and no unsupported member.
        if (at != floats) throw "signature has padding or a member type the pipeline cannot carry";
        return q;
    }();

    static constexpr bool has(Interpolation mode) {
        for (Interpolation q : interpolation)
            if (q == mode) return true;
        return false;
    }
};

// An Out signature: SV_Position first, then varyings.
// clang-format off
template <typename Out>
concept OutputSignature =
    FloatSignature<Out> &&
    requires(Out o) {
        { o.SV_Position } -> std::same_as<hlsl::float4&>;
    } &&
    offsetof(Out, SV_Position) == 0;
// clang-format on

template <OutputSignature Out>
struct OutputLayout : SignatureLayout<Out> {
    static constexpr std::size_t varying_floats = SignatureLayout<Out>::floats - 4;
};

}  // namespace softvs
