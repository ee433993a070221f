// observe.hpp — watching one vertex go through a program, for `softvs explain`.
//
// A program written over an arithmetic (SOFTVS_ARITHMETIC) can name its intermediate values:
//
//     real NdotL = dot(N, -g.g_LightDir);
//     observe("N.L", NdotL);
//
// In the arithmetics that render (hlsl::Float, Double, FastRsqrt) observe is an empty member and the
// call compiles to nothing. Observed<A> is A with a recording observer: the same scalar type and the
// same operations (so the same bits), and each observed value appended to a log. explain runs the
// program once in Observed<A> for the vertex it was asked about; the values it prints are the ones
// the program computed, never recomputed beside it.
#pragma once

#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "globals.hpp"
#include "hlsl.hpp"
#include "reflect.hpp"

namespace softvs {

// A named value as explain prints it: its HLSL type ("float3"), its shape and its numbers, row
// by row for a matrix (HLSL's rows, as the globals are given), widened to double exactly.
struct NamedValue {
    std::string name, type;
    std::vector<std::size_t> dims;
    std::vector<double> numbers;
};

namespace detail {
template <typename T>
void append_numbers(const T& v, std::vector<double>& out) {
    if constexpr (std::is_arithmetic_v<T>) {
        out.push_back(double(v));
    } else if constexpr (requires {
                             T::length();
                             v[0][0];
                         }) {  // a matrix: HLSL row r is glm column r
        for (glm::length_t r = 0; r < T::length(); ++r)
            for (glm::length_t c = 0; c < T::col_type::length(); ++c) out.push_back(double(v[r][c]));
    } else if constexpr (requires { T::length(); }) {
        for (glm::length_t i = 0; i < T::length(); ++i) out.push_back(double(v[i]));
    } else {  // an array
        for (const auto& e : v) append_numbers(e, out);
    }
}
}  // namespace detail

template <typename T>
NamedValue named_value(std::string name, const T& v) {
    NamedValue n{std::move(name), global_type_name<T>(), global_dims<T>(), {}};
    detail::append_numbers(v, n.numbers);
    return n;
}

// Every member of the aggregate `t` (an In or a Globals struct) as a named value.
template <typename T>
std::vector<NamedValue> named_members(const T& t) {
    std::vector<NamedValue> out;
    [&]<std::size_t... I>(std::index_sequence<I...>) {
        const auto members = reflect::tie_members(const_cast<T&>(t));
        (out.push_back(named_value(std::string(reflect::member_name<T, I>), std::get<I>(members))), ...);
    }
    (std::make_index_sequence<reflect::member_count<T>>());
    return out;
}

// The observer of Observed<A>: appends each value to `log` (when set).
struct ValueLog {
    std::vector<NamedValue>* log = nullptr;
    template <typename T>
    void operator()(const char* name, const T& v) const {
        if (log) log->push_back(named_value(name, v));
    }
};

namespace hlsl {
template <typename A>
struct Observed {
    using real = typename A::real;
    using Observer = ValueLog;
    template <glm::length_t N>
    static glm::vec<N, real> normalize(const glm::vec<N, real>& v) {
        return A::template normalize<N>(v);
    }
};
}  // namespace hlsl

}  // namespace softvs
