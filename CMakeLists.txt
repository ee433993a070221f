cmake_minimum_required(VERSION 3.25)
project(softvs VERSION 0.1.0 LANGUAGES CXX)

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
option(SOFTVS_FUZZ "Build only the libraries and the libFuzzer targets (clang; tests/fuzz)" OFF)

# Determinism: IEEE semantics only. No -ffast-math (it would also set FTZ/DAZ process-wide through
# crtfastmath.o); no fused multiply-add contraction (results would depend on compiler and target).
add_library(softvs_flags INTERFACE)
target_compile_options(softvs_flags INTERFACE -ffp-contract=off -fno-fast-math -Wall -Wextra -Wpedantic
                                              -Wshadow -Wconversion -Wno-sign-conversion)
if(SOFTVS_SANITIZE)
  target_compile_options(softvs_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                -fno-sanitize-recover=undefined)
  target_link_options(softvs_flags INTERFACE -fsanitize=address,undefined)
endif()

# ---- dependencies (Debian 12 packages; see README) ------------------------------------------------
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)  # its CMake config is broken on Debian 12
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)

# ---- the pipeline, in the order data flows through it ---------------------------------------------
add_library(softvs_rasterizer
  rasterizer/mesh.cpp
  rasterizer/target.cpp
  rasterizer/thread_pool.cpp)
target_include_directories(softvs_rasterizer PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(softvs_rasterizer PUBLIC glm::glm Threads::Threads softvs_flags)

add_library(softvs_programs
  vertex_programs/registry.cpp
  vertex_programs/entry_ambient_emissive.cpp
  vertex_programs/entry_lambert_world.cpp
  vertex_programs/entry_lambert_wit.cpp
  vertex_programs/entry_half_lambert.cpp
  vertex_programs/entry_normals.cpp)
target_link_libraries(softvs_programs PUBLIC softvs_rasterizer)

add_library(softvs_scenes
  scenes/limits.cpp
  scenes/input_file.cpp
  scenes/procedural.cpp
  scenes/camera.cpp
  scenes/json_locate.cpp
  scenes/gltf_container.cpp
  scenes/gltf.cpp
  scenes/scene.cpp
  scenes/render.cpp
  tools/interrupt.cpp
  tools/output_files.cpp
  tools/image_io.cpp
  tools/tradeoff.cpp)
target_link_libraries(softvs_scenes PUBLIC softvs_programs nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF PkgConfig::OIIO)

add_library(softvs_cli tools/command_line.cpp)
target_link_libraries(softvs_cli PUBLIC softvs_scenes CLI11::CLI11)
target_compile_definitions(softvs_cli PRIVATE SOFTVS_VERSION="${PROJECT_VERSION}")

add_executable(softvs tools/softvs.cpp)
target_link_libraries(softvs PRIVATE softvs_cli)

# ---- tests ----------------------------------------------------------------------------------------
include(CTest)
if(BUILD_TESTING AND NOT SOFTVS_FUZZ)
  add_subdirectory(tests)
endif()

# ---- benchmarks (Google Benchmark; not part of ctest) ----------------------------------------------
if(NOT SOFTVS_FUZZ)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/bench)
endif()

# ---- fuzz targets (libFuzzer; the fuzz preset, tools/fuzz.sh) -------------------------------------
if(SOFTVS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
