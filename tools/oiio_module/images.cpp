// images.cpp — the module's image files and comparisons (abi.hpp), and its entry point.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include "tools/oiio_module/canvas.hpp"
#include "tools/oiio_module/sink.hpp"

namespace softvs::oiio_module {
namespace {

using OIIO::ImageSpec;
using OIIO::TypeDesc;

ImageSpec spec_of(const softvs_oiio_pixels& px) {
    ImageSpec spec(px.width, px.height, px.channels, px.is_float ? TypeDesc::FLOAT : TypeDesc::UINT8);
    if (px.channel_names) spec.channelnames.assign(px.channel_names, px.channel_names + px.channels);
    for (const char* const* a = px.attributes; a && a[0]; a += 2) spec.attribute(a[0], a[1]);
    spec.attribute("DateTime", "");  // no time stamp (OpenEXR's capDate): the same image, the same bytes
    return spec;
}

// Encodes into memory (OpenImageIO's IOVecOutput): no codec touches the file system, so none can fail
// half-way through a file (or end the process, as libjpeg does on a full disk).
int encode(const char* file_name, const softvs_oiio_pixels* px, softvs_oiio_sink* sink) noexcept {
    return guarded(sink, [&] {
        auto out = OIIO::ImageOutput::create(file_name);
        if (!out) return fail(sink, "OpenImageIO cannot write this format: " + OIIO::geterror());
        std::vector<unsigned char> bytes;
        OIIO::Filesystem::IOVecOutput memory(bytes);
        ImageSpec spec = spec_of(*px);
        void* proxy = &memory;
        spec.attribute("oiio:ioproxy", TypeDesc::PTR, &proxy);
        bool ok = out->open(file_name, spec) && out->write_image(spec.format, px->data, px->pixel_stride);
        ok = out->close() && ok;
        if (!ok) return fail(sink, "encoding failed: " + out->geterror());
        return deliver(sink, bytes.data(), bytes.size());
    });
}

// Every channel of an opened input's first subimage as floats (to sink->buffer); `verb` for messages.
int read_floats(OIIO::ImageInput& in, const char* verb, int* width, int* height, int* channels,
                softvs_oiio_sink* sink) {
    const ImageSpec& spec = in.spec();
    const std::size_t floats = std::size_t(spec.width) * spec.height * spec.nchannels;
    void* pixels = sink->buffer(sink->context, floats * sizeof(float));
    if (!pixels) return fail(sink, "out of memory");
    if (!in.read_image(0, 0, 0, spec.nchannels, TypeDesc::FLOAT, pixels))
        return fail(sink, std::string(verb) + ": " + in.geterror());
    *width = spec.width, *height = spec.height, *channels = spec.nchannels;
    return 1;
}

int read(const char* file_name, int* width, int* height, int* channels, softvs_oiio_sink* sink) noexcept {
    return guarded(sink, [&] {
        auto in = OIIO::ImageInput::open(file_name);
        if (!in) return fail(sink, "cannot read: " + OIIO::geterror());
        return read_floats(*in, "cannot read", width, height, channels, sink);
    });
}

int decode(const char* name, const void* bytes, std::size_t size, unsigned long long max_texels, int* width,
           int* height, int* channels, softvs_oiio_sink* sink) noexcept {
    return guarded(sink, [&] {
        OIIO::Filesystem::IOMemReader memory(bytes, size);
        ImageSpec config;
        config.attribute("oiio:UnassociatedAlpha", 1);
        void* proxy = &memory;
        config.attribute("oiio:ioproxy", TypeDesc::PTR, &proxy);
        auto in = OIIO::ImageInput::create(name, false, &config, &memory);
        ImageSpec opened;
        if (in && !in->open(name, opened, config)) in.reset();
        if (!in) return fail(sink, "cannot decode: " + OIIO::geterror());
        const ImageSpec& spec = in->spec();
        *width = spec.width, *height = spec.height;  // also when it is too large: the caller says so
        if (spec.width <= 0 || spec.height <= 0 ||
            static_cast<unsigned long long>(spec.width) * static_cast<unsigned long long>(spec.height) >
                max_texels)
            return fail(sink, "an image of " + std::to_string(spec.width) + " x " +
                                  std::to_string(spec.height) + " texels is larger than may be decoded");
        return read_floats(*in, "cannot decode", width, height, channels, sink);
    });
}

OIIO::ImageBuf float_rgba(const float* pixels, int width, int height) {
    const ImageSpec spec(width, height, 4, TypeDesc::FLOAT);
    OIIO::ImageBuf b(spec);
    b.set_pixels(OIIO::ROI::All(), TypeDesc::FLOAT, pixels);
    return b;
}

int compare(const float* a, const float* b, int width, int height, float threshold,
            softvs_oiio_errors* result, softvs_oiio_sink* sink) noexcept {
    return guarded(sink, [&] {
        const OIIO::ImageBuf A = float_rgba(a, width, height), B = float_rgba(b, width, height);
        OIIO::ROI rgb = A.roi();
        rgb.chbegin = 0, rgb.chend = 3;
        const auto r = OIIO::ImageBufAlgo::compare(A, B, threshold, threshold, rgb);
        *result = {r.maxerror, r.rms_error, r.PSNR, static_cast<long long>(r.nfail)};
        return 1;
    });
}

int difference(const float* a, const float* b, int width, int height, float gain, float* rgb,
               softvs_oiio_sink* sink) noexcept {
    return guarded(sink, [&] {
        const OIIO::ImageBuf A = float_rgba(a, width, height), B = float_rgba(b, width, height);
        OIIO::ROI channels = A.roi();
        channels.chbegin = 0, channels.chend = 3;
        OIIO::ImageBuf d = OIIO::ImageBufAlgo::absdiff(A, B, channels);
        if (d.has_error()) return fail(sink, d.geterror());
        d = OIIO::ImageBufAlgo::mul(d, gain);
        if (d.has_error()) return fail(sink, d.geterror());
        channels = d.roi();  // the result may keep A's four channels: read back three
        channels.chbegin = 0, channels.chend = 3;
        if (!d.get_pixels(channels, TypeDesc::FLOAT, rgb)) return fail(sink, d.geterror());
        return 1;
    });
}

constexpr softvs_oiio_module kModule = {encode,       read,       compare,     canvas_create, canvas_destroy,
                                        canvas_line,  canvas_box, canvas_text, canvas_pixels, text_size,
                                        canvas_paste, difference, decode};

}  // namespace
}  // namespace softvs::oiio_module

extern "C" __attribute__((visibility("default"))) const softvs_oiio_module* softvs_oiio_module_v3() {
    return &softvs::oiio_module::kModule;
}
