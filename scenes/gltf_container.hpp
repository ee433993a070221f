// gltf_container.hpp — the checks that run on a glTF file before tinygltf parses it.
//
// tinygltf narrows every integer to int (2^32 + 1 becomes 1), keeps a sparse byteOffset signed (a
// negative one reads before its buffer view) and checks a .glb's BIN chunk without its header (a
// chunk may run 8 bytes past the file). So the raw JSON is read first, and every index, offset,
// length and count in it must be an integer in the range tinygltf can hold; and the .glb container
// is checked chunk by chunk.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "limits.hpp"

namespace softvs::scenes {

struct GlbChunks {
    std::string_view file;  // the bytes the header's length covers (anything after is ignored)
    std::string_view json;  // the JSON chunk's text
    std::optional<std::uint64_t> bin_bytes;  // the BIN chunk's length, if there is one
};
// Checks a .glb file's header and that every chunk, header included, lies inside the file; throws
// SceneError naming `source` and the byte offset.
GlbChunks check_glb(std::string_view glb, const std::string& source);

// Checks the raw glTF JSON: an object with an "asset" object; every integer property of the core
// spec (and of KHR_lights_punctual) at its place, a non-negative integer in range; primitive modes
// 0 to 6; at most `limits.max_nodes` nodes. Throws SceneError with the JSON path.
void check_gltf_json(const nlohmann::json& root, const std::string& source, const Limits& limits);

// Checks what the buffers and buffer views of the raw JSON claim before tinygltf loads them, so that
// every message has its JSON path: each buffer has a uri (but a .glb's first, which the BIN chunk
// holds, at least byteLength bytes); a data URI is base64 of exactly byteLength bytes (tinygltf's
// rule); an external file (relative to `base_dir`, or absolute) exists, is a regular file within the
// size limit and has exactly byteLength bytes; a byteStride is a multiple of 4 from 4 to 252.
void check_gltf_buffers(const nlohmann::json& root, const std::string& source,
                        const std::filesystem::path& base_dir,
                        const std::optional<std::uint64_t>& glb_bin_bytes, const Limits& limits);

// A URI's file name: %XX escapes decoded, as tinygltf decodes them.
std::string decode_uri(const std::string& uri);

}  // namespace softvs::scenes
