# Google Benchmark microbenchmarks of the pipeline, stage by stage (not part of ctest; see the header
# of bench_stages.cpp for what each measures and how to run them).
add_executable(bench_stages bench_stages.cpp)
target_link_libraries(bench_stages PRIVATE softvs_scenes benchmark::benchmark)

# The in-process cost of one test render (the library's use in a user's test suite).
add_executable(bench_testing bench_testing.cpp)
target_link_libraries(bench_testing PRIVATE softvs_testing benchmark::benchmark)
target_compile_definitions(bench_testing PRIVATE SOFTVS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
