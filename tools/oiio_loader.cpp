#include "tools/oiio_loader.hpp"

#include <dlfcn.h>  // in glibc's libc itself since 2.34: no libdl to link
#include <link.h>

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdlib>
#include <mutex>
#include <new>

#ifndef SOFTVS_OIIO_MODULE_DIR_FROM_BIN
#error "SOFTVS_OIIO_MODULE_DIR_FROM_BIN: the module's directory relative to the executables' (CMakeLists.txt)"
#endif

namespace softvs::oiio {
namespace {

namespace fs = std::filesystem;
constexpr const char* kModuleFile = "libsoftvs_oiio.so";

std::mutex loading;
const softvs_oiio_module* loaded = nullptr;

// dlerror() names the file it was given; a message that does not is prefixed with the path.
std::string reason(const std::string& path, const char* error) {
    const std::string e = error ? error : "unknown error";
    return e.find(path) == std::string::npos ? path + ": " + e : e;
}

const softvs_oiio_module* try_load(const std::string& path, std::string& failures) {
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        failures += (failures.empty() ? "" : "; ") + reason(path, dlerror());
        return nullptr;
    }
    const auto entry = reinterpret_cast<softvs_oiio_entry>(dlsym(handle, SOFTVS_OIIO_ENTRY));
    if (!entry) {
        failures += (failures.empty() ? "" : "; ") + reason(path, dlerror());
        dlclose(handle);
        return nullptr;
    }
    return entry();  // never closed: OpenImageIO keeps threads and caches until the process ends
}

// Results and errors from the module (abi.hpp: softvs_oiio_sink) into C++ values; nothing thrown
// through the module.
template <typename Buffer>
struct Sink {
    Buffer buffer;
    std::string error;
    softvs_oiio_sink c{this, allocate, fail};

    static void* allocate(void* self, std::size_t bytes) {
        try {
            Buffer& b = static_cast<Sink*>(self)->buffer;
            b.resize(bytes / sizeof(typename Buffer::value_type));
            return b.data();
        } catch (...) {
            return nullptr;
        }
    }
    static void fail(void* self, const char* message) {
        try {
            static_cast<Sink*>(self)->error = message;
        } catch (...) {
        }
    }
};

// The directories the dynamic loader searches for the program's own libraries: LD_LIBRARY_PATH, the
// program's RUNPATH, the system's. dlopen(name) would search them too, but with the caller's RUNPATH,
// and a dlopen interposer (AddressSanitizer's) makes itself the caller: absolute paths do not depend
// on who calls.
std::vector<std::string> library_path() {
    void* program = dlopen(nullptr, RTLD_LAZY);
    Dl_serinfo size{};
    std::vector<std::string> dirs;
    if (program && dlinfo(program, RTLD_DI_SERINFOSIZE, &size) == 0) {
        std::vector<std::max_align_t> storage(size.dls_size / sizeof(std::max_align_t) + 1);
        auto* info = reinterpret_cast<Dl_serinfo*>(storage.data());
        info->dls_size = size.dls_size, info->dls_cnt = size.dls_cnt;
        if (dlinfo(program, RTLD_DI_SERINFO, info) == 0)
            for (unsigned i = 0; i < info->dls_cnt; ++i) dirs.emplace_back(info->dls_serpath[i].dls_name);
    }
    if (program) dlclose(program);
    return dirs;
}

std::string lower_extension(const fs::path& file) {
    std::string ext = file.extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

}  // namespace

std::vector<std::string> module_candidates() {
    if (const char* env = std::getenv("SOFTVS_OIIO_MODULE"); env && *env) return {env};
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    std::vector<std::string> paths{
        ec ? std::string(kModuleFile)
           : (exe.parent_path() / SOFTVS_OIIO_MODULE_DIR_FROM_BIN / kModuleFile).lexically_normal().string()};
    for (const std::string& dir : library_path()) {
        const std::string path = (fs::path(dir) / kModuleFile).lexically_normal().string();
        if (fs::exists(path, ec) && std::find(paths.begin(), paths.end(), path) == paths.end())
            paths.push_back(path);
    }
    return paths;
}

const softvs_oiio_module& module(const std::string& purpose) {
    std::lock_guard lock(loading);
    if (loaded) return *loaded;
    std::string failures;
    for (const std::string& path : module_candidates())
        if ((loaded = try_load(path, failures))) return *loaded;
    const char* env = std::getenv("SOFTVS_OIIO_MODULE");
    throw ImageError(
        purpose + " needs softvs's OpenImageIO module, which cannot be loaded: " + failures +
        (env && *env ? " (the file SOFTVS_OIIO_MODULE names)"
                     : " (nor is it in the program's library path; SOFTVS_OIIO_MODULE may name the file)"));
}

std::string encode(const fs::path& file, const softvs_oiio_pixels& image) {
    const softvs_oiio_module& m = module(file.string() + ": writing " + lower_extension(file));
    Sink<std::string> sink;
    if (!m.encode(file.c_str(), &image, &sink.c)) throw ImageError(file.string() + ": " + sink.error);
    return std::move(sink.buffer);
}

ImageFile read(const fs::path& file) {
    const softvs_oiio_module& m = module(file.string() + ": reading it");
    Sink<std::vector<float>> sink;
    ImageFile img;
    if (!m.read(file.c_str(), &img.width, &img.height, &img.channels, &sink.c))
        throw ImageError(file.string() + ": " + sink.error);
    img.pixels = std::move(sink.buffer);
    return img;
}

ImageFile decode(const std::string& name, const std::string& bytes, std::uint64_t max_texels) {
    const softvs_oiio_module& m = module(name + ": decoding it");
    Sink<std::vector<float>> sink;
    ImageFile img;
    if (!m.decode(name.c_str(), bytes.data(), bytes.size(), max_texels, &img.width, &img.height,
                  &img.channels, &sink.c)) {
        if (img.width > 0 && img.height > 0 &&
            std::uint64_t(img.width) * std::uint64_t(img.height) > max_texels)
            throw ImageTooLarge(name + ": " + sink.error, img.width, img.height);
        throw ImageError(name + ": " + sink.error);
    }
    img.pixels = std::move(sink.buffer);
    return img;
}

softvs_oiio_errors compare(const float* a, const float* b, int width, int height, float threshold) {
    const softvs_oiio_module& m = module("comparing images");
    Sink<std::string> sink;
    softvs_oiio_errors r{};
    if (!m.compare(a, b, width, height, threshold, &r, &sink.c))
        throw ImageError("comparing images: " + sink.error);
    return r;
}

std::vector<float> difference(const float* a, const float* b, int width, int height, float gain) {
    const softvs_oiio_module& m = module("a difference image");
    Sink<std::string> sink;
    std::vector<float> rgb(std::size_t(width) * std::size_t(height) * 3);
    if (!m.difference(a, b, width, height, gain, rgb.data(), &sink.c))
        throw ImageError("a difference image: " + sink.error);
    return rgb;
}

Canvas::Canvas(int width, int height, const float* rgb, const std::string& purpose)
    : m_(module(purpose)),
      canvas_(m_.canvas_create(width, height, rgb)),
      width_(width),
      height_(height),
      purpose_(purpose) {
    if (!canvas_) throw std::bad_alloc();
}

Canvas::~Canvas() { m_.canvas_destroy(canvas_); }

void Canvas::line(int x0, int y0, int x1, int y1, const float* rgb) {
    m_.canvas_line(canvas_, x0, y0, x1, y1, rgb);
}

void Canvas::box(int x0, int y0, int x1, int y1, const float* rgb, bool fill) {
    m_.canvas_box(canvas_, x0, y0, x1, y1, rgb, fill ? 1 : 0);
}

std::string Canvas::text(int x, int y, const std::string& text, int size, const std::string& font,
                         const float* rgb) {
    Sink<std::string> sink;
    if (m_.canvas_text(canvas_, x, y, text.c_str(), size, font.c_str(), rgb, &sink.c)) return "";
    return sink.error.empty() ? "unknown error" : sink.error;
}

void Canvas::paste(int x, int y, int width, int height, const float* rgb) {
    Sink<std::string> sink;
    if (!m_.canvas_paste(canvas_, x, y, width, height, rgb, &sink.c))
        throw ImageError("pasting an image onto a canvas: " + sink.error);
}

void Canvas::label(int x, int y, const std::string& text, int size, const float* rgb) {
    if (const std::string error = this->text(x, y, text, size, kLabelFont, rgb); !error.empty())
        throw ImageError(purpose_ + ": cannot write its text with " + kLabelFont + ": " + error +
                         " (install fonts-dejavu-core)");
}

RenderTarget Canvas::target(ColorFormat format) const {
    const std::vector<float> rgb = pixels();
    RenderTarget out(width_, height_, format, false);
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x)
            for (int c = 0; c < 4; ++c) {
                const float v =
                    c < 3 ? rgb[(std::size_t(y) * std::size_t(width_) + std::size_t(x)) * 3 + c] : 1.0f;
                if (format == ColorFormat::rgba32f)
                    out.color_f32_row(y)[4 * x + c] = v;
                else
                    out.color_u8_row(y)[4 * x + c] = to_unorm8(v);
            }
    return out;
}

std::vector<float> Canvas::pixels() const {
    std::vector<float> rgb(std::size_t(width_) * height_ * 3);
    m_.canvas_pixels(canvas_, rgb.data());
    return rgb;
}

std::optional<std::array<int, 4>> text_size(const std::string& text, int size, const std::string& font,
                                            const std::string& purpose) {
    std::array<int, 4> box{};
    if (!module(purpose).text_size(text.c_str(), size, font.c_str(), box.data())) return std::nullopt;
    return box;
}

}  // namespace softvs::oiio
