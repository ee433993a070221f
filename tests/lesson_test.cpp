// The lesson's gallery (`softvs lesson`, tools/lesson_gallery.hpp) and the walkthrough
// (docs/walkthrough.en.md, .ja.md): the gallery's pictures are the renders and views their captions
// name; its page loads in headless Chromium with every image and no console message, and its
// screenshot shows the pictures; every command of both walkthroughs runs and prints the lines quoted
// under it; and the walkthrough's pictures are what `softvs lesson` makes today.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "scenes/procedural.hpp"
#include "scenes/views.hpp"
#include "test_util.hpp"
#include "tools/image_io.hpp"

namespace softvs::test {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

// The 8-bit image of a PNG file, top rows first (rows: how many to keep).
std::vector<std::uint8_t> png_bytes(const fs::path& file, int rows = -1) {
    const ImageFile f = read_image(file);
    std::vector<std::uint8_t> out;
    const int keep = rows < 0 ? f.height : rows;
    for (std::size_t i = 0; i < std::size_t(f.width) * keep * f.channels; ++i)
        out.push_back(std::uint8_t(std::lround(f.pixels[i] * 255)));
    return out;
}

std::vector<std::uint8_t> bytes_of(const RenderTarget& t) {
    std::vector<std::uint8_t> out;
    for (int y = 0; y < t.height(); ++y)
        for (int x = 0; x < t.width(); ++x) {
            const float4 p = t.pixel(x, y);
            for (int c = 0; c < 4; ++c) out.push_back(to_unorm8(p[c]));
        }
    return out;
}

// The gallery, once per test program, at a small size.
const fs::path& small_gallery() {
    static const fs::path dir = [] {
        const fs::path d = output_dir() / ("lesson_" + std::to_string(::getpid()));
        fs::remove_all(d);
        const CliRun r = run_softvs("lesson --threads 2 --size 160x120 --out " + d.string(), "lesson", true);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return d;
    }();
    return dir;
}

// The alt text (the file name) of every embedded PNG of the page (scanned: std::regex's recursion
// over a megabyte of base64 overflows the stack).
std::vector<std::string> pictures_in(const std::string& html) {
    std::vector<std::string> names;
    const std::string img = "<img src=\"data:image/png;base64,", alt = "alt=\"";
    for (std::size_t at = html.find(img); at != std::string::npos; at = html.find(img, at + 1)) {
        const std::size_t data_end = html.find('"', at + img.size());
        const std::size_t a = html.find(alt, data_end);
        if (data_end == std::string::npos || a == std::string::npos || html.find('>', data_end) < a) break;
        names.push_back(html.substr(a + alt.size(), html.find('"', a + alt.size()) - a - alt.size()));
    }
    return names;
}

TEST(LessonGallery, PicturesAreTheRendersTheirCaptionsName) {
    const fs::path& dir = small_gallery();
    const std::string html = read_text(dir / "index.html");
    const std::vector<std::string> names = pictures_in(html);
    EXPECT_EQ(names.size(), 16u);
    for (const std::string& n : names) EXPECT_TRUE(fs::exists(dir / n)) << n;
    const scenes::Scene s = scenes::load_scene(source_dir() / "scenes/lesson_nonuniform_sphere.json");
    auto options = [](const std::string& program) {
        scenes::RenderOptions o;
        o.width = 160, o.height = 120, o.threads = 2, o.program = program;
        return o;
    };
    for (const auto& [file, program] : {std::pair{"wrong_normal_lambert_world.png", "lambert_world"},
                                        std::pair{"half_lambert_clamped.png", "half_lambert_clamped"}})
        EXPECT_EQ(png_bytes(dir / file), bytes_of(scenes::render_scene(s, options(program)).target)) << file;
    // A step of Half-Lambert: the view of the value the program observes, above its legend.
    const RenderTarget squared =
        scenes::render_view(s, options("half_lambert"), scenes::View::value, "d * d").image;
    EXPECT_EQ(png_bytes(dir / "half_lambert_4_squared.png", 120), bytes_of(squared));
    // Per pixel on the 8 x 4 sphere.
    scenes::Scene coarse = s;
    const auto mesh = std::make_shared<const Mesh>(scenes::make_uv_sphere(8, 4));
    for (scenes::Object& o : coarse.objects) o.mesh = mesh;
    scenes::RenderOptions per_pixel = options("lambert_wit");
    per_pixel.quality.shading = Shading::per_pixel;
    EXPECT_EQ(png_bytes(dir / "gouraud_8x4_pixel.png"),
              bytes_of(scenes::render_scene(coarse, per_pixel).target));
    // The traces are explain's text, with the command that prints them.
    EXPECT_NE(
        html.find("$ softvs explain scenes/lesson_nonuniform_sphere.json --program half_lambert --vertex"),
        std::string::npos);
    EXPECT_NE(html.find("angle between them"), std::string::npos);
    EXPECT_NE(html.find("$ softvs explain scenes/lesson_nonuniform_sphere.json --program lambert_wit --size "
                        "160x120 --pixel 80,60"),
              std::string::npos);
    EXPECT_NE(html.find("The image's pixel:"), std::string::npos);  // a pixel trace's last line
    EXPECT_NE(html.find("d * d                   float"), std::string::npos);
}

TEST(LessonGallery, PageLoadsInHeadlessChromiumWithEveryImage) {
    if (std::system("command -v chromium >/dev/null 2>&1") != 0)
        GTEST_SKIP()
            << "SKIPPED: chromium is not installed (tools/install-deps.sh installs Debian's package)";
    const fs::path& dir = small_gallery();
    const fs::path profile = output_dir() / ("chromium_profile_" + std::to_string(::getpid()));
    const std::string chromium =
        "timeout 120 chromium --headless --no-sandbox --disable-gpu --hide-scrollbars "
        "--user-data-dir=" +
        profile.string() + " --virtual-time-budget=10000 ";
    const std::string page = "file://" + fs::absolute(dir / "index.html").string();
    const std::string tag = std::to_string(::getpid());
    const CliRun dom = run_captured(chromium + "--enable-logging=stderr --v=0 --dump-dom " + page,
                                    (output_dir() / ("chromium_dom_" + tag)).string());
    ASSERT_EQ(dom.exit_code, 0) << dom.err;
    EXPECT_NE(dom.out.find("data-images-loaded=\"16\""), std::string::npos) << "not every image loaded";
    std::istringstream err(dom.err);
    for (std::string line; std::getline(err, line);)
        EXPECT_EQ(line.find(":CONSOLE"), std::string::npos) << "the page wrote to the console: " << line;
    // The screenshot shows the pictures: the spheres' orange, and the normals' and heat map's colours.
    const fs::path shot = output_dir() / ("lesson_screenshot_" + std::to_string(::getpid()) + ".png");
    const CliRun s =
        run_captured(chromium + "--window-size=1400,2600 --screenshot=" + shot.string() + " " + page,
                     (output_dir() / "chromium_shot").string());
    ASSERT_EQ(s.exit_code, 0) << s.err;
    const ImageFile image = read_image(shot);
    int orange = 0, dark = 0;
    for (std::size_t i = 0; i + 2 < image.pixels.size(); i += std::size_t(image.channels)) {
        const float r = image.pixels[i], g = image.pixels[i + 1], b = image.pixels[i + 2];
        orange += r > 0.35f && r > g + 0.08f && g > b + 0.08f;
        dark += r < 0.1f && g < 0.1f && b < 0.15f;  // the pictures' backgrounds
    }
    EXPECT_GT(orange, 10000);
    EXPECT_GT(dark, 100000);
    fs::remove_all(profile);
}

// The walkthrough's fenced blocks: each ```sh line that starts with build/bin/softvs is run, from a
// folder where build/bin/softvs and scenes/ are the real ones; each ```text block is lines of the
// output of the last command before it (each line is part of some output line).
struct Step {
    std::string command;
    std::vector<std::string> expected;
};

std::vector<Step> steps_of(const std::string& markdown) {
    std::vector<Step> steps;
    std::istringstream in(markdown);
    std::string fence;
    for (std::string line; std::getline(in, line);) {
        if (line.starts_with("```")) {
            fence = fence.empty() ? line.substr(3) : "";
            continue;
        }
        if (fence == "sh" && line.starts_with("build/bin/softvs ")) steps.push_back({line, {}});
        if (fence == "text" && !line.empty() && !steps.empty()) steps.back().expected.push_back(line);
    }
    return steps;
}

class Walkthrough : public ::testing::TestWithParam<const char*> {};

TEST_P(Walkthrough, EveryCommandRunsAndPrintsWhatIsQuoted) {
    const std::string markdown = read_text(source_dir() / "docs" / GetParam());
    const std::vector<Step> steps = steps_of(markdown);
    EXPECT_GE(steps.size(), 20u);
    const fs::path work =
        output_dir() / ("walkthrough_" + std::string(GetParam()) + std::to_string(::getpid()));
    fs::remove_all(work);
    fs::create_directories(work / "build/bin");
    fs::create_symlink(SOFTVS_BINARY, work / "build/bin/softvs");
    fs::create_symlink(source_dir() / "scenes", work / "scenes");
    fs::create_directories(work / "docs");
    for (const Step& step : steps) {
        const CliRun r = run_captured("cd '" + work.string() + "' && " + kNoLeakTracer + step.command,
                                      (work.string() + "_step"));  // one per process and file
        EXPECT_EQ(r.exit_code, 0) << step.command << "\n" << r.err;
        for (const std::string& line : step.expected)
            EXPECT_NE(r.out.find(line), std::string::npos) << step.command << "\ndoes not print: " << line;
    }
    fs::remove_all(work);
}

TEST_P(Walkthrough, PicturesAreWhatTheLessonMakesToday) {
    const std::string markdown = read_text(source_dir() / "docs" / GetParam());
    std::set<std::string> linked;
    const std::string link = "](walkthrough/";  // ![caption](walkthrough/NAME.png)
    for (std::size_t at = markdown.find(link); at != std::string::npos; at = markdown.find(link, at + 1)) {
        const std::size_t begin = at + link.size(), end = markdown.find(')', begin);
        if (end != std::string::npos && markdown.compare(end - 4, 4, ".png") == 0)
            linked.insert(markdown.substr(begin, end - begin));
    }
    EXPECT_GE(linked.size(), 15u);
    static const fs::path fresh = [] {
        const fs::path d = output_dir() / ("lesson_default_" + std::to_string(::getpid()));
        fs::remove_all(d);
        const CliRun r = run_softvs("lesson --threads 2 --out " + d.string(), "lesson", true);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return d;
    }();
    for (const std::string& file : linked) {
        ASSERT_TRUE(fs::exists(source_dir() / "docs/walkthrough" / file)) << file;
        // The pictures' own rows: a view's legend text below them is FreeType's, which another
        // version of the library or the font may draw a pixel differently.
        const int rows = std::min(read_image(fresh / file).height, 240);
        EXPECT_EQ(png_bytes(source_dir() / "docs/walkthrough" / file, rows), png_bytes(fresh / file, rows))
            << "docs/walkthrough/" << file
            << " is not what softvs lesson makes today: build/bin/softvs lesson --out docs/walkthrough";
    }
}

INSTANTIATE_TEST_SUITE_P(Docs, Walkthrough, ::testing::Values("walkthrough.en.md", "walkthrough.ja.md"),
                         [](const auto& p) { return std::string(p.param).substr(12, 2); });

}  // namespace
}  // namespace softvs::test
