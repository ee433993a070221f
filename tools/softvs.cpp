// softvs — the command line.
//
//   softvs render SCENE.json|MODEL.gltf|MODEL.glb -o OUT.png|.exr|.tif|.jpg [options]
//   softvs info SCENE [options]          what will be drawn, and how
//   softvs programs                      each program with its In, Globals and Out
//
// Exit codes: 0 success, 1 rendering failed, 2 usage or bad input. Errors and notes go to stderr,
// results (statistics, listings) to stdout. An existing output file is replaced only by a complete
// image.
#include <unistd.h>
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

#include "scenes/render.hpp"
#include "tools/image_io.hpp"
#include "tools/tradeoff.hpp"
#include "vertex_programs/registry.hpp"

namespace {

using namespace softvs;

constexpr int kExitRenderFailed = 1;
constexpr int kExitBadInput = 2;

// Options that render and info share: they decide what is drawn.
struct SceneArgs {
    std::string scene, size, program, camera;
    int gltf_scene = -1;
    bool quiet = false, verbose = false;
};

// The speed/accuracy knobs (issue #4), as `render` options. Defaults: the lesson's pipeline.
struct KnobArgs {
    std::string arithmetic = "float", normal_matrix = "wit-double", edges = "fixed",
                interpolation = "perspective", shading = "vertex", pattern = "ordered", depth = "forward",
                color_buffer = "auto";
    int subpixel_bits = 8, samples = 1;
};

struct RenderArgs {
    std::string output, depth_out;
    unsigned threads = 0;
    int frames = 1;
    bool stats = false;
    KnobArgs knobs;
};

void add_knob_options(CLI::App* cmd, KnobArgs& k) {
    const std::string group = "Speed/accuracy knobs (defaults: the lesson's pipeline; see README)";
    auto choice = [&](const char* name, std::string& value, std::vector<std::string> allowed,
                      const std::string& help) {
        cmd->add_option(name, value, help)
            ->check(CLI::IsMember(std::move(allowed)))
            ->group(group)
            ->capture_default_str();
    };
    choice("--arithmetic", k.arithmetic, {"float", "double", "fast-rsqrt"},
           "vertex-stage arithmetic: float (D3D9), double, or float with a fast rsqrt + 1 Newton step in "
           "normalize");
    choice("--normal-matrix", k.normal_matrix, {"wit-double", "wit-float", "cofactor", "world"},
           "g_WIT: inverse-transpose in double or in float, cofactor x sign(det), or the lesson's wrong "
           "World 3x3");
    cmd->add_option("--subpixel-bits", k.subpixel_bits, "setup's snapping grid, 1/2^B px")
        ->check(CLI::IsMember({4, 8, 12, 16}))
        ->group(group)
        ->capture_default_str();
    choice("--edges", k.edges, {"fixed", "float"},
           "edge functions: exact fixed point (snapped), or float (unsnapped, as a naive rasterizer)");
    choice("--interpolation", k.interpolation, {"perspective", "affine"},
           "perspective-correct varyings, or affine (screen-linear, the PS1 look)");
    cmd->add_option("--samples", k.samples, "samples per pixel, resolved with a box filter")
        ->check(CLI::IsMember({1, 4, 16, 64}))
        ->group(group)
        ->capture_default_str();
    choice("--sample-pattern", k.pattern, {"ordered", "rotated"},
           "ordered grid, or rotated grid (D3D11's standard patterns; n-rooks for 64)");
    choice("--shading", k.shading, {"vertex", "pixel"},
           "run the program per vertex (Gouraud, the lesson), or per pixel on its interpolated inputs");
    choice("--depth", k.depth, {"forward", "reversed"},
           "float depth: forward (LESS, 0 at near) or reversed-Z");
    choice("--color-buffer", k.color_buffer, {"auto", "float", "rgba8"},
           "colour buffer: auto (8-bit for .png/.tif/.jpg, float for .exr), or forced");
}

// The knobs as a Quality, refusing combinations that are not compiled in before any work is done.
scenes::Quality to_quality(const KnobArgs& k) {
    scenes::Quality q;
    q.arithmetic = k.arithmetic == "double"       ? programs::Arithmetic::float64
                   : k.arithmetic == "fast-rsqrt" ? programs::Arithmetic::fast_rsqrt
                                                  : programs::Arithmetic::float32;
    q.normal_matrix = k.normal_matrix == "wit-float"  ? NormalMatrix::inverse_transpose_float
                      : k.normal_matrix == "cofactor" ? NormalMatrix::cofactor_sign
                      : k.normal_matrix == "world"    ? NormalMatrix::world
                                                      : NormalMatrix::inverse_transpose_double;
    q.raster = {k.subpixel_bits, k.interpolation == "affine", k.edges == "float"};
    q.samples = k.samples;
    q.pattern = k.pattern == "rotated" ? scenes::SamplePattern::rotated : scenes::SamplePattern::ordered;
    q.shading = k.shading == "pixel" ? programs::Shading::per_pixel : programs::Shading::per_vertex;
    q.reversed_z = k.depth == "reversed";
    auto compiled = [&](const auto& list) {
        return std::find(std::begin(list), std::end(list), q.raster) != std::end(list);
    };
    const bool ok = q.raster == kDefaultRaster ||
                    (q.arithmetic == programs::Arithmetic::float32 && compiled(kRasterConfigs)) ||
                    (q.arithmetic == programs::Arithmetic::float64 && compiled(kReferenceRasterConfigs));
    if (!ok) {
        std::string list;
        for (const RasterConfig& c : kRasterConfigs)
            if (c != kDefaultRaster) list += (list.empty() ? "" : "; ") + to_string(c);
        throw CLI::ValidationError("--subpixel-bits/--edges/--interpolation",
                                   "\"" + to_string(q.raster) + "\" with --arithmetic " + k.arithmetic +
                                       " is not compiled in. One knob at a time: with float arithmetic " +
                                       list +
                                       "; with double, subpixel 12 or 16; with fast-rsqrt, the default only");
    }
    return q;
}

void add_scene_options(CLI::App* cmd, SceneArgs& a) {
    cmd->add_option("scene", a.scene, "scene file (.json, see scenes/README.md) or glTF model (.gltf, .glb)")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--size", a.size, "image size WxH, overriding the scene's");
    cmd->add_option("--program", a.program,
                    "draw every object with this vertex program (see `softvs programs`)");
    cmd->add_option("--camera", a.camera, "camera by name or index (see `softvs info`), or \"auto\"");
    cmd->add_option("--gltf-scene", a.gltf_scene,
                    "for a .gltf/.glb: which of its scenes (default: its default)")
        ->check(CLI::Range(0, 1 << 20));
    cmd->add_flag("-q,--quiet", a.quiet, "print no notes, only errors");
    cmd->add_flag("-v,--verbose", a.verbose, "say what is loaded and which camera is used");
}

// "WxH" with two positive decimal integers and nothing else.
bool parse_size(const std::string& s, int& w, int& h) {
    const char* end = s.data() + s.size();
    auto [p, ec] = std::from_chars(s.data(), end, w);
    if (ec != std::errc() || p == end || *p != 'x') return false;
    auto [q, ec2] = std::from_chars(p + 1, end, h);
    return ec2 == std::errc() && q == end;
}

// Loads the scene and fills the options both subcommands need; prints the notes unless quiet.
scenes::Scene load(const SceneArgs& a, scenes::RenderOptions& opt) {
    if (!a.size.empty()) {
        if (!parse_size(a.size, opt.width, opt.height))
            throw CLI::ValidationError("--size", "expected WxH, e.g. 640x480, got \"" + a.size + "\"");
        if (opt.width < 1 || opt.height < 1 || opt.width > RenderTarget::kMaxSide ||
            opt.height > RenderTarget::kMaxSide ||
            static_cast<long long>(opt.width) * opt.height > RenderTarget::kMaxPixels)
            throw CLI::ValidationError(
                "--size", "each side must be 1.." + std::to_string(RenderTarget::kMaxSide) + ", at most " +
                              std::to_string(RenderTarget::kMaxPixels) + " pixels in all");
    }
    if (!a.program.empty() && !programs::find(a.program))
        throw CLI::ValidationError("--program",
                                   "unknown program \"" + a.program + "\"; known: " + programs::names());
    opt.program = a.program;
    opt.camera = a.camera;
    scenes::Scene scene = scenes::load_scene(a.scene, a.gltf_scene);
    if (!a.quiet)
        for (const std::string& note : scene.notes) std::cerr << "softvs: note: " << note << "\n";
    return scene;
}

std::string format_matrix_rows(const hlsl::double4x4& m, const std::string& indent) {
    std::ostringstream s;
    s << std::setprecision(6);
    for (int r = 0; r < 4; ++r) {  // HLSL rows = glm columns
        s << indent << "[";
        for (int c = 0; c < 4; ++c) s << (c ? ", " : "") << std::setw(10) << m[r][c];
        s << "]\n";
    }
    return s.str();
}

int run_render(const SceneArgs& sa, const RenderArgs& a) {
    scenes::RenderOptions opt;
    try {
        opt.format = color_format_for(a.output);  // fails before any work for an unknown extension
    } catch (const ImageError& e) {
        throw CLI::ValidationError("--output", e.what());
    }
    if (!a.depth_out.empty() && std::filesystem::path(a.depth_out).extension() != ".exr")
        throw CLI::ValidationError("--depth-out", "depth is written as EXR; give a .exr file name");
    if (a.knobs.color_buffer == "float") opt.format = ColorFormat::rgba32f;
    if (a.knobs.color_buffer == "rgba8") opt.format = ColorFormat::rgba8;
    opt.quality = to_quality(a.knobs);
    opt.threads = a.threads;
    opt.frames = a.frames;
    const scenes::Scene scene = load(sa, opt);
    const int width = opt.width > 0 ? opt.width : scene.width,
              height = opt.height > 0 ? opt.height : scene.height;
    if (sa.verbose) {
        const scenes::Camera cam = scenes::choose_camera(scene, opt.camera, double(width) / height);
        std::cerr << "softvs: " << scene.objects.size() << " objects, " << width << "x" << height
                  << ", camera \"" << cam.name << "\" at (" << cam.eye.x << ", " << cam.eye.y << ", "
                  << cam.eye.z << ")\n";
    }
    const scenes::RenderResult r = scenes::render(scene, opt);
    write_color(a.output, r.target);
    if (!a.depth_out.empty()) write_depth(a.depth_out, r.target);
    if (sa.verbose) std::cerr << "softvs: wrote " << a.output << "\n";
    if (a.stats) {
        std::cout << "image               " << r.target.width() << "x" << r.target.height() << "\n"
                  << r.stats;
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

// What will be drawn: cameras, light, and per object its mesh, program, globals, world matrix,
// mirror flag, cull mode and bounds. Nothing is rasterized.
int run_info(const SceneArgs& sa) {
    scenes::RenderOptions opt;
    const scenes::Scene scene = load(sa, opt);
    const int width = opt.width > 0 ? opt.width : scene.width,
              height = opt.height > 0 ? opt.height : scene.height;
    const scenes::Camera cam = scenes::choose_camera(scene, opt.camera, double(width) / height);
    std::ostream& o = std::cout;
    o << "scene      " << scene.source << "\n"
      << "image      " << width << "x" << height << "\n"
      << "cameras    " << scene.cameras.size()
      << (scene.cameras.empty() ? " (the automatic camera frames the scene)" : "") << "\n";
    for (std::size_t i = 0; i < scene.cameras.size(); ++i) {
        const scenes::Camera& c = scene.cameras[i];
        o << "  [" << i << "] \"" << c.name << "\" " << (c.orthographic ? "orthographic" : "perspective")
          << ", eye (" << c.eye.x << ", " << c.eye.y << ", " << c.eye.z << ")\n";
    }
    o << "using      \"" << cam.name << "\" (" << (cam.right_handed ? "right" : "left") << "-handed, "
      << (cam.orthographic ? "orthographic"
                           : "fov " + std::to_string(cam.fov_y * 180 / 3.141592653589793) + " deg")
      << ", near " << cam.z_near << ", far " << cam.z_far << ")\n"
      << "light      travels (" << scene.light.direction.x << ", " << scene.light.direction.y << ", "
      << scene.light.direction.z << "), diffuse (" << scene.light.diffuse.r << ", " << scene.light.diffuse.g
      << ", " << scene.light.diffuse.b << "), ambient (" << scene.light.ambient.r << ", "
      << scene.light.ambient.g << ", " << scene.light.ambient.b << ")\n";
    std::size_t triangles = 0;
    int warnings = 0;
    const scenes::Bounds all = scenes::world_bounds(scene);
    o << "bounds     (" << all.min.x << ", " << all.min.y << ", " << all.min.z << ") .. (" << all.max.x
      << ", " << all.max.y << ", " << all.max.z << ")\n"
      << "objects    " << scene.objects.size() << "\n";
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const scenes::Object& ob = scene.objects[i];
        const std::string& pname = opt.program.empty() ? ob.program : opt.program;
        const programs::ProgramEntry* p = programs::find(pname);
        const double det = glm::determinant(hlsl::double3x3(ob.world));
        scenes::Bounds b;
        for (const hlsl::float3& v : ob.mesh->positions)
            b.add(hlsl::double3(ob.world * hlsl::double4(hlsl::double3(v), 1.0)));
        const CullMode cull = scenes::cull_mode(scene, cam, ob);
        triangles += ob.mesh->triangle_count();
        std::string globals;
        for (const std::string& g : p->globals) globals += (globals.empty() ? "" : " ") + g;
        o << "  [" << i << "] " << ob.name << "\n"
          << "      mesh      " << ob.mesh->triangle_count() << " triangles, " << ob.mesh->vertex_count()
          << " vertices" << (ob.mesh->normals.empty() ? "" : ", normals")
          << (ob.mesh->colors.empty() ? "" : ", colours") << "\n"
          << "      program   " << pname << (ob.mesh->colors.empty() ? "" : " (material colour times COLOR0)")
          << "\n"
          << "      globals   " << globals << "\n"
          << "      world     (HLSL rows; det " << det << (det < 0 ? ", mirrors: cull winding flipped" : "")
          << ")\n"
          << format_matrix_rows(ob.world, "                ") << "      cull      "
          << (cull == CullMode::none        ? "none"
              : cull == CullMode::clockwise ? "clockwise"
                                            : "counter-clockwise")
          << (ob.double_sided ? " (double-sided)" : "") << "\n"
          << "      bounds    (" << b.min.x << ", " << b.min.y << ", " << b.min.z << ") .. (" << b.max.x
          << ", " << b.max.y << ", " << b.max.z << ")\n";
        // How far from singular, independent of a uniform scale: |det| against the cube of the longest
        // axis (1 for a rotation times a uniform scale, 1e-30 for a 1 : 1e-30 squash, 0 when flat).
        // (Computed on the matrix divided by its longest axis, so that nothing overflows. The axes
        // are the images of the unit vectors: HLSL rows, glm columns.)
        const hlsl::double3x3 a(ob.world);
        const double longest = std::max({glm::length(a[0]), glm::length(a[1]), glm::length(a[2])});
        const double flatness = longest > 0 ? std::fabs(glm::determinant(a / longest)) : 0.0;
        if (!(flatness > 0) || !std::isfinite(flatness)) {
            ++warnings;
            std::cerr << "softvs: warning: objects[" << i << "] " << ob.name
                      << ": the world matrix is singular (det " << det
                      << "): g_WIT falls back to the cofactor matrix, the flattened surface's normal\n";
        } else if (flatness < 1e-12) {
            ++warnings;
            std::cerr << "softvs: warning: objects[" << i << "] " << ob.name
                      << ": the world matrix is nearly singular (det " << det << ", " << flatness
                      << " of its longest axis cubed): the surface is lit as the flattened one "
                         "(g_WIT is computed in double and scaled into float's range)\n";
        }
    }
    o << "triangles  " << triangles << "\n";
    return 0;
}

struct TradeoffArgs {
    std::string knobs, out, tessellation;
    int runs = 5;
    unsigned threads = 0;
};

// "8x4,16x8,..." into segment pairs.
std::vector<std::pair<int, int>> parse_segments(const std::string& list) {
    std::vector<std::pair<int, int>> out;
    std::stringstream in(list);
    for (std::string item; std::getline(in, item, ',');) {
        int u = 0, v = 0;
        if (!parse_size(item, u, v) || u < 3 || v < 2 || u > 4096 || v > 4096)
            throw CLI::ValidationError("--tessellation",
                                       "expected segment pairs like 8x4,16x8, got \"" + item + "\"");
        out.emplace_back(u, v);
    }
    return out;
}

int run_tradeoff(const SceneArgs& sa, const TradeoffArgs& a) {
    scenes::RenderOptions opt;
    opt.threads = a.threads;
    const std::vector<tradeoff::Config> configs = [&] {
        try {
            return a.knobs.empty() ? tradeoff::standard_configs() : tradeoff::select(a.knobs);
        } catch (const std::invalid_argument& e) {
            throw CLI::ValidationError("--knobs", e.what());
        }
    }();
    const auto segments =
        a.tessellation.empty() ? std::vector<std::pair<int, int>>{} : parse_segments(a.tessellation);
    // The directory is created if missing (like `mkdir -p`); an existing non-directory is an error.
    if (!a.out.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(a.out, ec);
        if (!std::filesystem::is_directory(a.out))
            throw CLI::ValidationError("--out", "\"" + a.out + "\" is not a directory and cannot be created");
    }
    const scenes::Scene scene = load(sa, opt);
    const bool tty = isatty(2) && !sa.quiet;
    auto progress = [&](std::size_t i, std::size_t n) {
        if (!tty) return;
        const int width = 30, done = int(width * i / n);
        std::cerr << "\r[" << std::string(std::size_t(done), '#')
                  << std::string(std::size_t(width - done), ' ') << "] " << i << "/" << n << std::flush;
    };
    const tradeoff::Study study = tradeoff::run(scene, opt, configs, a.runs, progress);
    if (tty) std::cerr << "\r" << std::string(50, ' ') << "\r";
    std::cout << tradeoff::markdown(study);
    std::vector<tradeoff::TessellationRow> sweep;
    if (!segments.empty()) {
        sweep = tradeoff::tessellation_sweep(scene, opt, segments, a.runs);
        std::cout << "\nGouraud's model error against tessellation (every object a uv sphere of these "
                     "segments):\n\n"
                  << tradeoff::markdown(sweep);
    }
    if (!a.out.empty()) {
        const std::filesystem::path dir = a.out;
        // Everything is written to temporary files first and renamed only when all are complete, so
        // a failure leaves the directory as it was (no mix of new tables and an old plot).
        std::vector<std::pair<std::filesystem::path, std::filesystem::path>> outputs;  // temporary, final
        auto write_text = [&](const std::string& name, const std::string& text) {
            const std::filesystem::path tmp = dir / (name + ".tmp");
            outputs.emplace_back(tmp, dir / name);
            std::ofstream f(tmp);
            f << text;
            f.close();
            if (!f) throw std::runtime_error("cannot write " + (dir / name).string());
        };
        try {
            write_text("tradeoff.csv", tradeoff::csv(study));
            write_text("tradeoff.md", tradeoff::markdown(study));
            if (!sweep.empty()) write_text("tessellation.md", tradeoff::markdown(sweep));
            const std::filesystem::path png_tmp = dir / "tradeoff.tmp.png";  // OIIO picks PNG by extension
            outputs.emplace_back(png_tmp, dir / "tradeoff.png");
            tradeoff::plot(study, png_tmp,
                           "softvs: " + std::filesystem::path(scene.source).filename().string());
            for (const auto& [tmp, final_path] : outputs) std::filesystem::rename(tmp, final_path);
        } catch (...) {
            std::error_code ignore;
            for (const auto& [tmp, final_path] : outputs) std::filesystem::remove(tmp, ignore);
            throw;
        }
        if (sa.verbose)
            std::cerr << "softvs: wrote tradeoff.csv, tradeoff.md, tradeoff.png into " << a.out << "\n";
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

    SceneArgs render_scene, info_scene;
    RenderArgs ra;
    CLI::App* render = app.add_subcommand("render", "render a scene file or a glTF model to an image");
    add_scene_options(render, render_scene);
    render->add_option("-o,--output", ra.output, "output image: .png, .exr (float), .tif, .jpg")->required();
    render->add_option("--threads", ra.threads, "worker threads, caller included (default: all cores)")
        ->check(CLI::Range(1u, 256u));
    render->add_option("--depth-out", ra.depth_out, "also write the depth buffer as a float EXR");
    render
        ->add_option("--frames", ra.frames,
                     "render N times (1 warm-up + N-1 timed), report the median frame time")
        ->check(CLI::Range(1, 100000));
    render->add_flag("--stats", ra.stats, "print pipeline statistics (and frame times) to stdout");
    add_knob_options(render, ra.knobs);

    CLI::App* info =
        app.add_subcommand("info", "show what would be drawn: cameras, objects, matrices, globals");
    add_scene_options(info, info_scene);

    SceneArgs tradeoff_scene;
    TradeoffArgs ta;
    CLI::App* trade = app.add_subcommand(
        "tradeoff", "time each knob configuration and measure its error against a reference");
    add_scene_options(trade, tradeoff_scene);
    trade->add_option(
        "--knobs", ta.knobs,
        "configurations to study, comma separated (default: all of them; names as in the table)");
    trade->add_option("--runs", ta.runs, "timed frames per configuration, after one warm-up (default 5)")
        ->check(CLI::Range(1, 1000));
    trade->add_option("--out", ta.out, "directory to write tradeoff.csv, tradeoff.md and tradeoff.png into");
    trade->add_option("--tessellation", ta.tessellation,
                      "also sweep sphere segments, e.g. 8x4,16x8,32x16,64x32");
    trade->add_option("--threads", ta.threads, "worker threads (default: all cores)")
        ->check(CLI::Range(1u, 256u));

    app.add_subcommand("programs", "list the vertex programs with their In, Globals and Out");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);  // prints help/version (code 0) or the error
        return code == 0 ? 0 : kExitBadInput;
    }
    try {
        if (render->parsed()) return run_render(render_scene, ra);
        if (info->parsed()) return run_info(info_scene);
        if (trade->parsed()) return run_tradeoff(tradeoff_scene, ta);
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
