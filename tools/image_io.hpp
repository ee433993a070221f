// image_io.hpp — images in and out through OpenImageIO.
//
// Writing never leaves a half-written or clobbered file: the image goes to a temporary file in the
// same directory, which is renamed over the destination only once it is complete.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "rasterizer/target.hpp"

namespace softvs {

struct ImageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// What an output file name asks for: 8-bit formats get an RGBA8 colour buffer, EXR a float one.
// Throws ImageError for an extension softvs does not write.
ColorFormat color_format_for(const std::filesystem::path& file);

// Writes the colour buffer (PNG, TIFF, JPEG: 8-bit; EXR: 32-bit float, unclamped).
void write_color(const std::filesystem::path& file, const RenderTarget& target);
// Writes the depth buffer as a one-channel float EXR.
void write_depth(const std::filesystem::path& file, const RenderTarget& target);

struct Image {
    int width = 0, height = 0, channels = 0;
    std::vector<float> pixels;  // row-major, top row first, `channels` floats per pixel
};
Image read_image(const std::filesystem::path& file);

}  // namespace softvs
