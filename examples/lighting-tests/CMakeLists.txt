# lighting-tests: a project of its own that uses softvs as an installed package, and nothing else of
# it: a vertex program softvs does not ship (blinn_phong.hpp), GoogleTest tests of its images, and a
# softvs command line with the program in it. Build it against an installed softvs with
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<softvs prefix> && cmake --build build && ctest --test-dir build
cmake_minimum_required(VERSION 3.25)
project(lighting_tests LANGUAGES CXX)

find_package(softvs 0.2 CONFIG REQUIRED COMPONENTS oiio)  # oiio: softvs::oiio, OpenImageIO
find_package(GTest REQUIRED)
include(GoogleTest)
enable_testing()

# The program's registration, compiled once for both executables below (it instantiates the whole
# pipeline for the program: most of this project's build time).
add_library(blinn_phong OBJECT register_blinn_phong.cpp)
target_link_libraries(blinn_phong PRIVATE softvs::softvs)

# `lighting-softvs programs` lists blinn_phong; `lighting-softvs render` draws scene files naming it.
softvs_add_cli(lighting-softvs $<TARGET_OBJECTS:blinn_phong>)

add_executable(lighting_test lighting_test.cpp $<TARGET_OBJECTS:blinn_phong>)
target_link_libraries(lighting_test PRIVATE softvs::testing softvs::oiio GTest::gtest_main)
target_compile_definitions(lighting_test PRIVATE
  LIGHTING_SCENES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenes"
  LIGHTING_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  LIGHTING_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/test-output"
  LIGHTING_CLI="$<TARGET_FILE:lighting-softvs>")
add_dependencies(lighting_test lighting-softvs)

file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/test-output)
# A failed image assertion writes the actual, expected and difference images there.
gtest_discover_tests(lighting_test DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "SOFTVS_TEST_OUTPUT=${CMAKE_CURRENT_BINARY_DIR}/test-output")
