#include "normals.hpp"
#include "registry_entry.hpp"

namespace softvs::programs {
ProgramEntry normals_entry() { return entry<NormalsOf>(); }
}  // namespace softvs::programs
