#include "image_io.hpp"

#include <algorithm>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>

namespace softvs {
namespace {

namespace fs = std::filesystem;
using OIIO::ImageOutput;
using OIIO::ImageSpec;
using OIIO::TypeDesc;

std::string lower_extension(const fs::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

// Encodes with `write` into memory (OpenImageIO's IOVecOutput): no codec touches the file system, so
// none can fail half-way through a file (or end the process, as libjpeg does on a full disk).
template <typename Write>
std::string encode(const fs::path& name, const ImageSpec& base, Write write) {
    auto out = ImageOutput::create(name.string());
    if (!out) throw ImageError(name.string() + ": OpenImageIO cannot write this format: " + OIIO::geterror());
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput memory(bytes);
    ImageSpec spec = base;
    spec.attribute("DateTime", "");  // no time stamp (OpenEXR's capDate): the same image, the same bytes
    void* proxy = &memory;
    spec.attribute("oiio:ioproxy", TypeDesc::PTR, &proxy);
    bool ok = out->open(name.string(), spec) && write(*out);
    ok = out->close() && ok;
    if (!ok) throw ImageError(name.string() + ": encoding failed: " + out->geterror());
    return std::string(bytes.begin(), bytes.end());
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
    const bool jpeg = ext == ".jpg" || ext == ".jpeg";  // JPEG has no alpha channel
    const int channels = jpeg ? 3 : 4;
    const bool as_float = color_format_for(file) == ColorFormat::rgba32f;
    ImageSpec spec(target.width(), target.height(), channels, as_float ? TypeDesc::FLOAT : TypeDesc::UINT8);
    spec.attribute("Software", "softvs");
    if (as_float) spec.attribute("compression", "zip");
    return encode(file, spec, [&](ImageOutput& out) {
        const OIIO::stride_t pixel_stride = (target.format() == ColorFormat::rgba32f ? 4 : 1) * 4;
        if (target.format() == ColorFormat::rgba32f) {
            if (as_float) return out.write_image(TypeDesc::FLOAT, target.color_f32().data(), pixel_stride);
            std::vector<std::uint8_t> q(target.color_f32().size());
            for (std::size_t i = 0; i < q.size(); ++i) q[i] = to_unorm8(target.color_f32()[i]);
            return out.write_image(TypeDesc::UINT8, q.data(), 4);
        }
        if (!as_float) return out.write_image(TypeDesc::UINT8, target.color_u8().data(), pixel_stride);
        std::vector<float> f(target.color_u8().size());
        for (std::size_t i = 0; i < f.size(); ++i) f[i] = target.color_u8()[i] / 255.0f;
        return out.write_image(TypeDesc::FLOAT, f.data(), 16);
    });
}

std::string encode_depth(const fs::path& file, const RenderTarget& target) {
    if (lower_extension(file) != ".exr")
        throw ImageError(file.string() + ": depth is written as EXR; use a .exr name");
    ImageSpec spec(target.width(), target.height(), 1, TypeDesc::FLOAT);
    spec.channelnames = {"Z"};
    spec.attribute("compression", "zip");
    return encode(file, spec,
                  [&](ImageOutput& out) { return out.write_image(TypeDesc::FLOAT, target.depth().data()); });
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
    auto in = OIIO::ImageInput::open(file.string());
    if (!in) throw ImageError(file.string() + ": cannot read: " + OIIO::geterror());
    const ImageSpec& spec = in->spec();
    ImageFile img{spec.width, spec.height, spec.nchannels, {}};
    img.pixels.resize(std::size_t(img.width) * img.height * img.channels);
    if (!in->read_image(0, 0, 0, img.channels, TypeDesc::FLOAT, img.pixels.data()))
        throw ImageError(file.string() + ": cannot read: " + in->geterror());
    return img;
}

}  // namespace softvs
