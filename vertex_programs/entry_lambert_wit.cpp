#include "lambert_wit.hpp"
#include "registry_entry.hpp"

namespace softvs::programs {
ProgramEntry lambert_wit_entry() { return entry<LambertWitOf>(); }
}  // namespace softvs::programs
