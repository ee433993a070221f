#include "half_lambert.hpp"
#include "registry_entry.hpp"

namespace softvs::programs {
ProgramEntry half_lambert_entry() { return entry<HalfLambertOf>(); }
}  // namespace softvs::programs
