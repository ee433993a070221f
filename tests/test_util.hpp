// test_util.hpp — small helpers shared by the tests: test-only programs, pixel-space meshes,
// counting targets, image hashes and diffs, readable names and printers for parameterised tests.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "rasterizer/draw.hpp"

// Failure messages and parameters show glm vectors as "(x, y, z)", not as their bytes (gtest finds
// PrintTo through ADL, so it lives in glm's namespace).
namespace glm {
template <length_t N, typename T, qualifier Q>
void PrintTo(const vec<N, T, Q>& v, std::ostream* os) {
    *os << "(";
    for (length_t i = 0; i < N; ++i) *os << (i ? ", " : "") << v[i];
    *os << ")";
}
}  // namespace glm

namespace softvs::test {
using namespace softvs::hlsl;

// Passes clip-space positions and colours straight through: rasterization tests place vertices
// exactly where they want them.
struct ClipSpaceColor {
    static constexpr const char* name = "test_clip_space_color";
    struct In {
        float4 POSITION;
        float4 COLOR0;
    };
    struct Globals {};
    struct Out {
        float4 SV_Position;
        float4 COLOR0;
    };
    Out operator()(const In& in, const Globals&) const { return {in.POSITION, in.COLOR0}; }
};

// Outputs the world x coordinate three ways: perspective-correct, noperspective, and flat.
struct WorldX {
    static constexpr const char* name = "test_world_x";
    struct In {
        float4 POSITION;
    };
    struct Globals {
        float4x4 g_WVP;
    };
    struct Out {
        float4 SV_Position;
        float4 COLOR0;
        noperspective<float4> SCREEN0;
        nointerpolation<float4> FLAT0;
    };
    Out operator()(const In& in, const Globals& g) const {
        Out o;
        o.SV_Position = mul(in.POSITION, g.g_WVP);
        o.COLOR0 = float4(in.POSITION.x, 0, 0, 1);
        o.SCREEN0 = float4(in.POSITION.x, 0, 0, 1);
        o.FLAT0 = float4(in.POSITION.x, 0, 0, 1);
        return o;
    }
};

// Prints the interpolated COLOR0, SCREEN0 or FLAT0 into the target as the "colour".
template <int kWhich>
struct Select : WorldX {
    struct Out {
        float4 SV_Position;
        std::conditional_t<kWhich == 0, float4,
                           std::conditional_t<kWhich == 1, noperspective<float4>, nointerpolation<float4>>>
            COLOR0;
    };
    Out operator()(const In& in, const Globals& g) const {
        const WorldX::Out o = WorldX::operator()(in, g);
        return {o.SV_Position, kWhich == 0   ? float4(o.COLOR0)
                               : kWhich == 1 ? float4(o.SCREEN0)
                                             : float4(o.FLAT0)};
    }
};

// The plane z = 1.5 + 0.5 x for -1 <= x <= 3, -3 <= y <= 3: from the origin with a 90 degree fov its
// corners project onto the view's edges (x_ndc = x / z = -1 and +1), with w from 1 to 3 across it.
inline Mesh tilted_plane() {
    Mesh plane;
    for (auto [x, y] : {std::pair{-1.0, -3.0}, {3.0, -3.0}, {3.0, 3.0}, {-1.0, 3.0}})
        plane.positions.emplace_back(x, y, 1.5 + 0.5 * x);
    plane.indices = std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3};
    return plane;
}

// A pixel-space point (window coordinates, y down) as a clip-space position with w = 1. With a
// power-of-two viewport the conversion and its inverse in setup are exact.
inline float3 pixel_to_clip(double x, double y, int width, int height, double z = 0.5) {
    return float3(float(2.0 * x / width - 1.0), float(1.0 - 2.0 * y / height), float(z));
}

// Mesh of triangles given in pixel coordinates, each vertex coloured `color`.
inline Mesh pixel_mesh(const std::vector<float2>& xy, int width, int height, float4 color = {1, 0, 0, 1}) {
    Mesh m;
    for (const float2& p : xy) {
        m.positions.push_back(pixel_to_clip(p.x, p.y, width, height));
        m.colors.push_back(color);
    }
    return m;
}

// Every draw counts: additive blending, no depth test, no culling. The red channel of the float
// target then holds how many times each pixel was written.
inline DrawState counting_state() {
    DrawState s;
    s.cull = CullMode::none;
    s.depth_test = DepthTest::always;
    s.depth_write = false;
    s.blend = Blend::add;
    return s;
}

inline PipelineStats draw_clip_space(const Mesh& m, RenderTarget& t, const DrawState& s,
                                     unsigned threads = 1) {
    ThreadPool pool(threads);
    return draw(ClipSpaceColor{}, {}, m, s, t, pool);
}

// How many pixels were written exactly `times` times (red channel of a counting target).
inline long count_pixels_with(const RenderTarget& t, float times) {
    long n = 0;
    for (int y = 0; y < t.height(); ++y)
        for (int x = 0; x < t.width(); ++x) n += t.pixel(x, y).r == times;
    return n;
}

inline std::uint64_t fnv1a(const void* data, std::size_t size, std::uint64_t h = 1469598103934665603ull) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
}
inline std::uint64_t image_hash(const RenderTarget& t) {
    std::uint64_t h = t.format() == ColorFormat::rgba8
                          ? fnv1a(t.color_u8().data(), t.color_u8().size())
                          : fnv1a(t.color_f32().data(), t.color_f32().size() * sizeof(float));
    return fnv1a(t.depth().data(), t.depth().size() * sizeof(float), h);
}

// All of a file's bytes ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// A shell command's exit code, stdout and stderr; `base` names the two capture files (base.out,
// base.err), removed afterwards.
struct CliRun {
    int exit_code;
    std::string out, err;
};
inline CliRun run_captured(const std::string& command, const std::string& base) {
    const std::string cmd = command + " >'" + base + ".out' 2>'" + base + ".err' </dev/null";
    const int status = std::system(cmd.c_str());
    CliRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(base + ".out"), slurp(base + ".err")};
    std::filesystem::remove(base + ".out"), std::filesystem::remove(base + ".err");
    return r;
}

// Whether a softvs temporary (.softvs-*) is left in `dir`.
inline bool has_temporaries(const std::filesystem::path& dir) {
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().filename().string().rfind(".softvs-", 0) == 0) return true;
    return false;
}

// A parameterised test's name made of any text: gtest accepts only [A-Za-z0-9_], so every run of
// other characters becomes one '_', none at either end ("BAD/a.json --size 0x480" ->
// "BAD_a_json_size_0x480"). Distinct texts can meet ("a-b", "a b"); gtest refuses duplicates at
// start-up, so a clash shows at once.
inline std::string test_name(std::string_view text) {
    std::string name;
    bool gap = false;
    for (const char ch : text) {
        const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9');
        if (!ok) {
            gap = true;
            continue;
        }
        if (gap && !name.empty()) name += '_';
        name += ch, gap = false;
    }
    return name.empty() ? "empty" : name;
}

inline std::filesystem::path source_dir() { return SOFTVS_SOURCE_DIR; }
inline std::filesystem::path shared_dir() { return SOFTVS_SHARED_DIR; }
inline std::filesystem::path output_dir() { return SOFTVS_TEST_OUTPUT_DIR; }

// A command prefix for a process that writes through OpenImageIO's module (text, EXR, TIFF, JPEG,
// contact sheets): under the sanitizers, LeakSanitizer's tracer crashes at exit in some of them
// ("Tracer caught signal 11" on a garbage entry of the dynamic-TLS vector of OpenImageIO's
// ~260-library closure) while AddressSanitizer finds nothing, so leak checking is off for them.
// Without the sanitizers it changes nothing.
constexpr const char* kNoLeakTracer = "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 ";

#ifdef SOFTVS_BINARY
// Runs `softvs ARGS` (the built binary) through the shell, capturing stdout and stderr in files
// named after `tag`, the process and a counter; `module` says it writes through OpenImageIO's
// module (kNoLeakTracer).
inline CliRun run_softvs(const std::string& args, const std::string& tag, bool module = false) {
    static int counter = 0;
    const std::filesystem::path base =
        output_dir() / (tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    return run_captured(std::string(module ? kNoLeakTracer : "") + SOFTVS_BINARY + " " + args, base.string());
}
#endif

}  // namespace softvs::test
