// globals.hpp — a program's globals: the ones softvs computes, and the user's own, by name.
//
// A program's Globals struct is its constant table. Every member is found by its name (reflect.hpp):
//   - a name softvs knows (kKnownGlobals: g_WVP, g_WIT, g_LightDir, ...) is computed from the object's
//     state, in double, and rounded once to the member's type;
//   - any other name is a user global (g_SpecularPower, g_LightPos, float4x4 g_Palette[64]): its value
//     comes from a GlobalValues table, the object's first and then the scene's, given in C++ or in
//     the scene file ("globals": {...}). A user global nobody gives is an error that names it; it
//     is never silently zero.
// A user global is a scalar (float, double, int, uint, bool), a vector, a square matrix, or a 1-D
// array of one of those. Matrices are given as HLSL reads them: a list of rows, translation in the
// last row (D3DX); glm stores HLSL row i as its column i.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "hlsl.hpp"
#include "reflect.hpp"

namespace softvs {

// A global's value, or the error of binding one: std::invalid_argument, so the command line exits 2.
class GlobalsError : public std::invalid_argument {
  public:
    using std::invalid_argument::invalid_argument;
};

// A value for a global: its numbers in row-major order and its shape (dims: {} a scalar, {3} three
// numbers, {4, 4} four rows of four, {64, 4, 4} an array of 64 matrices).
struct GlobalValue {
    std::vector<std::size_t> dims;
    std::vector<double> numbers;
    std::string where;  // where it was given, for messages ("scene.json:12:5: objects[0].globals.g_X")
};

// "a number", "an array of 3 numbers", "4 arrays of 4 numbers", ...
std::string describe_shape(const std::vector<std::size_t>& dims);

namespace detail {
template <typename T>
struct global_shape;  // the dims of a member type, its HLSL name, and element access
template <typename T>
requires std::is_arithmetic_v<T>
struct global_shape<T> {
    static constexpr std::size_t rank = 0;
    static std::string name() {
        return std::is_same_v<T, bool>       ? "bool"
               : std::is_same_v<T, double>   ? "double"
               : std::is_floating_point_v<T> ? "float"
               : std::is_unsigned_v<T>       ? "uint"
                                             : "int";
    }
    static void dims(std::vector<std::size_t>&) {}
    static void assign(T& m, const double* v) { m = T(*v); }
    static constexpr std::size_t numbers = 1;
};
template <glm::length_t N, typename T>
struct global_shape<glm::vec<N, T>> {
    static std::string name() { return global_shape<T>::name() + std::to_string(N); }
    static void dims(std::vector<std::size_t>& d) { d.push_back(std::size_t(N)); }
    static void assign(glm::vec<N, T>& m, const double* v) {
        for (glm::length_t i = 0; i < N; ++i) m[i] = T(v[i]);
    }
    static constexpr std::size_t numbers = std::size_t(N);
};
template <glm::length_t N, typename T>
struct global_shape<glm::mat<N, N, T>> {
    static std::string name() {
        return global_shape<T>::name() + std::to_string(N) + "x" + std::to_string(N);
    }
    static void dims(std::vector<std::size_t>& d) {
        d.push_back(std::size_t(N)), d.push_back(std::size_t(N));
    }
    static void assign(glm::mat<N, N, T>& m, const double* v) {  // HLSL row i is glm column i
        for (glm::length_t r = 0; r < N; ++r)
            for (glm::length_t c = 0; c < N; ++c) m[r][c] = T(v[r * N + c]);
    }
    static constexpr std::size_t numbers = std::size_t(N) * std::size_t(N);
};
template <typename E, std::size_t K>
struct global_shape<E[K]> {
    static std::string name() {
        const std::string e = global_shape<E>::name();
        return e + "[" + std::to_string(K) + "]";
    }
    static void dims(std::vector<std::size_t>& d) { d.push_back(K), global_shape<E>::dims(d); }
    static void assign(E (&m)[K], const double* v) {
        for (std::size_t k = 0; k < K; ++k) global_shape<E>::assign(m[k], v + k * global_shape<E>::numbers);
    }
    static constexpr std::size_t numbers = K * global_shape<E>::numbers;
};

template <typename T>
concept GlobalType = requires(T& m, const double* v, std::vector<std::size_t>& d) {
    global_shape<T>::assign(m, v);
    global_shape<T>::dims(d);
};
}  // namespace detail

// The shape and HLSL type name of a global of C++ type T ("float4x4[64]").
template <typename T>
std::vector<std::size_t> global_dims() {
    std::vector<std::size_t> d;
    detail::global_shape<T>::dims(d);
    return d;
}
template <typename T>
std::string global_type_name() {
    return detail::global_shape<T>::name();
}

// Values for user globals, by name. set() takes the C++ value in the type the program declares
// (a float, a float3, a float4x4, a span of float4x4 for an array); the shape is checked when the
// table meets a program.
class GlobalValues {
  public:
    template <typename T>
    requires detail::GlobalType<T>
    void set(const std::string& name, const T& value) {
        GlobalValue v;
        v.dims = global_dims<T>();
        v.numbers.resize(detail::global_shape<T>::numbers);
        store(value, v.numbers.data());
        values_[name] = std::move(v);
    }
    template <typename T>
    requires detail::GlobalType<T>
    void set(const std::string& name, std::span<const T> array) {
        GlobalValue v;
        v.dims = global_dims<T>();
        v.dims.insert(v.dims.begin(), array.size());
        v.numbers.resize(array.size() * detail::global_shape<T>::numbers);
        for (std::size_t k = 0; k < array.size(); ++k)
            store(array[k], v.numbers.data() + k * detail::global_shape<T>::numbers);
        values_[name] = std::move(v);
    }
    // A value already in numbers and shape (the scene file's).
    void set(const std::string& name, GlobalValue value) { values_[name] = std::move(value); }

    // The value given for `name`, or nullptr.
    const GlobalValue* find(std::string_view name) const {
        auto it = values_.find(name);
        return it == values_.end() ? nullptr : &it->second;
    }
    bool empty() const { return values_.empty(); }
    // Every value, by name.
    const std::map<std::string, GlobalValue, std::less<>>& all() const { return values_; }

  private:
    template <typename T>
    static void store(const T& value, double* out) {
        if constexpr (std::is_arithmetic_v<T>) {
            *out = double(value);
        } else if constexpr (std::is_array_v<T>) {
            for (std::size_t k = 0; k < std::extent_v<T>; ++k)
                store(value[k], out + k * detail::global_shape<std::remove_extent_t<T>>::numbers);
        } else if constexpr (requires { typename T::col_type; }) {  // a glm matrix: HLSL rows are its columns
            const auto n = T::length();
            for (glm::length_t r = 0; r < n; ++r)
                for (glm::length_t c = 0; c < n; ++c) out[r * n + c] = double(value[r][c]);
        } else {
            for (glm::length_t i = 0; i < T::length(); ++i) out[i] = double(value[i]);
        }
    }
    std::map<std::string, GlobalValue, std::less<>> values_;
};

// The globals softvs computes, by name (program.hpp's SOFTVS_GLOBALS).
bool is_known_global(std::string_view name);
std::string known_global_names();  // "g_World, g_View, ..." for messages

// Where a draw's user globals come from, and what to call things in messages.
struct GlobalSources {
    const GlobalValues* object = nullptr;  // the object's own values, searched first
    const GlobalValues* scene = nullptr;   // scene-wide values
    std::string object_name, program_name;
};

namespace detail {
// Fills member `m` named `name` from the sources; throws GlobalsError when no source gives it or
// the given value's shape is not the member's.
template <typename M>
void bind_user_global(M& m, std::string_view name, const GlobalSources& src) {
    static_assert(GlobalType<M>,
                  "a user global must be a scalar, a vector, a square matrix or a 1-D array of one of them");
    const GlobalValue* v = src.object ? src.object->find(name) : nullptr;
    if (!v && src.scene) v = src.scene->find(name);
    if (!v)
        throw GlobalsError("the program " + src.program_name + " (drawing " + src.object_name +
                           ") declares " + global_type_name<M>() + " " + std::string(name) +
                           ", which softvs does not compute and nothing gives: set it in the scene file "
                           "(\"globals\": {\"" +
                           std::string(name) + "\": ...}) or in C++ (GlobalValues::set)");
    if (v->dims != global_dims<M>())
        throw GlobalsError((v->where.empty() ? std::string(name) : v->where) + ": the program " +
                           src.program_name + " declares " + global_type_name<M>() + " " + std::string(name) +
                           " (" + describe_shape(global_dims<M>()) + "), got " + describe_shape(v->dims));
    global_shape<M>::assign(m, v->numbers.data());
}
}  // namespace detail

// Every user global of G (every member whose name softvs does not know) from the sources.
template <typename G>
void bind_user_globals(G& g, const GlobalSources& src) {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
        auto members = reflect::tie_members(g);
        auto one = [&]<std::size_t K>() {
            constexpr std::string_view name = reflect::member_name<G, K>;
            if (!is_known_global(name)) detail::bind_user_global(std::get<K>(members), name, src);
        };
        (one.template operator()<I>(), ...);
    }
    (std::make_index_sequence<reflect::member_count<G>>());
}

// The names and types of every member of G, in order ("float4x4 g_WVP").
template <typename G>
std::vector<std::string> describe_globals() {
    std::vector<std::string> out;
    [&]<std::size_t... I>(std::index_sequence<I...>) {
        (out.push_back(global_type_name<reflect::member_type<G, I>>() + " " +
                       std::string(reflect::member_name<G, I>)),
         ...);
    }
    (std::make_index_sequence<reflect::member_count<G>>());
    return out;
}

// The names of G's user globals.
template <typename G>
std::vector<std::string> user_globals() {
    std::vector<std::string> out;
    [&]<std::size_t... I>(std::index_sequence<I...>) {
        ((is_known_global(reflect::member_name<G, I>) ? void()
                                                      : void(out.emplace_back(reflect::member_name<G, I>))),
         ...);
    }
    (std::make_index_sequence<reflect::member_count<G>>());
    return out;
}

}  // namespace softvs
