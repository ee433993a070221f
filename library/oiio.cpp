#include "softvs/oiio.hpp"

namespace softvs {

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
