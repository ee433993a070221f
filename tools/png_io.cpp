#include "tools/png_io.hpp"

#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <vector>

namespace softvs::png {
namespace {

// zlib level 6 without row filters: a third of the time of OpenImageIO's PNG writer for files 4-27%
// larger. A 1920x1080 RGBA8 render (the lesson's scene; the 1M-triangle grid), medians of 9 on the
// 2-core VM: OpenImageIO (libpng, adaptive filters, level 6) 96 / 84 ms for 118.9 / 166.2 kB; this
// 33 / 35 ms for 124.0 / 210.4 kB (640x480: 4.4 ms); libpng's adaptive filters at level 6 85 / 73 ms
// for OpenImageIO's sizes; level 1 without filters 17 ms for 261 / 290 kB (twice the size, for the
// goldens in git too). libspng 0.7.3 is as fast without filters (the same sizes) and 1.4-1.7x slower
// with them; libpng is softvs's golden decoder already (library/testing.cpp): no new dependency.
constexpr int kZlibLevel = 6;

// libpng reports errors by longjmp to the function that called setjmp: that function holds no
// object with a destructor, and everything it calls that is C++ returns before libpng can jump.
struct Failure {
    char message[256] = "";
};
void on_error(png_structp png, png_const_charp message) {
    std::snprintf(static_cast<Failure*>(png_get_error_ptr(png))->message, sizeof Failure::message, "%s",
                  message);
    png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}

void append(png_structp png, png_bytep data, std::size_t n) {
    bool ok = true;
    try {
        static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), n);
    } catch (...) {
        ok = false;
    }
    if (!ok) png_error(png, "out of memory");
}
void flush(png_structp) {}

// The row as OpenImageIO's PNG writer stores it: colour (c * 255) / a in integers, clamped to 255,
// where 0 < a < 255 (its deassociateAlpha); the row itself when no pixel has such an alpha.
const std::uint8_t* unpremultiplied(const std::uint8_t* row, int width, std::uint8_t* scratch) {
    bool partial = false;
    for (int x = 0; x < width && !partial; ++x) partial = row[4 * x + 3] != 0 && row[4 * x + 3] != 255;
    if (!partial) return row;
    for (int x = 0; x < width; ++x) {
        const unsigned a = row[4 * x + 3];
        for (int c = 0; c < 3; ++c)
            scratch[4 * x + c] = a ? std::uint8_t(std::min(255u, row[4 * x + c] * 255u / a)) : row[4 * x + c];
        scratch[4 * x + 3] = std::uint8_t(a);
    }
    return scratch;
}

bool write_rows(png_structp png, png_infop info, const std::uint8_t* rgba, int width, int height,
                std::uint8_t* scratch, std::string& out) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_set_write_fn(png, &out, append, flush);
    png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGB_ALPHA,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, kZlibLevel);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
    char key[] = "Software", value[] = "softvs";
    png_text text{};
    text.compression = PNG_TEXT_COMPRESSION_NONE, text.key = key, text.text = value;
    png_set_text(png, info, &text, 1);
    png_write_info(png, info);
    const std::size_t stride = std::size_t(width) * 4;
    for (int y = 0; y < height; ++y) png_write_row(png, unpremultiplied(rgba + y * stride, width, scratch));
    png_write_end(png, info);
    return true;
}

// What read_plain decodes; anything else is OpenImageIO's. An sRGB chunk changes nothing OpenImageIO
// 2.4 reads (every value and alpha checked; libpng then reports the sRGB gamma and chromaticities
// too); gamma without it, a profile, significant bits or a transparent colour might.
bool plain(png_structp png, png_infop info) {
    const int type = png_get_color_type(png, info);
    const png_uint_32 srgb = png_get_valid(png, info, PNG_INFO_sRGB) ? PNG_INFO_gAMA | PNG_INFO_cHRM : 0;
    const png_uint_32 unplain =
        (PNG_INFO_tRNS | PNG_INFO_gAMA | PNG_INFO_cHRM | PNG_INFO_iCCP | PNG_INFO_sBIT) & ~srgb;
    const bool colour_managed = png_get_valid(png, info, unplain) != 0;
    return png_get_bit_depth(png, info) == 8 && png_get_interlace_type(png, info) == PNG_INTERLACE_NONE &&
           (type == PNG_COLOR_TYPE_GRAY || type == PNG_COLOR_TYPE_GRAY_ALPHA || type == PNG_COLOR_TYPE_RGB ||
            type == PNG_COLOR_TYPE_RGB_ALPHA) &&
           !colour_managed;
}

struct Source {
    const std::string& bytes;
    std::size_t at = 0;
};
void take(png_structp png, png_bytep data, std::size_t n) {
    Source& s = *static_cast<Source*>(png_get_io_ptr(png));
    if (s.bytes.size() - s.at < n) png_error(png, "the file ends early");
    std::memcpy(data, s.bytes.data() + s.at, n);
    s.at += n;
}

// One row as OpenImageIO reads it: colour times alpha in integers (its associateAlpha), then
// v * (1/255.f) (its uint8 to float conversion).
void to_float(const std::uint8_t* row, int width, int channels, bool alpha, float* out) {
    constexpr float kScale = 1.0f / 255;
    for (int x = 0; x < width; ++x, row += channels, out += channels)
        for (int c = 0; c < channels; ++c) {
            const bool colour = alpha && c != channels - 1;
            out[c] = float(colour ? row[c] * unsigned(row[channels - 1]) / 255u : row[c]) * kScale;
        }
}

enum class Decoded { ok, not_plain, too_large, failed };

Decoded decode(png_structp png, png_infop info, Source& source, ImageFile& img,
               std::vector<std::uint8_t>& row) {
    if (setjmp(png_jmpbuf(png))) return Decoded::failed;
    png_set_read_fn(png, &source, take);
    png_read_info(png, info);
    if (!plain(png, info)) return Decoded::not_plain;
    img.width = int(png_get_image_width(png, info)), img.height = int(png_get_image_height(png, info));
    img.channels = png_get_channels(png, info);
    const bool alpha = (png_get_color_type(png, info) & PNG_COLOR_MASK_ALPHA) != 0;
    img.pixels.resize(std::size_t(img.width) * img.height * img.channels);
    row.resize(std::size_t(img.width) * img.channels);
    for (int y = 0; y < img.height; ++y) {
        png_read_row(png, row.data(), nullptr);
        to_float(row.data(), img.width, img.channels, alpha,
                 img.pixels.data() + std::size_t(y) * img.width * img.channels);
    }
    png_read_end(png, nullptr);
    return Decoded::ok;
}

// Any PNG as straight RGBA-like samples: palettes, low-bit grey and transparent colours expanded,
// interlacing undone; 8 or 16 bits per sample, as stored (no gamma applied). `raw` is the caller's.
Decoded decode_any(png_structp png, png_infop info, Source& source, ImageFile& img,
                   std::vector<std::uint8_t>& raw, int& depth, std::uint64_t max_texels) {
    if (setjmp(png_jmpbuf(png))) return Decoded::failed;
    png_set_read_fn(png, &source, take);
    png_read_info(png, info);
    const int type = png_get_color_type(png, info);
    if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (type == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(png, info) < 8) png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
    const int passes = png_set_interlace_handling(png);
    png_read_update_info(png, info);
    img.width = int(png_get_image_width(png, info)), img.height = int(png_get_image_height(png, info));
    img.channels = png_get_channels(png, info);
    depth = png_get_bit_depth(png, info);
    if (std::uint64_t(img.width) * std::uint64_t(img.height) > max_texels) return Decoded::too_large;
    const std::size_t row_bytes = png_get_rowbytes(png, info);
    raw.resize(row_bytes * std::size_t(img.height));
    for (int pass = 0; pass < passes; ++pass)
        for (int y = 0; y < img.height; ++y)
            png_read_row(png, raw.data() + row_bytes * std::size_t(y), nullptr);
    png_read_end(png, nullptr);
    return Decoded::ok;
}

// The file's first `at_most` bytes.
std::string read_file(const std::filesystem::path& file, std::size_t at_most) {
    std::ifstream in(file, std::ios::binary | std::ios::ate);
    const std::streamoff size = in ? std::streamoff(in.tellg()) : -1;
    if (size < 0) throw ImageError(file.string() + ": cannot read: " + std::strerror(errno));
    std::string bytes(std::min(std::size_t(size), at_most), '\0');
    in.seekg(0);
    in.read(bytes.data(), std::streamsize(bytes.size()));
    bytes.resize(std::size_t(in.gcount()));
    return bytes;
}

}  // namespace

std::string encode_rgba8(const std::filesystem::path& file, std::span<const std::uint8_t> rgba, int width,
                         int height) {
    Failure failure;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &failure, on_error, on_warning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    std::vector<std::uint8_t> scratch(std::size_t(width) * 4);
    std::string out;
    const bool ok = info && write_rows(png, info, rgba.data(), width, height, scratch.data(), out);
    png_destroy_write_struct(&png, &info);
    if (!ok)
        throw ImageError(file.string() + ": encoding failed: " + (info ? failure.message : "out of memory"));
    return out;
}

std::optional<ImageFile> read_plain(const std::filesystem::path& file) {
    constexpr std::size_t kSignature = 8;
    const std::string head = read_file(file, kSignature);
    if (head.size() < kSignature ||
        png_sig_cmp(reinterpret_cast<png_const_bytep>(head.data()), 0, kSignature))
        return std::nullopt;
    const std::string bytes = read_file(file, std::numeric_limits<std::size_t>::max());
    Failure failure;
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &failure, on_error, on_warning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!info) {
        png_destroy_read_struct(&png, nullptr, nullptr);
        throw ImageError(file.string() + ": cannot read: out of memory");
    }
    Source source{bytes};
    ImageFile img;
    std::vector<std::uint8_t> row;
    Decoded d = Decoded::failed;
    try {
        d = decode(png, info, source, img, row);
    } catch (...) {  // std::bad_alloc from the pixels' allocation
        png_destroy_read_struct(&png, &info, nullptr);
        throw;
    }
    png_destroy_read_struct(&png, &info, nullptr);
    if (d == Decoded::failed) throw ImageError(file.string() + ": cannot read: " + failure.message);
    if (d == Decoded::not_plain) return std::nullopt;
    return img;
}

ImageFile decode_texture(const std::string& bytes, const std::string& name, std::uint64_t max_texels) {
    Failure failure;
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &failure, on_error, on_warning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!info) {
        png_destroy_read_struct(&png, nullptr, nullptr);
        throw ImageError(name + ": cannot decode: out of memory");
    }
    Source source{bytes};
    ImageFile img;
    std::vector<std::uint8_t> raw;
    int depth = 8;
    Decoded d = Decoded::failed;
    try {
        d = decode_any(png, info, source, img, raw, depth, max_texels);
    } catch (...) {  // std::bad_alloc from the rows' allocation
        png_destroy_read_struct(&png, &info, nullptr);
        throw;
    }
    png_destroy_read_struct(&png, &info, nullptr);
    if (d == Decoded::too_large)
        throw ImageTooLarge(name + ": an image of " + std::to_string(img.width) + " x " +
                                std::to_string(img.height) + " texels is larger than may be decoded",
                            img.width, img.height);
    if (d != Decoded::ok) throw ImageError(name + ": cannot decode the PNG: " + failure.message);
    const std::size_t samples = std::size_t(img.width) * std::size_t(img.height) * std::size_t(img.channels);
    img.pixels.resize(samples);
    if (depth == 16)  // big-endian samples
        for (std::size_t i = 0; i < samples; ++i)
            img.pixels[i] = float(unsigned(raw[2 * i]) << 8 | raw[2 * i + 1]) * (1.0f / 65535);
    else
        for (std::size_t i = 0; i < samples; ++i) img.pixels[i] = float(raw[i]) * (1.0f / 255);
    return img;
}

}  // namespace softvs::png
