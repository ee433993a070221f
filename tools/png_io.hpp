// png_io.hpp — PNG, the commonest output, written and read with libpng (zlib its only dependency),
// so that a run writing a PNG does not load OpenImageIO (image_io.hpp sends every other image
// there). The files hold the pixels OpenImageIO's PNG writer and reader give, byte for byte.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "tools/image_io.hpp"

namespace softvs::png {

// RGBA8 pixels, top row first, as a PNG file's bytes. Colour is divided by alpha where 0 < alpha
// < 255, as OpenImageIO does (it takes buffers to be premultiplied). Throws ImageError naming `file`.
std::string encode_rgba8(const std::filesystem::path& file, std::span<const std::uint8_t> rgba, int width,
                         int height);

// The file decoded as OpenImageIO's read_image gives it (float v/255 as v * (1/255.f), colour
// multiplied by alpha in integers), when it is a PNG of the kind softvs writes: 8-bit grey, grey +
// alpha, RGB or RGBA, not interlaced, without transparency or gamma chunks (sRGB is fine).
// std::nullopt for any other file, which is left to OpenImageIO. Throws ImageError for a PNG it
// cannot decode.
std::optional<ImageFile> read_plain(const std::filesystem::path& file);

// Any PNG in memory (a texture's image), as its samples say: alpha straight (not multiplied into the
// colour), no gamma applied, v / 255 or v / 65535 per sample; palettes and transparent colours
// expanded. Throws ImageError naming `name`.
ImageFile decode_texture(const std::string& bytes, const std::string& name, std::uint64_t max_texels);

}  // namespace softvs::png
