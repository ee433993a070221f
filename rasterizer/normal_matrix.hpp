// normal_matrix.hpp — g_WIT, the matrix that transforms normals, computed on the CPU in double.
//
// A normal is not a position: under a world matrix whose upper 3x3 is A, a surface's normal goes to
// (A^-1)^T n, not A n (they agree only when A is a rotation times a uniform scale). Translation never
// touches a normal: only the upper 3x3 takes part.
//
// (A^-1)^T = cof(A) / det(A), where cof(A) is the cofactor matrix. Both give the same direction up to
// the sign of det(A); dividing by det keeps mirrored (det < 0) normals outward, which is what glTF's
// "winding flips when det < 0" rule expects. When A is singular (a zero scale axis flattens the mesh)
// the inverse does not exist; cof(A) still does and still gives the flattened surface's normal, so
// that is the fallback: cof(A) * sign, with sign = +1 when det is 0.
#pragma once

#include <algorithm>
#include <cmath>

#include "hlsl.hpp"

namespace softvs {

// Cofactor matrix of the upper 3x3, in glm's storage (the row-vector reading is its transpose,
// which is what the identities above need: see hlsl.hpp on why WIT reads the same both ways).
inline hlsl::double3x3 cofactor(const hlsl::double3x3& a) {
    // glm stores columns; cof(A)[c][r] = (-1)^(r+c) * minor(r, c), with the column-major minor formula
    // written out through cross products of the columns: cof(A) = [a1 x a2, a2 x a0, a0 x a1].
    return hlsl::double3x3(glm::cross(a[1], a[2]), glm::cross(a[2], a[0]), glm::cross(a[0], a[1]));
}

// How g_WIT is computed: a precision knob and a teaching device.
enum class NormalMatrix {
    inverse_transpose_double,  // the reference: (A^-1)^T in double, rounded to float once
    inverse_transpose_float,   // the same computed in float (what a float-only engine gets)
    cofactor_sign,             // cof(A) * sign(det A): no division, defined for singular A
    world,                     // the lesson's mistake: A itself (right only for rotation x uniform scale)
};

// A normal matrix scaled by a power of two so that its largest entry is in [1, 2) (the identity stays
// the identity). The program
// normalises after the transform, so a uniform factor changes nothing but the range: scaling by 2^k
// is exact, and mul(n, M) then normalize(.) gives bit for bit the same direction as before *unless*
// the float computation over- or underflowed. Without it, g_WIT of a world scaled by 1e20 has entries
// 1e-20, |n g_WIT|^2 = 1e-40 is subnormal, FTZ makes it 0 and normalize returns Inf (a white sphere);
// scaled by 1e-20 the square overflows to Inf and the normal becomes 0 (no diffuse light); a near-
// singular world (det 1e-30) fails the same way. Scale-free, g_WIT lights every uniform scale the
// same (tests/extremes_test.cpp).
inline hlsl::double3x3 scale_free(const hlsl::double3x3& m) {
    double largest = 0;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) largest = std::max(largest, std::fabs(m[c][r]));
    if (!(largest > 0) || !std::isfinite(largest)) return m;  // zero or non-finite: left as it is
    int e = 0;
    std::frexp(largest, &e);  // largest = f * 2^e with f in [0.5, 1)
    // Entry by entry: 2^(1-e) itself overflows to Inf when `largest` is subnormal (cofactors of a
    // world scaled by 1e-155 are 1e-310), while each scaled entry is exact and in range.
    hlsl::double3x3 r;
    for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k) r[c][k] = std::ldexp(m[c][k], 1 - e);
    return r;
}

// The world inverse-transpose as a 4x4 whose upper 3x3 is (A^-1)^T and whose last row and column are
// those of the identity (a normal has w = 0, so they never matter). The exact matrix: normal_matrix()
// below makes it scale-free before it becomes g_WIT.
inline hlsl::double4x4 world_inverse_transpose(const hlsl::double4x4& world) {
    const hlsl::double3x3 a(world);
    const hlsl::double3x3 cof = cofactor(a);
    const double det = glm::dot(a[0], cof[0]);  // det(A) = a0 . (a1 x a2)
    hlsl::double3x3 wit = cof * (1.0 / det);
    bool finite = std::isfinite(det) && det != 0.0;
    for (int c = 0; c < 3 && finite; ++c)
        for (int r = 0; r < 3; ++r) finite = finite && std::isfinite(wit[c][r]);
    if (!finite) wit = cof * (det < 0 ? -1.0 : 1.0);
    return hlsl::double4x4(wit);
}

}  // namespace softvs

namespace softvs {

// g_WIT by the chosen method (the shader normalises after the transform, so a uniform factor such
// as |det| does not matter; the sign does). The two methods computed in double are made scale-free;
// inverse_transpose_float and world are left as a float-only engine would have them (knobs).
inline hlsl::double4x4 normal_matrix(const hlsl::double4x4& world, NormalMatrix method) {
    const hlsl::double3x3 a(world);
    switch (method) {
        case NormalMatrix::inverse_transpose_float: {
            const glm::mat3 f(a);
            return hlsl::double4x4(hlsl::double3x3(glm::transpose(glm::inverse(f))));
        }
        case NormalMatrix::cofactor_sign: {
            const hlsl::double3x3 cof = cofactor(scale_free(a));
            const double det = glm::dot(a[0], cof[0]);
            return hlsl::double4x4(scale_free(cof * (det < 0 ? -1.0 : 1.0)));
        }
        case NormalMatrix::world:
            return hlsl::double4x4(a);
        default:
            // World made scale-free first too (a uniform factor k gives (kA)^-T = A^-T / k): the
            // cofactors are products of two entries and det of three, which leave double's range
            // for worlds scaled by 1e-155 or 1e150 although the normals are perfectly defined.
            return hlsl::double4x4(
                scale_free(hlsl::double3x3(world_inverse_transpose(hlsl::double4x4(scale_free(a))))));
    }
}

// The lesson's comparison, in double: an object-space normal taken by World (as a position is) and
// by the normal matrix `wit` (g_WIT), each by the matrices' 3x3 and normalised, and the angle
// between the two.
struct NormalsCompared {
    hlsl::double3 by_world, by_wit;
    double angle_degrees;
};
inline NormalsCompared compare_normal(const hlsl::double3& normal, const hlsl::double4x4& world,
                                      const hlsl::double4x4& wit) {
    const hlsl::double3 a = glm::normalize(hlsl::mul(normal, hlsl::double3x3(world)));
    const hlsl::double3 b = glm::normalize(hlsl::mul(normal, hlsl::double3x3(wit)));
    return {a, b, std::acos(std::clamp(glm::dot(a, b), -1.0, 1.0)) * 180 / 3.141592653589793};
}

}  // namespace softvs
