// fuzz_util.hpp — what the fuzz targets share: the source tree, and a private scratch directory.
#pragma once

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#include "scenes/limits.hpp"

namespace softvs::fuzz {

inline std::filesystem::path source_dir() { return SOFTVS_SOURCE_DIR; }

// The default limits but a smaller memory budget: what the budget admits then stays well inside
// libFuzzer's -rss_limit_mb under ASan, so an out-of-memory report points at an allocation that was
// never charged to the budget, not one the budget allowed.
inline scenes::Limits limits() {
    scenes::Limits l;
    l.max_memory = std::uint64_t(512) << 20;
    return l;
}

// A directory of this process's own, softvs-fuzz-WHAT-PID, under /dev/shm when there is one:
// targets that write their input to a file every run stay off the disk. libFuzzer often leaves by
// _Exit (time limits, crashes, -fork jobs), which skips atexit, so each start also removes the
// directories of processes that no longer exist.
inline std::filesystem::path make_temp_dir(const std::string& what) {
    std::error_code ec;
    const std::filesystem::path root = std::filesystem::is_directory("/dev/shm", ec)
                                           ? std::filesystem::path("/dev/shm")
                                           : std::filesystem::temp_directory_path();
    const std::string prefix = "softvs-fuzz-";
    for (const auto& e : std::filesystem::directory_iterator(root, ec)) {
        const std::string name = e.path().filename().string();
        const std::size_t dash = name.rfind('-');
        if (name.rfind(prefix, 0) != 0 || dash == std::string::npos) continue;
        char* end = nullptr;
        const long pid = std::strtol(name.c_str() + dash + 1, &end, 10);
        if (*end == 0 && pid > 0 && kill(pid_t(pid), 0) != 0 && errno == ESRCH)
            std::filesystem::remove_all(e.path(), ec);
    }
    static std::filesystem::path made;  // for the atexit handler; one per process
    made = root / (prefix + what + "-" + std::to_string(getpid()));
    std::filesystem::remove_all(made, ec);
    if (!std::filesystem::create_directory(made, ec))
        throw std::runtime_error("cannot create " + made.string() + ": " + ec.message());
    std::atexit([] {
        std::error_code ignored;
        std::filesystem::remove_all(made, ignored);
    });
    return made;
}

}  // namespace softvs::fuzz
