#include "ambient_emissive.hpp"
#include "registry_entry.hpp"

namespace softvs::programs {
ProgramEntry ambient_emissive_entry() { return entry<AmbientEmissiveOf>(); }
}  // namespace softvs::programs
