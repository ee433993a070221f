#include "gltf_container.hpp"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <vector>

#include <nlohmann/json.hpp>

#include "input_file.hpp"
#include "json_locate.hpp"

namespace softvs::scenes {
namespace {

using nlohmann::json;

std::uint32_t le32(std::string_view b, std::size_t at) {
    std::uint32_t v = 0;
    for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(b[at + std::size_t(k)]);
    return v;
}

// What an integer property may hold. tinygltf stores indices and counts as int, offsets and lengths
// as size_t; JSON numbers are exact integers up to 2^53.
enum class Kind { index, bytes, mode };
constexpr std::int64_t kMaxIndex = 2147483647;  // INT32_MAX: what tinygltf's int holds
constexpr std::int64_t kMaxBytes = std::int64_t(1) << 53;

struct Rule {
    const char* pattern;  // JSON path, '*' for any array index or object key
    Kind kind;
};

// Every integer-valued property of glTF 2.0 that softvs or tinygltf reads.
constexpr Rule kRules[] = {
    {"scene", Kind::index},
    {"scenes/*/nodes/*", Kind::index},
    {"nodes/*/children/*", Kind::index},
    {"nodes/*/mesh", Kind::index},
    {"nodes/*/camera", Kind::index},
    {"nodes/*/skin", Kind::index},
    {"nodes/*/extensions/KHR_lights_punctual/light", Kind::index},
    {"meshes/*/primitives/*/attributes/*", Kind::index},
    {"meshes/*/primitives/*/indices", Kind::index},
    {"meshes/*/primitives/*/material", Kind::index},
    {"meshes/*/primitives/*/mode", Kind::mode},
    {"meshes/*/primitives/*/targets/*/*", Kind::index},
    {"accessors/*/bufferView", Kind::index},
    {"accessors/*/byteOffset", Kind::bytes},
    {"accessors/*/componentType", Kind::index},
    {"accessors/*/count", Kind::index},
    {"accessors/*/sparse/count", Kind::index},
    {"accessors/*/sparse/indices/bufferView", Kind::index},
    {"accessors/*/sparse/indices/byteOffset", Kind::index},  // an int in tinygltf
    {"accessors/*/sparse/indices/componentType", Kind::index},
    {"accessors/*/sparse/values/bufferView", Kind::index},
    {"accessors/*/sparse/values/byteOffset", Kind::index},
    {"bufferViews/*/buffer", Kind::index},
    {"bufferViews/*/byteOffset", Kind::bytes},
    {"bufferViews/*/byteLength", Kind::bytes},
    {"bufferViews/*/byteStride", Kind::index},
    {"bufferViews/*/target", Kind::index},
    {"buffers/*/byteLength", Kind::bytes},
    {"skins/*/inverseBindMatrices", Kind::index},
    {"skins/*/skeleton", Kind::index},
    {"skins/*/joints/*", Kind::index},
    {"animations/*/channels/*/sampler", Kind::index},
    {"animations/*/channels/*/target/node", Kind::index},
    {"animations/*/samplers/*/input", Kind::index},
    {"animations/*/samplers/*/output", Kind::index},
    {"textures/*/sampler", Kind::index},
    {"textures/*/source", Kind::index},
    {"images/*/bufferView", Kind::index},
    {"samplers/*/magFilter", Kind::index},
    {"samplers/*/minFilter", Kind::index},
    {"samplers/*/wrapS", Kind::index},
    {"samplers/*/wrapT", Kind::index},
    {"materials/*/*/index", Kind::index},  // normalTexture, occlusionTexture, emissiveTexture
    {"materials/*/*/texCoord", Kind::index},
    {"materials/*/pbrMetallicRoughness/*/index", Kind::index},
    {"materials/*/pbrMetallicRoughness/*/texCoord", Kind::index},
};

bool matches(const char* pattern, const std::vector<std::string>& path) {
    std::size_t step = 0;
    for (const char* p = pattern; *p; ++step) {
        const char* end = std::strchr(p, '/');
        const std::size_t len = end ? std::size_t(end - p) : std::strlen(p);
        if (step >= path.size()) return false;
        if (!(len == 1 && *p == '*') && path[step] != std::string_view(p, len)) return false;
        p += len + (end ? 1 : 0);
    }
    return step == path.size();
}

class RawChecker {
  public:
    RawChecker(const std::string& source) : source_(source) {}

    // Recursion is bounded: the text was checked for nesting depth before it was parsed.
    void walk(const json& j) {
        if (j.is_object()) {
            for (auto it = j.begin(); it != j.end(); ++it) {
                if (it.key() == "extras") continue;  // the application's own data
                push(it.key(), it.key());
                walk(it.value());
                pop();
            }
        } else if (j.is_array()) {
            for (std::size_t i = 0; i < j.size(); ++i) {
                std::string shown = "[";  // (built step by step: GCC 12 warns falsely on "[" + s)
                shown += std::to_string(i);
                shown += ']';
                push("*", shown);
                walk(j[i]);
                pop();
            }
        } else {
            leaf(j);
        }
    }

  private:
    void leaf(const json& j) const {
        for (const Rule& r : kRules) {
            if (!matches(r.pattern, pattern_)) continue;
            const std::int64_t hi = r.kind == Kind::bytes ? kMaxBytes : r.kind == Kind::mode ? 6 : kMaxIndex;
            // 3.0 is an integer in JSON; 1e30 is not in range (and must never be cast to one).
            bool ok = false;
            if (j.is_number_unsigned()) {
                ok = j.get<std::uint64_t>() <= std::uint64_t(hi);
            } else if (j.is_number()) {
                const double d = j.get<double>();
                ok = d >= 0 && d <= double(hi) && d == std::floor(d);
            }
            if (!ok)
                throw SceneError(source_ + ": " + path_ + ": expected an integer from 0 to " +
                                 std::to_string(hi) + (r.kind == Kind::mode ? " (a primitive mode)" : "") +
                                 ", got " + excerpt(j.dump()));
            return;
        }
    }
    void push(const std::string& pattern_step, const std::string& shown) {
        pattern_.push_back(pattern_step);
        lengths_.push_back(path_.size());
        path_ += (shown[0] == '[' || path_.empty()) ? shown : "." + shown;
    }
    void pop() {
        pattern_.pop_back();
        path_.resize(lengths_.back());
        lengths_.pop_back();
    }

    const std::string& source_;
    std::vector<std::string> pattern_;  // array indices as "*"
    std::vector<std::size_t> lengths_;
    std::string path_;  // as messages show it: meshes[0].primitives[1].mode
};

}  // namespace

GlbChunks check_glb(std::string_view glb, const std::string& source) {
    auto fail = [&](const std::string& what) -> void {
        throw SceneError(source + ": not a valid .glb file: " + what);
    };
    if (glb.size() < 20)
        fail("the file is " + std::to_string(glb.size()) + " bytes, shorter than a GLB header");
    if (glb.substr(0, 4) != "glTF") fail("the magic is not \"glTF\"");
    if (le32(glb, 4) != 2) fail("version " + std::to_string(le32(glb, 4)) + " is not 2");
    const std::uint64_t length = le32(glb, 8);
    if (length > glb.size())
        fail("the header says " + std::to_string(length) + " bytes, the file has " +
             std::to_string(glb.size()));
    std::string_view json_chunk;
    std::optional<std::uint64_t> bin_bytes;
    int chunk = 0;
    for (std::uint64_t at = 12; at < length; ++chunk) {
        if (length - at < 8)
            fail("chunk " + std::to_string(chunk) + " at byte " + std::to_string(at) +
                 " has no room for its header");
        const std::uint64_t size = le32(glb, std::size_t(at)), type = le32(glb, std::size_t(at + 4));
        if (size > length - at - 8)
            fail("chunk " + std::to_string(chunk) + " at byte " + std::to_string(at) + " is " +
                 std::to_string(size) + " bytes, past the end of the file (" +
                 std::to_string(length - at - 8) + " bytes left)");
        if (size % 4 != 0)
            fail("chunk " + std::to_string(chunk) + "'s length " + std::to_string(size) +
                 " is not a multiple of 4");
        if (chunk == 0) {
            if (type != 0x4E4F534A) fail("the first chunk is not JSON");
            json_chunk = glb.substr(std::size_t(at + 8), std::size_t(size));
        } else if (chunk == 1) {
            if (type != 0x004E4942) fail("the second chunk is not BIN");
            bin_bytes = size;
        }
        at += 8 + size;
    }
    if (chunk == 0) fail("there is no JSON chunk");
    return {glb.substr(0, std::size_t(length)), json_chunk, bin_bytes};
}

void check_gltf_json(const json& root, const std::string& source, const Limits& limits) {
    if (!root.is_object())
        throw SceneError(source + ": (top level): expected an object, got " + root.type_name());
    if (!root.contains("asset"))
        throw SceneError(source + ": asset: missing (every glTF file has an \"asset\" object)");
    if (!root["asset"].is_object())
        throw SceneError(source + ": asset: expected an object, got " + root["asset"].type_name());
    if (!root["asset"].contains("version") || !root["asset"]["version"].is_string())
        throw SceneError(source + ": asset.version: expected a string such as \"2.0\"");
    for (const char* top : {"scenes", "nodes", "meshes", "accessors", "bufferViews", "buffers", "materials",
                            "cameras", "skins", "animations", "textures", "images", "samplers"})
        if (root.contains(top) && !root[top].is_array())
            throw SceneError(source + ": " + top + ": expected an array, got " + root[top].type_name());
    if (root.contains("nodes") && root["nodes"].size() > limits.max_nodes)
        throw LimitError(source + ": nodes: " + std::to_string(root["nodes"].size()) +
                         " nodes, more than the limit of " + std::to_string(limits.max_nodes) +
                         "; raise it with --max-nodes");
    RawChecker(source).walk(root);
}

std::string decode_uri(const std::string& uri) {
    std::string out;
    for (std::size_t i = 0; i < uri.size(); ++i) {
        auto hex = [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; };
        if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) && hex(uri[i + 2])) {
            out += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
            i += 2;
        } else {
            out += uri[i];
        }
    }
    return out;
}

namespace {

// The bytes a base64 payload decodes to, or nullopt when it is not base64.
std::optional<std::uint64_t> base64_bytes(std::string_view payload) {
    if (payload.size() % 4 != 0) return std::nullopt;
    for (std::size_t i = 0; i < payload.size(); ++i) {
        const char c = payload[i];
        const bool padding = c == '=' && i + 2 >= payload.size();
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '/' || padding))
            return std::nullopt;
    }
    std::uint64_t bytes = payload.size() / 4 * 3;
    if (payload.size() >= 1 && payload.back() == '=') --bytes;
    if (payload.size() >= 2 && payload[payload.size() - 2] == '=') --bytes;
    return bytes;
}

}  // namespace

void check_gltf_buffers(const json& root, const std::string& source, const std::filesystem::path& base_dir,
                        const std::optional<std::uint64_t>& glb_bin_bytes, const Limits& limits) {
    auto fail = [&](const std::string& path, const std::string& what) -> void {
        throw SceneError(source + ": " + path + ": " + what);
    };
    if (root.contains("bufferViews"))
        for (std::size_t i = 0; i < root["bufferViews"].size(); ++i) {
            const json& v = root["bufferViews"][i];
            const std::string path = "bufferViews[" + std::to_string(i) + "]";
            if (!v.is_object()) fail(path, "expected an object");
            if (!v.contains("byteLength")) fail(path + ".byteLength", "missing (it is required)");
            if (v.contains("byteStride")) {
                const std::uint64_t stride = v["byteStride"].get<std::uint64_t>();  // an integer: checked
                if (stride < 4 || stride > 252 || stride % 4 != 0)
                    fail(path + ".byteStride",
                         std::to_string(stride) + " is not a multiple of 4 from 4 to 252");
            }
        }
    if (!root.contains("buffers")) return;
    for (std::size_t i = 0; i < root["buffers"].size(); ++i) {
        const json& b = root["buffers"][i];
        const std::string path = "buffers[" + std::to_string(i) + "]";
        if (!b.is_object()) fail(path, "expected an object");
        if (!b.contains("byteLength")) fail(path + ".byteLength", "missing (it is required)");
        const std::uint64_t length = b["byteLength"].get<std::uint64_t>();
        if (!b.contains("uri")) {
            if (!glb_bin_bytes || i != 0)
                fail(path + ".uri",
                     "missing (only the first buffer of a .glb, held by its BIN chunk, has none)");
            if (length > *glb_bin_bytes)
                fail(path + ".byteLength", std::to_string(length) +
                                               " bytes, but the .glb's BIN chunk holds " +
                                               std::to_string(*glb_bin_bytes));
            continue;
        }
        if (!b["uri"].is_string())
            fail(path + ".uri", std::string("expected a string, got ") + b["uri"].type_name());
        const std::string uri = b["uri"].get<std::string>();
        if (uri.rfind("data:", 0) == 0) {
            const std::size_t comma = uri.find(',');
            const std::string header = uri.substr(0, comma);
            if (comma == std::string::npos || (header != "data:application/octet-stream;base64" &&
                                               header != "data:application/gltf-buffer;base64"))
                fail(path + ".uri",
                     "a data URI other than base64 application/octet-stream or "
                     "application/gltf-buffer: " +
                         excerpt(header));
            const auto bytes = base64_bytes(std::string_view(uri).substr(comma + 1));
            if (!bytes) fail(path + ".uri", "the data URI is not valid base64");
            if (*bytes != length)
                fail(path + ".uri", "the data URI holds " + std::to_string(*bytes) +
                                        " bytes; byteLength says " + std::to_string(length) +
                                        " (they must agree)");
            continue;
        }
        const std::filesystem::path name = decode_uri(uri);
        const std::filesystem::path file = name.is_absolute() ? name : base_dir / name;
        struct stat st {};
        if (::stat(file.c_str(), &st) != 0)
            fail(path + ".uri", "\"" + excerpt(uri) + "\": " + describe_errno(errno) + " (" +
                                    excerpt(file.string(), 1024) + ")");
        if (!S_ISREG(st.st_mode))
            fail(path + ".uri", "\"" + excerpt(uri) + "\" is " + describe_file_type(st.st_mode) +
                                    "; softvs reads only regular files");
        if (std::uint64_t(st.st_size) > limits.max_file_bytes)
            throw LimitError(source + ": " + path + ".uri: \"" + excerpt(uri) + "\" is " +
                             format_bytes(std::uint64_t(st.st_size)) + ", more than the limit of " +
                             format_bytes(limits.max_file_bytes) + "; raise it with --max-file-size");
        if (std::uint64_t(st.st_size) != length)
            fail(path + ".uri", "\"" + excerpt(uri) + "\" has " + std::to_string(st.st_size) +
                                    " bytes; byteLength says " + std::to_string(length) +
                                    " (they must agree)");
    }
}

}  // namespace softvs::scenes
