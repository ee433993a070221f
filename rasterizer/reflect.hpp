// reflect.hpp — just enough compile-time reflection to read a program's In and Out structs the way
// an HLSL compiler reads its input/output signatures: how many members, of which types, in order.
//
// A vertex program declares plain aggregates (`struct Out { float4 SV_Position; float4 COLOR0; };`),
// exactly as it would in HLSL; the pipeline discovers the members with structured bindings, so there
// is no registration macro to forget. Supports up to 12 members, which is more than D3D9's 10 output
// registers.
#pragma once

#include <cstddef>
#include <type_traits>

namespace softvs::reflect {

namespace detail {
// Converts to anything: `T{any, any}` compiles exactly when T is an aggregate with >= 2 members.
struct any_member {
    template <typename T>
    constexpr operator T() const noexcept;  // declared only; used in unevaluated contexts
};

template <typename T, typename... Fill>
consteval std::size_t count_members() {
    if constexpr (requires { T{Fill{}..., any_member{}}; })
        return count_members<T, Fill..., any_member>();
    else
        return sizeof...(Fill);
}
}  // namespace detail

template <typename T>
inline constexpr std::size_t member_count = detail::count_members<std::remove_cvref_t<T>>();

// Calls f(member) for each member of the aggregate `t`, in declaration order.
template <typename T, typename F>
constexpr void for_each_member(T&& t, F&& f) {
    constexpr std::size_t n = member_count<T>;
    static_assert(n >= 1 && n <= 12, "program structs have 1 to 12 members");
    // clang-format off
    if constexpr (n == 1) { auto& [a] = t; f(a); }
    else if constexpr (n == 2) { auto& [a, b] = t; f(a); f(b); }
    else if constexpr (n == 3) { auto& [a, b, c] = t; f(a); f(b); f(c); }
    else if constexpr (n == 4) { auto& [a, b, c, d] = t; f(a); f(b); f(c); f(d); }
    else if constexpr (n == 5) { auto& [a, b, c, d, e] = t; f(a); f(b); f(c); f(d); f(e); }
    else if constexpr (n == 6) { auto& [a, b, c, d, e, g] = t; f(a); f(b); f(c); f(d); f(e); f(g); }
    else if constexpr (n == 7) { auto& [a, b, c, d, e, g, h] = t; f(a); f(b); f(c); f(d); f(e); f(g); f(h); }
    else if constexpr (n == 8) { auto& [a, b, c, d, e, g, h, i] = t; f(a); f(b); f(c); f(d); f(e); f(g); f(h); f(i); }
    else if constexpr (n == 9) { auto& [a, b, c, d, e, g, h, i, j] = t; f(a); f(b); f(c); f(d); f(e); f(g); f(h); f(i); f(j); }
    else if constexpr (n == 10) { auto& [a, b, c, d, e, g, h, i, j, k] = t; f(a); f(b); f(c); f(d); f(e); f(g); f(h); f(i); f(j); f(k); }
    else if constexpr (n == 11) { auto& [a, b, c, d, e, g, h, i, j, k, l] = t; f(a); f(b); f(c); f(d); f(e); f(g); f(h); f(i); f(j); f(k); f(l); }
    else { auto& [a, b, c, d, e, g, h, i, j, k, l, m] = t; f(a); f(b); f(c); f(d); f(e); f(g); f(h); f(i); f(j); f(k); f(l); f(m); }
    // clang-format on
}

}  // namespace softvs::reflect
