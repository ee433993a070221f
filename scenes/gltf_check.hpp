// gltf_check.hpp — how the glTF reader reports: every check names the file and the JSON path of what is
// wrong, and every allocation sized by the file is charged to the memory budget first, under its path.
#pragma once

#include <cstdint>
#include <string>

#include "limits.hpp"
#include "scene_error.hpp"

namespace softvs::scenes {

class Checker {
  public:
    Checker(std::string file, MemoryBudget& budget) : file_(std::move(file)), budget_(budget) {}
    [[noreturn]] void fail(const std::string& path, const std::string& what) const {
        throw SceneError(file_ + ": " + path + ": " + what);
    }
    void charge(std::uint64_t bytes, const std::string& path) const {
        budget_.charge(bytes, file_ + ": " + path);
    }
    const std::string& file() const { return file_; }
    std::uint64_t remaining() const {
        return budget_.limit() > budget_.used() ? budget_.limit() - budget_.used() : 0;
    }

  private:
    std::string file_;
    MemoryBudget& budget_;
};

inline std::string at(const char* array, std::size_t i) {
    return std::string(array) + "[" + std::to_string(i) + "]";
}

}  // namespace softvs::scenes
