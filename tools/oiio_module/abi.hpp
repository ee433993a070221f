// abi.hpp — the boundary between softvs and its OpenImageIO module (libsoftvs_oiio.so), which softvs
// loads with dlopen the first time an image needs OpenImageIO (EXR, TIFF, JPEG, reading a file that
// is not a plain 8-bit PNG, the trade-off study's comparisons and plot). Mapping OpenImageIO's ~260
// shared libraries costs a run 0.2-0.5 s; a run that writes a PNG does not pay it.
//
// Plain C types only: the module is built with softvs, but the code loading it may be a user's test
// compiled with other flags (another compiler, debug iterators), so no std:: or OIIO type, and no
// exception, crosses this line. Memory and messages come back through a softvs_oiio_sink: the module
// never hands back memory it allocated.
#pragma once

#include <cstddef>

extern "C" {

// The one symbol the module exports: a function returning its table. A new ABI gets a new name, so
// a stale module fails to load with a message naming the symbol instead of misbehaving.
#define SOFTVS_OIIO_ENTRY "softvs_oiio_module_v3"

struct softvs_oiio_sink {
    void* context;
    // A buffer of `bytes` for the module to fill (encoded bytes, decoded pixels); null if out of memory.
    void* (*buffer)(void* context, std::size_t bytes);
    // Why a call failed.
    void (*error)(void* context, const char* message);
};

struct softvs_oiio_pixels {
    int width, height, channels;
    int is_float;                      // 0: one byte per channel, 1: a 32-bit float
    const void* data;                  // top row first, rows without padding
    std::ptrdiff_t pixel_stride;       // bytes from one pixel to the next (more than channels' size:
                                       // only the first `channels` of each pixel are written)
    const char* const* channel_names;  // `channels` names, or null for R, G, B, A
    const char* const* attributes;     // OpenImageIO string attributes: key, value, ..., null
};

struct softvs_oiio_errors {  // ImageBufAlgo::compare's figures
    double max_error, rms_error, psnr;
    long long pixels_over;
};

struct softvs_oiio_canvas;  // a float RGB image to draw on

// Functions returning int return 1 on success, 0 on failure (the reason given to sink->error).
struct softvs_oiio_module {
    // The image in the format `file_name`'s extension names, as that file's bytes (to sink->buffer).
    // Nothing touches the file system.
    int (*encode)(const char* file_name, const softvs_oiio_pixels* image, softvs_oiio_sink* sink);
    // Every channel of the file's first subimage as floats, top row first (to sink->buffer).
    int (*read)(const char* file_name, int* width, int* height, int* channels, softvs_oiio_sink* sink);
    // Two float RGBA images of the same size, compared on RGB; pixels_over counts those off by more
    // than `threshold` in some channel.
    int (*compare)(const float* a, const float* b, int width, int height, float threshold,
                   softvs_oiio_errors* result, softvs_oiio_sink* sink);

    // A canvas filled with `rgb`; null if out of memory. Coordinates are pixels, boxes inclusive.
    softvs_oiio_canvas* (*canvas_create)(int width, int height, const float* rgb);
    void (*canvas_destroy)(softvs_oiio_canvas* canvas);
    void (*canvas_line)(softvs_oiio_canvas* canvas, int x0, int y0, int x1, int y1, const float* rgb);
    void (*canvas_box)(softvs_oiio_canvas* canvas, int x0, int y0, int x1, int y1, const float* rgb,
                       int fill);
    // Text with its baseline's left end at (x, y), in the TrueType font file `font`.
    int (*canvas_text)(softvs_oiio_canvas* canvas, int x, int y, const char* text, int size, const char* font,
                       const float* rgb, softvs_oiio_sink* sink);
    // The canvas's pixels, width * height * 3 floats, top row first.
    void (*canvas_pixels)(const softvs_oiio_canvas* canvas, float* rgb);
    // The text's ink box relative to its origin: box = {xbegin, xend, ybegin, yend}; 0 when the font
    // cannot be loaded.
    int (*text_size)(const char* text, int size, const char* font, int* box);
    // A width x height float RGB image pasted with its top-left corner at (x, y) (clipped to the canvas).
    int (*canvas_paste)(softvs_oiio_canvas* canvas, int x, int y, int width, int height, const float* rgb,
                        softvs_oiio_sink* sink);
    // |a - b| * gain on RGB of two float RGBA images of the same size, into `rgb` (width * height * 3).
    int (*difference)(const float* a, const float* b, int width, int height, float gain, float* rgb,
                      softvs_oiio_sink* sink);
    // An image file's bytes in memory (a texture), every channel of its first subimage as floats, top
    // row first, alpha straight (not multiplied into the colour); `name`'s extension says the format
    // when the bytes do not. An image of more than `max_texels` fails before its pixels are read, with
    // its width and height set.
    int (*decode)(const char* name, const void* bytes, std::size_t size, unsigned long long max_texels,
                  int* width, int* height, int* channels, softvs_oiio_sink* sink);
};

typedef const softvs_oiio_module* (*softvs_oiio_entry)(void);

}  // extern "C"
