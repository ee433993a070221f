// oiio_loader.hpp — softvs's OpenImageIO module (libsoftvs_oiio.so, tools/oiio_module/abi.hpp),
// dlopen'ed the first time a run needs OpenImageIO, and C++ wrappers over its functions.
//
// The module is looked for, in order:
//   1. $SOFTVS_OIIO_MODULE, when set: that file only;
//   2. beside the executable: <its directory>/../lib/softvs/libsoftvs_oiio.so (the build tree's
//      bin/ and lib/, and an installed prefix's; the lib directory is the one softvs installs to);
//   3. libsoftvs_oiio.so in the program's library path: LD_LIBRARY_PATH, the program's RUNPATH (the
//      installed package's targets give every program that links softvs the prefix's module
//      directory), the system's directories.
// Every failure is an ImageError naming what needed the module, each path tried and dlerror().
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tools/image_io.hpp"
#include "tools/oiio_module/abi.hpp"

namespace softvs::oiio {

// The module's table, loaded once per process (thread-safe). `purpose` says what needs it
// ("x.exr: writing .exr"). A failed load is tried again on the next call.
const softvs_oiio_module& module(const std::string& purpose);
// Where the module is looked for: the list above, 2 and 3 only when 1 is unset, 3 only where the file
// exists.
std::vector<std::string> module_candidates();

// The image as the bytes of `file`'s format (abi.hpp: encode). Throws ImageError naming `file`.
std::string encode(const std::filesystem::path& file, const softvs_oiio_pixels& image);
ImageFile read(const std::filesystem::path& file);
// An image file's bytes (abi.hpp: decode), alpha straight. Throws ImageError naming `name`.
ImageFile decode(const std::string& name, const std::string& bytes, std::uint64_t max_texels);
// ImageBufAlgo::compare on RGB of two float RGBA images of the same size.
softvs_oiio_errors compare(const float* a, const float* b, int width, int height, float threshold);
// ImageBufAlgo::absdiff times `gain` on RGB of two float RGBA images of the same size: RGB floats.
std::vector<float> difference(const float* a, const float* b, int width, int height, float gain);

// The font of every label softvs writes on an image: DejaVu Sans, from Debian's fonts-dejavu-core
// (tools/install-deps.sh).
inline const std::string kLabelFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// A float RGB image drawn with ImageBufAlgo (abi.hpp: canvas_*); `purpose` says what needs the
// module. Boxes are inclusive, as ImageBufAlgo::render_box's.
class Canvas {
  public:
    Canvas(int width, int height, const float* rgb, const std::string& purpose);
    ~Canvas();
    Canvas(const Canvas&) = delete;
    Canvas& operator=(const Canvas&) = delete;

    void line(int x0, int y0, int x1, int y1, const float* rgb);
    void box(int x0, int y0, int x1, int y1, const float* rgb, bool fill);
    // Text with its baseline's left end at (x, y). Returns "" or OpenImageIO's reason for drawing
    // nothing (a missing font).
    [[nodiscard]] std::string text(int x, int y, const std::string& text, int size, const std::string& font,
                                   const float* rgb);
    // A width x height float RGB image (rows top first) with its top-left corner at (x, y).
    void paste(int x, int y, int width, int height, const float* rgb);
    // Text in kLabelFont, as text() draws it; throws ImageError naming the purpose and the font when
    // it cannot.
    void label(int x, int y, const std::string& text, int size, const float* rgb);
    std::vector<float> pixels() const;              // width * height * 3, top row first
    RenderTarget target(ColorFormat format) const;  // the pixels with alpha 1
    int width() const { return width_; }
    int height() const { return height_; }

  private:
    const softvs_oiio_module& m_;
    softvs_oiio_canvas* canvas_;
    int width_, height_;
    std::string purpose_;
};

// The text's ink box {xbegin, xend, ybegin, yend} relative to its origin; none without the font.
std::optional<std::array<int, 4>> text_size(const std::string& text, int size, const std::string& font,
                                            const std::string& purpose);

}  // namespace softvs::oiio
