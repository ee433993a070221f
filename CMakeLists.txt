cmake_minimum_required(VERSION 3.25)
project(softvs VERSION 0.2.0 LANGUAGES CXX)

# ---- build settings -------------------------------------------------------------------------------
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

set(SOFTVS_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "The shared/ folder with models/ and anchors/ (tests that need it skip loudly without it)")
option(SOFTVS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SOFTVS_FUZZ "Also build the libFuzzer targets (clang, with SOFTVS_SANITIZE; tests/fuzz)" OFF)

# Determinism: IEEE semantics only. No -ffast-math (it would also set FTZ/DAZ process-wide through
# crtfastmath.o); no fused multiply-add contraction (results would depend on compiler and target).
# The warnings are for softvs's own code: an installed softvs passes on only the flags results depend on.
add_library(softvs_flags INTERFACE)
target_compile_features(softvs_flags INTERFACE cxx_std_20)
target_compile_options(softvs_flags INTERFACE -ffp-contract=off -fno-fast-math
                       "$<BUILD_INTERFACE:-Wall;-Wextra;-Wpedantic;-Wshadow;-Wconversion;-Wno-sign-conversion>")
if(SOFTVS_SANITIZE)
  target_compile_options(softvs_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                -fno-sanitize-recover=undefined)
  target_link_options(softvs_flags INTERFACE -fsanitize=address,undefined)
endif()

# ---- dependencies (Debian 12 packages; see README) ------------------------------------------------
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)  # its CMake config is broken on Debian 12
find_package(PNG REQUIRED)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)

# ---- the pipeline, in the order data flows through it ---------------------------------------------
# The span kernels (rasterizer/span_kernel.hpp), the vertex stage's window kernel
# (rasterizer/window_kernel.hpp) and setup's triage kernel (rasterizer/triage_kernel.hpp), one object
# per instruction set; the widest the CPU
# supports is chosen at run time (rasterizer/span_dispatch.cpp). -Wno-psabi: the vectors never cross
# a function boundary between units compiled for different instruction sets. -Wno-maybe-uninitialized:
# GCC 12's own avx512fintrin.h warns about its _mm512_undefined_* placeholders when inlined.
set(SOFTVS_SPAN_ISAS sse2 avx2 avx512)
set(SOFTVS_SPAN_FLAGS_sse2 -msse2 -DSOFTVS_SPAN_LANES=4)
set(SOFTVS_SPAN_FLAGS_avx2 -mavx2 -DSOFTVS_SPAN_LANES=8)
set(SOFTVS_SPAN_FLAGS_avx512 -mavx512f -mavx512vl -mavx512dq -mavx512bw -DSOFTVS_SPAN_LANES=16
    $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
set(SOFTVS_SPAN_OBJECTS)
foreach(isa IN LISTS SOFTVS_SPAN_ISAS)
  add_library(softvs_span_${isa} OBJECT rasterizer/span_kernel.cpp rasterizer/window_kernel.cpp
              rasterizer/triage_kernel.cpp)
  target_compile_definitions(softvs_span_${isa} PRIVATE SOFTVS_SPAN_NS=${isa})
  target_compile_options(softvs_span_${isa} PRIVATE ${SOFTVS_SPAN_FLAGS_${isa}} -Wno-psabi)
  target_include_directories(softvs_span_${isa} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(softvs_span_${isa} PRIVATE softvs_flags)
  list(APPEND SOFTVS_SPAN_OBJECTS $<TARGET_OBJECTS:softvs_span_${isa}>)
endforeach()
# AVX-512's box kernel for boxes at most 8 px wide: the span kernels again, 8 lanes a step in AVX-512
# registers of 256 bits (span_dispatch.cpp says why).
add_library(softvs_span_avx512_8 OBJECT rasterizer/span_kernel.cpp)
target_compile_definitions(softvs_span_avx512_8 PRIVATE SOFTVS_SPAN_NS=avx512_8)
target_compile_options(softvs_span_avx512_8 PRIVATE -mavx512f -mavx512vl -mavx512dq -mavx512bw
                       -DSOFTVS_SPAN_LANES=8 $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized> -Wno-psabi)
target_include_directories(softvs_span_avx512_8 PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(softvs_span_avx512_8 PRIVATE softvs_flags)
list(APPEND SOFTVS_SPAN_OBJECTS $<TARGET_OBJECTS:softvs_span_avx512_8>)

add_library(softvs_rasterizer
  rasterizer/band_target.cpp
  rasterizer/draw_instances_color.cpp
  rasterizer/draw_instances_textured.cpp
  rasterizer/globals.cpp
  rasterizer/mesh.cpp
  rasterizer/span_dispatch.cpp
  ${SOFTVS_SPAN_OBJECTS}
  rasterizer/target.cpp
  rasterizer/texture.cpp
  rasterizer/thread_pool.cpp)
target_include_directories(softvs_rasterizer PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                   $<INSTALL_INTERFACE:include/softvs/internal>)
target_link_libraries(softvs_rasterizer PUBLIC glm::glm Threads::Threads softvs_flags)

# The shipped programs: every header in vertex_programs/ with a SOFTVS_SHIPPED_PROGRAM(Type) line gets
# a generated unit that registers Type (one unit each, so they compile in parallel), and one more
# that references them all so that the linker keeps them.
file(GLOB SOFTVS_PROGRAM_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/vertex_programs/*.hpp)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SOFTVS_PROGRAM_HEADERS})
set(SOFTVS_SHIPPED_UNITS)
set(SOFTVS_SHIPPED_DECLS "")
set(SOFTVS_SHIPPED_CALLS "")
foreach(header IN LISTS SOFTVS_PROGRAM_HEADERS)
  file(STRINGS ${header} marks REGEX "^SOFTVS_SHIPPED_PROGRAM\\([A-Za-z_0-9]+\\)")
  get_filename_component(stem ${header} NAME_WE)
  foreach(mark IN LISTS marks)
    string(REGEX REPLACE "^SOFTVS_SHIPPED_PROGRAM\\(([A-Za-z_0-9]+)\\).*" "\\1" type "${mark}")
    set(unit ${PROJECT_BINARY_DIR}/shipped_programs/${stem}.cpp)
    file(CONFIGURE OUTPUT ${unit} @ONLY CONTENT
"// Generated by CMakeLists.txt from vertex_programs/${stem}.hpp: registers ${type}.
#include \"vertex_programs/${stem}.hpp\"
#include \"vertex_programs/registry.hpp\"

namespace softvs::programs {
SOFTVS_REGISTER_PROGRAM(${type});
void shipped_${stem}() {}
}  // namespace softvs::programs
")
    list(APPEND SOFTVS_SHIPPED_UNITS ${unit})
    string(APPEND SOFTVS_SHIPPED_DECLS "void shipped_${stem}();\n")
    string(APPEND SOFTVS_SHIPPED_CALLS "    shipped_${stem}();\n")
  endforeach()
endforeach()
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/shipped_programs/link.cpp @ONLY CONTENT
"// Generated by CMakeLists.txt: one call per shipped program, so that each one's unit is linked.
namespace softvs::programs {
${SOFTVS_SHIPPED_DECLS}
void link_shipped_programs() {
${SOFTVS_SHIPPED_CALLS}}
}  // namespace softvs::programs
")

add_library(softvs_programs
  vertex_programs/registry.cpp
  ${SOFTVS_SHIPPED_UNITS}
  ${PROJECT_BINARY_DIR}/shipped_programs/link.cpp)
target_link_libraries(softvs_programs PUBLIC softvs_rasterizer)

# OpenImageIO's module: PNG, the commonest output, is libpng's (tools/png_io.cpp); every other image
# goes through OpenImageIO in this module, which softvs dlopens on first need (tools/oiio_loader.hpp),
# so that neither softvs nor its libraries map OpenImageIO's ~260 shared libraries at start-up. The
# build tree has the installed layout: bin/softvs finds ../lib/softvs/libsoftvs_oiio.so in both.
include(GNUInstallDirs)
set(SOFTVS_OIIO_MODULE_DIR ${CMAKE_INSTALL_LIBDIR}/softvs)
file(RELATIVE_PATH SOFTVS_OIIO_MODULE_DIR_FROM_BIN /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${SOFTVS_OIIO_MODULE_DIR})
cmake_path(ABSOLUTE_PATH SOFTVS_OIIO_MODULE_DIR_FROM_BIN BASE_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
           NORMALIZE OUTPUT_VARIABLE SOFTVS_OIIO_MODULE_BUILD_DIR)
add_library(softvs_oiio MODULE tools/oiio_module/images.cpp tools/oiio_module/canvas.cpp)
target_include_directories(softvs_oiio PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(softvs_oiio PRIVATE PkgConfig::OIIO softvs_flags)
set_target_properties(softvs_oiio PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                                             LIBRARY_OUTPUT_DIRECTORY ${SOFTVS_OIIO_MODULE_BUILD_DIR})

add_library(softvs_scenes
  scenes/limits.cpp
  scenes/input_file.cpp
  scenes/procedural.cpp
  scenes/camera.cpp
  scenes/json_locate.cpp
  scenes/gltf_container.cpp
  scenes/animation.cpp
  scenes/gltf.cpp
  scenes/gltf_textures.cpp
  scenes/scene.cpp
  scenes/supersampling.cpp
  scenes/render.cpp
  scenes/explain.cpp
  scenes/views.cpp
  scenes/knobs.cpp
  tools/interrupt.cpp
  tools/output_files.cpp
  tools/image_io.cpp tools/png_io.cpp tools/oiio_loader.cpp
  tools/tradeoff_study.cpp tools/tradeoff_plot.cpp tools/view_legend.cpp tools/compare_sheet.cpp
  tools/lesson_gallery.cpp)
target_link_libraries(softvs_scenes PUBLIC softvs_programs nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF
                                    PRIVATE PNG::PNG)
target_compile_definitions(softvs_scenes PRIVATE
                           SOFTVS_OIIO_MODULE_DIR_FROM_BIN="${SOFTVS_OIIO_MODULE_DIR_FROM_BIN}")
add_dependencies(softvs_scenes softvs_oiio)  # whatever links softvs finds its module built
# A project that adds softvs with add_subdirectory finds the module in this build through its
# programs' RUNPATH (an installed package gives its prefix's: cmake/softvs_install.cmake).
if(NOT PROJECT_IS_TOP_LEVEL)
  target_link_options(softvs_scenes INTERFACE "$<BUILD_INTERFACE:LINKER:-rpath,${SOFTVS_OIIO_MODULE_BUILD_DIR}>")
endif()

# The public API (include/softvs/): what another project's code and tests link.
add_library(softvs_library library/softvs.cpp)
target_include_directories(softvs_library PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:include>)
target_link_libraries(softvs_library PUBLIC softvs_scenes)
# softvs::oiio (include/softvs/oiio.hpp): images as OpenImageIO ImageBufs, the one library that links
# OpenImageIO, for projects that want its image operations.
add_library(softvs_oiio_api library/oiio.cpp)
target_link_libraries(softvs_oiio_api PUBLIC softvs_library PkgConfig::OIIO)

# The testing kit (include/softvs/testing.hpp): GoogleTest assertions for images.
find_package(GTest REQUIRED)
add_library(softvs_testing library/testing.cpp)
target_link_libraries(softvs_testing PUBLIC softvs_library GTest::gtest PRIVATE PNG::PNG)

add_library(softvs_cli tools/command_line.cpp tools/cli_main.cpp tools/bench_command.cpp tools/progress.cpp
                       tools/batch.cpp tools/video.cpp)
target_link_libraries(softvs_cli PUBLIC softvs_scenes CLI11::CLI11)
# SOFTVS_SCENES_DIR: where `softvs bench` finds the shipped scenes when it is not installed.
target_compile_definitions(softvs_cli PRIVATE SOFTVS_VERSION="${PROJECT_VERSION}"
                                              SOFTVS_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

add_executable(softvs tools/softvs.cpp)
target_link_libraries(softvs PRIVATE softvs_cli)

# ---- tests ----------------------------------------------------------------------------------------
include(CTest)
if(BUILD_TESTING AND PROJECT_IS_TOP_LEVEL)
  add_subdirectory(tests)
endif()

# ---- benchmarks (Google Benchmark; not part of ctest; not in the sanitizer builds, where their
# timings mean nothing and their pipeline instantiations cost CI minutes) --------------------------
if(NOT SOFTVS_SANITIZE AND PROJECT_IS_TOP_LEVEL)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/bench)
endif()

# ---- fuzz targets (libFuzzer; in the asan preset, tools/fuzz.sh) ----------------------------------
if(SOFTVS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# ---- the package: softvs::softvs, ::testing, ::cli, ::oiio for find_package and pkg-config -------
# The same names work in this build tree, for a project that adds softvs with add_subdirectory.
add_library(softvs::softvs ALIAS softvs_library)
add_library(softvs::testing ALIAS softvs_testing)
add_library(softvs::oiio ALIAS softvs_oiio_api)
add_library(softvs::cli ALIAS softvs_cli)
include(${PROJECT_SOURCE_DIR}/cmake/softvs_add_cli.cmake)

option(SOFTVS_INSTALL "Install softvs (by default only when it is the top-level project)" ${PROJECT_IS_TOP_LEVEL})
if(SOFTVS_INSTALL)
  include(${PROJECT_SOURCE_DIR}/cmake/softvs_install.cmake)
endif()
