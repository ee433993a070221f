// sanitizers.hpp — whether this unit is compiled under AddressSanitizer (GCC says so with
// __SANITIZE_ADDRESS__, Clang with __has_feature): code it cannot see into (asm) takes a checked path,
// and tests of memory use skip themselves.
#pragma once

namespace softvs {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kUnderAddressSanitizer = true;
#elif defined(__has_feature)
inline constexpr bool kUnderAddressSanitizer = __has_feature(address_sanitizer);
#else
inline constexpr bool kUnderAddressSanitizer = false;
#endif

}  // namespace softvs
