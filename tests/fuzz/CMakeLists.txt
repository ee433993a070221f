# libFuzzer targets under ASan + UBSan (built by the asan preset). tools/fuzz.sh runs one with its
# seed corpus and dictionary; ctest -L fuzz runs each for 30 seconds.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SOFTVS_FUZZ needs clang (libFuzzer): use `cmake --preset asan`")
endif()
if(NOT SOFTVS_SANITIZE)
  message(FATAL_ERROR "SOFTVS_FUZZ needs SOFTVS_SANITIZE=ON: a fuzzer without ASan/UBSan misses most bugs")
endif()

# Coverage instrumentation for everything that links softvs_flags, the libraries included (usage
# requirements are read at generation, so adding them here still reaches targets defined earlier).
# Only the fuzz executables link libFuzzer itself, which brings main(); the tests of the same build
# link the same instrumented libraries (the sanitizer runtime has the coverage callbacks), so one
# build serves both.
target_compile_options(softvs_flags INTERFACE -fsanitize=fuzzer-no-link)
target_link_options(softvs_flags INTERFACE -fsanitize=fuzzer-no-link)

add_custom_target(fuzzers)

function(softvs_fuzzer name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE softvs_scenes)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE SOFTVS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(fuzzers ${name})
  add_test(NAME ${name} COMMAND ${CMAKE_SOURCE_DIR}/tools/fuzz.sh ${name} 30)
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 600
                       ENVIRONMENT "SOFTVS_FUZZ_BUILD=${CMAKE_BINARY_DIR};SOFTVS_SHARED_DIR=${SOFTVS_SHARED_DIR}")
endfunction()

softvs_fuzzer(fuzz_scene)
softvs_fuzzer(fuzz_gltf)
softvs_fuzzer(fuzz_raster)
softvs_fuzzer(fuzz_cli)
target_link_libraries(fuzz_cli PRIVATE softvs_cli)

# Every finding stays a regression case: each reproducer in findings/ (TARGET-WHAT.EXT) is run once
# through its target, which fails on any sanitizer report.
file(GLOB softvs_findings ${CMAKE_CURRENT_SOURCE_DIR}/findings/*)
foreach(finding ${softvs_findings})
  get_filename_component(finding_name ${finding} NAME)
  string(REGEX MATCH "^fuzz_[a-z]+" finding_target ${finding_name})
  if(TARGET ${finding_target})
    add_test(NAME finding/${finding_name} COMMAND ${finding_target} ${finding})
    set_tests_properties(finding/${finding_name} PROPERTIES LABELS fuzz TIMEOUT 60)
  endif()
endforeach()
