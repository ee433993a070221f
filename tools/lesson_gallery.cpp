#include "lesson_gallery.hpp"

#include <cmath>
#include <memory>
#include <sstream>

#include "rasterizer/normal_matrix.hpp"
#include "scenes/explain.hpp"
#include "scenes/procedural.hpp"
#include "scenes/views.hpp"
#include "tools/view_legend.hpp"

namespace softvs::lesson {
namespace {

const char* const kSphere = "lesson_nonuniform_sphere.json";

struct Maker {
    const Options& options;
    scenes::Scene scene;

    scenes::RenderOptions render_options(const std::string& program) const {
        scenes::RenderOptions o;
        o.width = options.width, o.height = options.height, o.threads = options.threads, o.program = program;
        o.keep_depth = false;
        return o;
    }
    std::string command(const std::string& args) const {
        return "softvs render scenes/" + std::string(kSphere) + " " + args + " --size " +
               std::to_string(options.width) + "x" + std::to_string(options.height) + " -o OUT.png";
    }
    Picture image(const std::string& file, const std::string& program, const std::string& what,
                  scenes::Quality quality = {}) const {
        scenes::RenderOptions o = render_options(program);
        o.quality = quality;
        return {file, what + "\n" + command("--program " + program), scenes::render_scene(scene, o).target};
    }
    Picture view(const std::string& file, const std::string& program, const std::string& view_name,
                 const std::string& what) const {
        const scenes::View v = *scenes::parse_view(view_name);
        scenes::ViewImage i =
            scenes::render_view(scene, render_options(program), v, scenes::value_name(view_name));
        return {file, what + "\n" + command("--program " + program + " --view \"" + view_name + "\""),
                i.scale ? cli::with_legend(i.image, *i.scale) : std::move(i.image)};
    }
    // The image's centre pixel, on the sphere.
    Trace pixel(const std::string& program) const {
        const int x = options.width / 2, y = options.height / 2;
        const std::string at = std::to_string(x) + "," + std::to_string(y);
        return {"Pixel " + at + " with " + program,
                "softvs explain scenes/" + std::string(kSphere) + " --program " + program + " --size " +
                    std::to_string(options.width) + "x" + std::to_string(options.height) + " --pixel " + at,
                scenes::to_text(scenes::explain_pixel(scene, render_options(program), x, y))};
    }
    Trace vertex(const std::string& program, std::size_t index, const std::string& why) const {
        const scenes::VertexExplanation e =
            scenes::explain_vertex(scene, render_options(program), "0", index);
        return {"Vertex " + std::to_string(index) + " with " + program + ": " + why,
                "softvs explain scenes/" + std::string(kSphere) + " --program " + program + " --vertex \"" +
                    e.object + ":" + std::to_string(index) + "\"",
                scenes::to_text(e)};
    }
};

// The vertex whose normals by World and by g_WIT are furthest apart, and the one whose N.L by g_WIT
// is nearest -0.5 (on the dark side, where Half-Lambert and its clamped reading part ways).
std::pair<std::size_t, std::size_t> chosen_vertices(const Maker& m) {
    const std::vector<scenes::SceneDraw> draws =
        scenes::scene_draws(m.scene, m.render_options(""), m.options.width, m.options.height);
    const ObjectState& s = draws[0].state;
    const hlsl::double4x4 wit = normal_matrix(s.world, s.normal_method);
    std::size_t widest = 0, dark = 0;
    double widest_angle = -1, dark_gap = INFINITY;
    const std::vector<hlsl::float3>& normals = draws[0].mesh->normals;
    for (std::size_t i = 0; i < normals.size(); ++i) {
        const NormalsCompared n = compare_normal(hlsl::double3(normals[i]), s.world, wit);
        if (n.angle_degrees > widest_angle) widest_angle = n.angle_degrees, widest = i;
        if (const double gap = std::abs(glm::dot(n.by_wit, -s.light_dir) + 0.5); gap < dark_gap)
            dark_gap = gap, dark = i;
    }
    return {widest, dark};
}

Section wrong_normal(const Maker& m, std::size_t vertex) {
    Section s{"The wrong normal, and g_WIT",
              "The sphere is scaled by (2, 0.5, 1). lambert_world transforms the normal by World, as a "
              "position; lambert_wit by g_WIT, the inverse-transpose of World that the CPU computes once per "
              "object. Only the second stays perpendicular to the surface, so only it is lit right.",
              {},
              {}};
    s.pictures.push_back(m.image("wrong_normal_lambert_world.png", "lambert_world",
                                 "N = normalize(mul(normal, World)): wrong"));
    s.pictures.push_back(
        m.image("wrong_normal_lambert_wit.png", "lambert_wit", "N = normalize(mul(normal, g_WIT)): right"));
    s.pictures.push_back(
        m.view("wrong_normal_normals_world.png", "lambert_world", "normals", "lambert_world's N as colour"));
    s.pictures.push_back(
        m.view("wrong_normal_normals_wit.png", "lambert_wit", "normals", "lambert_wit's N as colour"));
    s.pictures.push_back(m.view("wrong_normal_gwit_error.png", "lambert_wit", "gwit-error",
                                "the angle between the two normals, per vertex"));
    s.traces.push_back(m.vertex("lambert_world", vertex, "where the two normals are furthest apart"));
    s.traces.push_back(m.vertex("lambert_wit", vertex, "the same vertex, lit right"));
    for (const char* program : {"lambert_world", "lambert_wit"}) s.traces.push_back(m.pixel(program));
    return s;
}

Section half_lambert_steps(const Maker& m, std::size_t vertex) {
    Section s{
        "Half-Lambert, step by step",
        "half_lambert takes the cosine N.L unclamped, multiplies it by 0.5, adds 0.5 and squares: [-1, 1] "
        "becomes [0, 1] and the light wraps around the dark side. Grey is a value >= 0, blue a value "
        "below 0. Read with the cosine clamped first (half_lambert_clamped), the whole dark side is a "
        "flat 0.25.",
        {},
        {}};
    const char* steps[][3] = {{"half_lambert_1_cosine.png", "value:N.L", "1. d = N.L, unclamped"},
                              {"half_lambert_2_times_half.png", "value:d * 0.5", "2. d = d * 0.5"},
                              {"half_lambert_3_plus_half.png", "value:d + 0.5", "3. d = d + 0.5"},
                              {"half_lambert_4_squared.png", "value:d * d", "4. d = d * d"}};
    for (const auto& [file, name, what] : steps)
        s.pictures.push_back(m.view(file, "half_lambert", name, what));
    s.pictures.push_back(m.image("half_lambert_result.png", "half_lambert", "the result: Half-Lambert"));
    s.pictures.push_back(m.image("half_lambert_clamped.png", "half_lambert_clamped", "the clamped reading"));
    s.pictures.push_back(m.image("half_lambert_lambert.png", "lambert_wit", "Lambert, for comparison"));
    s.traces.push_back(m.vertex("half_lambert", vertex, "on the dark side, N.L near -0.5"));
    s.traces.push_back(m.vertex("half_lambert_clamped", vertex, "the same vertex, clamped first"));
    return s;
}

Section gouraud_against_per_pixel(const Maker& m) {
    Section s{"Gouraud against per-pixel",
              "lambert_wit lights each vertex and the rasterizer interpolates the colours (Gouraud); per "
              "pixel, the same program runs on the interpolated inputs instead. On 8 x 4 segments the "
              "facets and the smeared highlight show; on 64 x 32 the two nearly agree.",
              {},
              {}};
    for (const auto& [u, v] : {std::pair{8, 4}, std::pair{64, 32}}) {
        Maker coarse{m.options, m.scene};
        const auto mesh = std::make_shared<const Mesh>(scenes::make_uv_sphere(u, v));
        for (scenes::Object& o : coarse.scene.objects) o.mesh = mesh;
        const std::string seg = std::to_string(u) + "x" + std::to_string(v);
        scenes::Quality per_pixel;
        per_pixel.shading = Shading::per_pixel;
        Picture gouraud =
            coarse.image("gouraud_" + seg + "_vertex.png", "lambert_wit", seg + " segments, per vertex");
        Picture pixel = coarse.image("gouraud_" + seg + "_pixel.png", "lambert_wit",
                                     seg + " segments, per pixel", per_pixel);
        gouraud.caption += " (the scene's sphere with " + seg + " segments)";
        pixel.caption += " --shading pixel (the scene's sphere with " + seg + " segments)";
        s.pictures.push_back(std::move(gouraud));
        s.pictures.push_back(std::move(pixel));
        if (u == 8) {
            const int x = m.options.width / 2, y = m.options.height / 2;
            s.traces.push_back(
                {"Pixel " + std::to_string(x) + "," + std::to_string(y) + " of the 8x4 sphere, per vertex",
                 "softvs explain (the 8x4 sphere) --program lambert_wit --pixel " + std::to_string(x) + "," +
                     std::to_string(y),
                 scenes::to_text(
                     scenes::explain_pixel(coarse.scene, coarse.render_options("lambert_wit"), x, y))});
        }
    }
    return s;
}

std::string escaped(const std::string& text) {
    std::string out;
    for (char c : text)
        out += c == '&'   ? "&amp;"
               : c == '<' ? "&lt;"
               : c == '>' ? "&gt;"
               : c == '"' ? "&quot;"
                          : std::string(1, c);
    return out;
}

std::string base64(const std::string& bytes) {
    static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
        std::uint32_t v = 0;
        for (std::size_t k = 0; k < 3; ++k) v = (v << 8) | (k < n ? std::uint8_t(bytes[i + k]) : 0u);
        for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63] : '=';
    }
    return out;
}

}  // namespace

std::vector<Section> make_gallery(const Options& options) {
    const Maker m{options, scenes::load_scene(options.scenes / kSphere)};
    const auto [widest, dark] = chosen_vertices(m);
    return {wrong_normal(m, widest), half_lambert_steps(m, dark), gouraud_against_per_pixel(m)};
}

std::string to_html(const std::vector<Section>& sections, std::string (*png)(const RenderTarget&)) {
    std::ostringstream h;
    h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<title>softvs: the lesson, inside the pipeline</title>\n<style>\n"
         "body { font-family: sans-serif; margin: 2em; max-width: 1400px; color: #222; }\n"
         "figure { display: inline-block; margin: 0 1em 1em 0; vertical-align: top; max-width: 340px; }\n"
         "figcaption { font-size: 0.85em; white-space: pre-wrap; }\n"
         "pre { background: #f4f4f4; padding: 0.8em; font-size: 0.8em; overflow-x: auto; }\n"
         "</style>\n</head>\n<body>\n<h1>The lesson, inside the pipeline</h1>\n"
         "<p>Every picture here was drawn by softvs (<code>softvs lesson --out DIR</code>); the caption says "
         "the command that draws it alone. The traces are <code>softvs explain</code>'s: the values the "
         "renderer computed, not recomputed beside it.</p>\n";
    for (const Section& s : sections) {
        h << "<section>\n<h2>" << escaped(s.title) << "</h2>\n<p>" << escaped(s.text) << "</p>\n";
        for (const Picture& p : s.pictures)
            h << "<figure><img src=\"data:image/png;base64," << base64(png(p.image)) << "\" width=\""
              << p.image.width() << "\" height=\"" << p.image.height() << "\" alt=\"" << escaped(p.file)
              << "\"><figcaption>" << escaped(p.caption) << "</figcaption></figure>\n";
        for (const Trace& t : s.traces)
            h << "<details><summary>" << escaped(t.title) << "</summary>\n<pre>$ " << escaped(t.command)
              << "\n\n"
              << escaped(t.text) << "</pre></details>\n";
        h << "</section>\n";
    }
    // Says on the page (and on the console, for a test in a headless browser) whether every image loaded.
    h << "<script>\nwindow.addEventListener('load', () => {\n"
         "  const bad = Array.from(document.images).filter(i => !i.complete || i.naturalWidth === 0);\n"
         "  if (bad.length) console.error('images that did not load: ' + bad.map(i => i.alt).join(', '));\n"
         "  document.body.dataset.imagesLoaded = String(document.images.length - bad.length);\n"
         "});\n</script>\n</body>\n</html>\n";
    return h.str();
}

}  // namespace softvs::lesson
