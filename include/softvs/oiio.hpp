// oiio.hpp — softvs images as OpenImageIO ImageBufs, for OpenImageIO's comparisons, statistics and
// text. A target of its own (CMake softvs::oiio, pkg-config softvs-oiio) that links OpenImageIO:
// softvs::softvs does not, so a program that only renders and saves PNG never loads it.
//
//     #include <softvs/oiio.hpp>
//     const OIIO::ImageBuf buf = softvs::image_buf(softvs::render(scene, MyProgram{}));
#pragma once

#include <OpenImageIO/imagebuf.h>

#include "softvs/softvs.hpp"

namespace softvs {

// A copy of the image: float RGBA, or UINT8 RGBA for an 8-bit image.
OIIO::ImageBuf image_buf(const Image& image);

}  // namespace softvs
