// bench_command.hpp — `softvs bench`: lpbench's workloads (../shared/anchors/llvmpipe) rendered by
// softvs from the shipped scenes, one lpbench-format CSV line per workload and thread count.
//
// A frame is what `softvs render --frames N --stats` times: clear + all draws + finish, on
// steady_clock (scenes::render_scene). As lpbench does, 2 untimed warm-up frames come first.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "scenes/limits.hpp"

namespace softvs::bench {

struct Workload {
    const char* id;       // "a"
    const char* scene;    // a file in the scenes folder
    int width, height;    // the size it is rendered at
    const char* mesh;     // lpbench's name for it (its CSV column `mesh`)
    const char* lpbench;  // the lpbench arguments that render the same frame
};

// The workloads, in the order `all` runs them.
const std::vector<Workload>& workloads();
// The workload with this id, or nullptr.
const Workload* find_workload(const std::string& id);
// "a, b, c, d, e, s" for messages.
std::string workload_ids();

struct Args {
    std::vector<std::string> workloads;    // ids, or "all"; empty: all
    std::vector<std::string> scene_files;  // more workloads, from any scene file
    std::vector<unsigned> threads;         // each is a run; empty: all cores
    int frames = 10;                       // timed, after 2 warm-up frames
    int width = 0, height = 0;             // > 0: every workload at this size
    bool header = false;
    std::string scenes_dir;  // empty: the shipped scenes (installed, or the source tree)
};

// The median, min and max of the frames after the first `warmup`.
struct FrameTimes {
    double median = 0, min = 0, max = 0;
    std::size_t count = 0;
};
FrameTimes summarize(const std::vector<double>& frame_ms, std::size_t warmup);

// The folder the shipped scenes are read from: share/softvs/scenes beside an installed binary's
// bin/, else the source tree's scenes/.
std::filesystem::path default_scenes_dir();

// Runs every workload x thread count: CSV lines to `out`, peak RSS per workload to `err`. Throws
// std::invalid_argument for an unknown workload id, SceneError for a scene that does not load.
void run(const Args& args, const scenes::Limits& limits, std::ostream& out, std::ostream& err);

}  // namespace softvs::bench
