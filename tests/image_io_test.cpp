// image_io_test — images in and out, and what each needs loaded: PNG with libpng, exactly the pixels
// OpenImageIO wrote and reads; every other format through softvs's OpenImageIO module, whose absence
// is a clear error that writes nothing.
#include <png.h>
#include <stdlib.h>

#include <fstream>

#include "test_util.hpp"
#include "tools/image_io.hpp"
#include "tools/oiio_loader.hpp"
#include "tools/png_io.hpp"

namespace softvs::test {
namespace {

namespace fs = std::filesystem;

// Every byte value in every channel; alpha 255, or a mix of 0, 255 and everything between.
RenderTarget pattern(int w, int h, bool partial_alpha) {
    RenderTarget t(w, h, ColorFormat::rgba8);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* p = t.color_u8_row(y) + 4 * x;
            for (int c = 0; c < 3; ++c) p[c] = std::uint8_t(x * 7 + y * 13 + c * 61);
            p[3] = partial_alpha ? std::uint8_t(x + 3 * y) : 255;
        }
    return t;
}

// A PNG's bytes as 8-bit RGBA, decoded by libpng alone.
std::vector<std::uint8_t> decode_rgba8(const std::string& bytes, int& w, int& h) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) return {};
    image.format = PNG_FORMAT_RGBA;
    std::vector<std::uint8_t> px(PNG_IMAGE_SIZE(image));
    if (!png_image_finish_read(&image, nullptr, px.data(), 0, nullptr)) return {};
    w = int(image.width), h = int(image.height);
    return px;
}

// The same target through OpenImageIO's PNG writer, in the module.
std::string oiio_png(const fs::path& name, const RenderTarget& t) {
    const char* attributes[] = {"Software", "softvs", nullptr};
    const softvs_oiio_pixels px{.width = t.width(),
                                .height = t.height(),
                                .channels = 4,
                                .is_float = 0,
                                .data = t.color_u8().data(),
                                .pixel_stride = 4,
                                .channel_names = nullptr,
                                .attributes = attributes};
    return oiio::encode(name, px);
}

fs::path write_file(const std::string& name, const std::string& bytes) {
    const fs::path p = output_dir() / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
}

TEST(PngWriter, DecodesToTheTargetsBytes) {
    const RenderTarget t = pattern(256, 19, false);
    const std::string bytes = encode_color("opaque.png", t);
    int w = 0, h = 0;
    const std::vector<std::uint8_t> back = decode_rgba8(bytes, w, h);
    ASSERT_EQ(w, 256);
    ASSERT_EQ(h, 19);
    EXPECT_TRUE(std::equal(back.begin(), back.end(), t.color_u8().begin(), t.color_u8().end()));
}

TEST(PngWriter, QuantizesAFloatTargetAsEveryFormatDoes) {
    RenderTarget f(64, 4, ColorFormat::rgba32f);
    for (std::size_t i = 0; i < f.color_f32().size(); ++i)
        f.color_f32_row(0)[i] = i % 4 == 3 ? 1.0f : float(int(i % 97) - 10) / 80.0f;  // below 0, above 1
    int w = 0, h = 0;
    const std::vector<std::uint8_t> back = decode_rgba8(encode_color("float.png", f), w, h);
    ASSERT_EQ(back.size(), f.color_f32().size());
    for (std::size_t i = 0; i < back.size(); ++i) ASSERT_EQ(back[i], to_unorm8(f.color_f32()[i])) << i;
}

// OpenImageIO divides colour by alpha when it writes a PNG; softvs's PNGs keep its pixels.
TEST(PngWriter, WritesThePixelsOpenImageIOWrote) {
    const RenderTarget t = pattern(256, 24, true);
    int w = 0, h = 0, ow = 0, oh = 0;
    const std::vector<std::uint8_t> ours = decode_rgba8(encode_color("alpha.png", t), w, h);
    const std::vector<std::uint8_t> theirs = decode_rgba8(oiio_png("alpha.png", t), ow, oh);
    ASSERT_EQ(w, ow);
    ASSERT_EQ(h, oh);
    ASSERT_EQ(ours.size(), theirs.size());
    long differing = 0;
    for (std::size_t i = 0; i < ours.size(); ++i) differing += ours[i] != theirs[i];
    EXPECT_EQ(differing, 0);
    EXPECT_NE(ours[4 * 100], t.color_u8()[4 * 100]) << "pixel 100 has alpha 100: its colour is divided";
}

// PNG kinds the lean reader decodes: written by libpng as 8-bit RGBA, RGB, grey and grey + alpha
// (with an sRGB chunk), and by softvs (without).
fs::path write_png(const std::string& name, png_uint_32 format, const RenderTarget& rgba) {
    png_image out{};
    out.version = PNG_IMAGE_VERSION;
    out.width = png_uint_32(rgba.width()), out.height = png_uint_32(rgba.height()), out.format = format;
    std::vector<std::uint8_t> converted(PNG_IMAGE_SIZE(out));
    const std::size_t channels = PNG_IMAGE_SAMPLE_CHANNELS(format);
    for (std::size_t i = 0; i < converted.size() / channels; ++i)
        for (std::size_t c = 0; c < channels; ++c)  // grey + alpha takes R and A
            converted[i * channels + c] = rgba.color_u8()[i * 4 + (channels == 2 && c == 1 ? 3 : c)];
    const fs::path file = output_dir() / name;
    EXPECT_TRUE(png_image_write_to_file(&out, file.c_str(), 0, converted.data(), 0, nullptr)) << out.message;
    return file;
}

TEST(PngReader, ReadsWhatOpenImageIOReads) {
    const RenderTarget t = pattern(256, 24, true);
    const std::pair<const char*, png_uint_32> kinds[] = {{"rgba", PNG_FORMAT_RGBA},
                                                         {"rgb", PNG_FORMAT_RGB},
                                                         {"grey", PNG_FORMAT_GRAY},
                                                         {"grey_alpha", PNG_FORMAT_GA}};
    for (const auto& [kind, format] : kinds) {
        SCOPED_TRACE(kind);
        const fs::path file = write_png(std::string("read_") + kind + ".png", format, t);
        const std::optional<ImageFile> ours = png::read_plain(file);
        ASSERT_TRUE(ours.has_value()) << "left to OpenImageIO";
        const ImageFile theirs = oiio::read(file);
        EXPECT_EQ(ours->width, theirs.width);
        EXPECT_EQ(ours->height, theirs.height);
        EXPECT_EQ(ours->channels, theirs.channels);
        EXPECT_EQ(ours->channels, int(PNG_IMAGE_SAMPLE_CHANNELS(format)));
        EXPECT_TRUE(ours->pixels == theirs.pixels) << "the floats differ";
    }
    const fs::path own = write_file("read_softvs.png", encode_color("read_softvs.png", t));
    const std::optional<ImageFile> ours = png::read_plain(own);
    ASSERT_TRUE(ours.has_value());
    EXPECT_TRUE(ours->pixels == oiio::read(own).pixels) << "the floats differ";
}

TEST(PngReader, LeavesOtherPngsToOpenImageIO) {
    // 16-bit linear RGBA (libpng writes it with a gAMA chunk): OpenImageIO's, through read_image.
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = 8, image.height = 2, image.format = PNG_FORMAT_LINEAR_RGB_ALPHA;
    std::vector<std::uint16_t> px(8 * 2 * 4, 40000);
    const fs::path file = output_dir() / "read_16bit.png";
    ASSERT_TRUE(png_image_write_to_file(&image, file.c_str(), 0, px.data(), 0, nullptr)) << image.message;
    EXPECT_FALSE(png::read_plain(file).has_value());
    const ImageFile img = read_image(file);
    EXPECT_EQ(img.width, 8);
    EXPECT_EQ(img.channels, 4);
    EXPECT_EQ(img.pixels.size(), 8u * 2 * 4);
}

TEST(PngReader, ReadsBackWhatSoftvsWrote) {
    const RenderTarget t = pattern(40, 30, false);
    const fs::path file = write_file("roundtrip.png", encode_color("roundtrip.png", t));
    const ImageFile img = read_image(file);
    ASSERT_EQ(img.channels, 4);
    ASSERT_EQ(img.pixels.size(), t.color_u8().size());
    for (std::size_t i = 0; i < img.pixels.size(); ++i) ASSERT_EQ(to_unorm8(img.pixels[i]), t.color_u8()[i]);
}

TEST(PngReader, BadFilesAreErrorsNamingThem) {
    auto expect_error = [](const fs::path& file, const std::string& message) {
        try {
            read_image(file);
            ADD_FAILURE() << "no error";
        } catch (const ImageError& e) {
            EXPECT_NE(std::string(e.what()).find(file.string() + message), std::string::npos) << e.what();
        }
    };
    const fs::path missing = output_dir() / "no_such_image.png";
    fs::remove(missing);
    expect_error(missing, ": cannot read");
    std::string bytes = encode_color("cut.png", pattern(64, 64, false));
    expect_error(write_file("cut.png", bytes.substr(0, bytes.size() / 2)), ": cannot read: ");
}

// A texture's image: decoded from memory, top row first, alpha straight (OpenImageIO's read_image
// multiplies it into the colour, which a texture must not), every PNG kind; other formats through
// the module. softvs writes the PNG: row 0 red, the rest blue, alpha 51 at pixel 1.
TEST(DecodeImage, TopRowFirstWithStraightAlpha) {
    RenderTarget t(2, 3, ColorFormat::rgba8);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 2; ++x) {
            std::uint8_t* p = t.color_u8_row(y) + 4 * x;
            p[0] = y == 0 ? 255 : 0, p[1] = 0, p[2] = y == 0 ? 0 : 255, p[3] = x == 1 ? 51 : 255;
        }
    const std::string png_bytes = encode_color("t.png", t);
    const ImageFile img = decode_image(png_bytes, "t.png", "image/png", 1000);
    ASSERT_EQ(img.width, 2);
    ASSERT_EQ(img.height, 3);
    ASSERT_EQ(img.channels, 4);
    EXPECT_EQ(img.pixels[0], 1.0f);                      // top left: red
    EXPECT_EQ(img.pixels[4 * 4 + 2], 1.0f);              // row 2: blue
    EXPECT_EQ(img.pixels[4 + 0], 1.0f);                  // pixel 1: red at full strength ...
    EXPECT_EQ(img.pixels[4 + 3], 51.0f * (1.0f / 255));  // ... with alpha 0.2 beside it
    // The same through the module (TIFF keeps alpha as written: straight there too).
    const std::string tif = encode_color("t.tif", t);
    const ImageFile via_oiio = decode_image(tif, "t.tif", "", 1000);
    EXPECT_EQ(via_oiio.pixels, img.pixels);
    // A PNG OpenImageIO alone reads otherwise (16-bit, gAMA): its samples, v / 65535.
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = 2, image.height = 1, image.format = PNG_FORMAT_LINEAR_RGB_ALPHA;
    const std::uint16_t px[8] = {0, 65535, 13107, 65535, 65535, 0, 0, 32768};
    std::vector<unsigned char> mem(1024);
    png_alloc_size_t size = mem.size();
    ASSERT_TRUE(png_image_write_to_memory(&image, mem.data(), &size, 0, px, 0, nullptr)) << image.message;
    const ImageFile wide = decode_image(std::string(mem.begin(), mem.begin() + long(size)), "w.png", "", 10);
    ASSERT_EQ(wide.pixels.size(), 8u);
    EXPECT_EQ(wide.pixels[2], 13107.0f / 65535.0f);
    EXPECT_EQ(wide.pixels[7], 32768.0f / 65535.0f);
    EXPECT_THROW(decode_image(png_bytes, "big.png", "", 5), ImageTooLarge) << "6 texels, 5 allowed";
    EXPECT_THROW(decode_image(tif, "big.tif", "", 5), ImageTooLarge);
    try {
        decode_image("not an image", "junk.jpg", "image/jpeg", 1000);
        ADD_FAILURE() << "no error";
    } catch (const ImageError& e) {
        EXPECT_NE(std::string(e.what()).find("junk.jpg"), std::string::npos) << e.what();
    }
}

TEST(OiioModule, IsLookedForBesideTheExecutableFirst) {
    ::unsetenv("SOFTVS_OIIO_MODULE");
    const std::vector<std::string> paths = oiio::module_candidates();
    ASSERT_FALSE(paths.empty());
    const fs::path build = fs::path(SOFTVS_BINARY).parent_path().parent_path();
    EXPECT_EQ(paths[0], (build / "lib/softvs/libsoftvs_oiio.so").string());
    EXPECT_TRUE(fs::exists(paths[0])) << paths[0] << ": the build puts the module there";
    ::setenv("SOFTVS_OIIO_MODULE", "/some/where.so", 1);
    EXPECT_EQ(oiio::module_candidates(), std::vector<std::string>{"/some/where.so"});
    ::unsetenv("SOFTVS_OIIO_MODULE");
}

// A copy of softvs with no module beside it finds one in its library path.
TEST(OiioModule, IsFoundInTheLibraryPath) {
    const fs::path dir = output_dir() / "softvs_elsewhere" / "bin", out = dir / "found.exr";
    fs::remove_all(dir.parent_path());
    fs::create_directories(dir);
    fs::copy_file(SOFTVS_BINARY, dir / "softvs");
    const fs::path modules = fs::path(SOFTVS_BINARY).parent_path().parent_path() / "lib/softvs";
    const std::string render = (dir / "softvs").string() + " render " +
                               (source_dir() / "scenes/lpbench_sphere.json").string() + " --size 32x24 -o ";
    const std::string base = (dir / "run").string();
    const CliRun lost = run_captured(render + out.string(), base);
    EXPECT_EQ(lost.exit_code, 1);
    EXPECT_NE(lost.err.find((dir.parent_path() / "lib/softvs/libsoftvs_oiio.so").string()), std::string::npos)
        << lost.err;
    const CliRun found =
        run_captured("LD_LIBRARY_PATH='" + modules.string() + "' " + render + out.string(), base);
    EXPECT_EQ(found.exit_code, 0) << found.err;
    EXPECT_EQ(read_image(out).width, 32);
}

// ---- the command line without its module --------------------------------------------------------

CliRun softvs_with_module(const std::string& module, const std::string& args) {
    static int counter = 0;
    const fs::path base =
        output_dir() / ("image_io_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    return run_captured("SOFTVS_OIIO_MODULE='" + module + "' " + std::string(SOFTVS_BINARY) + " " + args,
                        base.string());
}

std::string sphere() { return (source_dir() / "scenes" / "lpbench_sphere.json").string(); }

TEST(OiioModule, AMissingModuleIsAClearErrorAndNothingIsWritten) {
    const fs::path module = output_dir() / "no_such_module.so", out = output_dir() / "no_module.exr";
    fs::remove(module);
    std::ofstream(out) << "the old file";
    const CliRun r =
        softvs_with_module(module.string(), "render " + sphere() + " --size 64x48 -o " + out.string());
    EXPECT_EQ(r.exit_code, 1);
    for (const std::string& part :
         std::vector<std::string>{out.string() + ": writing .exr needs softvs's OpenImageIO module",
                                  module.string() + ": cannot open shared object file", "SOFTVS_OIIO_MODULE"})
        EXPECT_NE(r.err.find(part), std::string::npos) << part << " is missing from:\n" << r.err;
    std::ifstream in(out);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "the old file");
    for (const auto& e : fs::directory_iterator(output_dir()))
        EXPECT_EQ(e.path().filename().string().find("no_module.exr."), std::string::npos)
            << "a temporary is left";
}

TEST(OiioModule, ABrokenModuleIsAClearError) {
    const fs::path text = output_dir() / "not_a_module.so";
    std::ofstream(text) << std::string(256, 'x');
    const fs::path out = output_dir() / "broken_module.tif";
    fs::remove(out);
    const CliRun r =
        softvs_with_module(text.string(), "render " + sphere() + " --size 64x48 -o " + out.string());
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find(text.string() + ": invalid ELF header"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
    // A shared library without the module's entry point (zlib, which softvs links anyway).
    const CliRun z =
        softvs_with_module("libz.so.1", "render " + sphere() + " --size 64x48 -o " + out.string());
    EXPECT_EQ(z.exit_code, 1);
    EXPECT_NE(z.err.find("libz.so.1: undefined symbol: softvs_oiio_module_v3"), std::string::npos) << z.err;
    EXPECT_FALSE(fs::exists(out));
}

TEST(OiioModule, PngAndListingsNeedNoModule) {
    const fs::path out = output_dir() / "no_module_needed.png";
    fs::remove(out);
    const std::string none = "/no/such/module.so";
    const CliRun r = softvs_with_module(none, "render " + sphere() + " --size 64x48 -o " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_image(out).width, 64);
    EXPECT_EQ(softvs_with_module(none, "--version").exit_code, 0);
    EXPECT_EQ(softvs_with_module(none, "programs").exit_code, 0);
    EXPECT_EQ(softvs_with_module(none, "info " + sphere()).exit_code, 0);
}

TEST(OiioModule, ATradeoffStudyWithoutItFailsAndLeavesNothing) {
    const fs::path dir = output_dir() / "tradeoff_no_module";
    fs::remove_all(dir);
    const CliRun r = softvs_with_module(
        "/no/such/module.so",
        "tradeoff " + sphere() + " --size 32x24 --runs 1 --knobs default --out " + dir.string());
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("/no/such/module.so: cannot open shared object file"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir));
}

}  // namespace
}  // namespace softvs::test
