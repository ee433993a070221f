// bench_testing — the in-process cost of one test of lighting, as a user's suite pays it: the scene
// is loaded once; each iteration renders 256x256 with a user program (tests/user_programs.hpp) and
// compares the image with its golden (softvs/testing.hpp), exactly.
//
//   BM_TestRender/threads:N   one render + comparison, with N threads (1 and 2)
//   BM_RenderOnly/threads:N   the render alone
//
// Build and run:
//   cmake --build build --target bench_testing -j2
//   build/bin/bench_testing --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <softvs/testing.hpp>

#include "../user_programs.hpp"

namespace {

using namespace softvs;

const Scene& scene() {
    static const Scene s = [] {
        Scene loaded = load_scene(std::filesystem::path(SOFTVS_SOURCE_DIR) / "scenes/lpbench_sphere.json");
        test::give_blinn_phong_globals(loaded.globals);
        loaded.objects[0].material.diffuse = {0.7, 0.45, 0.25};
        return loaded;
    }();
    return s;
}

RenderOptions options(benchmark::State& state) {
    RenderOptions o;
    o.width = o.height = 256;
    o.threads = unsigned(state.range(0));
    return o;
}

void BM_TestRender(benchmark::State& state) {
    const RenderOptions o = options(state);
    const auto golden = std::filesystem::path(SOFTVS_SOURCE_DIR) / "tests/golden/blinn_phong_256.png";
    for (auto _ : state) {
        const auto c =
            softvs::testing::compare_with_golden(render(scene(), test::BlinnPhong{}, o), golden, 0.0);
        if (!c.passed) state.SkipWithError(c.message.c_str());
    }
}
void BM_RenderOnly(benchmark::State& state) {
    const RenderOptions o = options(state);
    for (auto _ : state) benchmark::DoNotOptimize(render(scene(), test::BlinnPhong{}, o));
}
BENCHMARK(BM_TestRender)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderOnly)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
