#include "lambert_world.hpp"
#include "registry_entry.hpp"

namespace softvs::programs {
ProgramEntry lambert_world_entry() { return entry<LambertWorldOf>(); }
}  // namespace softvs::programs
