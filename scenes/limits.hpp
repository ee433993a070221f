// limits.hpp — how much a render may ask of the machine, checked before anything is allocated.
//
// softvs reads files other people made: a 300-byte file must not be able to ask for 50 GB. Every
// allocation whose size comes from input is charged to a MemoryBudget first; a charge past the
// limit is a LimitError (bad input, exit 2) that states the estimate and the flag that raises it.
#pragma once

#include <cstdint>
#include <string>

#include "scene_error.hpp"

namespace softvs::scenes {

struct Limits {
    std::uint64_t max_memory = std::uint64_t(4) << 30;        // --max-memory: loading + one render
    std::uint64_t max_file_bytes = std::uint64_t(256) << 20;  // --max-file-size: any one input file
    std::uint64_t max_nodes = 1 << 16;                        // --max-nodes: glTF nodes in one file
    std::uint64_t max_objects = 1 << 16;                      // --max-objects: objects drawn in all
    int max_json_depth = 64;  // nesting of arrays and objects (no scene or glTF file needs 10)
};

// A limit was exceeded: the message says the estimate, the limit and the flag that raises it.
struct LimitError : SceneError {
    using SceneError::SceneError;
};

// "1.5 GiB", "512 MiB", "37 KiB", "12 B".
std::string format_bytes(std::uint64_t bytes);
// "8G", "512M", "100k", "4096" (binary multiples); false when not a size.
bool parse_bytes(const std::string& text, std::uint64_t& bytes);

// The bytes that input asks for, added up as they are asked for, against Limits::max_memory.
class MemoryBudget {
  public:
    explicit MemoryBudget(std::uint64_t limit) : limit_(limit) {}
    // Adds `bytes` for `what` (where it comes from: "scene.json: objects[3].mesh"); throws LimitError
    // when the total passes the limit. Saturates instead of wrapping.
    void charge(std::uint64_t bytes, const std::string& what);
    std::uint64_t used() const { return used_; }
    std::uint64_t limit() const { return limit_; }

  private:
    std::uint64_t limit_, used_ = 0;
};

// Multiplies for an estimate without wrapping: saturates at UINT64_MAX.
std::uint64_t saturating_mul(std::uint64_t a, std::uint64_t b);
std::uint64_t saturating_add(std::uint64_t a, std::uint64_t b);

}  // namespace softvs::scenes
