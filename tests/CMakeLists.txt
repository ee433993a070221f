find_package(GTest REQUIRED)
include(GoogleTest)

# One gtest executable per area; every TEST becomes its own ctest test (gtest_discover_tests).
# softvs_test(name [RUNS_LONG] [LABEL extra_label] [ENVIRONMENT VAR=value]): the executable's name is
# always a label too.
#
# The test units' optimisation is their own (the library's is the build type's): most of their
# time is compiling the pipeline for the programs they draw, not running it. GCC's -O3 took 51 s over
# programs_test.cpp and -O2 11 s, so the release build's tests are -O2. Under the sanitizers, where
# instrumented code compiles slowest, they are -O0 (explain_test's unit 87 s at -O1, 37 s at -O0),
# but for those marked RUNS_LONG, whose own code (reference draws, JSON, images) ran 1.4 to 4 times as
# long at -O0, more than their compile saved.
function(softvs_test name)
  cmake_parse_arguments(ARG "RUNS_LONG" "LABEL;ENVIRONMENT" "" ${ARGN})
  add_executable(${name} ${name}.cpp ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE softvs_scenes GTest::gtest_main ZLIB::ZLIB)
  if(SOFTVS_SANITIZE AND NOT ARG_RUNS_LONG)
    target_compile_options(${name} PRIVATE -O0)
  elseif(CMAKE_BUILD_TYPE STREQUAL "Release")
    target_compile_options(${name} PRIVATE -O2)
  endif()
  target_compile_definitions(${name} PRIVATE
    SOFTVS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    SOFTVS_SHARED_DIR="${SOFTVS_SHARED_DIR}"
    SOFTVS_BINARY="$<TARGET_FILE:softvs>"
    SOFTVS_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output")
  set(properties LABELS "${name};${ARG_LABEL}")
  if(ARG_ENVIRONMENT)
    list(APPEND properties ENVIRONMENT "${ARG_ENVIRONMENT}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
endfunction()

file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-output)

softvs_test(hlsl_test)
softvs_test(programs_test)
softvs_test(raster_rules_test)
softvs_test(points_lines_test)
softvs_test(pipeline_test)
softvs_test(thread_pool_test)
softvs_test(golden_test)
softvs_test(llvmpipe_parity_test)
# The shared models' JPEG textures load OpenImageIO's module into gltf_test itself; with its closure
# mapped, LeakSanitizer's exit-time tracer crashes (after every test has passed). So gltf_test runs as
# the subprocesses that write through the module do (kNoLeakTracer, test_util.hpp): ASan still checks
# every access, leaks are not looked for.
softvs_test(gltf_test ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
softvs_test(cli_test RUNS_LONG)
# A one-node Slurm cluster started on this machine runs a batch as a job array (tests/slurm_test.sh);
# exit 77 (SKIPPED LOUDLY) without Slurm's packages or root.
add_test(NAME SlurmJobArray COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:softvs>
         ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-output/slurm)
set_tests_properties(SlurmJobArray PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 300)
softvs_test(progress_test)
target_link_libraries(progress_test PRIVATE softvs_cli)
softvs_test(knobs_test)
softvs_test(reliability_test)
softvs_test(library_test)
target_link_libraries(library_test PRIVATE softvs_library softvs_oiio_api)  # image_buf: softvs/oiio.hpp
softvs_test(animation_test)
softvs_test(lesson_test)
softvs_test(views_test RUNS_LONG)
target_link_libraries(views_test PRIVATE softvs_library)  # the user program: <softvs/softvs.hpp>
softvs_test(explain_test)
target_link_libraries(explain_test PRIVATE softvs_library)  # the user program: <softvs/softvs.hpp>
softvs_test(texture_test)
softvs_test(span_kernel_test RUNS_LONG)
softvs_test(triage_kernel_test)
# The kernel-against-scalar tests once more under each instruction set's kernels.
foreach(isa IN LISTS SOFTVS_SPAN_ISAS)
  add_test(NAME SpanKernel.EqualsTheScalarFragmentCode.${isa}
           COMMAND span_kernel_test --gtest_filter=SpanKernel.EqualsTheScalarFragmentCode*)
  set_tests_properties(SpanKernel.EqualsTheScalarFragmentCode.${isa} PROPERTIES
                       ENVIRONMENT SOFTVS_SPAN_ISA=${isa} LABELS "span_kernel_test" SKIP_REGULAR_EXPRESSION "SKIPPED:")
endforeach()
softvs_test(testing_test)
target_link_libraries(testing_test PRIVATE softvs_testing)
softvs_test(image_io_test)
target_link_libraries(image_io_test PRIVATE PNG::PNG)
add_dependencies(image_io_test softvs)
# softvs, the libraries and the testing kit start without OpenImageIO (tools/oiio_loader.hpp).
add_test(NAME LeanStartup COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_lean_startup.sh
         $<TARGET_FILE:softvs> $<TARGET_FILE:golden_test> $<TARGET_FILE:testing_test>)
set_tests_properties(LeanStartup PROPERTIES LABELS "image_io_test")
# The numerical extremes: ctest -L extremes runs them all.
softvs_test(extremes_test LABEL extremes)
add_dependencies(cli_test softvs)

# The JSON Schema of scene files against the shipped scenes and the bad-input corpus.
# Debian's own python3, which has python3-jsonschema (not a pyenv or venv one found first on PATH).
find_program(SOFTVS_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME SceneSchema COMMAND ${SOFTVS_DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_schema.py
         ${CMAKE_SOURCE_DIR} $<TARGET_FILE:softvs>)
set_tests_properties(SceneSchema PROPERTIES LABELS schema)

# tools/ab_bench.py: a line a workload from two binaries (here the same one twice), and a path that is
# not a binary refused by name with exit status 1.
add_test(NAME AbBench.ComparesTwoBinariesLineByLine
         COMMAND ${SOFTVS_DEBIAN_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/ab_bench.py --rounds 2 --frames 2
                 --workloads d,a $<TARGET_FILE:softvs> $<TARGET_FILE:softvs>)
set_tests_properties(AbBench.ComparesTwoBinariesLineByLine PROPERTIES LABELS bench PASS_REGULAR_EXPRESSION
  "new_over_old,rounds\nsphere_64x32_g1-640x480,1,[0-9.]+,[0-9.]+,[0-9.]+,2\nsphere_64x32_g1-1920x1080,1,[0-9.]+,[0-9.]+,[0-9.]+,2\n")
add_test(NAME AbBench.RefusesAPathThatIsNotABinary
         COMMAND bash -c "out=$(\"$0\" \"$1\" \"$2\" /nonexistent 2>&1); rc=$?; echo \"$out\"; [[ $rc -eq 1 && $out == *'/nonexistent: not an executable file'* ]]"
                 ${SOFTVS_DEBIAN_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/ab_bench.py $<TARGET_FILE:softvs>)
set_tests_properties(AbBench.RefusesAPathThatIsNotABinary PROPERTIES LABELS bench)

# Bit-identical images for any thread count, every run, with every core kept busy: ctest -L stress.
add_test(NAME DeterminismUnderStress COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stress_determinism.sh $<TARGET_FILE:softvs> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-output/stress)
set_tests_properties(DeterminismUnderStress PROPERTIES LABELS "stress" RUN_SERIAL TRUE TIMEOUT 900)
softvs_test(bad_input_test RUNS_LONG)
add_dependencies(bad_input_test softvs)

# softvs as an installed package: installs this build into a fresh prefix and builds and runs
# examples/lighting-tests against it alone (ctest -L package). It installs what the full build made,
# so it runs after `cmake --build` (as .ci/run does), alone: the example's build takes both cores.
add_test(NAME InstalledPackageExample
         COMMAND ${PROJECT_SOURCE_DIR}/tools/test-installed-example.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_BINARY_DIR}/installed-example)
set_tests_properties(InstalledPackageExample PROPERTIES LABELS "package" TIMEOUT 600 RUN_SERIAL TRUE)
