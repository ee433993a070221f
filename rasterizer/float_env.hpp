// float_env.hpp — the floating-point environment every pipeline thread runs in.
//
// softvs flushes denormals (FTZ: results that would be subnormal become 0; DAZ: subnormal inputs
// are read as 0), as D3D10+ requires of shaders ("denorms MUST be flushed to sign-preserved zero",
// D3D11 functional spec §3.1). MXCSR is per thread, so this is set explicitly in every worker at the
// start of every job, and restored when the caller's own thread leaves the pipeline — a library must
// not leave its user's float environment changed. Rounding stays round-to-nearest-even.
#pragma once

#include <xmmintrin.h>

namespace softvs {

enum class Denormals { flush, keep };

// Sets FTZ/DAZ (or clears them) for the current thread while in scope.
class ScopedFloatEnvironment {
  public:
    explicit ScopedFloatEnvironment(Denormals mode = Denormals::flush) : saved_(_mm_getcsr()) {
        constexpr unsigned kFlushToZero = 0x8000, kDenormalsAreZero = 0x0040, kRoundingMask = 0x6000;
        unsigned csr = saved_ & ~(kFlushToZero | kDenormalsAreZero | kRoundingMask);  // nearest-even
        if (mode == Denormals::flush) csr |= kFlushToZero | kDenormalsAreZero;
        _mm_setcsr(csr);
    }
    ~ScopedFloatEnvironment() { _mm_setcsr(saved_); }
    ScopedFloatEnvironment(const ScopedFloatEnvironment&) = delete;
    ScopedFloatEnvironment& operator=(const ScopedFloatEnvironment&) = delete;

  private:
    unsigned saved_;
};

}  // namespace softvs
