// hlsl_test — the HLSL layer (rasterizer/hlsl.hpp) and g_WIT (rasterizer/normal_matrix.hpp).
//
// Every expected value below is a literal worked out by hand (the derivation is in the comment next
// to it), never GLM computing the same thing: the point is to pin the row-vector convention and the
// D3DX layouts, which GLM itself does not know about.
#include <cmath>
#include <cstddef>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include "rasterizer/hlsl.hpp"
#include "rasterizer/hlsl_lanes.hpp"
#include "rasterizer/normal_matrix.hpp"

namespace softvs {
namespace {

using namespace softvs::hlsl;

constexpr double kDeg = std::numbers::pi / 180.0;

// Component-wise |actual - expected| <= tol, printing both vectors on failure.
template <glm::length_t N, typename T>
::testing::AssertionResult VecNear(const glm::vec<N, T>& actual, std::initializer_list<double> expected,
                                   double tol) {
    if (expected.size() != static_cast<std::size_t>(N))
        return ::testing::AssertionFailure() << "expected has " << expected.size() << " components";
    bool ok = true;
    std::ostringstream a, e;
    a.precision(17);
    e.precision(17);
    glm::length_t i = 0;
    for (double x : expected) {
        const double v = static_cast<double>(actual[i]);
        if (!(std::abs(v - x) <= tol)) ok = false;
        a << (i ? ", " : "") << v;
        e << (i ? ", " : "") << x;
        ++i;
    }
    if (ok) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "actual (" << a.str() << ") vs expected (" << e.str() << "), tolerance " << tol;
}

// Compares a matrix against its rows in the HLSL/D3DX reading: rows[i][j] is _(i+1)(j+1) == m[i][j].
template <glm::length_t C, glm::length_t R, typename T>
::testing::AssertionResult RowsNear(const glm::mat<C, R, T>& m,
                                    std::initializer_list<std::initializer_list<double>> rows, double tol) {
    if (rows.size() != static_cast<std::size_t>(C))
        return ::testing::AssertionFailure() << "expected has " << rows.size() << " rows";
    glm::length_t i = 0;
    for (const auto& row : rows) {
        ::testing::AssertionResult r = VecNear(m[i], row, tol);
        if (!r) return ::testing::AssertionFailure() << "row " << i << ": " << r.message();
        ++i;
    }
    return ::testing::AssertionSuccess();
}

// A matrix with 16 distinct entries, given by its HLSL rows (glm's constructor takes columns, and an
// HLSL row is a glm column — the memory-layout test below pins that independently):
//   r0 = ( 1,  2,  3,  4)
//   r1 = ( 5,  6,  7,  8)
//   r2 = ( 9, 10, 11, 12)
//   r3 = (13, 14, 15, 16)
float4x4 distinct_matrix() {
    return float4x4(float4(1, 2, 3, 4), float4(5, 6, 7, 8), float4(9, 10, 11, 12), float4(13, 14, 15, 16));
}

// ---- mul ------------------------------------------------------------------------------------------

// Why: a row vector times a D3DX translation must add the translation (w = 1) and ignore it (w = 0).
TEST(HlslMul, RowVectorTimesTranslationAddsOffset) {
    const float4x4 t(translation(10, 20, 30));
    EXPECT_TRUE(VecNear(mul(float4(1, 2, 3, 1), t), {11, 22, 33, 1}, 0));
    EXPECT_TRUE(VecNear(mul(float4(1, 2, 3, 0), t), {1, 2, 3, 0}, 0));  // a direction does not move
}

// Why: mul(v, M) is v times M's rows (a linear combination of rows), not M's rows dotted with v.
TEST(HlslMul, RowVectorTimesDistinctMatrixByHand) {
    // v * M = 1*r0 + 2*r1 + 3*r2 + 4*r3
    //       = (1+10+27+52, 2+12+30+56, 3+14+33+60, 4+16+36+64) = (90, 100, 110, 120).
    // (The transposed reading would give (r0.v, r1.v, r2.v, r3.v) = (30, 70, 110, 150).)
    EXPECT_TRUE(VecNear(mul(float4(1, 2, 3, 4), distinct_matrix()), {90, 100, 110, 120}, 0));
}

// Why: mul(M, v) is HLSL's column-vector form: the rows of M dotted with v.
TEST(HlslMul, MatrixTimesColumnVectorDotsRows) {
    // r0.v = 1+4+9+16 = 30, r1.v = 5+12+21+32 = 70, r2.v = 9+20+33+48 = 110, r3.v = 13+28+45+64 = 150.
    EXPECT_TRUE(VecNear(mul(distinct_matrix(), float4(1, 2, 3, 4)), {30, 70, 110, 150}, 0));
}

// Why: mul(A, B) must compose so that A applies first to a row vector (World * View * Proj order).
TEST(HlslMul, MatrixProductAppliesLeftOperandFirst) {
    const float4x4 a = distinct_matrix();
    // B rows: (0,1,0,0), (-1,0,0,0), (0,0,2,0), (1,1,1,1).
    const float4x4 b(float4(0, 1, 0, 0), float4(-1, 0, 0, 0), float4(0, 0, 2, 0), float4(1, 1, 1, 1));
    const float4 v(1, 2, 3, 4);
    // v*A = (90,100,110,120); (v*A)*B = 90*(0,1,0,0) + 100*(-1,0,0,0) + 110*(0,0,2,0) + 120*(1,1,1,1)
    //     = (-100+120, 90+120, 220+120, 120) = (20, 210, 340, 120).
    EXPECT_TRUE(VecNear(mul(mul(v, a), b), {20, 210, 340, 120}, 0));
    EXPECT_TRUE(VecNear(mul(v, mul(a, b)), {20, 210, 340, 120}, 0));
    // Row 0 of A*B = r0(A) * B = 1*(0,1,0,0) + 2*(-1,0,0,0) + 3*(0,0,2,0) + 4*(1,1,1,1) = (2, 5, 10, 4).
    EXPECT_TRUE(VecNear(mul(a, b)[0], {2, 5, 10, 4}, 0));
    // The other order differs: v*B = (2,5,10,4); (v*B)*A = 2r0+5r1+10r2+4r3 = (169, 190, 211, 232).
    EXPECT_TRUE(VecNear(mul(v, mul(b, a)), {169, 190, 211, 232}, 0));
}

// Why: D3DX keeps translation in _41.._43, so the 16 floats uploaded to the GPU must be in that order.
TEST(HlslLayout, TranslationLivesInFourthRowAndMemoryIsD3dxOrder) {
    const float4x4 m(translation(10, 20, 30));
    EXPECT_TRUE(VecNear(m[3], {10, 20, 30, 1}, 0));
    const float expected[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 10, 20, 30, 1};
    const float* p = &m[0][0];
    for (int i = 0; i < 16; ++i) EXPECT_EQ(p[i], expected[i]) << "float " << i;
    // The double builder has the same layout.
    const double4x4 d = translation(-1.5, 2.5, 7);
    const double* q = &d[0][0];
    EXPECT_EQ(q[12], -1.5);
    EXPECT_EQ(q[13], 2.5);
    EXPECT_EQ(q[14], 7.0);
    EXPECT_EQ(q[15], 1.0);
}

// Why: the row-by-row matrix construction these tests use must match memory: row i = floats 4i..4i+3.
TEST(HlslLayout, DistinctMatrixRowsAreContiguousFloats) {
    const float4x4 m = distinct_matrix();
    const float* p = &m[0][0];
    for (int i = 0; i < 16; ++i) EXPECT_EQ(p[i], static_cast<float>(i + 1)) << "float " << i;
}

// ---- float3x3, transpose, inverse, determinant ------------------------------------------------------

// Why: (float3x3)M in HLSL keeps _11.._33, so a normal transform never sees the translation row.
TEST(HlslMatrix, Float3x3TruncationKeepsUpperLeftAndDropsTranslation) {
    EXPECT_TRUE(RowsNear(float3x3(distinct_matrix()), {{1, 2, 3}, {5, 6, 7}, {9, 10, 11}}, 0));
    EXPECT_TRUE(RowsNear(float3x3(float4x4(translation(10, 20, 30))), {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, 0));
}

// Why: transpose swaps _ij and _ji.
TEST(HlslMatrix, TransposeSwapsRowsAndColumns) {
    EXPECT_TRUE(RowsNear(transpose(distinct_matrix()),
                         {{1, 5, 9, 13}, {2, 6, 10, 14}, {3, 7, 11, 15}, {4, 8, 12, 16}}, 0));
}

// Why: inverse of "scale then translate" must be "untranslate then unscale", in D3DX layout.
TEST(HlslMatrix, InverseOfScaleThenTranslateByHand) {
    // p * S(2,4,5) * T(1,2,3) = (2x+1, 4y+2, 5z+3): rows (2,0,0,0), (0,4,0,0), (0,0,5,0), (1,2,3,1).
    const float4x4 m(mul(scaling(2, 4, 5), translation(1, 2, 3)));
    EXPECT_TRUE(RowsNear(m, {{2, 0, 0, 0}, {0, 4, 0, 0}, {0, 0, 5, 0}, {1, 2, 3, 1}}, 0));
    // Inverse: ((X-1)/2, (Y-2)/4, (Z-3)/5) = (0.5X - 0.5, 0.25Y - 0.5, 0.2Z - 0.6).
    EXPECT_TRUE(
        RowsNear(inverse(m), {{0.5, 0, 0, 0}, {0, 0.25, 0, 0}, {0, 0, 0.2, 0}, {-0.5, -0.5, -0.6, 1}}, 1e-6));
    // Same in double, to 1e-15.
    EXPECT_TRUE(RowsNear(inverse(mul(scaling(2, 4, 5), translation(1, 2, 3))),
                         {{0.5, 0, 0, 0}, {0, 0.25, 0, 0}, {0, 0, 0.2, 0}, {-0.5, -0.5, -0.6, 1}}, 1e-15));
}

// Why: determinant by cofactor expansion, and its sign for a mirror.
TEST(HlslMatrix, DeterminantByHand) {
    // det of scale (2,4,5) then translate = 2*4*5 = 40 (translation does not change volume).
    EXPECT_NEAR(determinant(float4x4(mul(scaling(2, 4, 5), translation(1, 2, 3)))), 40.0, 1e-5);
    // rows (2,0,1), (1,3,2), (1,1,4): 2*(3*4-2*1) - 0*(1*4-2*1) + 1*(1*1-3*1) = 20 - 0 - 2 = 18.
    const float3x3 m(float3(2, 0, 1), float3(1, 3, 2), float3(1, 1, 4));
    EXPECT_NEAR(determinant(m), 18.0, 1e-5);
    EXPECT_EQ(determinant(scaling(-1, 1, 1)), -1.0);  // a mirror has negative determinant
    EXPECT_EQ(determinant(distinct_matrix()), 0.0f);  // rows are in arithmetic progression: rank 2
}

// ---- vector intrinsics -----------------------------------------------------------------------------

// Why: normalize is v * (1/sqrt(dot(v,v))); (3,4,0) has length 5, so the result is (0.6, 0.8, 0) to an ulp.
TEST(HlslIntrinsics, NormalizeThreeFourZero) {
    EXPECT_TRUE(VecNear(normalize(float3(3, 4, 0)), {0.6, 0.8, 0.0}, 1e-7));
    // In float it is even exact: 1/5 rounds to 0.2f = 0.200000003; 3 * 0.2f = 0.600000009 rounds to 0.6f
    // (= 0.600000024, the nearest float), and 4 * 0.2f = 0.8f exactly (a power-of-two scaling).
    EXPECT_EQ(normalize(float3(3, 4, 0)).x, 0.6f);
    EXPECT_EQ(normalize(float3(3, 4, 0)).y, 0.8f);
    // In double, 3 * (1/5) = 0.6000000000000001: one ulp (1.1e-16) above 0.6.
    EXPECT_TRUE(VecNear(normalize(double3(3, 4, 0)), {0.6, 0.8, 0.0}, 2.3e-16));
    EXPECT_TRUE(VecNear(normalize(float3(0, 0, -2)), {0, 0, -1}, 0));
    // A zero vector gives NaN (documented: as on a GPU).
    EXPECT_TRUE(std::isnan(normalize(float3(0, 0, 0)).x));
}

// Why: dot and cross by hand (cross fixes handedness: X x Y = Z).
TEST(HlslIntrinsics, DotAndCrossByHand) {
    EXPECT_EQ(dot(float3(1, 2, 3), float3(4, -5, 6)), 12.0f);  // 4 - 10 + 18
    EXPECT_EQ(dot(float4(1, 1, 1, 1), float4(1, 2, 3, 4)), 10.0f);
    EXPECT_TRUE(VecNear(cross(float3(1, 0, 0), float3(0, 1, 0)), {0, 0, 1}, 0));
    // (1,2,3) x (4,5,6) = (2*6-3*5, 3*4-1*6, 1*5-2*4) = (-3, 6, -3).
    EXPECT_TRUE(VecNear(cross(float3(1, 2, 3), float3(4, 5, 6)), {-3, 6, -3}, 0));
}

// Why: saturate clamps to [0,1] and maps NaN to 0 (D3D10+ rule), for scalars and per component.
TEST(HlslIntrinsics, SaturateClampsAndMapsNanToZero) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    EXPECT_EQ(saturate(nan), 0.0f);
    EXPECT_EQ(saturate(-1.0f), 0.0f);
    EXPECT_EQ(saturate(2.0f), 1.0f);
    EXPECT_EQ(saturate(0.5f), 0.5f);
    EXPECT_EQ(saturate(0.0f), 0.0f);
    EXPECT_EQ(saturate(1.0f), 1.0f);
    EXPECT_EQ(saturate(std::numeric_limits<float>::infinity()), 1.0f);
    EXPECT_EQ(saturate(-std::numeric_limits<float>::infinity()), 0.0f);
    static_assert(saturate(2.0f) == 1.0f && saturate(-3.0f) == 0.0f, "saturate is constexpr");
    EXPECT_TRUE(VecNear(saturate(float4(-0.5f, 0.25f, 1.5f, nan)), {0, 0.25, 1, 0}, 0));
}

// Why: max/min pick per component; max(0, x) is the Lambert clamp.
TEST(HlslIntrinsics, MaxAndMinByHand) {
    EXPECT_EQ(max(0.0f, -0.3f), 0.0f);
    EXPECT_EQ(max(0.0f, 0.7f), 0.7f);
    EXPECT_EQ(min(0.0f, -0.3f), -0.3f);
    EXPECT_TRUE(VecNear(max(float3(1, 5, 3), float3(4, 2, 6)), {4, 5, 6}, 0));
    EXPECT_TRUE(VecNear(min(float3(1, 5, 3), float3(4, 2, 6)), {1, 2, 3}, 0));
}

// Why: lerp(a, b, s) = a + (b - a) * s: s = 0 gives a, s = 1 gives b.
TEST(HlslIntrinsics, LerpByHand) {
    EXPECT_EQ(lerp(0.0f, 10.0f, 0.25f), 2.5f);
    EXPECT_EQ(lerp(2.0f, 4.0f, 0.0f), 2.0f);
    EXPECT_EQ(lerp(2.0f, 4.0f, 1.0f), 4.0f);
    EXPECT_TRUE(VecNear(lerp(float3(0, 2, 4), float3(4, 6, 8), 0.5f), {2, 4, 6}, 0));
}

// ---- builders -------------------------------------------------------------------------------------

// Why: D3DXMatrixScaling puts the factors on the diagonal.
TEST(HlslBuilders, ScalingIsDiagonal) {
    EXPECT_TRUE(RowsNear(scaling(2, 3, 4), {{2, 0, 0, 0}, {0, 3, 0, 0}, {0, 0, 4, 0}, {0, 0, 0, 1}}, 0));
    EXPECT_TRUE(VecNear(mul(double4(1, 1, 1, 1), scaling(2, 3, 4)), {2, 3, 4, 1}, 0));
}

// Why: with row vectors, rotation_axis(+X, 90°) sends +Y to +Z (and +Z to -Y), like D3DXMatrixRotationX.
TEST(HlslBuilders, RotationAboutXNinetyMapsYToZ) {
    const double4x4 r = rotation_axis({1, 0, 0}, 90 * kDeg);
    EXPECT_TRUE(VecNear(mul(double4(0, 1, 0, 0), r), {0, 0, 1, 0}, 1e-15));
    EXPECT_TRUE(VecNear(mul(double4(0, 0, 1, 0), r), {0, -1, 0, 0}, 1e-15));
    EXPECT_TRUE(VecNear(mul(double4(1, 0, 0, 0), r), {1, 0, 0, 0}, 1e-15));
    // D3DXMatrixRotationX(30°) layout: _22 = cos, _23 = sin, _32 = -sin, _33 = cos.
    const double c = std::sqrt(3.0) / 2;  // cos 30°
    EXPECT_TRUE(RowsNear(rotation_x(30 * kDeg), {{1, 0, 0, 0}, {0, c, 0.5, 0}, {0, -0.5, c, 0}, {0, 0, 0, 1}},
                         1e-15));
}

// Why: rotation_z(90°) sends +X to +Y and +Y to -X (row vectors).
TEST(HlslBuilders, RotationZNinetyMapsXToY) {
    const double4x4 r = rotation_z(90 * kDeg);
    EXPECT_TRUE(VecNear(mul(double4(1, 0, 0, 0), r), {0, 1, 0, 0}, 1e-15));
    EXPECT_TRUE(VecNear(mul(double4(0, 1, 0, 0), r), {-1, 0, 0, 0}, 1e-15));
    // rotation_y(90°): +Z goes to +X and +X to -Z (right-hand rule about +Y).
    EXPECT_TRUE(VecNear(mul(double4(0, 0, 1, 0), rotation_y(90 * kDeg)), {1, 0, 0, 0}, 1e-15));
    EXPECT_TRUE(VecNear(mul(double4(1, 0, 0, 0), rotation_y(90 * kDeg)), {0, 0, -1, 0}, 1e-15));
}

// Why: a rotation about a general axis leaves the axis fixed and turns a perpendicular vector by Rodrigues.
TEST(HlslBuilders, RotationAxisGeneralPreservesAxisAndTurnsPerpendicular) {
    const double4x4 r = rotation_axis({1, 2, 3}, 40 * kDeg);
    EXPECT_TRUE(VecNear(mul(double4(1, 2, 3, 0), r), {1, 2, 3, 0}, 1e-14));
    EXPECT_TRUE(VecNear(mul(double4(2, 4, 6, 1), r), {2, 4, 6, 1}, 1e-14));  // points on the axis too
    // The axis need not be unit length: (2,4,6) is the same axis.
    EXPECT_TRUE(RowsNear(rotation_axis({2, 4, 6}, 40 * kDeg),
                         {{r[0][0], r[0][1], r[0][2], 0},
                          {r[1][0], r[1][1], r[1][2], 0},
                          {r[2][0], r[2][1], r[2][2], 0},
                          {0, 0, 0, 1}},
                         1e-15));
    // v = (3,0,-1) is perpendicular to a = (1,2,3)/sqrt(14). Rodrigues (right-hand rule):
    //   v' = v cos40 + (a x v) sin40, a x v = (2*-1 - 3*0, 3*3 - 1*-1, 1*0 - 2*3)/sqrt(14) =
    //   (-2,10,-6)/sqrt(14) cos40 = 0.766044443, sin40/sqrt(14) = 0.642787610/3.741657387 = 0.171790 v' =
    //   (2.298133 - 0.343580, 1.717902, -0.766044 - 1.030742) = (1.954549, 1.717922, -1.796798)
    EXPECT_TRUE(VecNear(mul(double4(3, 0, -1, 0), r), {1.9545489, 1.7179221, -1.7967977, 0}, 1e-6));
}

// Why: D3DXMatrixRotationYawPitchRoll applies roll (Z) first, then pitch (X), then yaw (Y).
TEST(HlslBuilders, YawPitchRollOrderIsRollPitchYaw) {
    // Each alone: yaw is about Y (+Z -> +X), pitch about X (+Y -> +Z), roll about Z (+X -> +Y).
    EXPECT_TRUE(
        VecNear(mul(double4(0, 0, 1, 0), rotation_yaw_pitch_roll(90 * kDeg, 0, 0)), {1, 0, 0, 0}, 1e-15));
    EXPECT_TRUE(
        VecNear(mul(double4(0, 1, 0, 0), rotation_yaw_pitch_roll(0, 90 * kDeg, 0)), {0, 0, 1, 0}, 1e-15));
    EXPECT_TRUE(
        VecNear(mul(double4(1, 0, 0, 0), rotation_yaw_pitch_roll(0, 0, 90 * kDeg)), {0, 1, 0, 0}, 1e-15));
    // All 90°: Z(90): X->Y, Y->-X, Z->Z; X(90): X->X, Y->Z, Z->-Y; Y(90): X->-Z, Y->Y, Z->X.
    //   X -> Y -> Z -> X;  Y -> -X -> -X -> Z;  Z -> Z -> -Y -> -Y.
    //   So (1,2,3) -> 1*X + 2*Z + 3*(-Y) = (1, -3, 2).
    // (Yaw first instead would give X -> -Z -> Y -> -X, Y -> Z, Z -> Y: (-1, 3, 2).)
    const double4x4 ypr = rotation_yaw_pitch_roll(90 * kDeg, 90 * kDeg, 90 * kDeg);
    EXPECT_TRUE(VecNear(mul(double4(1, 2, 3, 0), ypr), {1, -3, 2, 0}, 1e-14));
    EXPECT_TRUE(VecNear(mul(double4(1, 0, 0, 0), ypr), {1, 0, 0, 0}, 1e-15));
}

// Why: D3DXMatrixLookAtLH from (0,0,-4) at the origin, up +Y, is the identity rotation pushed 4 along +z.
TEST(HlslBuilders, LookAtLhByHand) {
    // zaxis = normalize(at - eye) = (0,0,1); xaxis = normalize(up x z) = (0,1,0)x(0,0,1) = (1,0,0);
    // yaxis = z x x = (0,1,0); row 4 = (-x.eye, -y.eye, -z.eye, 1) = (0, 0, 4, 1).
    const double4x4 v = look_at_lh({0, 0, -4}, {0, 0, 0}, {0, 1, 0});
    EXPECT_TRUE(RowsNear(v, {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 4, 1}}, 1e-15));
    EXPECT_TRUE(VecNear(mul(double4(0, 0, -4, 1), v), {0, 0, 0, 1}, 1e-15));  // the eye is the origin
    EXPECT_TRUE(VecNear(mul(double4(0, 0, 0, 1), v), {0, 0, 4, 1}, 1e-15));   // the target is at +z 4
}

// Why: D3DXMatrixLookAtRH for the same camera flips x and z (the camera looks down -z).
TEST(HlslBuilders, LookAtRhByHand) {
    // zaxis = normalize(eye - at) = (0,0,-1); xaxis = (0,1,0)x(0,0,-1) = (1*-1 - 0*0, 0*0 - 0*-1, 0) =
    // (-1,0,0); yaxis = z x x = (0,0,-1)x(-1,0,0) = (0*0 - -1*0, -1*-1 - 0*0, 0*0 - 0*-1) = (0,1,0); rows:
    // (x.x, y.x, z.x, 0) = (-1,0,0,0), (0,1,0,0), (x.z, y.z, z.z, 0) = (0,0,-1,0),
    //       (-x.eye, -y.eye, -z.eye, 1) = (0, 0, -(-1*-4), 1) = (0,0,-4,1).
    const double4x4 v = look_at_rh({0, 0, -4}, {0, 0, 0}, {0, 1, 0});
    EXPECT_TRUE(RowsNear(v, {{-1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, -1, 0}, {0, 0, -4, 1}}, 1e-15));
    EXPECT_TRUE(VecNear(mul(double4(0, 0, -4, 1), v), {0, 0, 0, 1}, 1e-15));
    EXPECT_TRUE(VecNear(mul(double4(0, 0, 0, 1), v), {0, 0, -4, 1}, 1e-15));  // in front = -z
}

// Why: D3DXMatrixPerspectiveFovLH entries for fov 90° (cot 45° = 1), aspect 2, zn 2, zf 10.
TEST(HlslBuilders, PerspectiveFovLhEntriesByHand) {
    // yScale = 1, xScale = 1/2, _33 = 10/8 = 1.25, _34 = 1, _43 = -2*10/8 = -2.5.
    const double4x4 p = perspective_fov_lh(90 * kDeg, 2, 2, 10);
    EXPECT_TRUE(RowsNear(p, {{0.5, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1.25, 1}, {0, 0, -2.5, 0}}, 1e-15));
}

// Why: D3DXMatrixPerspectiveFovRH entries: _33 = zf/(zn-zf), _34 = -1, _43 = zn*zf/(zn-zf).
TEST(HlslBuilders, PerspectiveFovRhEntriesByHand) {
    // _33 = 10/(2-10) = -1.25, _43 = 20/(2-10) = -2.5.
    const double4x4 p = perspective_fov_rh(90 * kDeg, 2, 2, 10);
    EXPECT_TRUE(RowsNear(p, {{0.5, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, -1.25, -1}, {0, 0, -2.5, 0}}, 1e-15));
}

// Why: D3D clip z is 0 at the near plane and w at the far plane (w = view depth); frustum edges at |x| = w.
TEST(HlslBuilders, PerspectiveMapsNearToZeroAndFarToW) {
    const double4x4 lh = perspective_fov_lh(90 * kDeg, 2, 2, 10);
    // LH view z = 2: z = 2*1.25 - 2.5 = 0, w = 2. z = 10: 12.5 - 2.5 = 10 = w.
    EXPECT_TRUE(VecNear(mul(double4(0, 0, 2, 1), lh), {0, 0, 0, 2}, 1e-14));
    EXPECT_TRUE(VecNear(mul(double4(0, 0, 10, 1), lh), {0, 0, 10, 10}, 1e-14));
    // At depth 2 the frustum reaches x = ±2*tan45*aspect = ±4, y = ±2: clip (4*0.5, 2, 0, 2) = (2,2,0,2).
    EXPECT_TRUE(VecNear(mul(double4(4, 2, 2, 1), lh), {2, 2, 0, 2}, 1e-14));
    const double4x4 rh = perspective_fov_rh(90 * kDeg, 2, 2, 10);
    // RH view z = -2: z = -2*-1.25 - 2.5 = 0, w = 2. z = -10: 12.5 - 2.5 = 10 = w.
    EXPECT_TRUE(VecNear(mul(double4(0, 0, -2, 1), rh), {0, 0, 0, 2}, 1e-14));
    EXPECT_TRUE(VecNear(mul(double4(0, 0, -10, 1), rh), {0, 0, 10, 10}, 1e-14));
    EXPECT_TRUE(VecNear(mul(double4(4, 2, -2, 1), rh), {2, 2, 0, 2}, 1e-14));
}

// ---- normal_matrix -------------------------------------------------------------------------------

// Why: (A^-1)^T of diag(1, 0.4, 2) is diag(1, 2.5, 0.5), and the translation row never takes part.
TEST(NormalMatrix, NonUniformScaleInvertsDiagonalAndIgnoresTranslation) {
    const double4x4 wit = world_inverse_transpose(mul(scaling(1, 0.4, 2), translation(5, -6, 7)));
    EXPECT_TRUE(RowsNear(wit, {{1, 0, 0, 0}, {0, 2.5, 0, 0}, {0, 0, 0.5, 0}, {0, 0, 0, 1}}, 1e-14));
}

// Why: a shear is not symmetric, so unlike a diagonal scale it catches a missing or doubled transpose.
TEST(NormalMatrix, ShearByHandPinsTranspose) {
    // Geometrically: the plane x = c becomes X - Y = c, normal (1,-1,0); planes y = c keep (0,1,0).
    // World rows (1,0,0), (1,1,0), (0,0,1): p * W = (x + y, y, z).
    // W^-1 rows (1,0,0), (-1,1,0), (0,0,1); (W^-1)^T rows (1,-1,0), (0,1,0), (0,0,1).
    const double4x4 world(double4(1, 0, 0, 0), double4(1, 1, 0, 0), double4(0, 0, 1, 0), double4(0, 0, 0, 1));
    const double4x4 wit = world_inverse_transpose(world);
    EXPECT_TRUE(RowsNear(wit, {{1, -1, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}, 1e-15));
    const float3x3 n3{float4x4(wit)};
    EXPECT_TRUE(VecNear(mul(float3(1, 0, 0), n3), {1, -1, 0}, 0));
    EXPECT_TRUE(VecNear(mul(float3(0, 1, 0), n3), {0, 1, 0}, 0));
}

// Why: for a rotation, (R^-1)^T = R: normals rotate like positions.
TEST(NormalMatrix, PureRotationEqualsRotation) {
    // rotation_z(90°) rows by hand: (0,1,0), (-1,0,0), (0,0,1).
    EXPECT_TRUE(RowsNear(world_inverse_transpose(rotation_z(90 * kDeg)),
                         {{0, 1, 0, 0}, {-1, 0, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}, 1e-15));
    const double4x4 r = rotation_axis({1, 2, 3}, 40 * kDeg);
    const double4x4 wit = world_inverse_transpose(r);
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) EXPECT_NEAR(wit[i][j], r[i][j], 1e-15) << "_" << i + 1 << j + 1;
}

// Why: dividing by det < 0 keeps a mirrored surface's normals outward: x-mirror sends (1,0,0) to (-1,0,0).
TEST(NormalMatrix, MirrorKeepsNormalsOutward) {
    const double4x4 wit = world_inverse_transpose(scaling(-1, 1, 1));
    EXPECT_TRUE(RowsNear(wit, {{-1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}, 0));
    EXPECT_TRUE(VecNear(mul(double3(1, 0, 0), double3x3(wit)), {-1, 0, 0}, 0));
}

// Why: a zero scale axis has no inverse; the fallback is the cofactor matrix, finite, keeping +Y normals +Y.
TEST(NormalMatrix, SingularScaleFallsBackToCofactor) {
    // A = diag(1, 0, 1): cof(A) = diag(0*1 - 0, 1*1, 1*0) = diag(0, 1, 0), det = 0 -> sign +1.
    const double4x4 wit = world_inverse_transpose(scaling(1, 0, 1));
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) EXPECT_TRUE(std::isfinite(wit[i][j])) << "_" << i + 1 << j + 1;
    EXPECT_TRUE(RowsNear(wit, {{0, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 1}}, 0));
    const double3 n = mul(double3(0, 1, 0), double3x3(wit));
    EXPECT_EQ(n.x, 0.0);
    EXPECT_GT(n.y, 0.0);
    EXPECT_EQ(n.z, 0.0);
}

// ---- lanes (hlsl_lanes.hpp): the scalar operations, four vertices at once ---------------------------

const float kSpecials[] = {0.0f,
                           -0.0f,
                           0.5f,
                           1.0f,
                           2.0f,
                           -1.0f,
                           std::numeric_limits<float>::infinity(),
                           -std::numeric_limits<float>::infinity(),
                           std::numeric_limits<float>::quiet_NaN(),
                           std::numeric_limits<float>::max()};

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Why: max, min and saturate decide by comparisons, and NaN and the zeros' signs go whichever way
// the scalar comparison sends them; a lane must send them the same way.
TEST(Lanes, MaxMinSaturateAreTheScalarOnesInEveryLane) {
    for (float a : kSpecials)
        for (float b : kSpecials) {
            const FloatLanes la(FloatLanes::Vector{a, b, a, b}), lb(FloatLanes::Vector{b, a, b, a});
            const FloatLanes mx = max(la, lb), mn = min(la, lb), sat = saturate(la);
            const FloatLanes mx0 = max(0, la);
            for (int k = 0; k < kVertexLanes; ++k) {
                const float x = la[k], y = lb[k];
                EXPECT_TRUE(same_bits(mx[k], hlsl::max(x, y))) << x << ", " << y;
                EXPECT_TRUE(same_bits(mn[k], hlsl::min(x, y))) << x << ", " << y;
                EXPECT_TRUE(same_bits(sat[k], saturate(x))) << x;
                EXPECT_TRUE(same_bits(mx0[k], hlsl::max(0, x))) << x;
            }
        }
}

// Why: normalize is a dot product, a square root, a division and three products; in lanes those
// are the packed instructions of the same IEEE operations, so the bits match even where the
// result is NaN (a zero vector) or zero (a huge one).
TEST(Lanes, NormalizeIsTheFloatOneInEveryLane) {
    const float3 vectors[] = {{3, 4, 12},        {0, 0, 0},
                              {1e30f, 1e30f, 0}, {1e-30f, 0, 0},
                              {-0.0f, 2, -1},    {std::numeric_limits<float>::infinity(), 0, 0},
                              {0.1f, 0.2f, 0.3f}};
    for (const float3& a : vectors)
        for (const float3& b : vectors) {
            glm::vec<3, FloatLanes> v;
            for (int i = 0; i < 3; ++i) v[i] = FloatLanes(FloatLanes::Vector{a[i], b[i], b[i], a[i]});
            const glm::vec<3, FloatLanes> n = Lanes::normalize(v);
            const float3 na = Float::normalize(a), nb = Float::normalize(b);
            for (int i = 0; i < 3; ++i) {
                EXPECT_TRUE(same_bits(n[i][0], na[i]) && same_bits(n[i][3], na[i])) << a[i];
                EXPECT_TRUE(same_bits(n[i][1], nb[i]) && same_bits(n[i][2], nb[i])) << b[i];
            }
        }
}

// Why: a uniform is one value in every lane, -0 and NaN included (a broadcast by 0 + s would turn
// -0 into +0).
TEST(Lanes, AUniformIsTheSameBitsInEveryLane) {
    for (float s : kSpecials) {
        const FloatLanes l = s;
        for (int k = 0; k < kVertexLanes; ++k) EXPECT_TRUE(same_bits(l[k], s)) << s;
    }
}

}  // namespace
}  // namespace softvs
