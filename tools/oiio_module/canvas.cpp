// canvas.cpp — drawing on a float RGB ImageBuf with ImageBufAlgo (fill, lines, boxes, TrueType text).
#include "tools/oiio_module/canvas.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "tools/oiio_module/sink.hpp"

struct softvs_oiio_canvas {
    OIIO::ImageBuf image;
};

namespace softvs::oiio_module {
namespace {

OIIO::cspan<float> colour(const float* rgb) { return OIIO::cspan<float>(rgb, 3); }

}  // namespace

// Drawing that fails has nothing to report (OpenImageIO clips to the image); an exception (out of
// memory) must still not leave the module.
softvs_oiio_canvas* canvas_create(int width, int height, const float* rgb) noexcept {
    try {
        auto* c =
            new softvs_oiio_canvas{OIIO::ImageBuf(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT))};
        OIIO::ImageBufAlgo::fill(c->image, colour(rgb));
        return c;
    } catch (...) {
        return nullptr;
    }
}

void canvas_destroy(softvs_oiio_canvas* canvas) noexcept { delete canvas; }

void canvas_line(softvs_oiio_canvas* canvas, int x0, int y0, int x1, int y1, const float* rgb) noexcept {
    try {
        OIIO::ImageBufAlgo::render_line(canvas->image, x0, y0, x1, y1, colour(rgb));
    } catch (...) {
    }
}

void canvas_box(softvs_oiio_canvas* canvas, int x0, int y0, int x1, int y1, const float* rgb,
                int fill) noexcept {
    try {
        OIIO::ImageBufAlgo::render_box(canvas->image, x0, y0, x1, y1, colour(rgb), fill != 0);
    } catch (...) {
    }
}

int canvas_text(softvs_oiio_canvas* canvas, int x, int y, const char* text, int size, const char* font,
                const float* rgb, softvs_oiio_sink* sink) noexcept {
    return guarded(sink, [&] {
        if (!OIIO::ImageBufAlgo::render_text(canvas->image, x, y, text, size, font, colour(rgb)))
            return fail(sink, canvas->image.geterror());
        return 1;
    });
}

void canvas_pixels(const softvs_oiio_canvas* canvas, float* rgb) noexcept {
    try {
        canvas->image.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, rgb);
    } catch (...) {
    }
}

int canvas_paste(softvs_oiio_canvas* canvas, int x, int y, int width, int height, const float* rgb,
                 softvs_oiio_sink* sink) noexcept {
    return guarded(sink, [&] {
        OIIO::ImageBuf tile(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT));
        if (!tile.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, rgb) ||
            !OIIO::ImageBufAlgo::paste(canvas->image, x, y, 0, 0, tile))
            return fail(sink, tile.has_error() ? tile.geterror() : canvas->image.geterror());
        return 1;
    });
}

int text_size(const char* text, int size, const char* font, int* box) noexcept {
    try {
        const OIIO::ROI r = OIIO::ImageBufAlgo::text_size(text, size, font);
        if (!r.defined()) return 0;
        box[0] = r.xbegin, box[1] = r.xend, box[2] = r.ybegin, box[3] = r.yend;
        return 1;
    } catch (...) {
        return 0;
    }
}

}  // namespace softvs::oiio_module
