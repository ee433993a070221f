// shipped.hpp — SOFTVS_SHIPPED_PROGRAM(Type): in a shipped program's header, names the program the
// build registers (CMakeLists.txt reads the line and generates the unit that registers it, so a new
// shipped program is its header alone). It expands to nothing the compiler keeps.
#pragma once

#define SOFTVS_SHIPPED_PROGRAM(type) static_assert(true, #type)
