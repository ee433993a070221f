// registry.hpp — the programs a scene file or the command line can name: the shipped ones and the
// user's, registered the same way, by SOFTVS_REGISTER_PROGRAM in a .cpp file:
//
//     #include "blinn_phong.hpp"
//     SOFTVS_REGISTER_PROGRAM(BlinnPhong)       // a plain struct
//     SOFTVS_REGISTER_PROGRAM(HalfLambertOf)    // or a template over the arithmetic
//
// Registration runs before main (like GoogleTest's TEST): the registry is complete when main
// starts, and should not be read from another static initialiser. Each shipped program is one
// header in vertex_programs/ that names itself with SOFTVS_SHIPPED_PROGRAM(Type); the build makes
// one registering translation unit per such header (CMakeLists.txt), so nothing else lists them.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "dispatch.hpp"

namespace softvs::programs {

// Every registered program, sorted by name.
const std::vector<Program>& all();
const Program* find(std::string_view name);  // nullptr when unknown
std::string names();                         // "a, b, c" for messages

// Adds a program; returns true. A second registration of the same type is ignored; another type
// under a name already taken is reported on stderr and ignored.
bool add(Program program);

}  // namespace softvs::programs

#define SOFTVS_DETAIL_CONCAT2(a, b) a##b
#define SOFTVS_DETAIL_CONCAT(a, b) SOFTVS_DETAIL_CONCAT2(a, b)
#define SOFTVS_REGISTER_PROGRAM(...)                                                        \
    [[maybe_unused]] static const bool SOFTVS_DETAIL_CONCAT(softvs_registered_, __LINE__) = \
        ::softvs::programs::add(::softvs::make_program<__VA_ARGS__>())
