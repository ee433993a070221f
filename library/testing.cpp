#include "softvs/testing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include <png.h>

#include "tools/image_io.hpp"

namespace softvs::testing {
namespace {

std::filesystem::path output_directory() {
    const char* dir = std::getenv("SOFTVS_TEST_OUTPUT");
    return dir && *dir ? std::filesystem::path(dir) : std::filesystem::path("softvs-test-output");
}

bool update_requested() {
    const char* v = std::getenv("SOFTVS_UPDATE_GOLDEN");
    return v && std::string(v) == "1";
}

std::string format(const hlsl::float4& c) {
    std::ostringstream s;
    s << "(" << c.r << ", " << c.g << ", " << c.b << ", " << c.a << ")";
    return s.str();
}

double largest_difference(const hlsl::float4& a, const hlsl::float4& b) {
    double d = 0;
    for (int k = 0; k < 4; ++k) d = std::max(d, std::fabs(double(a[k]) - double(b[k])));
    return d;
}

// The golden as float RGBA (a grey or RGB file gets alpha 1 and repeated channels as OIIO reads them).
std::vector<hlsl::float4> read_rgba(const std::filesystem::path& file, int& width, int& height) {
    const ImageFile f = read_image(file);
    width = f.width, height = f.height;
    std::vector<hlsl::float4> px(std::size_t(f.width) * f.height);
    for (std::size_t i = 0; i < px.size(); ++i) {
        const float* p = f.pixels.data() + i * f.channels;
        hlsl::float4 c(0, 0, 0, 1);
        for (int k = 0; k < std::min(f.channels, 4); ++k) c[k] = p[k];
        if (f.channels < 3) c.g = c.b = c.r;
        px[i] = c;
    }
    return px;
}

// A PNG golden as 8-bit RGBA, decoded by libpng's simplified API: a general image library's open
// took 1.9 ms, three times a 256x256 render (bench_testing), and a suite opens one golden per test.
bool read_png_rgba8(const std::filesystem::path& file, int& width, int& height,
                    std::vector<std::uint8_t>& px) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&image, file.c_str())) return false;
    image.format = PNG_FORMAT_RGBA;
    px.resize(PNG_IMAGE_SIZE(image));
    if (!png_image_finish_read(&image, nullptr, px.data(), 0, nullptr)) {
        png_image_free(&image);
        return false;
    }
    width = int(image.width), height = int(image.height);
    return true;
}

// The golden's pixels as float RGBA, from its RGBA8 bytes when it is an 8-bit PNG already read.
std::vector<hlsl::float4> golden_pixels(const std::filesystem::path& file,
                                        const std::vector<std::uint8_t>& bytes, int& width, int& height) {
    if (bytes.empty()) return read_rgba(file, width, height);
    std::vector<hlsl::float4> px(bytes.size() / 4);
    for (std::size_t i = 0; i < px.size(); ++i)
        px[i] = hlsl::float4(bytes[4 * i], bytes[4 * i + 1], bytes[4 * i + 2], bytes[4 * i + 3]) / 255.0f;
    return px;
}

bool is_png(const std::filesystem::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".png";
}

// |actual - expected| per channel, scaled so that the largest difference is white; alpha 1.
RenderTarget difference_image(const Image& image, const std::vector<hlsl::float4>& expected, double largest) {
    RenderTarget d(image.width(), image.height(), ColorFormat::rgba8);
    std::uint8_t* px = d.color_u8_row(0);
    const double scale = largest > 0 ? 1.0 / largest : 1.0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            const std::size_t i = std::size_t(y) * image.width() + x;
            const hlsl::float4 a = image.pixel(x, y);
            for (int k = 0; k < 3; ++k)
                px[4 * i + k] = to_unorm8(float(std::fabs(a[k] - expected[i][k]) * scale));
            px[4 * i + 3] = 255;
        }
    return d;
}

}  // namespace

ImageComparison compare_with_golden(const Image& image, const std::filesystem::path& golden,
                                    double tolerance) {
    ImageComparison c;
    if (update_requested()) {
        if (golden.has_parent_path()) std::filesystem::create_directories(golden.parent_path());
        save(image, golden);
        c.passed = c.updated = true;
        c.message = "SOFTVS_UPDATE_GOLDEN=1: rewrote " + golden.string() + "; review it by eye";
        return c;
    }
    const std::filesystem::path dir = output_directory();
    const std::string stem = golden.stem().string();
    c.actual = dir / (stem + ".actual.png");
    auto write_actual = [&] {
        std::filesystem::create_directories(dir);
        save(image, c.actual);
    };
    if (!std::filesystem::exists(golden)) {
        write_actual();
        c.message = "the golden " + golden.string() + " does not exist; the actual image is " +
                    c.actual.string() +
                    " (run with SOFTVS_UPDATE_GOLDEN=1 to create the golden, then review it)";
        return c;
    }
    int w = 0, h = 0;
    std::vector<std::uint8_t> golden_bytes;
    if (is_png(golden) && !read_png_rgba8(golden, w, h, golden_bytes)) golden_bytes.clear();
    // The common case of a passing suite: the same bytes.
    if (image.format() == ColorFormat::rgba8 && w == image.width() && h == image.height() &&
        std::equal(golden_bytes.begin(), golden_bytes.end(), image.rgba8_pixels().begin(),
                   image.rgba8_pixels().end())) {
        c.passed = true;
        return c;
    }
    std::vector<hlsl::float4> expected = golden_pixels(golden, golden_bytes, w, h);
    if (w != image.width() || h != image.height()) {
        write_actual();
        c.message = "the image is " + std::to_string(image.width()) + "x" + std::to_string(image.height()) +
                    ", the golden " + golden.string() + " is " + std::to_string(w) + "x" + std::to_string(h) +
                    "; the actual image is " + c.actual.string();
        return c;
    }
    // An 8-bit image is compared in its own steps (a file's v/255 as OpenImageIO reads it need not be
    // the float the image's byte v gives; a PNG's bytes are in those steps already).
    if (image.format() == ColorFormat::rgba8 && golden_bytes.empty())
        for (hlsl::float4& e : expected)
            for (int k = 0; k < 4; ++k) e[k] = float(to_unorm8(e[k])) / 255.0f;
    double sum_sq = 0;
    std::vector<PixelDifference> all;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const hlsl::float4 a = image.pixel(x, y), e = expected[std::size_t(y) * w + x];
            const double d = largest_difference(a, e);
            for (int k = 0; k < 4; ++k) sum_sq += (double(a[k]) - e[k]) * (double(a[k]) - e[k]);
            c.max_difference = std::max(c.max_difference, d);
            if (d > tolerance) ++c.pixels_over, all.push_back({x, y, a, e, d});
        }
    c.rmse = std::sqrt(sum_sq / (4.0 * w * h));
    c.passed = c.pixels_over == 0;
    if (c.passed) return c;
    std::partial_sort(
        all.begin(), all.begin() + std::min<std::ptrdiff_t>(5, std::ssize(all)), all.end(),
        [](const PixelDifference& p, const PixelDifference& q) { return p.difference > q.difference; });
    c.worst.assign(all.begin(), all.begin() + std::min<std::ptrdiff_t>(5, std::ssize(all)));
    write_actual();
    c.expected = dir / (stem + ".expected.png");
    c.difference = dir / (stem + ".difference.png");
    std::filesystem::copy_file(golden, c.expected, std::filesystem::copy_options::overwrite_existing);
    write_color(c.difference, difference_image(image, expected, c.max_difference));
    std::ostringstream m;
    m << c.pixels_over << " pixels differ from " << golden.string() << " by more than " << tolerance
      << " (largest " << c.max_difference << ", RMSE " << c.rmse << ")\n  actual:     " << c.actual.string()
      << "\n  expected:   " << c.expected.string() << "\n  difference: " << c.difference.string()
      << "\n  worst pixels:";
    for (const PixelDifference& p : c.worst)
        m << "\n    (" << p.x << ", " << p.y << ") actual " << format(p.actual) << " expected "
          << format(p.expected);
    c.message = m.str();
    return c;
}

::testing::AssertionResult ImageNear(const char* image_expr, const char*, const char*, const Image& image,
                                     const std::filesystem::path& golden, double tolerance) {
    const ImageComparison c = compare_with_golden(image, golden, tolerance);
    if (c.passed) {
        if (c.updated) std::cerr << "softvs: " << c.message << "\n";
        return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << image_expr << ": " << c.message;
}

::testing::AssertionResult PixelNear(const char* image_expr, const char*, const char*, const char*,
                                     const char*, const Image& image, int x, int y,
                                     const hlsl::float4& expected, double tolerance) {
    if (x < 0 || y < 0 || x >= image.width() || y >= image.height())
        return ::testing::AssertionFailure()
               << image_expr << ": pixel (" << x << ", " << y << ") is outside the " << image.width() << "x"
               << image.height() << " image";
    const hlsl::float4 a = image.pixel(x, y);
    const double d = largest_difference(a, expected);
    if (d <= tolerance) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << image_expr << " at (" << x << ", " << y << ") is " << format(a) << ", expected "
           << format(expected) << " within " << tolerance << " (off by " << d << ")";
}

::testing::AssertionResult RegionsNear(const char* image_expr, const char*, const char*, const char*,
                                       const char*, const Image& image, const Region& a, const Region& b,
                                       Flip flip, double tolerance) {
    auto inside = [&](const Region& r) {
        return r.x >= 0 && r.y >= 0 && r.width > 0 && r.height > 0 && r.x + r.width <= image.width() &&
               r.y + r.height <= image.height();
    };
    if (!inside(a) || !inside(b) || a.width != b.width || a.height != b.height)
        return ::testing::AssertionFailure()
               << image_expr << ": the regions must be the same size and inside the " << image.width() << "x"
               << image.height() << " image";
    PixelDifference worst;
    long over = 0;
    for (int j = 0; j < a.height; ++j)
        for (int i = 0; i < a.width; ++i) {
            const int bi = flip == Flip::horizontal ? a.width - 1 - i : i;
            const int bj = flip == Flip::vertical ? a.height - 1 - j : j;
            const hlsl::float4 pa = image.pixel(a.x + i, a.y + j), pb = image.pixel(b.x + bi, b.y + bj);
            const double d = largest_difference(pa, pb);
            if (d > tolerance) ++over;
            if (d > worst.difference) worst = {a.x + i, a.y + j, pa, pb, d};
        }
    if (over == 0) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << image_expr << ": " << over << " pixels of the first region differ from "
           << "the second by more than " << tolerance << "; worst at (" << worst.x << ", " << worst.y
           << "): " << format(worst.actual) << " against " << format(worst.expected);
}

}  // namespace softvs::testing
