# Google Benchmark microbenchmarks of the pipeline, stage by stage (not part of ctest; see the header
# of bench_stages.cpp for what each measures and how to run them).
add_executable(bench_stages bench_stages.cpp)
target_link_libraries(bench_stages PRIVATE softvs_scenes benchmark::benchmark)
