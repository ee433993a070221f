// hlsl.hpp — the HLSL-like layer that vertex programs are written in.
//
// Types: float2/3/4, float3x3, float4x4 (and double3/double4x4 for the CPU side), with HLSL's
// row-vector semantics: `mul(v, M)` multiplies the row vector v by M, and a D3DX matrix keeps its
// translation in the 4th row (_41 _42 _43).
//
// How this maps to GLM (stated once, here):
//   GLM is column-vector and column-major: glm computes M_c * v. HLSL/D3DX is row-vector:
//   v * M_r with M_r = transpose(M_c). A row-vector matrix stored row-major has *the same 16 floats*
//   as the column-vector matrix stored column-major. So one glm::mat4 holds both readings:
//     mul(v, M)        ==  M * v          (glm)   — HLSL row vector times matrix
//     mul(A, B)        ==  B * A          (glm)   — so World*View*Proj (HLSL) is Proj*View*World (glm)
//     M[3]             ==  M[3]           (glm)   — HLSL row 3 = glm column 3 = the translation
//     float3x3(M)      ==  glm::mat3(M)   (glm)   — HLSL truncation keeps the leading rows/columns
//     transpose(M), inverse(M)  map to glm::transpose / glm::inverse unchanged.
//   Consequence worth knowing: g_WIT = transpose(inverse(World)) reads the same in both conventions,
//   and mul(n, (float3x3)g_WIT) is exactly the normal transform (World^-1)^T n.
//   Do not use GLM's `*` between a matrix and a vector in a program: write mul(), as in HLSL.
//
// Builders follow the D3DX functions of the same names (D3DXMatrixTranslation, ...RotationAxis,
// ...LookAtLH/RH, ...PerspectiveFovLH/RH). Clip-space z is in [0, 1] (D3D), w = view depth.
#pragma once

#include <bit>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <type_traits>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_inverse.hpp>

namespace softvs::hlsl {

using float2 = glm::vec2;
using float3 = glm::vec3;
using float4 = glm::vec4;
using float3x3 = glm::mat3;
using float4x4 = glm::mat4;
using double3 = glm::dvec3;
using double4 = glm::dvec4;
using double3x3 = glm::dmat3;
using double4x4 = glm::dmat4;
using uint4 = glm::uvec4;  // BLENDINDICES

// ---- intrinsics -----------------------------------------------------------------------------------
// mul(row vector, matrix), mul(matrix, matrix) and mul(matrix, column vector), as in HLSL.
// A row vector times a matrix is glm's M * v written out per component, with
// glm's operations in glm's order: the pairwise sum of its 4x4 case, left to right in the others,
// so the same bytes. Written out and always inlined because GCC inlines neither glm's operator* nor
// a plain version into a program, and the call goes through memory: the caller stores the vector (or
// float3x3(M)) a float at a time and the callee loads it whole, which the CPU cannot forward from
// its stores but waits for them to reach the cache (the two calls took a quarter of the
// million-triangle frame's time).
template <typename T>
[[gnu::always_inline]] constexpr glm::vec<4, T> mul(const glm::vec<4, T>& v, const glm::mat<4, 4, T>& m) {
    auto component = [&](int i) {
        return (m[0][i] * v[0] + m[1][i] * v[1]) + (m[2][i] * v[2] + m[3][i] * v[3]);
    };
    return glm::vec<4, T>(component(0), component(1), component(2), component(3));
}
template <typename T>
[[gnu::always_inline]] constexpr glm::vec<3, T> mul(const glm::vec<3, T>& v, const glm::mat<3, 3, T>& m) {
    auto component = [&](int i) { return m[0][i] * v[0] + m[1][i] * v[1] + m[2][i] * v[2]; };
    return glm::vec<3, T>(component(0), component(1), component(2));
}
template <typename T>
[[gnu::always_inline]] constexpr glm::vec<2, T> mul(const glm::vec<2, T>& v, const glm::mat<2, 2, T>& m) {
    return glm::vec<2, T>(m[0][0] * v[0] + m[1][0] * v[1], m[0][1] * v[0] + m[1][1] * v[1]);
}
template <glm::length_t N, typename T>
constexpr glm::vec<N, T> mul(const glm::mat<N, N, T>& m, const glm::vec<N, T>& v) {
    return v * m;
}
template <glm::length_t N, typename T>
constexpr glm::mat<N, N, T> mul(const glm::mat<N, N, T>& a, const glm::mat<N, N, T>& b) {
    return b * a;
}

// normalize is the exact IEEE form v * (1 / sqrt(dot(v, v))): deterministic on every x86 CPU
// (the rsqrtss instruction would not be: Intel and AMD round it differently; see
// ../shared/research/anchors.md E11). A zero vector gives NaN, as on a GPU; callers that can see
// zero-length input decide what that means.
template <glm::length_t N, typename T>
inline glm::vec<N, T> normalize(const glm::vec<N, T>& v) {
    return v * (T(1) / std::sqrt(glm::dot(v, v)));
}

// The fast reciprocal square root of Quake III (0x5f3759df) with one Newton-Raphson step: a
// precision knob (hlsl::FastRsqrt). Plain IEEE operations on the bits, so still deterministic;
// its relative error is below 1.8e-3 (Lomont, "Fast inverse square root", 2003), about 2^-9, where
// the exact form is correctly rounded to 2^-24. Zero gives a large finite value, not Inf.
inline float fast_rsqrt(float x) {
    const float y = std::bit_cast<float>(0x5f3759df - (std::bit_cast<std::uint32_t>(x) >> 1));
    return y * (1.5f - 0.5f * x * y * y);
}
template <glm::length_t N>
inline glm::vec<N, float> normalize_fast(const glm::vec<N, float>& v) {
    return v * fast_rsqrt(glm::dot(v, v));
}

template <glm::length_t N, typename T>
constexpr T dot(const glm::vec<N, T>& a, const glm::vec<N, T>& b) {
    return glm::dot(a, b);
}
template <typename T>
constexpr glm::vec<3, T> cross(const glm::vec<3, T>& a, const glm::vec<3, T>& b) {
    return glm::cross(a, b);
}
// saturate clamps to [0, 1]. Written with comparisons so that NaN maps to 0, as D3D10+ does.
template <std::floating_point T>
constexpr T saturate(T x) {
    return x > T(0) ? (x < T(1) ? x : T(1)) : T(0);
}
template <glm::length_t N, typename T>
constexpr glm::vec<N, T> saturate(const glm::vec<N, T>& v) {
    glm::vec<N, T> r;
    for (glm::length_t i = 0; i < N; ++i) r[i] = saturate(v[i]);
    return r;
}
// max and min of two scalars of any arithmetic types, in their common type (HLSL's max(0, x)
// with an integer literal), or of two vectors of one type.
template <typename A, typename B>
requires std::is_arithmetic_v<A> && std::is_arithmetic_v<B>
constexpr std::common_type_t<A, B> max(A a, B b) {
    using T = std::common_type_t<A, B>;
    return T(a) < T(b) ? T(b) : T(a);  // glm::max's order: b only when a < b (so NaN in b is dropped)
}
template <typename A, typename B>
requires std::is_arithmetic_v<A> && std::is_arithmetic_v<B>
constexpr std::common_type_t<A, B> min(A a, B b) {
    using T = std::common_type_t<A, B>;
    return T(b) < T(a) ? T(b) : T(a);
}
// Component by component with the scalar max and min: glm::max's comparisons, which lanes of a
// vector type (hlsl_lanes.hpp) can make too.
template <glm::length_t N, typename T>
constexpr glm::vec<N, T> max(const glm::vec<N, T>& a, const glm::vec<N, T>& b) {
    glm::vec<N, T> r;
    for (glm::length_t i = 0; i < N; ++i) r[i] = max(a[i], b[i]);
    return r;
}
template <glm::length_t N, typename T>
constexpr glm::vec<N, T> min(const glm::vec<N, T>& a, const glm::vec<N, T>& b) {
    glm::vec<N, T> r;
    for (glm::length_t i = 0; i < N; ++i) r[i] = min(a[i], b[i]);
    return r;
}
// HLSL converts a literal to the vector's type: N * 0.5f + 0.5f reads the same whether N is a
// float3 or, in double arithmetic, a double3 (GLM itself wants both operands of one type).
#define SOFTVS_SCALAR_OP(op)                                                                        \
    template <glm::length_t N, typename T, typename U>                                              \
    requires std::is_arithmetic_v<U> &&(!std::is_same_v<T, U>)constexpr glm::vec<N, T> operator op( \
        const glm::vec<N, T>& v, U s) {                                                             \
        return v op T(s);                                                                           \
    }                                                                                               \
    template <glm::length_t N, typename T, typename U>                                              \
    requires std::is_arithmetic_v<U> &&(!std::is_same_v<T, U>)constexpr glm::vec<N, T> operator op( \
        U s, const glm::vec<N, T>& v) {                                                             \
        return T(s) op v;                                                                           \
    }
SOFTVS_SCALAR_OP(+)
SOFTVS_SCALAR_OP(-)
SOFTVS_SCALAR_OP(*)
SOFTVS_SCALAR_OP(/)
#undef SOFTVS_SCALAR_OP
template <typename V, typename S>
constexpr V lerp(const V& a, const V& b, const S& s) {
    return a + (b - a) * s;
}
template <typename M>
constexpr M transpose(const M& m) {
    return glm::transpose(m);
}
template <typename M>
constexpr M inverse(const M& m) {
    return glm::inverse(m);
}
template <typename M>
constexpr auto determinant(const M& m) {
    return glm::determinant(m);
}

// ---- the vertex stage's arithmetic (a precision knob) --------------------------------------
// A program is written once, as a template on one of these, and reads as HLSL in each: inside it,
// SOFTVS_ARITHMETIC(A) makes float2 ... float4x4 vectors and matrices of A::real, `real` its scalar
// type, and normalize() A's normalize. In, Globals and Out then hold A::real too: the pipeline fills
// them from float vertex streams and from double CPU-side matrices, and rounds the outputs to float
// for the interpolators.
// What observe("name", value) does in a program (observe.hpp): here, nothing.
struct NoObserver {
    template <typename T>
    void operator()(const char*, const T&) const {}
};

struct Float {  // the lesson's, and D3D9's: float everywhere, the exact normalize
    using real = float;
    using Observer = NoObserver;
    template <glm::length_t N>
    static glm::vec<N, real> normalize(const glm::vec<N, real>& v) {
        return hlsl::normalize(v);
    }
};
struct Double {  // the reference: the same program in double (HLSL's double, shader model 5)
    using real = double;
    using Observer = NoObserver;
    template <glm::length_t N>
    static glm::vec<N, real> normalize(const glm::vec<N, real>& v) {
        return hlsl::normalize(v);
    }
};
struct FastRsqrt {  // float, with normalize by fast_rsqrt (+ one Newton step): the old speed trick
    using real = float;
    using Observer = NoObserver;
    template <glm::length_t N>
    static glm::vec<N, real> normalize(const glm::vec<N, real>& v) {
        return normalize_fast(v);
    }
};

}  // namespace softvs::hlsl

// Inside a program template <typename A> struct ...: the HLSL type names in A's arithmetic.
// (A member function normalize() hides hlsl::normalize inside the program, so `normalize(v)` is A's.)
// observe("name", value) names an intermediate value for `softvs explain` (observe.hpp); it does
// nothing, and takes no space, in the arithmetics that render.
#define SOFTVS_ARITHMETIC(A)                                         \
    using real = typename A::real;                                   \
    using float2 = glm::vec<2, real>;                                \
    using float3 = glm::vec<3, real>;                                \
    using float4 = glm::vec<4, real>;                                \
    using float3x3 = glm::mat<3, 3, real>;                           \
    using float4x4 = glm::mat<4, 4, real>;                           \
    template <glm::length_t N>                                       \
    static glm::vec<N, real> normalize(const glm::vec<N, real>& v) { \
        return A::template normalize<N>(v);                          \
    }                                                                \
    [[no_unique_address]] typename A::Observer observe{};

namespace softvs::hlsl {

// ---- D3DX-style builders (double: scene matrices are composed in double, then stored as float) ----
// Each is written out entry by entry, in D3DX's row-vector reading: r(i, j) is row i, column j.
namespace detail {
// Fills a glm matrix from rows of the row-vector (D3DX) matrix; glm column j, row i holds r(j, i).
inline double4x4 from_rows(const double4& r0, const double4& r1, const double4& r2, const double4& r3) {
    return double4x4(r0, r1, r2, r3);  // glm's constructor takes columns: HLSL row i == glm column i.
}
}  // namespace detail

inline double4x4 translation(double x, double y, double z) {
    return detail::from_rows({1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {x, y, z, 1});
}
inline double4x4 scaling(double x, double y, double z) {
    return detail::from_rows({x, 0, 0, 0}, {0, y, 0, 0}, {0, 0, z, 0}, {0, 0, 0, 1});
}
// D3DXMatrixRotationAxis: rotation by `radians` about `axis` (normalised here). For a row vector
// this is the right-hand-rule rotation in a right-handed frame (and looks clockwise in a left-handed
// one): rotation_axis({1,0,0}, a) maps +Y toward +Z.
inline double4x4 rotation_axis(double3 axis, double radians) {
    const double3 a = axis / std::sqrt(glm::dot(axis, axis));
    const double c = std::cos(radians), s = std::sin(radians), t = 1 - c;
    return detail::from_rows({t * a.x * a.x + c, t * a.x * a.y + s * a.z, t * a.x * a.z - s * a.y, 0},
                             {t * a.x * a.y - s * a.z, t * a.y * a.y + c, t * a.y * a.z + s * a.x, 0},
                             {t * a.x * a.z + s * a.y, t * a.y * a.z - s * a.x, t * a.z * a.z + c, 0},
                             {0, 0, 0, 1});
}
inline double4x4 rotation_x(double r) { return rotation_axis({1, 0, 0}, r); }
inline double4x4 rotation_y(double r) { return rotation_axis({0, 1, 0}, r); }
inline double4x4 rotation_z(double r) { return rotation_axis({0, 0, 1}, r); }
// D3DXMatrixRotationYawPitchRoll: roll about Z first, then pitch about X, then yaw about Y.
inline double4x4 rotation_yaw_pitch_roll(double yaw, double pitch, double roll) {
    return mul(mul(rotation_z(roll), rotation_x(pitch)), rotation_y(yaw));
}

// D3DXMatrixLookAtLH / RH. The camera looks along +z_view (LH) or -z_view (RH).
inline double4x4 look_at(double3 eye, double3 at, double3 up, bool right_handed) {
    const double3 zaxis = glm::normalize(right_handed ? eye - at : at - eye);
    const double3 xaxis = glm::normalize(glm::cross(up, zaxis));
    const double3 yaxis = glm::cross(zaxis, xaxis);
    return detail::from_rows({xaxis.x, yaxis.x, zaxis.x, 0}, {xaxis.y, yaxis.y, zaxis.y, 0},
                             {xaxis.z, yaxis.z, zaxis.z, 0},
                             {-glm::dot(xaxis, eye), -glm::dot(yaxis, eye), -glm::dot(zaxis, eye), 1});
}
inline double4x4 look_at_lh(double3 eye, double3 at, double3 up) { return look_at(eye, at, up, false); }
inline double4x4 look_at_rh(double3 eye, double3 at, double3 up) { return look_at(eye, at, up, true); }

// D3DXMatrixPerspectiveFovLH / RH: clip z in [0, w] between zn and zf, w = distance along the view
// direction (view z for LH, -view z for RH).
inline double4x4 perspective_fov(double fov_y, double aspect, double zn, double zf, bool right_handed) {
    const double y_scale = 1.0 / std::tan(fov_y / 2), x_scale = y_scale / aspect;
    const double q = zf / (right_handed ? zn - zf : zf - zn);
    const double sign = right_handed ? -1.0 : 1.0;
    return detail::from_rows({x_scale, 0, 0, 0}, {0, y_scale, 0, 0}, {0, 0, q, sign},
                             {0, 0, -sign * zn * q, 0});
}
inline double4x4 perspective_fov_lh(double fov_y, double aspect, double zn, double zf) {
    return perspective_fov(fov_y, aspect, zn, zf, false);
}
inline double4x4 perspective_fov_rh(double fov_y, double aspect, double zn, double zf) {
    return perspective_fov(fov_y, aspect, zn, zf, true);
}

}  // namespace softvs::hlsl
