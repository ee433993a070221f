// softvs — the command line.
//
//   softvs render SCENE.json -o OUT.png|OUT.exr [--size WxH] [--threads N] [--program NAME] [--stats]
//   softvs programs
//
// Exit codes: 0 success, 1 rendering failed, 2 usage or bad input. Errors go to stderr, results
// (statistics, listings) to stdout. An existing output file is replaced only by a complete image.
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>

#include "scenes/render.hpp"
#include "tools/image_io.hpp"
#include "vertex_programs/registry.hpp"

namespace {

using namespace softvs;

constexpr int kExitRenderFailed = 1;
constexpr int kExitBadInput = 2;

struct RenderArgs {
    std::string scene, output, size, program, depth_out;
    unsigned threads = 0;
    int frames = 1;
    bool stats = false;
};

// "WxH" with two positive decimal integers and nothing else.
bool parse_size(const std::string& s, int& w, int& h) {
    const char* end = s.data() + s.size();
    auto [p, ec] = std::from_chars(s.data(), end, w);
    if (ec != std::errc() || p == end || *p != 'x') return false;
    auto [q, ec2] = std::from_chars(p + 1, end, h);
    return ec2 == std::errc() && q == end;
}

int run_render(const RenderArgs& a) {
    scenes::RenderOptions opt;
    if (!a.size.empty()) {
        if (!parse_size(a.size, opt.width, opt.height))
            throw CLI::ValidationError("--size", "expected WxH, e.g. 640x480, got \"" + a.size + "\"");
        if (opt.width < 1 || opt.height < 1 || opt.width > RenderTarget::kMaxSide ||
            opt.height > RenderTarget::kMaxSide)
            throw CLI::ValidationError("--size",
                                       "each side must be 1.." + std::to_string(RenderTarget::kMaxSide));
    }
    if (!a.program.empty() && !programs::find(a.program))
        throw CLI::ValidationError("--program",
                                   "unknown program \"" + a.program + "\"; known: " + programs::names());
    opt.program = a.program;
    opt.threads = a.threads;
    opt.frames = a.frames;
    try {
        opt.format = color_format_for(a.output);  // fails before any work for an unknown extension
    } catch (const ImageError& e) {
        throw CLI::ValidationError("--output", e.what());
    }
    if (!a.depth_out.empty() && std::filesystem::path(a.depth_out).extension() != ".exr")
        throw CLI::ValidationError("--depth-out", "depth is written as EXR; give a .exr file name");

    const scenes::Scene scene = scenes::load_scene(a.scene);
    const scenes::RenderResult r = scenes::render(scene, opt);
    write_color(a.output, r.target);
    if (!a.depth_out.empty()) write_depth(a.depth_out, r.target);
    if (a.stats) {
        std::cout << "image               " << r.target.width() << "x" << r.target.height() << "\n" << r.stats;
        if (r.frame_ms.size() == 1) {
            std::cout << "render ms           " << r.frame_ms[0] << "\n";
        } else {  // the first frame is a warm-up (first touch of the buffers); the rest are timed
            std::vector<double> ms(r.frame_ms.begin() + 1, r.frame_ms.end());
            std::sort(ms.begin(), ms.end());
            const std::size_t n = ms.size();
            const double median = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
            std::cout << "first frame ms      " << r.frame_ms[0] << "\n"
                      << "frame ms median     " << median << " (min " << ms.front() << ", max " << ms.back()
                      << ", " << n << " frames)\n";
        }
    }
    return 0;
}

int run_programs() {
    for (const programs::ProgramEntry& p : programs::all()) {
        auto join = [](const std::vector<std::string>& v) {
            std::string s;
            for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
            return s;
        };
        std::cout << p.name << " — " << p.summary << "\n"
                  << "  In:      " << join(p.inputs) << "\n"
                  << "  Globals: " << join(p.globals) << "\n"
                  << "  Out:     " << join(p.outputs) << "\n";
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"softvs — a CPU rasterizer that runs D3D9-style vertex programs written in C++"};
    app.set_version_flag("--version", std::string("softvs ") + SOFTVS_VERSION);
    app.require_subcommand(1);

    RenderArgs ra;
    CLI::App* render = app.add_subcommand("render", "render a scene file to an image");
    render->add_option("scene", ra.scene, "scene file (JSON, see scenes/README.md)")
        ->required()
        ->check(CLI::ExistingFile);
    render->add_option("-o,--output", ra.output, "output image: .png, .exr (float), .tif, .jpg")->required();
    render->add_option("--size", ra.size, "image size WxH, overriding the scene's");
    render->add_option("--threads", ra.threads, "worker threads, caller included (default: all cores)")
        ->check(CLI::Range(1u, 256u));
    render->add_option("--program", ra.program, "draw every object with this vertex program");
    render->add_option("--depth-out", ra.depth_out, "also write the depth buffer as a float EXR");
    render->add_option("--frames", ra.frames, "render N times (1 warm-up + N-1 timed) and report the median frame time")
        ->check(CLI::Range(1, 100000));
    render->add_flag("--stats", ra.stats, "print pipeline statistics (and frame times) to stdout");

    app.add_subcommand("programs", "list the vertex programs with their In, Globals and Out");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);  // prints help/version (code 0) or the error
        return code == 0 ? 0 : kExitBadInput;
    }
    try {
        if (render->parsed()) return run_render(ra);
        return run_programs();
    } catch (const CLI::ValidationError& e) {
        std::cerr << "softvs: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const scenes::SceneError& e) {
        std::cerr << "softvs: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const ImageError& e) {
        std::cerr << "softvs: " << e.what() << "\n";
        return kExitRenderFailed;
    } catch (const std::invalid_argument& e) {
        std::cerr << "softvs: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::cerr << "softvs: rendering failed: " << e.what() << "\n";
        return kExitRenderFailed;
    }
}
