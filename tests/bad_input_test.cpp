// bad_input_test — the bad-input corpus, generated when the test runs: every case writes its inputs
// into a fresh directory, runs the real binary there, and checks how it fails: the exit code, a message
// on stderr that names the file (and the key or JSON path), nothing on stdout, and a directory left
// exactly as it was (no output created, an existing output untouched, no temporary `.softvs-*`).
// The cases that reach the outputs (and a few of each other kind) run a second time with every output
// pre-created as "precious". The big inputs (100,000-deep nesting, a 100 KB data URI, 70,000 nodes)
// exist only here, generated. SOFTVS_SHOW_STDERR=1 prints what softvs said in every case.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "test_util.hpp"

namespace softvs::test {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Running softvs

void write(const fs::path& p, const std::string& bytes) {
    std::ofstream f(p, std::ios::binary);
    f << bytes;
    if (!f) throw std::runtime_error("cannot write " + p.string());
}

// Runs `softvs ARGS` with `dir` as the working directory; ARGS that wrap the binary themselves (a
// shorter timeout, a ulimit) name it SOFTVS. stdout and stderr go to files beside `dir`, not in it: the
// directory is compared before and after. The timeout turns a hang into a failure (exit 124, which
// softvs never uses) instead of a stuck test.
CliRun softvs_in(const fs::path& dir, std::string args) {
    const std::string base = dir.string();
    if (const std::size_t at = args.find("SOFTVS"); at != std::string::npos)
        args.replace(at, 6, SOFTVS_BINARY);
    else
        args = "timeout -k 5 60 " + std::string(SOFTVS_BINARY) + " " + args;
    return run_captured("cd '" + base + "' && " + args, base);
}

// What a directory holds, recursively: type and content of each entry. Links are not followed (the
// cases make symlink loops), FIFOs not opened.
void snapshot(const fs::path& dir, const std::string& prefix, std::map<std::string, std::string>& entries) {
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
        const std::string name = prefix + e.path().filename().string();
        const fs::file_status st = fs::symlink_status(e.path());
        if (fs::is_symlink(st)) {
            entries[name] = "symlink -> " + fs::read_symlink(e.path()).string();
        } else if (fs::is_regular_file(st)) {
            entries[name] = "file " + slurp(e.path());
        } else if (fs::is_directory(st)) {
            entries[name] = "directory";
            snapshot(e.path(), name + "/", entries);
        } else {
            entries[name] = "special";
        }
    }
}
std::map<std::string, std::string> snapshot(const fs::path& dir) {
    std::map<std::string, std::string> entries;
    snapshot(dir, "", entries);
    return entries;
}

// The paths after -o/--output and --depth-out: the files a run would write.
std::vector<std::string> output_args(const std::string& args) {
    std::istringstream in(args);
    std::vector<std::string> outs;
    for (std::string word, prev; in >> word; prev = word)
        if (prev == "-o" || prev == "--output" || prev == "--depth-out")
            outs.push_back(word.back() == '\'' ? word.substr(0, word.size() - 1) : word);
    return outs;
}

// ---------------------------------------------------------------------------------------------
// Generated inputs

// "@slot@" in a template is replaced by the value given, or else by its default. A value for a slot
// the template does not have is a mistake in the table, not a silently unchanged file.
using Slots = std::map<std::string, std::string>;
std::string fill(std::string text, const Slots& defaults, const Slots& given) {
    for (const auto& [slot, value] : given)
        if (!defaults.count(slot)) throw std::logic_error("no slot " + slot);
    for (const auto& [slot, fallback] : defaults) {
        const std::string key = "@" + slot + "@";
        const auto it = given.find(slot);
        const std::string& value = it == given.end() ? fallback : it->second;
        for (std::size_t at; (at = text.find(key)) != std::string::npos;) text.replace(at, key.size(), value);
    }
    return text;
}

// `text` with its one `from` replaced by `to`; a `from` that is not there is a mistake in the table.
std::string replace_once(std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    if (at == std::string::npos || text.find(from, at + 1) != std::string::npos)
        throw std::logic_error("not exactly once: " + from);
    return text.replace(at, from.size(), to);
}

std::string base64(const std::string& bytes) {
    static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        std::uint32_t v = std::uint32_t(static_cast<unsigned char>(bytes[i])) << 16;
        if (i + 1 < bytes.size()) v |= std::uint32_t(static_cast<unsigned char>(bytes[i + 1])) << 8;
        if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
        out += kAlphabet[(v >> 18) & 63];
        out += kAlphabet[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? kAlphabet[v & 63] : '=';
    }
    return out;
}

template <class T>
void append(std::string& s, T v) {
    s.append(reinterpret_cast<const char*>(&v), sizeof v);  // little-endian, as glTF is (x86, arm)
}

// 80 bytes: positions of a unit triangle (0..36), its +Z normals (36..72), u16 indices 0 1 2 (72..78).
std::string triangle_bin() {
    std::string b;
    for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) append(b, f);
    for (int i = 0; i < 3; ++i) append(b, 0.f), append(b, 0.f), append(b, 1.f);
    for (int i : {0, 1, 2, 0}) append(b, std::uint16_t(i));
    return b;
}
std::string triangle_uri() { return "data:application/octet-stream;base64," + base64(triangle_bin()); }

// A valid one-triangle glTF (two nodes drawing it, a camera and a material) with slots for what the
// cases break. Unbroken it renders (BadInputTemplates checks that), so each case breaks one thing.
std::string gltf(const Slots& given = {}) {
    static const char* const kTemplate = R"({
 "asset": {"version": "2.0"@asset_extra@},
 "scene": 0,
 "scenes": [{"nodes": [@scene_node@]}],
 "nodes": [
  {"name": "root", "mesh": @node_mesh@, "children": [@child@]@node_extra@},
  {"name": "child", "mesh": 0, "camera": @camera@, "translation": [2, 0, 0]}
 ],
 "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}],
 "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 0.5, 0.2, 1]}}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": @position@, "NORMAL": 1}, "indices": @indices@,
                             "material": @material@, "mode": @mode@}]}],
 "accessors": [
  {"bufferView": @pos_view@, "byteOffset": @pos_offset@, "componentType": @pos_type@, "count": @pos_count@,
   "type": "VEC3", "min": @pos_min@, "max": [1, 1, 0]@pos_extra@},
  {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
  {"bufferView": 2, "componentType": 5123, "count": 3, "type": "SCALAR"}
 ],
 "bufferViews": [
  {"buffer": @buffer@, "byteOffset": @view_offset@, "byteLength": @view_length@@view_extra@},
  {"buffer": 0, "byteOffset": 36, "byteLength": 36},
  {"buffer": 0, "byteOffset": 72, "byteLength": 6}
 ],
 "buffers": [{"byteLength": @buffer_length@@uri@}]@top_extra@
}
)";
    static const Slots kDefaults = {
        {"asset_extra", ""},      {"scene_node", "0"},
        {"node_mesh", "0"},       {"child", "1"},
        {"node_extra", ""},       {"camera", "0"},
        {"position", "0"},        {"indices", "2"},
        {"material", "0"},        {"mode", "4"},
        {"pos_view", "0"},        {"pos_offset", "0"},
        {"pos_type", "5126"},     {"pos_count", "3"},
        {"pos_min", "[0, 0, 0]"}, {"pos_extra", ""},
        {"buffer", "0"},          {"view_offset", "0"},
        {"view_length", "36"},    {"view_extra", ""},
        {"buffer_length", "80"},  {"uri", ", \"uri\": \"" + triangle_uri() + "\""},
        {"top_extra", ""}};
    return fill(kTemplate, kDefaults, given);
}

// A GLB: header, JSON chunk (padded with spaces), BIN chunk (padded with zeros).
std::string glb(std::string json, std::string bin) {
    while (json.size() % 4) json += ' ';
    while (bin.size() % 4) bin += '\0';
    std::string g = "glTF";
    append(g, std::uint32_t(2));
    append(g, std::uint32_t(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size())));
    append(g, std::uint32_t(json.size()));
    append(g, std::uint32_t(0x4E4F534A));  // "JSON"
    g += json;
    if (!bin.empty()) {
        append(g, std::uint32_t(bin.size()));
        append(g, std::uint32_t(0x004E4942));  // "BIN\0"
        g += bin;
    }
    return g;
}
std::string triangle_glb() { return glb(gltf({{"uri", ""}}), triangle_bin()); }
constexpr std::size_t kGlbJsonLengthAt = 12;
// Where the BIN chunk's header starts in triangle_glb().
std::size_t glb_bin_chunk_at(const std::string& g) {
    std::uint32_t json_length;
    std::memcpy(&json_length, g.data() + kGlbJsonLengthAt, 4);
    return 20 + json_length;
}
std::string patch_u32(std::string g, std::size_t at, std::uint32_t v) {
    std::memcpy(g.data() + at, &v, 4);
    return g;
}

// A scene of one object; `object` is the rest of the object after its opening brace.
std::string scene(const std::string& object = R"("mesh": {"type": "cube"})") {
    return "{\n \"objects\": [{" + object + "}]\n}\n";
}

std::string repeat(const std::string& s, std::size_t n) {
    std::string r;
    r.reserve(s.size() * n);
    for (std::size_t i = 0; i < n; ++i) r += s;
    return r;
}
// `n` nested arrays or objects: [[[...]]] or {"a":{"a":...1}}.
std::string nested_arrays(std::size_t n) { return repeat("[", n) + repeat("]", n); }
std::string nested_objects(std::size_t n) { return repeat("{\"a\": ", n) + "1" + repeat("}", n); }

// Where the nesting error points: the opening bracket of level 65, in a one-line text that starts
// with `prefix` (`prefix_depth` levels deep) and continues with units of `unit_length` characters.
std::string level_65_column(const std::string& prefix, int prefix_depth, std::size_t unit_length) {
    return "1:" + std::to_string(prefix.size() + std::size_t(64 - prefix_depth) * unit_length + 1);
}

// ---------------------------------------------------------------------------------------------
// The table

using Setup = std::function<void(const fs::path&)>;

struct Case {
    std::string name;
    Setup setup;       // writes the inputs into the (empty) case directory
    std::string args;  // after the binary, run in the case directory
    int exit_code;
    std::vector<std::string> expect;  // substrings of stderr
    // Run a second time with every output pre-created as "precious": for the cases that reach the
    // outputs, and a few of each kind that fail before (where the file must not be touched either).
    bool existing_output_variant = false;
};

// Setups
using Files = std::vector<std::pair<std::string, std::string>>;
Setup files(Files list) {
    return [list = std::move(list)](const fs::path& dir) {
        for (const auto& [name, bytes] : list) write(dir / name, bytes);
    };
}
Setup one(const std::string& name, const std::string& bytes) { return files({{name, bytes}}); }
Setup both(Setup a, Setup b) {
    return [a, b](const fs::path& dir) { a(dir), b(dir); };
}
Setup fifo(const std::string& name) {
    return [name](const fs::path& dir) {
        if (::mkfifo((dir / name).c_str(), 0644) != 0) throw std::runtime_error("mkfifo failed");
    };
}
Setup symlink(const std::string& target, const std::string& name) {
    return [target, name](const fs::path& dir) { fs::create_symlink(target, dir / name); };
}
Setup directory(const std::string& name) {
    return [name](const fs::path& dir) { fs::create_directory(dir / name); };
}
const Setup kCube = one("scene.json", scene());
// A normal scene: the shipped lpbench sphere, 1.3 KB, 640x480.
const Setup kNormal = [](const fs::path& dir) {
    fs::copy_file(source_dir() / "scenes/lpbench_sphere.json", dir / "scene.json");
};

// One row per bad value of one glTF integer property: `slot` gets each value, the message names `path`.
void add_gltf_integer_cases(std::vector<Case>& cases, const std::string& what, const std::string& slot,
                            const std::string& path) {
    const std::pair<const char*, const char*> values[] = {
        {"TwoPow32", "4294967296"},  // 2^32: index 0 once cut to 32 bits
        {"TwoPow32Plus1", "4294967297"},
        {"TwoPow31", "2147483648"},  // INT_MIN once cut to int
        {"MinusOne", "-1"},
        {"OnePointFive", "1.5"},
        {"String", "\"3\""},
    };
    for (const auto& [label, value] : values) {
        if (std::string(label) == "TwoPow32Plus1" && slot != "scene_node" && slot != "child" &&
            slot != "position")
            continue;  // 2^32 + 1 aliases a valid index only where there is an index 1
        cases.push_back(
            {"Gltf" + what + label,
             one("m.gltf", gltf({{slot, value}})),
             "render m.gltf -o out.png",
             2,
             {"m.gltf: " + path + ": expected an integer from 0 to 2147483647, got " + std::string(value)}});
    }
}

std::vector<Case> make_cases() {
    std::vector<Case> c;
    auto add = [&](std::string name, Setup setup, std::string args, int exit_code,
                   std::vector<std::string> expect) {
        c.push_back({std::move(name), std::move(setup), std::move(args), exit_code, std::move(expect)});
    };
    // Marks the last row added for the second run with the outputs pre-created.
    auto and_with_existing_output = [&] { c.back().existing_output_variant = true; };
    const std::string render = "render m.gltf -o out.png";

    // --- Deep nesting: refused before parsing, at the bracket that opens level 65 ----------------
    const std::string nest = "the JSON nests deeper than 64 levels";
    {
        const std::string p1 = "{\"objects\": ";
        add("SceneArrays100000Deep", one("s.json", p1 + nested_arrays(100000) + "}"),
            "render s.json -o out.png", 2, {"s.json:" + level_65_column(p1, 1, 1) + ": " + nest});
        and_with_existing_output();
        add("SceneArrays10000Deep", one("s.json", p1 + nested_arrays(10000) + "}"),
            "render s.json -o out.png", 2, {"s.json:" + level_65_column(p1, 1, 1) + ": " + nest});
        const std::string p2 = R"({"objects": [{"mesh": {"type": "cube"}, "name": )";
        add("SceneObjects100000Deep", one("s.json", p2 + nested_objects(100000) + "}]}"),
            "render s.json -o out.png", 2, {"s.json:" + level_65_column(p2, 3, 6) + ": " + nest});
        add("SceneObjects10000Deep", one("s.json", p2 + nested_objects(10000) + "}]}"),
            "render s.json -o out.png", 2, {"s.json:" + level_65_column(p2, 3, 6) + ": " + nest});
        const std::string p3 = "{\"comment\": ";
        add("SceneCommentArrays100000DeepInInfo",
            one("s.json", p3 + nested_arrays(100000) + R"(, "objects": [{"mesh": {"type": "cube"}}]})"),
            "info s.json", 2, {"s.json:" + level_65_column(p3, 1, 1) + ": " + nest});
        // A glTF with `value` in one of its slots; the error points into the value's first line.
        auto gltf_deep = [&](const std::string& name, const std::string& slot, const std::string& value) {
            const std::string text = gltf({{slot, value}});
            const std::size_t at = text.find(value) + value.find_first_of("[{");
            const std::size_t line_start = text.rfind('\n', at) + 1;
            const long line = std::count(text.begin(), text.begin() + std::ptrdiff_t(at), '\n') + 1;
            int depth = 0;  // levels open before the nesting starts
            for (std::size_t i = 0; i < at; ++i)
                depth += (text[i] == '{' || text[i] == '[') - (text[i] == '}' || text[i] == ']');
            const std::size_t unit = text[at] == '[' ? 1 : 6;
            const std::string where = std::to_string(line) + ":" +
                                      std::to_string(at - line_start + std::size_t(64 - depth) * unit + 1);
            add(name, one("m.gltf", text), render, 2, {"m.gltf:" + where + ": " + nest});
        };
        gltf_deep("GltfNodeExtrasArrays100000Deep", "node_extra", ", \"extras\": " + nested_arrays(100000));
        and_with_existing_output();
        gltf_deep("GltfNodeExtrasObjects100000Deep", "node_extra", ", \"extras\": " + nested_objects(100000));
        gltf_deep("GltfAssetExtrasArrays10000Deep", "asset_extra", ", \"extras\": " + nested_arrays(10000));
        gltf_deep("GltfAssetExtrasObjects10000Deep", "asset_extra", ", \"extras\": " + nested_objects(10000));
        gltf_deep("GltfExtensionsArrays100000Deep", "top_extra",
                  ", \"extensions\": " + nested_arrays(100000));
        gltf_deep("GltfAccessorMinArrays10000Deep", "pos_min", nested_arrays(10000));
        add("GlbJsonArrays100000Deep",
            one("m.glb", glb(gltf({{"uri", ""}, {"node_extra", ", \"extras\": " + nested_arrays(100000)}}),
                             triangle_bin())),
            "render m.glb -o out.png", 2, {"m.glb: at byte ", nest});  // a binary file: no line
        add("GltfInSceneArrays100000Deep",
            files({{"s.json", scene(R"("gltf": "m.gltf")")},
                   {"m.gltf", gltf({{"node_extra", ", \"extras\": " + nested_arrays(100000)}})}}),
            "render s.json -o out.png", 2, {"m.gltf:6:", nest});
    }

    // --- glTF integers out of range or aliased: checked on the raw JSON, before tinygltf narrows ---
    add_gltf_integer_cases(c, "NodeMesh", "node_mesh", "nodes[0].mesh");
    and_with_existing_output();
    add_gltf_integer_cases(c, "SceneNode", "scene_node", "scenes[0].nodes[0]");
    add_gltf_integer_cases(c, "NodeChild", "child", "nodes[0].children[0]");
    add_gltf_integer_cases(c, "Position", "position", "meshes[0].primitives[0].attributes.POSITION");
    add_gltf_integer_cases(c, "Indices", "indices", "meshes[0].primitives[0].indices");
    add_gltf_integer_cases(c, "Material", "material", "meshes[0].primitives[0].material");
    add_gltf_integer_cases(c, "Camera", "camera", "nodes[1].camera");
    add_gltf_integer_cases(c, "BufferView", "pos_view", "accessors[0].bufferView");
    add_gltf_integer_cases(c, "Buffer", "buffer", "bufferViews[0].buffer");
    for (const auto& [label, value] :
         {std::pair{"MinusThree", "-3"}, {"Seven", "7"}, {"TwoPow32Plus4", "4294967300"}})
        add(std::string("GltfMode") + label, one("m.gltf", gltf({{"mode", value}})), render, 2,
            {"m.gltf: meshes[0].primitives[0].mode: expected an integer from 0 to 6 (a primitive mode), "
             "got " +
             std::string(value)});
    add("GltfComponentTypeUnknown", one("m.gltf", gltf({{"pos_type", "5127"}})), render, 2,
        {"m.gltf: accessors[0].componentType"});
    add("GltfComponentTypeTwoPow32PlusFloat", one("m.gltf", gltf({{"pos_type", "4294972422"}})), render, 2,
        {"m.gltf: accessors[0].componentType: expected an integer from 0 to 2147483647, got 4294972422"});
    add("GltfComponentTypeString", one("m.gltf", gltf({{"pos_type", "\"5126\""}})), render, 2,
        {"m.gltf: accessors[0].componentType: expected an integer from 0 to 2147483647, got \"5126\""});
    add("GltfComponentTypeNegative", one("m.gltf", gltf({{"pos_type", "-5126"}})), render, 2,
        {"m.gltf: accessors[0].componentType: expected an integer from 0 to 2147483647, got -5126"});

    // Sparse accessors: one position replaced, its index from view 2, its value from view 0.
    auto sparse = [](const std::string& count, const std::string& index_offset,
                     const std::string& value_offset) {
        return gltf({{"pos_extra",
                      ", \"sparse\": {\"count\": " + count +
                          ", \"indices\": {\"bufferView\": 2, \"byteOffset\": " + index_offset +
                          ", \"componentType\": 5123}, \"values\": {\"bufferView\": 0, \"byteOffset\": " +
                          value_offset + "}}"}});
    };
    const std::string sparse_at = "m.gltf: accessors[0].sparse.";
    add("GltfSparseIndicesByteOffsetMinus8", one("m.gltf", sparse("1", "-8", "0")), render, 2,
        {sparse_at + "indices.byteOffset: expected an integer from 0 to 2147483647, got -8"});
    add("GltfSparseIndicesByteOffsetMinusTwoPow31", one("m.gltf", sparse("1", "-2147483648", "0")), render, 2,
        {sparse_at + "indices.byteOffset: expected an integer from 0 to 2147483647, got -2147483648"});
    add("GltfSparseValuesByteOffsetMinus8", one("m.gltf", sparse("1", "0", "-8")), render, 2,
        {sparse_at + "values.byteOffset: expected an integer from 0 to 2147483647, got -8"});
    add("GltfSparseValuesByteOffsetMinusTwoPow31", one("m.gltf", sparse("1", "0", "-2147483648")), render, 2,
        {sparse_at + "values.byteOffset: expected an integer from 0 to 2147483647, got -2147483648"});
    add("GltfSparseCountPastAccessorCount", one("m.gltf", sparse("4", "0", "0")), render, 2,
        {sparse_at + "count"});
    add("GltfSparseIndicesPastTheirView", one("m.gltf", sparse("1", "6", "0")), render, 2,
        {sparse_at + "indices"});
    add("GltfSparseValuesPastTheirView", one("m.gltf", sparse("1", "0", "28")), render, 2,
        {sparse_at + "values"});

    // Byte ranges: JSON allows integers to 2^53; past that, or negative, is refused as a value.
    const std::string bytes_range = "expected an integer from 0 to 9007199254740992, got ";
    add("GltfViewOffsetPastBuffer", one("m.gltf", gltf({{"view_offset", "48"}})), render, 2,
        {"m.gltf: bufferViews[0].byteLength: bytes 48..84 run past the end of buffers[0]"});
    add("GltfViewOffsetNegative", one("m.gltf", gltf({{"view_offset", "-4"}})), render, 2,
        {"m.gltf: bufferViews[0].byteOffset: " + bytes_range + "-4"});
    add("GltfViewOffsetTwoPow60", one("m.gltf", gltf({{"view_offset", "1152921504606846976"}})), render, 2,
        {"m.gltf: bufferViews[0].byteOffset: " + bytes_range + "1152921504606846976"});
    add("GltfViewLengthNegative", one("m.gltf", gltf({{"view_length", "-36"}})), render, 2,
        {"m.gltf: bufferViews[0].byteLength: " + bytes_range + "-36"});
    add("GltfViewLengthTwoPow60", one("m.gltf", gltf({{"view_length", "1152921504606846976"}})), render, 2,
        {"m.gltf: bufferViews[0].byteLength: " + bytes_range + "1152921504606846976"});
    add("GltfViewLengthTwoPow53", one("m.gltf", gltf({{"view_length", "9007199254740992"}})), render, 2,
        {"m.gltf: bufferViews[0].byteLength: bytes 0..9007199254740992 run past the end of buffers[0]"});
    add("GltfViewOffsetAndLengthTwoPow53",
        one("m.gltf", gltf({{"view_offset", "9007199254740992"}, {"view_length", "9007199254740992"}})),
        render, 2,
        {"m.gltf: bufferViews[0].byteLength: bytes 9007199254740992..18014398509481984 run past the end"});
    add("GltfBufferLengthTwoPow60", one("m.gltf", gltf({{"buffer_length", "1152921504606846976"}})), render,
        2, {"m.gltf: buffers[0].byteLength: " + bytes_range + "1152921504606846976"});
    add("GltfBufferLengthPastItsData", one("m.gltf", gltf({{"buffer_length", "84"}})), render, 2,
        {"m.gltf: ", "buffers[0]"});
    add("GltfBufferWithoutUri", one("m.gltf", gltf({{"uri", ""}})), render, 2, {"m.gltf: ", "buffers[0]"});
    add("GltfAccessorOffsetPastView", one("m.gltf", gltf({{"pos_offset", "4"}})), render, 2,
        {"m.gltf: accessors[0]", "bufferViews[0]"});
    add("GltfAccessorOffsetNegative", one("m.gltf", gltf({{"pos_offset", "-12"}})), render, 2,
        {"m.gltf: accessors[0].byteOffset: " + bytes_range + "-12"});
    add("GltfAccessorOffsetTwoPow60", one("m.gltf", gltf({{"pos_offset", "1152921504606846976"}})), render, 2,
        {"m.gltf: accessors[0].byteOffset: " + bytes_range + "1152921504606846976"});

    // byteStride: glTF allows 4..252 in multiples of 4 (tests/bad_input has 8 and 14).
    for (const char* stride : {"1", "2", "3", "18", "253", "256"})
        add(std::string("GltfByteStride") + stride,
            one("m.gltf", gltf({{"view_extra", std::string(", \"byteStride\": ") + stride}})), render, 2,
            {"m.gltf: ", "bufferViews[0].byteStride", stride});

    // Counts.
    add("GltfAccessorCountZero", one("m.gltf", gltf({{"pos_count", "0"}})), render, 2,
        {"m.gltf: accessors[0].count"});
    // Without a bufferView an accessor is all zeros: its count alone says how much memory it takes.
    add("GltfAccessorCountTwoPow31Minus1WithoutView",
        one("m.gltf",
            replace_once(gltf({{"pos_count", "2147483647"}}), R"("bufferView": 0, "byteOffset": 0, )", "")),
        render, 2, {"m.gltf: accessors[0]", "raise it with --max-memory"});
    add("GltfAccessorCountPastView", one("m.gltf", gltf({{"pos_count", "4"}})), render, 2,
        {"m.gltf: accessors[0].count: 4 elements"});
    add("GltfAccessorCountTwoPow31Minus1PastView", one("m.gltf", gltf({{"pos_count", "2147483647"}})), render,
        2, {"m.gltf: accessors[0].count: 2147483647 elements"});

    // --- .glb containers --------------------------------------------------------------------------
    {
        const std::string good = triangle_glb();
        const std::size_t bin_at = glb_bin_chunk_at(good);
        const std::uint32_t json_length = std::uint32_t(bin_at - 20);
        auto glb_case = [&](const std::string& name, const std::string& bytes, const std::string& expect) {
            add(name, one("m.glb", bytes), "render m.glb -o out.png", 2,
                {"m.glb: not a valid .glb file: " + expect});
        };
        glb_case("GlbBadMagic", "glTf" + good.substr(4), "the magic is not \"glTF\"");
        and_with_existing_output();
        glb_case("GlbVersion1", patch_u32(good, 4, 1), "version 1 is not 2");
        glb_case("GlbHeaderLengthPastFile", patch_u32(good, 8, std::uint32_t(good.size() + 4)),
                 "the header says " + std::to_string(good.size() + 4) + " bytes, the file has " +
                     std::to_string(good.size()));
        glb_case("GlbJsonChunkPastEnd", patch_u32(good, kGlbJsonLengthAt, std::uint32_t(good.size())),
                 "chunk 0 at byte 12 is " + std::to_string(good.size()) +
                     " bytes, past the end of the file (" + std::to_string(good.size() - 20) +
                     " bytes left)");
        for (std::uint32_t k = 1; k <= 8; ++k)
            glb_case("GlbBinChunkPastEndBy" + std::to_string(k), patch_u32(good, bin_at, 80 + k),
                     "chunk 1 at byte " + std::to_string(bin_at) + " is " + std::to_string(80 + k) +
                         " bytes, past the end of the file (80 bytes left)");
        // 4 bytes shorter: the BIN chunk's header then starts inside the JSON.
        glb_case("GlbJsonChunkLengthNotMultipleOf4", patch_u32(good, kGlbJsonLengthAt, json_length - 4 + 2),
                 "chunk 0's length " + std::to_string(json_length - 2) + " is not a multiple of 4");
        glb_case("GlbBinChunkLengthNotMultipleOf4",
                 patch_u32(patch_u32(good, bin_at, 78), 8, std::uint32_t(good.size() - 2))
                     .substr(0, good.size() - 2),
                 "chunk 1's length 78 is not a multiple of 4");
        glb_case("GlbFirstChunkNotJson", patch_u32(good, 16, 0x004E4942), "the first chunk is not JSON");
        glb_case("GlbSecondChunkNotBin", patch_u32(good, bin_at + 4, 0x4E4F534A),
                 "the second chunk is not BIN");
        glb_case("Glb19Bytes", good.substr(0, 19), "the file is 19 bytes, shorter than a GLB header");
        glb_case("GlbEmpty", "", "the file is 0 bytes, shorter than a GLB header");
        glb_case("GlbChunkHeaderCutShort", patch_u32(good.substr(0, 20), 8, 16),
                 "chunk 0 at byte 12 has no room for its header");
        glb_case("GlbJsonChunkCutShort", patch_u32(good.substr(0, 24), 8, 24),
                 "chunk 0 at byte 12 is " + std::to_string(json_length) +
                     " bytes, past the end of the file (4 bytes left)");
        glb_case("GlbNoChunks", patch_u32(good.substr(0, 12), 8, 12) + std::string(8, '\0'),
                 "there is no JSON chunk");
        add("GlbBinShorterThanItsBuffer",
            one("m.glb", glb(gltf({{"uri", ""}}), triangle_bin().substr(0, 40))), "render m.glb -o out.png",
            2, {"m.glb: ", "buffers[0]"});
    }

    // --- Allocation limits: refused before anything is allocated, naming the flag that raises them --
    add("SphereSegments16384x16384",
        one("s.json", scene(R"("mesh": {"type": "uv_sphere", "segments": [16384, 16384]})")),
        "render s.json -o out.png", 2, {"s.json: objects[0].mesh", "raise it with --max-memory"});
    and_with_existing_output();
    add("Spheres65536OfSegments512x256",
        one("s.json", "{\"objects\": [" +
                          repeat(R"({"mesh": {"type": "uv_sphere", "segments": [512, 256]}}, )", 65535) +
                          R"({"mesh": {"type": "uv_sphere", "segments": [512, 256]}}]})"),
        "render s.json -o out.png", 2, {"s.json: this render needs about", "raise it with --max-memory"});
    and_with_existing_output();
    add("Size32768x4096Samples4", kNormal, "render scene.json -o out.png --size 32768x4096 --samples 4", 2,
        {"scene.json: this render needs about", "raise it with --max-memory"});
    and_with_existing_output();
    add("MaxMemory1MOnANormalScene", kNormal, "render scene.json -o out.png --max-memory 1M", 2,
        {"scene.json: ", "more than the limit of 1 MiB; raise it with --max-memory"});
    and_with_existing_output();
    add("MaxFileSize100OnANormalScene", kNormal, "render scene.json -o out.png --max-file-size 100", 2,
        {"scene.json: ", "more than the limit of 100 B; raise it with --max-file-size"});
    and_with_existing_output();
    add("MaxFileSizeOnAGltfBuffer",
        files({{"m.gltf", gltf({{"uri", ", \"uri\": \"m.bin\""}})},
               {"m.bin", triangle_bin() + std::string(2000, '\0')}}),
        "render m.gltf -o out.png --max-file-size 1500", 2,
        {"m.gltf: ", "m.bin", "more than the limit of 1.46 KiB", "--max-file-size"});
    add("MaxNodes1OnTwoNodes", one("m.gltf", gltf()), "render m.gltf -o out.png --max-nodes 1", 2,
        {"m.gltf: nodes: 2 nodes, more than the limit of 1; raise it with --max-nodes"});
    and_with_existing_output();
    add("MaxObjects2OnThreeObjects",
        one("s.json", "{\"objects\": [" + repeat(R"({"mesh": {"type": "cube"}}, )", 2) +
                          R"({"mesh": {"type": "cube"}}]})"),
        "render s.json -o out.png --max-objects 2", 2, {"s.json:1:13: objects: ", "--max-objects"});
    and_with_existing_output();
    add("MaxObjects1OnAGltfOfTwoNodes", files({{"s.json", scene(R"("gltf": "m.gltf")")}, {"m.gltf", gltf()}}),
        "render s.json -o out.png --max-objects 1", 2,
        {"m.gltf: nodes[1]: more than 1 primitives to draw; raise the limit with --max-objects"});
    // The root, its child, and 69,998 empty nodes.
    add("Gltf70000Nodes",
        one("m.gltf", replace_once(gltf(), R"("translation": [2, 0, 0]})",
                                   R"("translation": [2, 0, 0]})" + repeat(", {}", 69998))),
        render, 2, {"m.gltf: nodes: 70000 nodes, more than the limit of 65536; raise it with --max-nodes"});
    // 8192 px at 1/65536 px is past the fixed-point range the edge arithmetic is proven for.
    add("SubpixelBits16Size8192x100", kNormal,
        "render scene.json -o out.png --subpixel-bits 16 --size 8192x100", 2,
        {"an image side of 8192 px is too large for 16 subpixel bits (at most 4096 px)"});
    and_with_existing_output();
    for (const auto& [label, value] : {std::pair{"Abc", "abc"},
                                       {"Zero", "0"},
                                       {"OneQ", "1Q"},
                                       {"Negative", "-1G"},
                                       {"TwoPow64", "18446744073709551616"},
                                       {"TwoPow64ByItsSuffix", "17179869184G"},
                                       {"Empty", "''"}})
        add(std::string("MaxMemory") + label, kNormal,
            std::string("render scene.json -o out.png --max-memory ") + value, 2,
            {"--max-memory: expected a size such as 512M, 8G or 100000, got \"" +
             std::string(value == std::string("''") ? "" : value) + "\""});
    add("MaxFileSizeAbc", kNormal, "render scene.json -o out.png --max-file-size abc", 2,
        {"--max-file-size: expected a size such as 512M, 8G or 100000, got \"abc\""});
    add("MaxNodesZero", kNormal, "render scene.json -o out.png --max-nodes 0", 2, {"--max-nodes"});

    // --- Not regular files: refused at once, never waited on ----------------------------------------
    const std::string only_regular = "; softvs reads only regular files";
    add("SceneIsAFifo", fifo("s.json"), "timeout 10 SOFTVS render s.json -o out.png", 2,
        {"s.json: ", "is a FIFO (named pipe)" + only_regular});
    and_with_existing_output();
    add("SceneIsDevZero", {}, "render /dev/zero -o out.png", 2,
        {"/dev/zero: ", "is a character device" + only_regular});
    add("SceneIsADirectory", directory("s.json"), "render s.json -o out.png", 2,
        {"s.json: ", "is a directory"});
    add("SceneIsASymlinkLoop", both(symlink("b.json", "a.json"), symlink("a.json", "b.json")),
        "render a.json -o out.png", 2, {"a.json: ", "too many levels of symbolic links"});
    add("SceneIsADanglingSymlink", symlink("gone.json", "s.json"), "render s.json -o out.png", 2,
        {"s.json: ", "no such file"});
    add("GltfIsAFifo", fifo("m.gltf"), "timeout 10 SOFTVS render m.gltf -o out.png", 2,
        {"m.gltf: ", "is a FIFO (named pipe)" + only_regular});
    add("GltfOfASceneIsAFifo", both(one("s.json", scene(R"("gltf": "m.gltf")")), fifo("m.gltf")),
        "timeout 10 SOFTVS render s.json -o out.png", 2, {"m.gltf", "is a FIFO (named pipe)"});
    auto buffer_uri = [](const std::string& uri) { return gltf({{"uri", ", \"uri\": \"" + uri + "\""}}); };
    add("GltfBufferIsAFifo", both(one("m.gltf", buffer_uri("m.bin")), fifo("m.bin")),
        "timeout 10 SOFTVS render m.gltf -o out.png", 2, {"m.gltf: ", "buffers[0]", "m.bin", "is a FIFO"});
    add("GltfBufferIsDot", one("m.gltf", buffer_uri(".")), render, 2,
        {"m.gltf: ", "buffers[0]", "is a directory"});
    add("GltfBufferIsADirectory", both(one("m.gltf", buffer_uri("bin")), directory("bin")), render, 2,
        {"m.gltf: ", "buffers[0]", "bin", "is a directory"});
    add("GltfBufferIsMissing", one("m.gltf", buffer_uri("gone.bin")), render, 2,
        {"m.gltf: ", "buffers[0]", "gone.bin"});
    add("GltfBufferIsDevZero", one("m.gltf", buffer_uri("/dev/zero")), render, 2,
        {"m.gltf: ", "buffers[0]", "/dev/zero", "is a character device"});
    add("GltfBufferIsADanglingSymlink",
        both(one("m.gltf", buffer_uri("m.bin")), symlink("gone.bin", "m.bin")), render, 2,
        {"m.gltf: ", "buffers[0]", "m.bin"});

    // --- Numbers that overflow a double: not JSON softvs can hold -----------------------------------
    add("SceneNumber1e309", one("s.json", scene(R"("mesh": {"type": "cube", "size": 1e309})")),
        "render s.json -o out.png", 2, {"s.json: not valid JSON"});
    and_with_existing_output();
    add("GltfCameraYfov1e309", one("m.gltf", replace_once(gltf(), "\"yfov\": 0.8", "\"yfov\": 1e309")),
        render, 2, {"m.gltf: not valid JSON"});
    add("GltfAccessorMinMinus1e309", one("m.gltf", gltf({{"pos_min", "[0, -1e309, 0]"}})), render, 2,
        {"m.gltf: not valid JSON"});
    add("GltfAccessorMax1e400",
        one("m.gltf", replace_once(gltf(), "\"max\": [1, 1, 0]", "\"max\": [1, 1e400, 0]")), render, 2,
        {"m.gltf: not valid JSON"});
    add("GltfNodeMatrix1e309",
        one("m.gltf",
            gltf({{"node_extra", ", \"matrix\": [1e309, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]"}})),
        render, 2, {"m.gltf: not valid JSON"});
    add("GlbNumber1e309",
        one("m.glb", glb(gltf({{"uri", ""}, {"pos_min", "[1e309, 0, 0]"}}), triangle_bin())),
        "render m.glb -o out.png", 2, {"m.glb: not valid JSON"});

    // --- Outputs: checked against the inputs and each other before the render ------------------------
    const std::string is_input = "is also an input of this run; softvs never overwrites its inputs";
    const std::string own_name = "; give each output its own name";
    // A scene with a .png name is still read as a scene: every extension but .gltf/.glb is JSON.
    add("OutputIsTheSceneFile", one("s.png", scene()), "render s.png -o s.png", 2, {"s.png: -o " + is_input});
    add("OutputIsTheSceneFileByAnotherPath", one("s.png", scene()), "render s.png -o ./s.png", 2,
        {"./s.png: -o " + is_input});
    add("OutputIsAHardLinkToTheScene",
        [](const fs::path& d) {
            write(d / "s.json", scene()), fs::create_hard_link(d / "s.json", d / "s.png");
        },
        "render s.json -o s.png", 2, {"s.png: -o " + is_input});
    add("OutputIsASymlinkToTheScene", both(one("s.json", scene()), symlink("s.json", "s.png")),
        "render s.json -o s.png", 2, {"s.png: -o " + is_input});
    add("OutputIsTheGltfFile", one("m.gltf", gltf()), "render m.gltf -o m.gltf", 2,
        {"-o", "m.gltf"});  // refused for its extension before the inputs are compared
    add("OutputIsTheGltfBuffer",
        files({{"m.gltf", gltf({{"uri", ", \"uri\": \"m.png\""}})}, {"m.png", triangle_bin()}}),
        "render m.gltf -o m.png", 2, {"m.png: -o " + is_input});
    add("OutputIsTheGltfBufferOfASceneObject",
        files({{"s.json", scene(R"("gltf": "m.gltf")")},
               {"m.gltf", gltf({{"uri", ", \"uri\": \"m.tif\""}})},
               {"m.tif", triangle_bin()}}),
        "render s.json -o m.tif", 2, {"m.tif: -o " + is_input});
    add("DepthOutIsTheGltfBuffer",
        files({{"m.gltf", gltf({{"uri", ", \"uri\": \"m.exr\""}})}, {"m.exr", triangle_bin()}}),
        "render m.gltf -o out.png --depth-out m.exr", 2, {"m.exr: --depth-out " + is_input});
    and_with_existing_output();
    add("DepthOutIsTheOutput", kCube, "render scene.json -o x.exr --depth-out x.exr", 2,
        {"x.exr: --depth-out is the same file as x.exr" + own_name});
    and_with_existing_output();
    add("DepthOutIsTheOutputByAnotherPath", kCube, "render scene.json -o x.exr --depth-out ./x.exr", 2,
        {"./x.exr: --depth-out is the same file as x.exr" + own_name});
    and_with_existing_output();
    add("DepthOutIsTheOutputThroughADirectory", both(kCube, directory("sub")),
        "render scene.json -o x.exr --depth-out sub/../x.exr", 2,
        {"sub/../x.exr: --depth-out is the same file as x.exr" + own_name});
    add("DepthOutIsAHardLinkToTheOutput",
        both(kCube,
             [](const fs::path& d) {
                 write(d / "x.exr", "precious"), fs::create_hard_link(d / "x.exr", d / "y.exr");
             }),
        "render scene.json -o x.exr --depth-out y.exr", 2,
        {"y.exr: --depth-out is the same file as x.exr" + own_name});
    add("DepthOutIsASymlinkToTheOutput",
        both(both(kCube, one("x.exr", "precious")), symlink("x.exr", "y.exr")),
        "render scene.json -o x.exr --depth-out y.exr", 2,
        {"y.exr: --depth-out is the same file as x.exr" + own_name});
    add("OutputIsASymlinkToDevNull", both(kCube, symlink("/dev/null", "out.png")),
        "render scene.json -o out.png", 2,
        {"out.png (-> /dev/null): -o is a character device; softvs replaces only regular files"});
    add("OutputIsADanglingSymlink", both(kCube, symlink("later.png", "out.png")),
        "render scene.json -o out.png", 2,
        {"out.png: -o is a symlink that cannot be followed: no such file"});
    add("OutputIsASymlinkLoop", both(kCube, both(symlink("b.png", "a.png"), symlink("a.png", "b.png"))),
        "render scene.json -o a.png", 2, {"a.png: -o is a symlink that cannot be followed: too many levels"});
    add("OutputIsADirectory", both(kCube, directory("out.png")), "render scene.json -o out.png", 2,
        {"out.png: -o is a directory; softvs replaces only regular files"});
    add("OutputIsAFifo", both(kCube, fifo("out.png")), "timeout 10 SOFTVS render scene.json -o out.png", 2,
        {"out.png: -o is a FIFO (named pipe); softvs replaces only regular files"});
    add("OutputInAMissingDirectory", kCube, "render scene.json -o nodir/out.png", 2,
        {"nodir/out.png: -o's directory nodir does not exist"});
    add("DepthOutInAMissingDirectory", kCube, "render scene.json -o out.png --depth-out nodir/z.exr", 2,
        {"nodir/z.exr: --depth-out's directory nodir does not exist"});
    and_with_existing_output();
    add("OutputUnderARegularFile", kCube, "render scene.json -o scene.json/out.png", 2,
        {"scene.json/out.png: -o's directory scene.json does not exist"});
    add("OutputUnknownExtension", kCube, "render scene.json -o out.webp", 2,
        {"--output: out.webp: unknown image extension \".webp\""});
    and_with_existing_output();
    add("OutputNoExtension", kCube, "render scene.json -o out", 2,
        {"--output: out: unknown image extension \"\""});
    add("OutputEndsInASlash", kCube, "render scene.json -o sub/", 2, {"sub/", "-o"});
    add("DepthOutPngAfterExr", kCube, "render scene.json -o out.png --depth-out z.exr.png", 2,
        {"--depth-out: depth is written as EXR; give a .exr file name"});
    and_with_existing_output();
    add("DepthOutTif", kCube, "render scene.json -o out.png --depth-out z.tif", 2,
        {"--depth-out: depth is written as EXR; give a .exr file name"});
    add("OutputNameOf300Characters", kCube, "render scene.json -o " + std::string(296, 'n') + ".png", 2,
        {std::string(40, 'n'), "-o", "the file name is too long"});

    // --- tradeoff --out: a failed study leaves no directory behind ----------------------------------
    add("TradeoffBadSceneLeavesNoOutDir", one("s.json", scene(R"("mesh": {"type": "cube"}, "x": 1)")),
        "tradeoff s.json --runs 1 --knobs default --out newdir/sub", 2,
        {"s.json:2:", "objects[0].x: unknown key"});
    add("TradeoffBadKnobLeavesNoOutDir", kCube,
        "tradeoff scene.json --runs 1 --knobs bilinear --out newdir/sub", 2,
        {"unknown configuration \"bilinear\""});
    // A 1 KiB file-size limit fails the first write (EFBIG, as a full disk fails with ENOSPC).
    add("TradeoffFailedWriteLeavesNoOutDir", kCube,
        "sh -c 'ulimit -f 1; trap \"\" XFSZ; exec SOFTVS tradeoff scene.json --runs 1 --knobs default "
        "--size 32x32 --out newdir/sub'",
        1, {"newdir/sub/tradeoff.", "writing failed"});
    add("TradeoffOutUnderARegularFile", kCube,
        "tradeoff scene.json --runs 1 --knobs default --size 32x32 --out scene.json/sub", 2,
        {"--out: \"scene.json\" exists and is not a directory"});
    add("TradeoffOutWouldReplaceTheScene", one("tradeoff.md", scene()),
        "tradeoff tradeoff.md --runs 1 --knobs default --size 32x32 --out .", 2,
        {"./tradeoff.md: --out " + is_input});
    add("RenderFailedWriteLeavesNothing", kCube,
        "sh -c 'ulimit -f 1; trap \"\" XFSZ; exec SOFTVS render scene.json -o out.exr --depth-out z.exr'", 1,
        {"writing failed"});
    and_with_existing_output();

    // --- Messages: cut short, located, and naming the key -------------------------------------------
    add("GltfBuffer100KBBadDataUriIsCutShort",
        one("m.gltf", buffer_uri("data:application/octet-stream;base64," + std::string(100000, '!'))), render,
        2, {"m.gltf: buffers[0].uri: the data URI is not valid base64"});
    add("GltfBuffer100KBDataUriOfTheWrongLengthIsCutShort",
        one("m.gltf", buffer_uri("data:application/octet-stream;base64," + std::string(100000, 'A'))), render,
        2, {"m.gltf: buffers[0].uri: the data URI holds 75000 bytes; byteLength says"});
    add("Scene100KBProgramNameIsCutShort",
        one("s.json", scene(R"("mesh": {"type": "cube"}, "program": ")" + std::string(100000, 'a') + "\"")),
        "render s.json -o out.png", 2,
        {"s.json:2:52: objects[0].program: unknown program \"aaaa", "... (100000 characters)\"; known: "});
    add("Scene100KBKeyIsCutShort",
        one("s.json", scene(R"("mesh": {"type": "cube"}, ")" + std::string(100000, 'k') + "\": 1")),
        "render s.json -o out.png", 2,
        {"s.json:2:41: objects[0].kkkk", "... (100000 characters): unknown key"});
    add("Scene100KBGltfNameIsCutShort",
        one("s.json", scene(R"("gltf": ")" + std::string(100000, 'g') + ".gltf\"")),
        "render s.json -o out.png", 2, {"s.json:2:", "objects[0].gltf: ", "characters)"});
    add("GltfNodeNameInSceneIsWrong",
        files({{"s.json", "{\n \"objects\": [\n  {\"gltf\": \"m.gltf\",\n   \"node\": \"nope\"}\n ]\n}\n"},
               {"m.gltf", gltf()}}),
        "render s.json -o out.png", 2, {"s.json:4:12: objects[0].node: ", "\"nope\""});
    add("GltfSceneIndexInSceneIsWrong",
        files({{"s.json", "{\n \"objects\": [\n  {\"gltf\": \"m.gltf\",\n   \"scene\": 9}\n ]\n}\n"},
               {"m.gltf", gltf()}}),
        "render s.json -o out.png", 2, {"s.json:4:13: objects[0].scene: ", "9"});
    add("GltfScene9OnOneScene", one("m.gltf", gltf()), "render m.gltf -o out.png --gltf-scene 9", 2,
        {"m.gltf: ", "scene 9 does not exist"});
    add("SceneWithBomKeepsLineAndColumn",
        one("s.json",
            "\xEF\xBB\xBF{\n \"objects\": [{\"mesh\": {\"type\": \"cube\"},\n  \"materiel\": {}}]\n}\n"),
        "render s.json -o out.png", 2, {"s.json:3:3: objects[0].materiel: unknown key"});
    add("SceneWithBomOnTheErrorLine",
        one("s.json", "\xEF\xBB\xBF{\"objects\": [{\"mesh\": {\"type\": \"cube\"}, \"materiel\": {}}]}\n"),
        "render s.json -o out.png", 2, {"s.json:1:41: objects[0].materiel: unknown key"});
    add("EscapedKeyMisspelled",
        one("s.json",
            "{\n \"objects\": [{\"mesh\": {\"type\": \"cube\"},\n  \"material\": {\"\\u0064ifuse\": "
            "[1, 0, 0]}}]\n}\n"),
        "render s.json -o out.png", 2, {"s.json:3:16: objects[0].material.difuse: unknown key"});
    add("EscapedKeyWithABadValue",
        one("s.json",
            "{\n \"objects\": [{\"mesh\": {\"type\": \"cube\"},\n  \"material\": {\"\\u0064iffuse\": "
            "[1, -1, 0]}}]\n}\n"),
        "render s.json -o out.png", 2, {"s.json:3:", "objects[0].material.diffuse[1]: expected a colour"});
    add("GltfAssetIsAString", one("m.gltf", R"({"asset": "2.0"})"), render, 2,
        {"m.gltf: asset: expected an object, got string"});
    add("GltfAssetIsMissing", one("m.gltf", R"({"scenes": []})"), render, 2, {"m.gltf: asset: missing"});
    add("GltfAssetVersionIsANumber", one("m.gltf", R"({"asset": {"version": 2}})"), render, 2,
        {"m.gltf: asset.version: expected a string"});
    add("GltfTopLevelIsAnArray", one("m.gltf", "[]"), render, 2,
        {"m.gltf: (top level): expected an object, got array"});
    add("GltfNodesIsAnObject", one("m.gltf", R"({"asset": {"version": "2.0"}, "nodes": {}})"), render, 2,
        {"m.gltf: nodes: expected an array, got object"});
    add("SceneTopLevelIsAnArray", one("s.json", "[]"), "render s.json -o out.png", 2, {"s.json:1:1: "});
    add("SceneIsEmpty", one("s.json", ""), "render s.json -o out.png", 2, {"s.json: not valid JSON"});
    add("SceneHasANulByte", one("s.json", std::string("{\"objects\"\0: []}", 16)), "render s.json -o out.png",
        2, {"s.json:1:11: a NUL byte"});
    // Whatever follows a NUL byte is still part of the file: garbage there is as bad as anywhere.
    add("SceneWithGarbageAfterANulByte", one("s.json", scene() + std::string(1, '\0') + "{{{{ garbage"),
        "render s.json -o out.png", 2, {"s.json:", ": a NUL byte; JSON text cannot hold one"});
    add("GltfWithGarbageAfterANulByte", one("m.gltf", gltf() + std::string(1, '\0') + "{{{{ garbage"), render,
        2, {"m.gltf:", ": a NUL byte; JSON text cannot hold one"});
    add("SceneHasADuplicateKey",
        one("s.json", "{\n \"objects\": [{\"mesh\": {\"type\": \"cube\"}}],\n \"objects\": []\n}\n"),
        "render s.json -o out.png", 2, {"s.json:3:2: ", "objects"});  // where the value used is
    add("InfoOnAMissingScene", {}, "info gone.json", 2, {"gone.json: ", "no such file"});
    return c;
}

const std::vector<Case>& all_cases() {
    static const std::vector<Case> cases = make_cases();
    return cases;
}

struct Param {
    const Case* c;
    bool existing_output;  // every output is pre-created as "precious" before the run
};

void PrintTo(const Param& p, std::ostream* os) {
    *os << p.c->name << (p.existing_output ? " with existing outputs" : "") << ": softvs " << p.c->args;
}

std::vector<Param> params() {
    std::vector<Param> p;
    for (const Case& c : all_cases()) {
        p.push_back({&c, false});
        if (c.existing_output_variant) {
            if (output_args(c.args).empty()) throw std::logic_error(c.name + " has no output to pre-create");
            p.push_back({&c, true});
        }
    }
    return p;
}

class BadInput : public ::testing::TestWithParam<Param> {};

TEST_P(BadInput, FailsWithAMessageAndLeavesTheDirectoryAsItWas) {
    const Case& c = *GetParam().c;
    const fs::path dir =
        output_dir() / "bad_input" / (c.name + (GetParam().existing_output ? "_ExistingOutput" : ""));
    fs::remove_all(dir);
    fs::create_directories(dir);
    if (c.setup) c.setup(dir);
    if (GetParam().existing_output)  // where the setup has not put something already
        for (const std::string& out : output_args(c.args)) {
            const fs::path p = dir / out;
            std::error_code ec;
            if (!fs::exists(fs::symlink_status(p, ec)) && fs::is_directory(p.parent_path(), ec))
                write(p, "precious");
        }
    const auto before = snapshot(dir);

    const CliRun r = softvs_in(dir, c.args);

    if (std::getenv("SOFTVS_SHOW_STDERR"))
        std::cout << "softvs " << c.args << "\n  -> " << r.exit_code << ": " << r.err;
    EXPECT_EQ(r.exit_code, c.exit_code) << "softvs " << c.args << "\n" << r.err;
    for (const std::string& e : c.expect)
        EXPECT_NE(r.err.find(e), std::string::npos) << "expected: " << e << "\ngot: " << r.err;
    EXPECT_LT(r.err.size(), 2048u) << "long values should be cut short in messages";
    EXPECT_EQ(r.err.find("AddressSanitizer"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("runtime error:"), std::string::npos) << r.err;  // UBSan
    // Bad input prints no result; a tradeoff whose files fail to write has printed its table.
    if (c.exit_code == 2 || c.args.find("tradeoff") == std::string::npos) {
        EXPECT_TRUE(r.out.empty()) << r.out;
    }
    const auto after = snapshot(dir);
    for (const auto& [name, what] : after) {
        EXPECT_NE(fs::path(name).filename().string().rfind(".softvs-", 0), 0u) << "temporary left: " << name;
        EXPECT_TRUE(before.count(name)) << "created: " << name;
    }
    for (const auto& [name, what] : before) {
        const auto it = after.find(name);
        if (it == after.end())
            ADD_FAILURE() << "removed: " << name;
        else
            EXPECT_TRUE(it->second == what) << "changed: " << name;
    }
}

std::string param_name(const ::testing::TestParamInfo<Param>& info) {
    return info.param.c->name + (info.param.existing_output ? "_ExistingOutput" : "");
}

INSTANTIATE_TEST_SUITE_P(Generated, BadInput, ::testing::ValuesIn(params()), param_name);

// The unbroken template renders: what the cases break is the only thing wrong with them.
TEST(BadInputTemplates, GltfAndGlbTemplatesRender) {
    const fs::path dir = output_dir() / "bad_input" / "Templates";
    fs::remove_all(dir);
    fs::create_directories(dir);
    write(dir / "m.gltf", gltf());
    write(dir / "m.glb", triangle_glb());
    write(dir / "e.gltf", gltf({{"uri", ", \"uri\": \"m.bin\""}}));
    write(dir / "m.bin", triangle_bin());
    write(dir / "s.json", scene(R"("gltf": "m.gltf", "node": "child")"));
    for (const char* input : {"m.gltf", "m.glb", "e.gltf", "s.json"}) {
        const CliRun r = softvs_in(dir, std::string("render ") + input + " -o out.png --size 32x32 --quiet");
        EXPECT_EQ(r.exit_code, 0) << input << ": " << r.err;
        EXPECT_TRUE(fs::is_regular_file(dir / "out.png")) << input;
        fs::remove(dir / "out.png");
    }
}

// Edge cases that look odd but are fine: each renders with exit code 0.
fs::path accepted_dir(const std::string& name) {
    const fs::path dir = output_dir() / "bad_input" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    write(dir / "scene.json", scene());
    return dir;
}
const std::string kRenderSmall = "render scene.json --size 32x32 ";

TEST(BadInputAccepted, UpperCaseExtensions) {
    const fs::path dir = accepted_dir("AcceptedUpperCase");
    CliRun r = softvs_in(dir, kRenderSmall + "-o x.png --depth-out y.EXR");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_regular_file(dir / "y.EXR"));
    r = softvs_in(dir, kRenderSmall + "-o X.PNG");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_regular_file(dir / "X.PNG"));
}

TEST(BadInputAccepted, LongOutputNames) {
    const fs::path dir = accepted_dir("AcceptedLongNames");
    // 250 characters, and 255 (the most a directory entry holds): the temporary's short name still fits.
    for (std::size_t length : {250, 255}) {
        const std::string name = std::string(length - 4, 'n') + ".png";
        const CliRun r = softvs_in(dir, kRenderSmall + "-o " + name);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        EXPECT_TRUE(fs::is_regular_file(dir / name)) << length;
    }
    for (const auto& entry : fs::directory_iterator(dir))
        EXPECT_NE(entry.path().filename().string().rfind(".softvs-", 0), 0u) << entry.path();
}

// A symlink to a regular file: the link stays a link, and the file it names is replaced.
TEST(BadInputAccepted, OutputThroughASymlinkReplacesItsTarget) {
    const fs::path dir = accepted_dir("AcceptedSymlink");
    write(dir / "target.png", "precious");
    fs::create_symlink("target.png", dir / "link.png");
    const CliRun r = softvs_in(dir, kRenderSmall + "-o link.png");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_symlink(dir / "link.png"));
    EXPECT_EQ(fs::read_symlink(dir / "link.png"), "target.png");
    EXPECT_EQ(slurp(dir / "target.png").substr(1, 3), "PNG");
    for (const auto& entry : fs::directory_iterator(dir))
        EXPECT_NE(entry.path().filename().string().rfind(".softvs-", 0), 0u) << entry.path();
}

}  // namespace
}  // namespace softvs::test
