#include "image_io.hpp"

#include <algorithm>

#include "tools/oiio_loader.hpp"
#include "tools/png_io.hpp"

namespace softvs {
namespace {

namespace fs = std::filesystem;

std::string lower_extension(const fs::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

// The colour buffer as 8-bit RGBA: its own buffer, or `q` filled from the float one.
std::span<const std::uint8_t> rgba8(const RenderTarget& target, std::vector<std::uint8_t>& q) {
    if (target.format() == ColorFormat::rgba8) return target.color_u8();
    q.resize(target.color_f32().size());
    for (std::size_t i = 0; i < q.size(); ++i) q[i] = to_unorm8(target.color_f32()[i]);
    return q;
}

// The colour buffer as floats: its own buffer, or `f` filled from the 8-bit one (v / 255).
std::span<const float> rgba32f(const RenderTarget& target, std::vector<float>& f) {
    if (target.format() == ColorFormat::rgba32f) return target.color_f32();
    f.resize(target.color_u8().size());
    for (std::size_t i = 0; i < f.size(); ++i) f[i] = target.color_u8()[i] / 255.0f;
    return f;
}

}  // namespace

ColorFormat color_format_for(const fs::path& file) {
    const std::string ext = lower_extension(file);
    if (ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".jpg" || ext == ".jpeg")
        return ColorFormat::rgba8;
    if (ext == ".exr") return ColorFormat::rgba32f;
    throw ImageError(file.string() + ": unknown image extension \"" + ext +
                     "\"; softvs writes .png, .exr, .tif/.tiff, .jpg/.jpeg");
}

std::string encode_color(const fs::path& file, const RenderTarget& target) {
    const std::string ext = lower_extension(file);
    const bool as_float = color_format_for(file) == ColorFormat::rgba32f;
    std::vector<std::uint8_t> q;
    std::vector<float> f;
    if (ext == ".png") return png::encode_rgba8(file, rgba8(target, q), target.width(), target.height());
    const char* with_zip[] = {"Software", "softvs", "compression", "zip", nullptr};
    const char* plain[] = {"Software", "softvs", nullptr};
    const softvs_oiio_pixels px{
        .width = target.width(),
        .height = target.height(),
        .channels = ext == ".jpg" || ext == ".jpeg" ? 3 : 4,  // JPEG has no alpha: 3 of each pixel's 4
        .is_float = as_float ? 1 : 0,
        .data = as_float ? static_cast<const void*>(rgba32f(target, f).data()) : rgba8(target, q).data(),
        .pixel_stride = as_float ? 16 : 4,
        .channel_names = nullptr,
        .attributes = as_float ? with_zip : plain,
    };
    return oiio::encode(file, px);
}

std::string encode_depth(const fs::path& file, const RenderTarget& target) {
    if (lower_extension(file) != ".exr")
        throw ImageError(file.string() + ": depth is written as EXR; use a .exr name");
    const char* names[] = {"Z"};
    const char* attributes[] = {"compression", "zip", nullptr};
    const softvs_oiio_pixels px{.width = target.width(),
                                .height = target.height(),
                                .channels = 1,
                                .is_float = 1,
                                .data = target.depth().data(),
                                .pixel_stride = 4,
                                .channel_names = names,
                                .attributes = attributes};
    return oiio::encode(file, px);
}

void write_color(const fs::path& file, const RenderTarget& target) {
    OutputSet out;
    out.write(out.add(file), encode_color(file, target));
    out.commit();
}

void write_depth(const fs::path& file, const RenderTarget& target) {
    OutputSet out;
    out.write(out.add(file), encode_depth(file, target));
    out.commit();
}

bool is_depth_format(const fs::path& file) { return lower_extension(file) == ".exr"; }

ImageFile read_image(const fs::path& file) {
    if (std::optional<ImageFile> plain = png::read_plain(file)) return std::move(*plain);
    return oiio::read(file);
}

ImageFile decode_image(const std::string& bytes, const std::string& name, const std::string& mime_type,
                       std::uint64_t max_texels) {
    static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (bytes.size() >= 8 && std::equal(kPng, kPng + 8, reinterpret_cast<const unsigned char*>(bytes.data())))
        return png::decode_texture(bytes, name, max_texels);
    // OpenImageIO picks the reader by the name's extension first.
    std::string as = name;
    if (mime_type == "image/jpeg" && fs::path(name).extension().empty()) as += ".jpg";
    return oiio::decode(as, bytes, max_texels);
}

}  // namespace softvs
