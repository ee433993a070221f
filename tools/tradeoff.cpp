#include "tradeoff.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "scenes/procedural.hpp"
#include "tools/image_io.hpp"

namespace softvs::tradeoff {
namespace {

using programs::Shading;

Config make(std::string name, auto&& edit) {
    Config c;
    c.name = std::move(name);
    edit(c);
    return c;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n == 0 ? 0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Renders and returns the float image and the median time of the timed frames.
std::pair<RenderTarget, double> render_timed(const scenes::Scene& scene, scenes::RenderOptions opt,
                                             const Config& c, int runs) {
    opt.quality = c.quality;
    opt.format = c.color;
    opt.frames = 1 + std::max(1, runs);
    scenes::RenderResult r = scenes::render(scene, opt);
    const double ms = median(std::vector<double>(r.frame_ms.begin() + 1, r.frame_ms.end()));
    if (r.target.format() == ColorFormat::rgba32f) return {std::move(r.target), ms};
    RenderTarget f(r.target.width(), r.target.height(), ColorFormat::rgba32f);  // 8-bit, as float
    for (int y = 0; y < f.height(); ++y)
        for (int x = 0; x < f.width(); ++x) {
            const hlsl::float4 p = r.target.pixel(x, y);
            for (int ch = 0; ch < 4; ++ch) f.color_f32_row(y)[4 * x + ch] = p[ch];
        }
    return {std::move(f), ms};
}

OIIO::ImageBuf as_imagebuf(const RenderTarget& t) {
    OIIO::ImageSpec spec(t.width(), t.height(), 4, OIIO::TypeDesc::FLOAT);
    OIIO::ImageBuf b(spec);
    b.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, t.color_f32().data());
    return b;
}

std::string fixed(double v, int digits) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(digits) << v;
    return s.str();
}
std::string sci(double v) {
    std::ostringstream s;
    s << std::setprecision(3) << v;
    return s.str();
}
std::string psnr_text(double p) { return std::isinf(p) ? "inf" : fixed(p, 1); }

}  // namespace

std::vector<Config> standard_configs() {
    using scenes::SamplePattern;
    return {
        make("default", [](Config&) {}),
        make("subpixel 4", [](Config& c) { c.quality.raster.subpixel_bits = 4; }),
        make("subpixel 12", [](Config& c) { c.quality.raster.subpixel_bits = 12; }),
        make("subpixel 16", [](Config& c) { c.quality.raster.subpixel_bits = 16; }),
        make("float edges", [](Config& c) { c.quality.raster.float_edges = true; }),
        make("affine", [](Config& c) { c.quality.raster.affine = true; }),
        make("double", [](Config& c) { c.quality.arithmetic = programs::Arithmetic::float64; }),
        make("fast rsqrt", [](Config& c) { c.quality.arithmetic = programs::Arithmetic::fast_rsqrt; }),
        make("WIT float", [](Config& c) { c.quality.normal_matrix = NormalMatrix::inverse_transpose_float; }),
        make("cofactor", [](Config& c) { c.quality.normal_matrix = NormalMatrix::cofactor_sign; }),
        make("World (wrong)", [](Config& c) { c.quality.normal_matrix = NormalMatrix::world; }),
        make("4x ordered", [](Config& c) { c.quality.samples = 4; }),
        make("4x rotated",
             [](Config& c) { c.quality.samples = 4, c.quality.pattern = SamplePattern::rotated; }),
        make("16x ordered", [](Config& c) { c.quality.samples = 16; }),
        make("16x rotated",
             [](Config& c) { c.quality.samples = 16, c.quality.pattern = SamplePattern::rotated; }),
        make("per-pixel", [](Config& c) { c.quality.shading = Shading::per_pixel; }),
        make("reversed-Z", [](Config& c) { c.quality.reversed_z = true; }),
        make("8-bit colour", [](Config& c) { c.color = ColorFormat::rgba8; }),
    };
}

std::vector<Config> select(const std::string& names) {
    const std::vector<Config> all = standard_configs();
    std::vector<Config> out;
    std::stringstream in(names);
    for (std::string name; std::getline(in, name, ',');) {
        const auto it = std::find_if(all.begin(), all.end(), [&](const Config& c) { return c.name == name; });
        if (it == all.end()) {
            std::string known;
            for (const Config& c : all) known += (known.empty() ? "" : ", ") + c.name;
            throw std::invalid_argument("unknown configuration \"" + name + "\"; known: " + known);
        }
        out.push_back(*it);
    }
    return out;
}

Config reference(Shading shading, int width, int height) {
    Config c;
    c.name = shading == Shading::per_pixel ? "reference (per-pixel)" : "reference (per-vertex)";
    c.quality.samples = 64;  // n-rooks: unlike any pattern it judges (render.cpp)
    c.quality.pattern = scenes::SamplePattern::rotated;
    c.quality.arithmetic = programs::Arithmetic::float64;
    // 16 subpixel bits limit the image to 4096 px a side (fixed_point.hpp); 12 above.
    c.quality.raster.subpixel_bits = std::max(width, height) <= 4096 ? 16 : 12;
    c.quality.shading = shading;
    return c;
}

Errors compare(const RenderTarget& a, const RenderTarget& b, float threshold) {
    const OIIO::ImageBuf A = as_imagebuf(a), B = as_imagebuf(b);
    OIIO::ROI rgb = A.roi();
    rgb.chbegin = 0, rgb.chend = 3;
    const auto r = OIIO::ImageBufAlgo::compare(A, B, threshold, threshold, rgb);
    return {r.maxerror, r.rms_error, r.PSNR, long(r.nfail)};
}

Study run(const scenes::Scene& scene, const scenes::RenderOptions& base_in,
          const std::vector<Config>& configs, int runs,
          const std::function<void(std::size_t, std::size_t)>& progress) {
    const int w = base_in.width > 0 ? base_in.width : scene.width,
              h = base_in.height > 0 ? base_in.height : scene.height;
    for (const scenes::Object& o : scene.objects)
        if (!o.mesh->colors.empty())
            throw std::invalid_argument(
                "object \"" + o.name +
                "\" has vertex colours (COLOR_0): the trade-off study's reference (double, "
                "per pixel) is not compiled for vertex-coloured meshes");
    // The study holds four float images at once (the two references, the default's, the one being
    // judged: RGBA + depth) and compare()'s two OpenImageIO copies; each render gets what is left.
    constexpr std::uint64_t kHeldBytesPerPixel = 4 * (16 + 4) + 2 * 16;
    const std::uint64_t held = std::uint64_t(w) * std::uint64_t(h) * kHeldBytesPerPixel;
    if (held >= base_in.max_memory)
        throw scenes::LimitError(scene.source + ": the trade-off study at " + std::to_string(w) + "x" +
                                 std::to_string(h) + " holds about " + scenes::format_bytes(held) +
                                 " of images, more than the limit of " +
                                 scenes::format_bytes(base_in.max_memory) + "; raise it with --max-memory");
    scenes::RenderOptions base = base_in;
    base.max_memory -= held;
    const std::size_t steps = configs.size() + 2;
    if (progress) progress(0, steps);
    auto [ref_vertex, ref_vertex_ms] = render_timed(scene, base, reference(Shading::per_vertex, w, h), 1);
    if (progress) progress(1, steps);
    auto [ref_pixel, ref_pixel_ms] = render_timed(scene, base, reference(Shading::per_pixel, w, h), 1);
    Study s;
    s.model_error = compare(ref_vertex, ref_pixel);
    s.reference_ms = ref_pixel_ms;
    s.reference_subpixel_bits = reference(Shading::per_pixel, w, h).quality.raster.subpixel_bits;
    std::optional<RenderTarget> lesson;  // the default configuration's image, to show what a knob changes
    {
        Config d;
        lesson.emplace(render_timed(scene, base, d, 1).first);
    }
    for (std::size_t i = 0; i < configs.size(); ++i) {
        if (progress) progress(i + 2, steps);
        const auto [img, ms] = render_timed(scene, base, configs[i], runs);
        const RenderTarget& ref = configs[i].quality.shading == Shading::per_pixel ? ref_pixel : ref_vertex;
        s.rows.push_back({configs[i], ms, compare(img, ref), compare(img, *lesson, 0.0f)});
    }
    return s;
}

std::string markdown(const Study& s) {
    std::ostringstream o;
    o << "| configuration | ms (median) | max abs | RMSE | PSNR dB | px > 1/255 | px changed vs default | "
         "max change |\n"
      << "|---|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const Row& r : s.rows)
        o << "| " << r.config.name << " | " << fixed(r.median_ms, 2) << " | " << sci(r.error.max_abs) << " | "
          << sci(r.error.rmse) << " | " << psnr_text(r.error.psnr) << " | " << r.error.pixels_over_1_255
          << " | " << r.vs_default.pixels_over_1_255 << " | " << sci(r.vs_default.max_abs) << " |\n";
    o << "\nImplementation error: each configuration against the reference of its shading model "
         "(vertex stage and g_WIT in double, 64 n-rooks samples, "
      << s.reference_subpixel_bits << " subpixel bits, float colour; per-vertex or per-pixel).\n"
      << "Model error (per-vertex reference against per-pixel reference): max abs "
      << sci(s.model_error.max_abs) << ", RMSE " << sci(s.model_error.rmse) << ", PSNR "
      << psnr_text(s.model_error.psnr) << " dB, " << s.model_error.pixels_over_1_255
      << " px > 1/255. The per-pixel reference took " << fixed(s.reference_ms, 1) << " ms.\n";
    return o.str();
}

std::string csv(const Study& s) {
    std::ostringstream o;
    o << "configuration,arithmetic,normal_matrix,subpixel_bits,float_edges,affine,samples,pattern,shading,"
         "reversed_z,color,median_ms,max_abs,rmse,psnr,pixels_over_1_255,pixels_changed_vs_default,"
         "max_change_vs_default\n";
    auto psnr = [](double p) { return std::isinf(p) ? 999.0 : p; };  // 999: identical images
    for (const Row& r : s.rows) {
        const scenes::Quality& q = r.config.quality;
        const char* arithmetic = q.arithmetic == programs::Arithmetic::float64      ? "double"
                                 : q.arithmetic == programs::Arithmetic::fast_rsqrt ? "fast_rsqrt"
                                                                                    : "float";
        const char* normal = q.normal_matrix == NormalMatrix::inverse_transpose_float ? "wit_float"
                             : q.normal_matrix == NormalMatrix::cofactor_sign         ? "cofactor"
                             : q.normal_matrix == NormalMatrix::world                 ? "world"
                                                                                      : "wit_double";
        o << '"' << r.config.name << "\"," << arithmetic << ',' << normal << ',' << q.raster.subpixel_bits
          << ',' << (q.raster.float_edges ? 1 : 0) << ',' << (q.raster.affine ? 1 : 0) << ',' << q.samples
          << ',' << (q.pattern == scenes::SamplePattern::rotated ? "rotated" : "ordered") << ','
          << (q.shading == Shading::per_pixel ? "per_pixel" : "per_vertex") << ',' << (q.reversed_z ? 1 : 0)
          << ',' << (r.config.color == ColorFormat::rgba8 ? "rgba8" : "rgba32f") << ',' << r.median_ms << ','
          << r.error.max_abs << ',' << r.error.rmse << ',' << psnr(r.error.psnr) << ','
          << r.error.pixels_over_1_255 << ',' << r.vs_default.pixels_over_1_255 << ',' << r.vs_default.max_abs
          << '\n';
    }
    o << "\"model error (per-vertex vs per-pixel reference)\",,,,,,,,,,,," << s.model_error.max_abs << ','
      << s.model_error.rmse << ',' << psnr(s.model_error.psnr) << ',' << s.model_error.pixels_over_1_255
      << ",,\n";
    return o.str();
}

RenderTarget plot(const Study& s, const std::string& title) {
    constexpr int W = 1100, H = 720, L = 90, R = 260, T = 70, B = 70;            // margins: labels go right
    const std::string font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";  // Debian fonts-dejavu-core
    OIIO::ImageBuf img(OIIO::ImageSpec(W, H, 3, OIIO::TypeDesc::FLOAT));
    const float white[3] = {1, 1, 1}, black[3] = {0, 0, 0}, grey[3] = {0.8f, 0.8f, 0.8f},
                red[3] = {0.85f, 0.1f, 0.1f}, blue[3] = {0.1f, 0.3f, 0.8f};
    OIIO::ImageBufAlgo::fill(img, white);
    // Log axes over the data's range; a zero error sits on the floor of the y axis.
    constexpr double kFloor = 1e-6;
    double tmin = 1e30, tmax = 0, emin = 1e30, emax = 0;
    for (const Row& r : s.rows) {
        tmin = std::min(tmin, r.median_ms), tmax = std::max(tmax, r.median_ms);
        emin = std::min(emin, std::max(kFloor, r.error.rmse)),
        emax = std::max(emax, std::max(kFloor, r.error.rmse));
    }
    const double lt0 = std::floor(std::log10(std::max(tmin, 1e-3))),
                 lt1 = std::ceil(std::log10(std::max(tmax, 1e-3)) + 1e-9);
    const double le0 = std::floor(std::log10(emin)), le1 = std::ceil(std::log10(emax) + 1e-9);
    auto px = [&](double ms) {
        return L + int((std::log10(std::max(ms, 1e-3)) - lt0) / std::max(lt1 - lt0, 1.0) * (W - L - R));
    };
    auto py = [&](double e) {
        return H - B - int((std::log10(std::max(e, kFloor)) - le0) / std::max(le1 - le0, 1.0) * (H - T - B));
    };
    auto text = [&](int x, int y, const std::string& t, const float* c, int size = 14) {
        if (!OIIO::ImageBufAlgo::render_text(img, x, y, t, size, font, OIIO::cspan<float>(c, 3)))
            throw ImageError("the trade-off plot: cannot draw its labels with " + font + ": " +
                             img.geterror() + " (install fonts-dejavu-core)");
    };
    for (double d = lt0; d <= lt1 + 1e-9; ++d) {  // decades, with grid lines
        const int x = px(std::pow(10.0, d));
        OIIO::ImageBufAlgo::render_line(img, x, T, x, H - B, OIIO::cspan<float>(grey, 3));
        text(x - 14, H - B + 20, sci(std::pow(10.0, d)), black);
    }
    for (double d = le0; d <= le1 + 1e-9; ++d) {
        const int y = py(std::pow(10.0, d));
        OIIO::ImageBufAlgo::render_line(img, L, y, W - R, y, OIIO::cspan<float>(grey, 3));
        text(10, y + 5, sci(std::pow(10.0, d)), black);
    }
    OIIO::ImageBufAlgo::render_box(img, L, T, W - R, H - B, OIIO::cspan<float>(black, 3));
    text(L, 26, title, black, 18);
    text((W - R) / 2 - 80, H - 20, "median frame time, ms (log)", black, 15);
    text(10, T - 14, "RMSE vs reference (log)", black, 15);

    // The Pareto front: points with no other point both at most as slow and at most as wrong.
    std::vector<std::size_t> front;
    for (std::size_t i = 0; i < s.rows.size(); ++i) {
        bool dominated = false;
        for (std::size_t j = 0; j < s.rows.size() && !dominated; ++j)
            dominated =
                j != i && s.rows[j].median_ms <= s.rows[i].median_ms &&
                s.rows[j].error.rmse <= s.rows[i].error.rmse &&
                (s.rows[j].median_ms < s.rows[i].median_ms || s.rows[j].error.rmse < s.rows[i].error.rmse);
        if (!dominated) front.push_back(i);
    }
    std::sort(front.begin(), front.end(),
              [&](std::size_t a, std::size_t b) { return s.rows[a].median_ms < s.rows[b].median_ms; });
    for (std::size_t k = 1; k < front.size(); ++k)
        OIIO::ImageBufAlgo::render_line(img, px(s.rows[front[k - 1]].median_ms),
                                        py(s.rows[front[k - 1]].error.rmse), px(s.rows[front[k]].median_ms),
                                        py(s.rows[front[k]].error.rmse), OIIO::cspan<float>(red, 3));
    for (std::size_t i = 0; i < s.rows.size(); ++i) {
        const bool on_front = std::find(front.begin(), front.end(), i) != front.end();
        const int x = px(s.rows[i].median_ms), y = py(s.rows[i].error.rmse);
        OIIO::ImageBufAlgo::render_box(img, x - 4, y - 4, x + 4, y + 4,
                                       OIIO::cspan<float>(on_front ? red : blue, 3), true);
        text(x + 8, y + 5, std::to_string(i + 1), on_front ? red : blue, 13);
        text(W - R + 12, T + 18 + int(i) * 20, std::to_string(i + 1) + "  " + s.rows[i].config.name,
             on_front ? red : blue, 13);
    }
    text(W - R + 12, T + 30 + int(s.rows.size()) * 20, "red: Pareto front", red, 13);
    RenderTarget out(W, H, ColorFormat::rgba8);
    std::vector<float> rgb(std::size_t(W) * H * 3);
    img.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, rgb.data());
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            std::uint8_t* p = out.color_u8_row(y) + 4 * x;
            for (int c = 0; c < 3; ++c) p[c] = to_unorm8(rgb[(std::size_t(y) * W + x) * 3 + c]);
            p[3] = 255;
        }
    return out;
}

std::vector<TessellationRow> tessellation_sweep(const scenes::Scene& scene, const scenes::RenderOptions& base,
                                                const std::vector<std::pair<int, int>>& segments, int runs) {
    std::vector<TessellationRow> rows;
    for (const auto& [u, v] : segments) {
        scenes::Scene s = scene;
        const auto mesh = std::make_shared<const Mesh>(scenes::make_uv_sphere(u, v));
        for (scenes::Object& o : s.objects) o.mesh = mesh;
        Config vertex, pixel;
        pixel.quality.shading = Shading::per_pixel;
        auto [a, ms_vertex] = render_timed(s, base, vertex, runs);
        auto [b, ms_pixel] = render_timed(s, base, pixel, runs);
        rows.push_back({u, v, mesh->triangle_count() * s.objects.size(), ms_vertex, ms_pixel, compare(a, b)});
    }
    return rows;
}

std::string markdown(const std::vector<TessellationRow>& rows) {
    std::ostringstream o;
    o << "| sphere segments | triangles | per-vertex ms | per-pixel ms | model error: max abs | RMSE | PSNR "
         "dB | px > "
         "1/255 |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const TessellationRow& r : rows)
        o << "| " << r.u << "x" << r.v << " | " << r.triangles << " | " << fixed(r.per_vertex_ms, 2) << " | "
          << fixed(r.per_pixel_ms, 2) << " | " << sci(r.model_error.max_abs) << " | "
          << sci(r.model_error.rmse) << " | " << psnr_text(r.model_error.psnr) << " | "
          << r.model_error.pixels_over_1_255 << " |\n";
    return o.str();
}

}  // namespace softvs::tradeoff
