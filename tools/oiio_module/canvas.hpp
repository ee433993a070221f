// canvas.hpp — the module's drawing functions (abi.hpp), for the trade-off plot, view legends and
// contact sheets.
#pragma once

#include "tools/oiio_module/abi.hpp"

namespace softvs::oiio_module {

softvs_oiio_canvas* canvas_create(int width, int height, const float* rgb) noexcept;
void canvas_destroy(softvs_oiio_canvas* canvas) noexcept;
void canvas_line(softvs_oiio_canvas* canvas, int x0, int y0, int x1, int y1, const float* rgb) noexcept;
void canvas_box(softvs_oiio_canvas* canvas, int x0, int y0, int x1, int y1, const float* rgb,
                int fill) noexcept;
int canvas_text(softvs_oiio_canvas* canvas, int x, int y, const char* text, int size, const char* font,
                const float* rgb, softvs_oiio_sink* sink) noexcept;
void canvas_pixels(const softvs_oiio_canvas* canvas, float* rgb) noexcept;
int text_size(const char* text, int size, const char* font, int* box) noexcept;
int canvas_paste(softvs_oiio_canvas* canvas, int x, int y, int width, int height, const float* rgb,
                 softvs_oiio_sink* sink) noexcept;

}  // namespace softvs::oiio_module
