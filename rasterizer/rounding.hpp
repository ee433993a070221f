// rounding.hpp — round to nearest integer, ties to even, in one instruction.
//
// std::nearbyint is an out-of-line libm call; the SSE conversions round by MXCSR, which every
// pipeline thread sets to round-to-nearest-even (float_env.hpp). Same result, inline.
#pragma once

#include <cstdint>

#include <emmintrin.h>

namespace softvs {

inline std::int64_t round_to_int(double v) { return _mm_cvtsd_si64(_mm_set_sd(v)); }
inline std::int32_t round_to_int(float v) { return _mm_cvtss_si32(_mm_set_ss(v)); }

}  // namespace softvs
