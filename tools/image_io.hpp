// image_io.hpp — images in and out: PNG with libpng (png_io.hpp), every other format through
// OpenImageIO in softvs's module (oiio_loader.hpp), which only a run that needs it loads.
//
// Images are encoded in memory, then written through an OutputSet (output_files.hpp): never a
// half-written or clobbered file, never an input overwritten.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "rasterizer/target.hpp"
#include "tools/output_files.hpp"

namespace softvs {

struct ImageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};
// An image larger than a decoder was allowed to decode (its size, from the file's header).
struct ImageTooLarge : ImageError {
    ImageTooLarge(const std::string& what, int w, int h) : ImageError(what), width(w), height(h) {}
    int width, height;
};

// What an output file name asks for: 8-bit formats get an RGBA8 colour buffer, EXR a float one.
// Throws ImageError for an extension softvs does not write.
ColorFormat color_format_for(const std::filesystem::path& file);

// The colour buffer in the format `file`'s extension names (PNG, TIFF, JPEG: 8-bit; EXR: 32-bit
// float, unclamped), as the bytes of that file. Throws ImageError (also when a format other than PNG
// needs the OpenImageIO module and it cannot be loaded).
std::string encode_color(const std::filesystem::path& file, const RenderTarget& target);
// The depth buffer as a one-channel float EXR file's bytes.
std::string encode_depth(const std::filesystem::path& file, const RenderTarget& target);
// Whether `file`'s extension (in any case: .exr, .EXR) is the depth buffer's format.
bool is_depth_format(const std::filesystem::path& file);

// Encodes and writes one file (an OutputSet of one; throws ImageError, OutputError, WriteError).
void write_color(const std::filesystem::path& file, const RenderTarget& target);
void write_depth(const std::filesystem::path& file, const RenderTarget& target);

struct ImageFile {  // a decoded image file
    int width = 0, height = 0, channels = 0;
    std::vector<float> pixels;  // row-major, top row first, `channels` floats per pixel
};
// Any format OpenImageIO reads, as its read_image gives it (a plain 8-bit PNG without loading it).
ImageFile read_image(const std::filesystem::path& file);
// An image file's bytes in memory, as a texture reads them: alpha straight, no gamma applied. PNG
// with libpng; any other format through OpenImageIO's module, `name`'s extension (or `mime_type`,
// image/jpeg or image/png) telling the format when the bytes do not. Throws ImageError naming `name`.
// An image of more than `max_texels` is refused (ImageTooLarge) before its pixels are decoded.
ImageFile decode_image(const std::string& bytes, const std::string& name, const std::string& mime_type,
                       std::uint64_t max_texels);

}  // namespace softvs
