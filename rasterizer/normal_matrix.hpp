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

// How g_WIT is computed: a precision knob (issue #4) and a teaching device.
enum class NormalMatrix {
    inverse_transpose_double,  // the reference: (A^-1)^T in double, rounded to float once
    inverse_transpose_float,   // the same computed in float (what a float-only engine gets)
    cofactor_sign,             // cof(A) * sign(det A): no division, defined for singular A
    world,                     // the lesson's mistake: A itself (right only for rotation x uniform scale)
};

// The world inverse-transpose as a 4x4 whose upper 3x3 is (A^-1)^T and whose last row and column are
// those of the identity (a normal has w = 0, so they never matter).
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
// as |det| does not matter; the sign does).
inline hlsl::double4x4 normal_matrix(const hlsl::double4x4& world, NormalMatrix method) {
    const hlsl::double3x3 a(world);
    switch (method) {
        case NormalMatrix::inverse_transpose_float: {
            const glm::mat3 f(a);
            return hlsl::double4x4(hlsl::double3x3(glm::transpose(glm::inverse(f))));
        }
        case NormalMatrix::cofactor_sign: {
            const hlsl::double3x3 cof = cofactor(a);
            const double det = glm::dot(a[0], cof[0]);
            return hlsl::double4x4(cof * (det < 0 ? -1.0 : 1.0));
        }
        case NormalMatrix::world:
            return hlsl::double4x4(a);
        default:
            return world_inverse_transpose(world);
    }
}

}  // namespace softvs
