#include "softvs/softvs.hpp"

#include <cstring>

#include "tools/image_io.hpp"

namespace softvs {

Scene load_scene(const std::filesystem::path& file) { return scenes::load_scene(file); }

Image render(const Scene& scene, const RenderOptions& options) {
    return Image(scenes::render_scene(scene, options).target);
}

void save(const Image& image, const std::filesystem::path& file) { write_color(file, image.target()); }

OIIO::ImageBuf image_buf(const Image& image) {
    const bool f32 = image.format() == ColorFormat::rgba32f;
    const OIIO::ImageSpec spec(image.width(), image.height(), 4,
                               f32 ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    OIIO::ImageBuf buf(spec);
    const void* pixels = f32 ? static_cast<const void*>(image.float_pixels().data())
                             : static_cast<const void*>(image.rgba8_pixels().data());
    buf.set_pixels(OIIO::ROI::All(), spec.format, pixels);
    return buf;
}

}  // namespace softvs
