// cli_test — the real `softvs` binary, end to end: what it writes, what it prints, and how it fails.
// Exit codes: 0 success, 1 rendering failed, 2 usage or bad input; a failed run leaves no output
// file and never clobbers an existing one.
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "scenes/knobs.hpp"
#include "test_util.hpp"
#include "tools/image_io.hpp"

namespace softvs::test {
namespace {

namespace fs = std::filesystem;

// Runs `softvs ARGS` through the shell, capturing stdout and stderr.
CliRun softvs(const std::string& args) { return run_softvs(args, "cli"); }

std::string scene(const char* name) { return (source_dir() / "scenes" / name).string(); }
fs::path out_file(const std::string& name) {
    const fs::path p = output_dir() / name;
    fs::remove(p);
    return p;
}

std::string file_bytes(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// A scene seen by an orbit of 8 frames, 20 degrees up: `camera`, when given, replaces the orbit.
fs::path orbit_scene(const std::string& name, const std::string& camera = "") {
    const fs::path p = output_dir() / name;
    std::ofstream(p) << R"({"image": {"width": 64, "height": 48}, )"
                     << (camera.empty() ? R"("orbit": {"radius": 4, "elevation_degrees": 20, "frames": 8,
                                                  "fov_y_degrees": 45, "near": 0.5, "far": 20})"
                                        : camera)
                     << R"(, "objects": [{"mesh": {"type": "torus", "segments": [24, 12]},
                                         "transform": {"scale": [1, 0.5, 1.5]}}]})";
    return p;
}

// A sequence writes one file per frame, named by its number; frame k is the same bytes whether it is
// rendered in the sequence or alone, and the frames differ as the orbit turns.
TEST(Sequence, EachFrameAloneEqualsTheSameFrameInTheSequence) {
    const fs::path s = orbit_scene("seq_orbit.json");
    const std::string dir = output_dir().string();
    for (int k = 0; k < 4; ++k) fs::remove(dir + "/seq_" + std::to_string(k) + "_%.png");
    const CliRun all = softvs("render " + s.string() + " --frames 0..3 -o " + dir + "/seq_%d_%%.png");
    ASSERT_EQ(all.exit_code, 0) << all.err;
    for (int k = 0; k < 4; ++k) EXPECT_TRUE(fs::exists(dir + "/seq_" + std::to_string(k) + "_%.png")) << k;
    const CliRun one = softvs("render " + s.string() + " --frames 2..2 -o " + dir + "/alone_%03d.png");
    ASSERT_EQ(one.exit_code, 0) << one.err;
    EXPECT_EQ(file_bytes(dir + "/alone_002.png"), file_bytes(dir + "/seq_2_%.png"));
    EXPECT_NE(file_bytes(dir + "/seq_1_%.png"), file_bytes(dir + "/seq_2_%.png"));
}

// The orbit's frame 0 looks from +Z, elevation degrees up: a still render with a look-at camera at
// that eye (radius (0, sin 20°, cos 20°), to 17 digits) gives the same image.
TEST(Sequence, OrbitFrameZeroEqualsAStillRenderFromItsEye) {
    const double e = 20 * 3.141592653589793 / 180;
    std::ostringstream camera;
    camera.precision(17);
    camera << R"("camera": {"eye": [0, )" << 4 * std::sin(e) << ", " << 4 * std::cos(e)
           << R"(], "target": [0, 0, 0], "fov_y_degrees": 45, "near": 0.5, "far": 20})";
    const fs::path orbit = orbit_scene("seq_orbit0.json"),
                   still = orbit_scene("seq_still.json", camera.str());
    const std::string dir = output_dir().string();
    ASSERT_EQ(softvs("render " + orbit.string() + " --frames 0..0 -o " + dir + "/orbit0_%d.png").exit_code,
              0);
    const fs::path plain = out_file("orbit0_still.png"), unsequenced = out_file("orbit0_unsequenced.png");
    ASSERT_EQ(softvs("render " + still.string() + " -o " + plain.string()).exit_code, 0);
    ASSERT_EQ(softvs("render " + orbit.string() + " -o " + unsequenced.string()).exit_code, 0);
    EXPECT_EQ(file_bytes(dir + "/orbit0_0.png"), file_bytes(plain));
    EXPECT_EQ(file_bytes(unsequenced), file_bytes(plain))
        << "a still render of an orbit scene is its frame 0";
}

// An animated frame is the model posed at k / fps: frame 2 at 4 fps equals --time 0.5.
TEST(Sequence, AnAnimatedFrameEqualsTheModelPosedAtItsTime) {
    const fs::path cube = shared_dir() / "models/AnimatedMorphCube/AnimatedMorphCube.gltf";
    if (!fs::exists(cube)) GTEST_SKIP() << "SKIPPED LOUDLY: " << cube << " is missing";
    const std::string dir = output_dir().string();
    const CliRun r = softvs("render " + cube.string() + " --animation 0 --fps 4 --frames 1..2 -o " + dir +
                            "/cube_%d.png --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const fs::path posed = out_file("cube_posed.png");
    ASSERT_EQ(
        softvs("render " + cube.string() + " --animation 0 --time 0.5 -o " + posed.string() + " --quiet")
            .exit_code,
        0);
    EXPECT_EQ(file_bytes(dir + "/cube_2.png"), file_bytes(posed));
    EXPECT_NE(file_bytes(dir + "/cube_1.png"), file_bytes(posed));
}

// --shard I/N renders the frames k with k mod N = I: three shards of 10 frames write, between them,
// every frame once, each the bytes of the unsharded sequence's.
TEST(Sequence, ShardsTogetherEqualTheWholeSequence) {
    const fs::path s = orbit_scene("seq_shards.json");
    const std::string dir = output_dir().string();
    for (int k = 0; k < 10; ++k) fs::remove(dir + "/shard_" + std::to_string(k) + ".png");
    ASSERT_EQ(
        softvs("render " + s.string() + " --frames 0..9 --threads 1 -o " + dir + "/whole_%d.png").exit_code,
        0);
    for (int i = 0; i < 3; ++i) {
        const CliRun r = softvs("render " + s.string() + " --frames 0..9 --shard " + std::to_string(i) +
                                "/3 -o " + dir + "/shard_%d.png");
        ASSERT_EQ(r.exit_code, 0) << r.err;
        for (int k = 0; k < 10; ++k)  // written by shard k % 3, by the time it is done
            EXPECT_EQ(fs::exists(dir + "/shard_" + std::to_string(k) + ".png"), k % 3 <= i) << i << " " << k;
    }
    for (int k = 0; k < 10; ++k)
        EXPECT_EQ(file_bytes(dir + "/shard_" + std::to_string(k) + ".png"),
                  file_bytes(dir + "/whole_" + std::to_string(k) + ".png"))
            << k;
}

// A sequence as one file: -o turn.mp4 (H.264) or turn.gif, through ffmpeg. Each has the sequence's
// frames at its size; the same command gives the same bytes (any thread count); a GIF frame decodes
// to the PNG frame's colours within its palette's rounding (mean error under 2/255). Without ffmpeg:
// exit 2, a message, no file.
TEST(Sequence, VideosHoldEveryFrameReproducibly) {
    const std::string dir = output_dir().string(), s = orbit_scene("seq_video.json").string();
    if (std::system("command -v ffmpeg >/dev/null 2>&1 && command -v ffprobe >/dev/null 2>&1") != 0)
        GTEST_SKIP() << "SKIPPED LOUDLY: ffmpeg is not installed (tools/install-deps.sh installs it)";
    ASSERT_EQ(softvs("render " + s + " --frames 0..5 -o " + dir + "/frames_%d.png").exit_code, 0);
    for (const char* ext : {"mp4", "gif"}) {
        const fs::path a = out_file(std::string("turn_a.") + ext), b = out_file(std::string("turn_b.") + ext);
        const CliRun r = softvs("render " + s + " --frames 0..5 --fps 12 -o " + a.string() + " --quiet");
        ASSERT_EQ(r.exit_code, 0) << r.err;
        ASSERT_EQ(softvs("render " + s + " --frames 0..5 --fps 12 --threads 1 -o " + b.string() + " --quiet")
                      .exit_code,
                  0);
        EXPECT_EQ(file_bytes(a), file_bytes(b)) << ext;
        const CliRun probe = run_captured(
            "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
            "stream=nb_read_frames,width,height -of csv=p=0 " +
                a.string(),
            "ffprobe");
        EXPECT_EQ(probe.out, "64,48,6\n") << ext << ": " << probe.err;
    }
    const fs::path raw = out_file("turn_frame2.rgb");
    ASSERT_EQ(std::system(("ffmpeg -v error -y -i " + (output_dir() / "turn_a.gif").string() +
                           " -vf 'select=eq(n\\,2)' -frames:v 1 -f rawvideo -pix_fmt rgb24 " + raw.string())
                              .c_str()),
              0);
    const std::string rgb = file_bytes(raw);
    const ImageFile png = read_image(dir + "/frames_2.png");
    ASSERT_EQ(rgb.size(), std::size_t(64 * 48 * 3));
    double error = 0;
    for (std::size_t i = 0; i < 64 * 48; ++i)
        for (std::size_t ch = 0; ch < 3; ++ch)
            error +=
                std::fabs(double(static_cast<unsigned char>(rgb[3 * i + ch])) / 255 - png.pixels[4 * i + ch]);
    EXPECT_LT(error / (64 * 48 * 3), 2.0 / 255);
    const fs::path none = out_file("no_ffmpeg.mp4");
    const CliRun refused =
        run_captured("env -u SOFTVS_FFMPEG PATH=/nonexistent " + std::string(SOFTVS_BINARY) + " render " + s +
                         " --frames 0..5 -o " + none.string(),
                     "no_ffmpeg");
    EXPECT_EQ(refused.exit_code, 2);
    EXPECT_NE(refused.err.find("needs ffmpeg"), std::string::npos) << refused.err;
    EXPECT_FALSE(fs::exists(none));
}

// --sheet: every K-th frame from the first in a grid of up to 4 a row, each labelled under it, its
// pixels the frame's own (cell k at 4 + (k % 4) (w + 4), 4 + (k / 4) (h + 22 + 4)).
TEST(Sequence, AContactSheetShowsEveryKthFrame) {
    const std::string dir = output_dir().string(), s = orbit_scene("seq_sheet.json").string();
    const fs::path sheet = out_file("seq_sheet.png");
    // (The sheet's labels load OpenImageIO's module: a run without LeakSanitizer's tracer, test_util.hpp.)
    const CliRun r = run_softvs("render " + s + " --frames 1..10 --sheet-every 3 --sheet " + sheet.string() +
                                    " -o " + dir + "/sheet_frame_%d.png --quiet",
                                "cli", true);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const ImageFile g = read_image(sheet);
    ASSERT_EQ(g.width, 4 + 4 * (64 + 4));  // frames 1, 4, 7, 10: one row of four
    ASSERT_EQ(g.height, 4 + (48 + 22 + 4));
    for (int k = 0; k < 4; ++k) {
        const ImageFile f = read_image(dir + "/sheet_frame_" + std::to_string(1 + 3 * k) + ".png");
        long differ = 0;
        for (int y = 0; y < 48; ++y)
            for (int x = 0; x < 64; ++x)
                for (int ch = 0; ch < 3; ++ch)
                    differ += g.pixels[4 * ((4 + y) * std::size_t(g.width) + 4 + k * 68 + x) + ch] !=
                              f.pixels[4 * (y * 64 + x) + ch];
        EXPECT_EQ(differ, 0) << "cell " << k;
    }
}

TEST(Sequence, BadRangesAndPatternsAreRefusedBeforeAnyWork) {
    const std::string s = orbit_scene("seq_bad.json").string(), dir = output_dir().string();
    for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
             {"--frames 3 -o " + dir + "/b_%d.png", "expected A..B"},
             {"--frames 4..2 -o " + dir + "/b_%d.png", "expected A..B"},
             {"--frames 0..x -o " + dir + "/b_%d.png", "expected A..B"},
             {"--frames 0..2 -o " + dir + "/b.png", "one frame number field"},
             {"--frames 0..2 -o " + dir + "/b_%d_%d.png", "one frame number field"},
             {"--frames 0..2 -o " + dir + "/b_%5d.png", "one frame number field"},
             {"--frames 0..2 --repeat 3 -o " + dir + "/b_%d.png", "--repeat"},
             {"--frames 0..2 --stats -o " + dir + "/b_%d.png", "--stats"},
             {"--frames 0..2 --view depth -o " + dir + "/b_%d.png", "--view"},
             {"--frames 0..2 --depth-out " + dir + "/d.exr -o " + dir + "/b_%d.png", "--depth-out"},
             {"--frames 0..2 --fps 0 -o " + dir + "/b_%d.png", "--fps"},
             {"--frames 0..2 --shard 3/3 -o " + dir + "/b_%d.png", "expected I/N"},
             {"--frames 0..2 --shard 1 -o " + dir + "/b_%d.png", "expected I/N"},
             {"--shard 0/2 -o " + dir + "/b_%d.png", "give --frames"},
             {"-o " + dir + "/b.mp4", "a video is a sequence of frames"},
             {"--frames 0..2 --shard 0/2 -o " + dir + "/b.gif", "a video is one file"},
             {"--sheet " + dir + "/s.png -o " + dir + "/b.png", "give --frames"},
             {"--frames 0..2 --sheet " + dir + "/s.bmp -o " + dir + "/b_%d.png", "--sheet"},
             {"--frames 0..2 --shard 0/2 --sheet " + dir + "/s.png -o " + dir + "/b_%d.png",
              "not with --shard"}}) {
        const CliRun r = softvs("render " + s + " " + args);
        EXPECT_EQ(r.exit_code, 2) << args;
        EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
    }
    EXPECT_FALSE(fs::exists(dir + "/b_0.png"));
}

// A manifest of `jobs` lines in a fresh directory: lpbench's sphere under the shipped programs in
// turn, at `size` with `knobs`, as JSON Lines or CSV.
fs::path manifest(const std::string& dir_name, int jobs, bool csv = false, const std::string& knobs = "",
                  const std::string& size = "96x72") {
    const fs::path dir = output_dir() / dir_name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path m = dir / (csv ? "jobs.csv" : "jobs.jsonl");
    std::ofstream f(m);
    const char* programs[] = {"lambert_wit", "half_lambert", "lambert_world", "normals"};
    if (csv) f << "scene,output,program,size" << (knobs.empty() ? "" : ",knobs") << "\n";
    for (int j = 0; j < jobs; ++j) {
        const std::string out = "job_" + std::to_string(j) + ".png";
        if (csv)
            f << scene("lpbench_sphere.json") << "," << out << "," << programs[j % 4] << "," << size
              << (knobs.empty() ? "" : "," + knobs) << "\n";
        else
            f << R"({"scene": ")" << scene("lpbench_sphere.json") << R"(", "output": ")" << out
              << R"(", "program": ")" << programs[j % 4] << R"(", "size": ")" << size << "\""
              << (knobs.empty() ? "" : R"(, "knobs": ")" + knobs + "\"") << "}\n";
    }
    return m;
}
int lines_of(const fs::path& p) {
    const std::string text = file_bytes(p);
    return int(std::count(text.begin(), text.end(), '\n'));
}

// Every job's image is the bytes `render` writes for it; JSON Lines and CSV name the same jobs; a
// second run skips them all (the journal), and one whose file changed since is rendered again.
TEST(Batch, RendersEachJobAsRenderDoesAndSkipsFinishedOnes) {
    const fs::path m = manifest("batch_json", 4), c = manifest("batch_csv", 4, true);
    const CliRun r = softvs("batch " + m.string() + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("| 4 | 0 | 0 |"), std::string::npos) << r.out;
    ASSERT_EQ(softvs("batch " + c.string() + " --quiet").exit_code, 0);
    const fs::path single = out_file("batch_single.png");
    ASSERT_EQ(softvs("render " + scene("lpbench_sphere.json") + " --program half_lambert --size 96x72 -o " +
                     single.string())
                  .exit_code,
              0);
    EXPECT_EQ(file_bytes(m.parent_path() / "job_1.png"), file_bytes(single));
    for (int j = 0; j < 4; ++j)
        EXPECT_EQ(file_bytes(m.parent_path() / ("job_" + std::to_string(j) + ".png")),
                  file_bytes(c.parent_path() / ("job_" + std::to_string(j) + ".png")))
            << j;
    EXPECT_EQ(lines_of(m.string() + ".journal"), 4);
    EXPECT_EQ(softvs("batch " + m.string() + " --count").out, "4\n");
    const CliRun verified = softvs("batch " + m.string() + " --check --quiet");
    EXPECT_EQ(verified.exit_code, 0);
    EXPECT_NE(verified.out.find("| 4 | 0 |"), std::string::npos) << verified.out;
    std::ofstream(m.parent_path() / "job_2.png", std::ios::app) << "x";  // no longer what was written
    const CliRun changed = softvs("batch " + m.string() + " --check --quiet");
    EXPECT_EQ(changed.exit_code, 1);
    EXPECT_NE(changed.out.find("| 3 | 1 |"), std::string::npos) << changed.out;
    const CliRun again = softvs("batch " + m.string() + " --quiet");
    EXPECT_NE(again.out.find("| 1 | 3 | 0 |"), std::string::npos) << again.out;
    EXPECT_EQ(file_bytes(m.parent_path() / "job_2.png"), file_bytes(c.parent_path() / "job_2.png"));
}

// The journal keeps each job's settings: a manifest line edited since (another program) renders its
// job again, the others are skipped.
TEST(Batch, AnEditedLineRendersItsJobAgain) {
    const fs::path m = manifest("batch_edited", 3);
    ASSERT_EQ(softvs("batch " + m.string() + " --quiet").exit_code, 0);
    const std::string before = file_bytes(m.parent_path() / "job_0.png");
    std::string text = file_bytes(m);
    text.replace(text.find("lambert_wit"), std::string("lambert_wit").size(), "normals");
    std::ofstream(m, std::ios::trunc) << text;
    const CliRun r = softvs("batch " + m.string() + " --quiet");
    EXPECT_NE(r.out.find("| 1 | 2 | 0 |"), std::string::npos) << r.out;
    EXPECT_NE(file_bytes(m.parent_path() / "job_0.png"), before);
}

// A failed job is reported with its line and reason, the others are still done, and the exit code is 1.
TEST(Batch, AFailedJobDoesNotStopTheOthers) {
    const fs::path m = manifest("batch_fail", 2);
    std::ofstream(m, std::ios::app) << R"({"scene": "no_such_scene.json", "output": "lost.png"})"
                                    << "\n";
    const CliRun r = softvs("batch " + m.string() + " --quiet");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.out.find("| 2 | 0 | 1 |"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("| 3 | "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("no_such_scene.json"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(m.parent_path() / "job_1.png"));
}

// Three shards of twelve jobs write, between them, what one unsharded run writes.
TEST(Batch, ShardsTogetherEqualOneRun) {
    const fs::path whole = manifest("batch_whole", 12), shards = manifest("batch_shards", 12);
    ASSERT_EQ(softvs("batch " + whole.string() + " --quiet").exit_code, 0);
    for (int i = 0; i < 3; ++i) {
        const CliRun r = softvs("batch " + shards.string() + " --quiet --shard " + std::to_string(i) + "/3");
        ASSERT_EQ(r.exit_code, 0) << r.err;
        EXPECT_NE(r.out.find("| 4 | 0 | 0 |"), std::string::npos) << r.out;
    }
    for (int j = 0; j < 12; ++j) {
        const std::string name = "job_" + std::to_string(j) + ".png";
        EXPECT_EQ(file_bytes(shards.parent_path() / name), file_bytes(whole.parent_path() / name)) << j;
    }
}

// GNU parallel as the engine on one machine (docs/scale.md): one process per shard, the same images.
TEST(Batch, GnuParallelOverShardsEqualsOneRun) {
    if (std::system("command -v parallel >/dev/null 2>&1") != 0)
        GTEST_SKIP() << "SKIPPED LOUDLY: GNU parallel is not installed (tools/install-deps.sh installs it)";
    const fs::path whole = manifest("batch_parallel_whole", 9), shards = manifest("batch_parallel", 9);
    ASSERT_EQ(softvs("batch " + whole.string() + " --quiet").exit_code, 0);
    const std::string command = "parallel --halt now,fail=1 " + std::string(SOFTVS_BINARY) + " batch " +
                                shards.string() + " --quiet --jobs 1 --shard {}/3 ::: 0 1 2 >/dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    for (int j = 0; j < 9; ++j) {
        const std::string name = "job_" + std::to_string(j) + ".png";
        EXPECT_EQ(file_bytes(shards.parent_path() / name), file_bytes(whole.parent_path() / name)) << j;
    }
    int journaled = 0;  // each shard keeps a journal of its own
    for (int i = 0; i < 3; ++i)
        journaled += lines_of(shards.string() + ".shard-" + std::to_string(i) + "-of-3.journal");
    EXPECT_EQ(journaled, 9);
}

// SIGINT in the middle of a batch: exit 130, no partial or temporary file, every image there is in
// the journal; the run started again renders only the rest, and the images equal an uninterrupted run's.
TEST(Batch, ResumesAfterSigintWithoutDuplicateWorkOrPartialFiles) {
    const fs::path m = manifest("batch_interrupted", 12, false, "samples=16", "320x240"),
                   whole = manifest("batch_uninterrupted", 12, false, "samples=16", "320x240");
    const fs::path dir = m.parent_path();
    const std::string journal = m.string() + ".journal";
    const CliRun r = softvs("batch " + m.string() + " --quiet --jobs 1 & p=$!; i=0; while [ \"$(cat " +
                            journal + " 2>/dev/null | wc -l)\" -lt 3 ] && [ $i -lt 3000 ]; do sleep 0.01; " +
                            "i=$((i+1)); done; kill -INT $p; wait $p; echo rc=$?");
    ASSERT_NE(r.out.find("rc=130"), std::string::npos) << r.out << r.err;
    int images = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        EXPECT_EQ(name.find("tmp"), std::string::npos) << name;
        images += e.path().extension() == ".png";
    }
    const int journaled = lines_of(journal);
    EXPECT_EQ(images, journaled);
    EXPECT_GE(journaled, 3);
    ASSERT_LT(journaled, 12) << "the batch finished before the signal: make its jobs slower";
    const CliRun again = softvs("batch " + m.string() + " --quiet");
    ASSERT_EQ(again.exit_code, 0) << again.err;
    EXPECT_NE(
        again.out.find("| " + std::to_string(12 - journaled) + " | " + std::to_string(journaled) + " | 0 |"),
        std::string::npos)
        << again.out;
    ASSERT_EQ(softvs("batch " + whole.string() + " --quiet").exit_code, 0);
    for (int j = 0; j < 12; ++j) {
        const std::string name = "job_" + std::to_string(j) + ".png";
        EXPECT_EQ(file_bytes(dir / name), file_bytes(whole.parent_path() / name)) << j;
    }
}

TEST(Batch, BadManifestsAreNamedByFileAndLineBeforeAnyWork) {
    const fs::path dir = output_dir() / "batch_bad";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string sphere = scene("lpbench_sphere.json");
    for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
             {R"({"scene": ")" + sphere + R"(", "output": "a.png", "colour": "red"})",
              "jobs.jsonl:1: unknown key"},
             {R"({"scene": ")" + sphere + R"("})", "jobs.jsonl:1: \"output\" is required"},
             {"not json", "jobs.jsonl:1: not a JSON object"},
             {R"({"scene": ")" + sphere + R"(", "output": "a.png", "time": "1"})", "time: poses the model"},
             {R"({"scene": ")" + sphere + R"(", "output": "a.png", "knobs": "samples=3"})", "knobs: samples"},
             {R"({"scene": ")" + sphere + R"(", "output": "a.png", "size": "0x5"})", "size"},
             {R"({"scene": ")" + sphere + R"(", "output": "a.bmp"})", "output: "},
             {R"({"scene": ")" + sphere + R"(", "output": "a.png", "frames": "0..2"})", "frame number field"},
             {R"({"scene": ")" + sphere +
                  R"(", "output": "a.png"})"
                  "\n"
                  R"({"scene": ")" +
                  sphere + R"(", "output": "a.png"})",
              "jobs.jsonl:2: output"}}) {
        std::ofstream(dir / "jobs.jsonl") << text << "\n";
        const CliRun r = softvs("batch " + (dir / "jobs.jsonl").string());
        EXPECT_EQ(r.exit_code, 2) << text;
        EXPECT_NE(r.err.find(message), std::string::npos) << text << ": " << r.err;
        EXPECT_FALSE(fs::exists(dir / "a.png")) << text;
    }
}

TEST(Cli, VersionAndHelp) {
    const CliRun v = softvs("--version");
    EXPECT_EQ(v.exit_code, 0);
    EXPECT_NE(v.out.find("softvs 0."), std::string::npos) << v.out;
    const CliRun h = softvs("render --help");
    EXPECT_EQ(h.exit_code, 0);
    EXPECT_NE(h.out.find("--threads"), std::string::npos) << h.out;
    EXPECT_EQ(softvs("").exit_code, 2);  // a subcommand is required
    EXPECT_EQ(softvs("paint").exit_code, 2);
}

TEST(Cli, ProgramsListsEachProgramWithItsSignature) {
    const CliRun r = softvs("programs");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* p : {"ambient_emissive", "lambert_world", "lambert_wit", "half_lambert", "normals"})
        EXPECT_NE(r.out.find(p), std::string::npos) << p;
    // A program's entry: its line and the indented lines under it.
    auto entry = [&](const std::string& name) {
        const std::size_t begin = r.out.find(name + " —");
        if (begin == std::string::npos) return std::string();
        std::size_t end = begin;
        while ((end = r.out.find('\n', end + 1)) != std::string::npos && end + 1 < r.out.size() &&
               r.out[end + 1] == ' ') {
        }
        return r.out.substr(begin, end - begin);
    };
    // lambert_wit reads g_WIT; ambient_emissive declares no normal matrix and reads no NORMAL.
    EXPECT_NE(entry("lambert_wit").find("float4x4 g_WIT"), std::string::npos) << r.out;
    const std::string ae = entry("ambient_emissive");
    EXPECT_NE(ae.find("float4x4 g_WVP"), std::string::npos) << ae;
    EXPECT_EQ(ae.find("g_WIT"), std::string::npos) << ae;
    EXPECT_EQ(ae.find("NORMAL"), std::string::npos) << ae;
}

// The command line's knob options are the knob table's rows, and `info` prints their values.
TEST(Cli, EveryKnobOfTheTableIsAnOptionAndInfoShowsThem) {
    const CliRun help = softvs("render --help");
    for (const scenes::Knob& k : scenes::knob_table())
        EXPECT_NE(help.out.find("--" + std::string(k.name) + " "), std::string::npos) << k.name;
    const CliRun info = softvs("info " + scene("lpbench_sphere.json") + " --samples 4 --edges float");
    ASSERT_EQ(info.exit_code, 0) << info.err;
    EXPECT_NE(info.out.find("edges=float interpolation=perspective samples=4"), std::string::npos)
        << info.out;
}

TEST(Cli, RenderWritesPngWithStatsAndDepth) {
    const fs::path png = out_file("cli_sphere.png"), depth = out_file("cli_sphere_depth.exr");
    const CliRun r = softvs("render " + scene("lpbench_sphere.json") + " -o " + png.string() +
                            " --threads 2 --stats" + " --program half_lambert --depth-out " + depth.string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    EXPECT_NE(r.out.find("triangles in        3968"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("vertices shaded     2112"), std::string::npos) << r.out;
    const ImageFile img = read_image(png);
    EXPECT_EQ(img.width, 640);
    EXPECT_EQ(img.height, 480);
    EXPECT_EQ(img.channels, 4);
    const ImageFile z = read_image(depth);
    EXPECT_EQ(z.channels, 1);
    long nearer = 0;
    for (float d : z.pixels) nearer += d < 1.0f;
    EXPECT_GT(nearer, 30000);  // the sphere's pixels
}

TEST(Cli, SizeOverrideAndFloatExr) {
    const fs::path exr = out_file("cli_small.exr");
    const CliRun r =
        softvs("render " + scene("lesson_nonuniform_sphere.json") + " -o " + exr.string() + " --size 160x90");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const ImageFile img = read_image(exr);
    EXPECT_EQ(img.width, 160);
    EXPECT_EQ(img.height, 90);
}

// Each bad input: exit code 2, a message naming the file and what is wrong, and no output file.
struct Bad {
    const char* args;    // after "render"; OUT is replaced by the output path
    const char* expect;  // a substring of the error message
};
void PrintTo(const Bad& b, std::ostream* os) {
    *os << "softvs render " << b.args << " (expects \"" << b.expect << "\")";
}
class CliBadInput : public ::testing::TestWithParam<Bad> {};

TEST_P(CliBadInput, ExitsTwoWithAMessageAndWritesNothing) {
    const fs::path out = out_file("cli_bad.png");
    std::string args = GetParam().args;
    if (args.find("OUT") != std::string::npos) args.replace(args.find("OUT"), 3, out.string());
    for (std::size_t at; (at = args.find("BAD/")) != std::string::npos;)
        args.replace(at, 4, (source_dir() / "tests/bad_input/").string());
    const CliRun r = softvs("render " + args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(GetParam().expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_TRUE(r.out.empty()) << r.out;
}

// The input file's name and the flags after it: "BAD/scene_gltf_missing.json -o OUT" ->
// "scene_gltf_missing_json", "BAD/../../scenes/lpbench_sphere.json -o OUT --size 0x480" ->
// "lpbench_sphere_json_size_0x480". "-o OUT" says nothing and is left out; its absence is named.
std::string bad_input_name(const ::testing::TestParamInfo<Bad>& info) {
    const std::string args = info.param.args, file = args.substr(0, args.find(' '));
    std::string rest = args.substr(file.size());
    const std::string out = " -o OUT";
    if (rest.rfind(out, 0) == 0 && (rest.size() == out.size() || rest[out.size()] == ' '))
        rest.erase(0, out.size());
    else if (rest.find(" -o ") == std::string::npos)
        rest += " no output";
    return test_name(fs::path(file).filename().string() + rest);
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, CliBadInput,
    ::testing::Values(
        Bad{"BAD/truncated.json -o OUT", "truncated.json: not valid JSON: "},
        Bad{"BAD/unknown_key.json -o OUT", "objects[0].material.difuse: unknown key"},
        Bad{"BAD/wrong_type.json -o OUT", "image.width: expected an integer"},
        Bad{"BAD/unknown_program.json -o OUT", "objects[0].program: unknown program \"phong\""},
        Bad{"BAD/zero_light.json -o OUT", "light.direction: the light direction must have a non-zero"},
        Bad{"BAD/zero_size.json -o OUT", "image.width: expected an integer from 1"},
        Bad{"BAD/no_objects.json -o OUT", "missing required key \"objects\""},
        Bad{"BAD/bad_segments.json -o OUT", "objects[0].mesh.segments[0]: expected an integer from 3"},
        Bad{"BAD/near_after_far.json -o OUT", "camera: \"far\" must be greater than \"near\""},
        Bad{"BAD/unknown_mesh.json -o OUT", "objects[0].mesh.type: expected one of"},
        Bad{"BAD/bad_quads_order.json -o OUT",
            "bad_quads_order.json:1:68: objects[0].mesh.order: expected one of \"b2f\", \"f2b\""},
        Bad{"BAD/matrix_and_scale.json -o OUT", "objects[0].transform: \"matrix\" replaces"},
        Bad{"BAD/negative_colour.json -o OUT", "objects[0].material.diffuse[1]: expected a colour"},
        Bad{"BAD/eye_is_target.json -o OUT", "camera: \"eye\" and \"target\" are the same point"},
        Bad{"BAD/orbit_and_camera.json -o OUT", "give one of \"camera\", \"cameras\" and \"orbit\""},
        Bad{"BAD/orbit_zero_frames.json -o OUT", "orbit.frames"},
        Bad{"BAD/missing_file.json -o OUT", "missing_file.json"},
        Bad{"BAD/gltf_index_out_of_range.gltf -o OUT",
            "gltf_index_out_of_range.gltf: accessors[2]: index 2 is 7"},
        Bad{"BAD/gltf_bufferview_past_buffer.gltf -o OUT",
            "bufferViews[0].byteLength: bytes 0..4000 run past the end of buffers[0]"},
        Bad{"BAD/gltf_stride_too_small.gltf -o OUT",
            "bufferViews[0].byteStride: 8 is smaller than one element"},
        Bad{"BAD/gltf_stride_not_multiple_of_4.gltf -o OUT",
            "bufferViews[0].byteStride: 14 is not a multiple of 4 from 4 to 252"},
        Bad{"BAD/gltf_nan_position.gltf -o OUT", "accessors[0]: POSITION element 1 is not finite"},
        Bad{"BAD/lights_cone_on_point.json -o OUT",
            "lights_cone_on_point.json:2:15: lights[0]: cone angles are for a spot light"},
        Bad{"BAD/lights_spot_without_direction.json -o OUT",
            "lights_spot_without_direction.json:2:15: lights[0]: missing required key \"direction\""},
        Bad{"BAD/gltf_joint_past_skin.gltf -o OUT",
            "meshes[0].primitives[0].attributes: skin influence set 0: vertex 0 names bone 1 of a "
            "palette of 1 (skins[0] has 1 joints)"},
        Bad{"BAD/gltf_joints_without_weights.gltf -o OUT",
            "meshes[0].primitives[0].attributes.JOINTS_0: comes without WEIGHTS_0"},
        Bad{"BAD/gltf_count_past_view.gltf -o OUT", "accessors[0].count: 30 elements"},
        Bad{"BAD/gltf_no_position.gltf -o OUT", "meshes[0].primitives[0].attributes: has no POSITION"},
        Bad{"BAD/gltf_position_not_float.gltf -o OUT",
            "accessors[0].componentType: UNSIGNED_SHORT is not allowed"},
        Bad{"BAD/gltf_missing_accessor.gltf -o OUT",
            "gltf_missing_accessor.gltf: not a valid glTF file: primitive indices accessor out of bounds"},
        Bad{"BAD/gltf_node_cycle.gltf -o OUT", "nodes[0].children: the node hierarchy has a cycle"},
        Bad{"BAD/gltf_two_parents.gltf -o OUT", "nodes[0]: is the child of two nodes"},
        Bad{"BAD/gltf_normal_count_mismatch.gltf -o OUT",
            "attributes.NORMAL: accessor 1 has 2 elements but POSITION has 3"},
        Bad{"BAD/gltf_indices_not_multiple_of_3.gltf -o OUT", "accessors[2].count: 4 is not a multiple of 3"},
        Bad{"BAD/gltf_lines_odd_count.gltf -o OUT",
            "accessors[2].count: 3 is not a multiple of 2 (mode LINES)"},
        Bad{"BAD/gltf_bad_mode.gltf -o OUT",
            "meshes[0].primitives[0].mode: expected an integer from 0 to 6 (a primitive mode), got 7"},
        Bad{"BAD/gltf_bad_camera.gltf -o OUT", "cameras[0].perspective: yfov and znear must be > 0"},
        Bad{"BAD/gltf_bad_alpha_mode.gltf -o OUT",
            "gltf_bad_alpha_mode.gltf: materials[0].alphaMode: is \"HALF\"; glTF's modes are OPAQUE, MASK "
            "and BLEND"},
        Bad{"BAD/gltf_image_not_decodable.gltf -o OUT",
            "gltf_image_not_decodable.gltf: images[0]: its data URI: cannot decode the PNG"},
        Bad{"BAD/gltf_required_extension.gltf -o OUT",
            "extensionsRequired: softvs does not support the required extension KHR_draco"},
        Bad{"BAD/gltf_zero_quaternion.gltf -o OUT", "nodes[0].rotation: is a zero quaternion"},
        Bad{"BAD/gltf_missing_buffer_file.gltf -o OUT",
            "gltf_missing_buffer_file.gltf: buffers[0].uri: \"no_such_file.bin\": no such file"},
        Bad{"BAD/gltf_index_normalized.gltf -o OUT", "accessors[2].normalized: must not be true"},
        Bad{"BAD/gltf_missing_scene.gltf -o OUT", "gltf_missing_scene.gltf: scene: scene 3 does not exist"},
        Bad{"BAD/gltf_truncated.gltf -o OUT", "gltf_truncated.gltf: not valid JSON: "},
        Bad{"BAD/gltf_garbage.glb -o OUT", "gltf_garbage.glb: not a valid .glb file: the header says"},
        Bad{"BAD/scene_gltf_missing.json -o OUT",
            "scene_gltf_missing.json:1:23: objects[0].gltf: no such file"},
        Bad{"BAD/scene_mesh_and_gltf.json -o OUT", "objects[0]: give exactly one of \"mesh\""},
        Bad{"BAD/scene_bad_gltf_inside.json -o OUT",
            "gltf_index_out_of_range.gltf: accessors[2]: index 2 is 7"},
        Bad{"BAD/scene_camera_and_cameras.json -o OUT", "give one of \"camera\", \"cameras\" and \"orbit\""},
        Bad{"BAD/../../scenes/lpbench_sphere.json -o OUT --camera 7", "no camera \"7\"; there are: auto, 0"},
        Bad{"BAD/../../scenes/lpbench_sphere.json -o OUT --gltf-scene 1",
            "--gltf-scene applies to a .gltf/.glb"},
        Bad{"BAD/../../scenes/lpbench_sphere.json -o OUT --size 40000x2", "--size"},
        Bad{"BAD/unknown_key.json", "--output is required"},
        Bad{"BAD/../../scenes/lpbench_sphere.json -o OUT --size 640by480", "--size"},
        Bad{"BAD/../../scenes/lpbench_sphere.json -o OUT --size 0x480", "--size"},
        Bad{"BAD/../../scenes/lpbench_sphere.json -o OUT --threads 0", "--threads"},
        Bad{"BAD/../../scenes/lpbench_sphere.json -o OUT --program phong", "unknown program \"phong\""},
        Bad{"BAD/../../scenes/lpbench_sphere.json -o OUT.bmp", "unknown image extension"},
        Bad{"BAD/../../scenes/lpbench_sphere.json -o OUT --depth-out depth.png", "--depth-out"},
        Bad{"BAD/../../scenes/lpbench_sphere.json -o OUT --samples 8", "--samples: 8 not in {1,4,16,64}"},
        Bad{"BAD/../../scenes/lpbench_sphere.json -o OUT --subpixel-bits 10", "--subpixel-bits"},
        Bad{"BAD/../../scenes/lpbench_sphere.json -o OUT --arithmetic half", "--arithmetic"},
        Bad{"BAD/../../scenes/lpbench_sphere.json -o OUT --normal-matrix inverse", "--normal-matrix"}),
    bad_input_name);

// The CSV fields of one line.
std::vector<std::string> fields(const std::string& line) {
    std::vector<std::string> f;
    std::stringstream in(line);
    for (std::string item; std::getline(in, item, ',');) f.push_back(item);
    return f;
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> v;
    std::stringstream in(text);
    for (std::string line; std::getline(in, line);) v.push_back(line);
    return v;
}

// `softvs bench` prints lpbench's header and one lpbench-format line per workload and thread count.
TEST(Cli, BenchPrintsLpbenchCsvLines) {
    const CliRun r = softvs("bench --workload d --frames 1 --threads 1 --header");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::vector<std::string> out = lines(r.out);
    ASSERT_EQ(out.size(), 2u) << r.out;
    EXPECT_EQ(out[0],
              "driver,threads,mesh,tris,width,height,lighting,ms_per_frame_median,ms_min,ms_max,Mtris_per_s,"
              "Mpix_per_s");
    const std::vector<std::string> f = fields(out[1]);
    ASSERT_EQ(f.size(), 12u) << out[1];
    EXPECT_EQ(f[0], "softvs");
    EXPECT_EQ(f[1], "1");
    EXPECT_EQ(f[2], "sphere_64x32_g1");  // lpbench's name for --seg 64,32 (grid 1)
    EXPECT_EQ(f[3], "3968");
    EXPECT_EQ(f[4], "640");
    EXPECT_EQ(f[5], "480");
    EXPECT_EQ(f[6], "wit");
    const double median = std::stod(f[7]), lo = std::stod(f[8]), hi = std::stod(f[9]);
    EXPECT_GT(lo, 0);
    EXPECT_EQ(lo, median);  // one timed frame
    EXPECT_EQ(hi, median);
    EXPECT_GT(std::stod(f[10]), 0);
    EXPECT_GT(std::stod(f[11]), 0);
    EXPECT_NE(r.err.find("softvs bench: (d) sphere_64x32_g1 640x480: peak RSS "), std::string::npos) << r.err;
}

// Workloads in the table's order, each with every thread count, at --size; and scene files.
TEST(Cli, BenchRunsEachWorkloadWithEachThreadCount) {
    const CliRun r =
        softvs("bench --workload d,c --threads 1,2 --threads 3 --frames 2 --size 64x48 --scene " +
               scene("lpbench_torus.json"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::vector<std::string> out = lines(r.out);
    ASSERT_EQ(out.size(), 9u) << r.out;
    const char* expected[9][3] = {
        {"quads_L16_b2f", "1", "32"},     {"quads_L16_b2f", "2", "32"},     {"quads_L16_b2f", "3", "32"},
        {"sphere_64x32_g1", "1", "3968"}, {"sphere_64x32_g1", "2", "3968"}, {"sphere_64x32_g1", "3", "3968"},
        {"lpbench_torus", "1", "4096"},   {"lpbench_torus", "2", "4096"},   {"lpbench_torus", "3", "4096"}};
    for (std::size_t i = 0; i < out.size(); ++i) {
        const std::vector<std::string> f = fields(out[i]);
        ASSERT_EQ(f.size(), 12u) << out[i];
        EXPECT_EQ(f[2], expected[i][0]) << out[i];
        EXPECT_EQ(f[1], expected[i][1]) << out[i];
        EXPECT_EQ(f[3], expected[i][2]) << out[i];
        EXPECT_EQ(f[4] + "x" + f[5], "64x48") << out[i];
    }
    const CliRun help = softvs("bench --help");
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_NE(help.out.find("s  sphere_512x256_g1 640x480"), std::string::npos) << help.out;
}

// The fill quads are made for the size rendered: 0.95 (4 + 1.5) tan(30°) = 3.01666 high, times the
// aspect wide, for the last layer.
TEST(Cli, InfoShowsTheQuadsMadeForTheSize) {
    const CliRun wide = softvs("info " + scene("lpbench_quads16.json") + " --size 400x100");
    ASSERT_EQ(wide.exit_code, 0) << wide.err;
    EXPECT_NE(wide.out.find("bounds     (-12.0666, -3.01666, 0) .. (12.0666, 3.01666, 1.5)"),
              std::string::npos)
        << wide.out;
    const CliRun own = softvs("info " + scene("lpbench_quads16.json"));
    EXPECT_NE(own.out.find("bounds     (-5.36294, -3.01666, 0) .. (5.36294, 3.01666, 1.5)"),
              std::string::npos)
        << own.out;
}

// The punctual lights of a scene file, each as given (the spot's direction normalised).
TEST(Cli, InfoListsThePunctualLights) {
    const CliRun info = softvs("info " + scene("punctual_lights.json"));
    ASSERT_EQ(info.exit_code, 0) << info.err;
    EXPECT_NE(info.out.find("lights     2 (the light arrays)\n"
                            "  [0] point at (1.5, 0.5, 0), colour x intensity (1, 0.3, 0.2), range 3\n"
                            "  [1] spot at (-1, 2, -1) travels (0.348155, -0.870388, 0.348155), colour x "
                            "intensity (1.8, 3.6, 6), cone 15..30 deg\n"),
              std::string::npos)
        << info.out;
}

// Bad bench options: exit 2, a message naming the option (or file), nothing on stdout.
TEST(Cli, BenchRefusesBadOptions) {
    const std::pair<std::string, std::string> cases[] = {
        {"--workload d,x", "--workload: unknown workload \"x\"; known: a, b, c, d, e, s, all"},
        {"--threads 0", "--threads"},
        {"--threads 1,two", "--threads"},
        {"--repeat 0", "--repeat"},
        {"--size 640by480", "--size: expected WxH"},
        {"--size 0x480", "--size"},
        {"--workload d --scenes /no/such/dir", "/no/such/dir/lpbench_sphere.json"},
        {"--scene /no/such.json", "/no/such.json"},
        {"--workload d --max-memory 1K", "--max-memory"},
        {"--colour red", "--colour"}};
    for (const auto& [args, expect] : cases) {
        const CliRun r = softvs("bench " + args);
        EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
        EXPECT_NE(r.err.find(expect), std::string::npos) << args << ": " << r.err;
        EXPECT_TRUE(r.out.empty()) << args << ": " << r.out;
    }
}

// Every knob as a render option: each renders, and changes the image (or, for reversed-Z on a
// scene without z-fighting, does not).
TEST(Cli, EveryKnobRendersAndChangesWhatItShould) {
    const fs::path base = out_file("cli_knob_default.exr");
    ASSERT_EQ(softvs("render " + scene("lpbench_sphere.json") + " -o " + base.string() + " --size 160x120")
                  .exit_code,
              0);
    const ImageFile ref = read_image(base);
    const std::pair<const char*, bool> knobs[] = {
        {"--arithmetic double", true},    {"--arithmetic fast-rsqrt", true},
        {"--normal-matrix world", true},  {"--normal-matrix wit-float", true},
        {"--subpixel-bits 4", true},      {"--edges float", true},
        {"--interpolation affine", true}, {"--samples 4 --sample-pattern rotated", true},
        {"--shading pixel", true},        {"--depth reversed", false},
        {"--color-buffer rgba8", true},   {"--arithmetic double --subpixel-bits 16 --shading pixel", true}};
    for (const auto& [flags, changes] : knobs) {
        const fs::path out = out_file("cli_knob.exr");
        const CliRun r = softvs("render " + scene("lpbench_sphere.json") + " -o " + out.string() +
                                " --size 160x120 " + flags);
        ASSERT_EQ(r.exit_code, 0) << flags << ": " << r.err;
        const ImageFile img = read_image(out);
        ASSERT_EQ(img.pixels.size(), ref.pixels.size());
        long differing = 0;
        for (std::size_t i = 0; i < img.pixels.size(); ++i) differing += img.pixels[i] != ref.pixels[i];
        EXPECT_EQ(differing > 0, changes) << flags << ": " << differing << " values differ";
    }
}

// The trade-off study end to end: the table on stdout, the CSV, Markdown and plot in --out.
TEST(Cli, TradeoffWritesTableCsvAndPlot) {
    const fs::path dir = output_dir() / "cli_tradeoff";
    fs::remove_all(dir);
    const CliRun r =
        softvs("tradeoff " + scene("lpbench_sphere.json") +
               " --size 160x120 --runs 1 --knobs default,affine,World\\ \\(wrong\\) --tessellation 8x4,32x16"
               " --out " +
               dir.string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("| default |"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("| World (wrong) |"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("| 32x16 | 960 |"), std::string::npos) << r.out;
    for (const char* f : {"tradeoff.csv", "tradeoff.md", "tradeoff.png", "tessellation.md"})
        EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
    std::ifstream csv(dir / "tradeoff.csv");
    std::string header, line;
    std::getline(csv, header);
    int rows = 0;
    while (std::getline(csv, line)) rows += !line.empty();
    EXPECT_EQ(rows, 4);  // three configurations and the model error
    const ImageFile plot = read_image(dir / "tradeoff.png");
    EXPECT_GT(plot.width, 400);
    // A scene with vertex colours is studied too (every knob, per pixel and in double included).
    const CliRun colours =
        softvs("tradeoff " + (source_dir() / "tests/gltf_cases/interleaved_u8_colours.gltf").string() +
               " --runs 1 --size 48x32 --knobs default,double,per-pixel --out " + (dir / "colours").string());
    EXPECT_EQ(colours.exit_code, 0) << colours.err;
    EXPECT_TRUE(fs::exists(dir / "colours" / "tradeoff.csv"));
    // Unknown configuration names are refused, with the known ones listed.
    const CliRun bad = softvs("tradeoff " + scene("lpbench_sphere.json") + " --knobs default,bilinear");
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.err.find("unknown configuration \"bilinear\"; known: default,"), std::string::npos)
        << bad.err;
}

// info warns about singular and nearly singular world matrices (scale-independent: a uniformly tiny
// object is not warned about), and says what softvs does with them (docs/extremes.md).
TEST(Cli, InfoWarnsAboutSingularAndNearlySingularWorlds) {
    auto info_for_scale = [](const std::string& scale) {
        const fs::path p =
            out_file("cli_singular_" + std::to_string(std::hash<std::string>{}(scale)) + ".json");
        std::ofstream(p) << R"({ "objects": [ { "mesh": { "type": "cube" }, "transform": { "scale": )"
                         << scale << R"( }, "program": "lambert_wit" } ] })";
        return softvs("info " + p.string());
    };
    const CliRun zero = info_for_scale("[1, 0, 1]"), tiny = info_for_scale("[1, 1e-30, 1]"),
                 small = info_for_scale("[1e-8, 1e-8, 1e-8]");
    EXPECT_EQ(zero.exit_code, 0);
    EXPECT_NE(zero.err.find("the world matrix is singular (det 0): g_WIT falls back to the cofactor"),
              std::string::npos)
        << zero.err;
    EXPECT_NE(tiny.err.find("the world matrix is nearly singular (det 1e-30"), std::string::npos) << tiny.err;
    EXPECT_EQ(small.err.find("singular"), std::string::npos) << small.err;
}

TEST(Cli, InfoShowsAlphaModes) {
    const CliRun b = softvs("info " + (source_dir() / "tests/gltf_cases/alpha_blend_quads.gltf").string());
    ASSERT_EQ(b.exit_code, 0) << b.err;
    EXPECT_NE(b.out.find("alpha     BLEND, factor 0.5\n"), std::string::npos) << b.out;
    const CliRun m = softvs("info " + (source_dir() / "tests/gltf_cases/alpha_mask_quad.gltf").string());
    ASSERT_EQ(m.exit_code, 0) << m.err;
    EXPECT_NE(m.out.find("alpha     MASK, factor 1, cutoff 0.5\n"), std::string::npos) << m.out;
}

TEST(Cli, InfoShowsObjectsMatricesGlobalsAndMirrors) {
    const CliRun r = softvs("info " + scene("lpbench_sphere.json"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("triangles  3968"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("float4x4 g_WVP, float4x4 g_WIT, float3 g_LightDir"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("cull      clockwise"), std::string::npos) << r.out;
    const std::string negative = (shared_dir() / "models/NegativeScaleTest/NegativeScaleTest.gltf").string();
    if (!fs::exists(negative)) GTEST_SKIP() << "SKIPPED LOUDLY: " << negative << " is missing";
    const CliRun m = softvs("info " + negative + " --program normals");
    ASSERT_EQ(m.exit_code, 0) << m.err;
    EXPECT_NE(m.out.find("mirrors: cull winding flipped"), std::string::npos) << m.out;
    EXPECT_NE(m.out.find("program   normals"), std::string::npos) << m.out;
    const CliRun d = softvs("info " + (shared_dir() / "models/Duck/Duck.gltf").string());
    ASSERT_EQ(d.exit_code, 0) << d.err;
    EXPECT_NE(
        d.out.find("texture   base colour DuckCM.png 512 x 512, TEXCOORD0, NEAREST_MIPMAP_LINEAR / LINEAR, "
                   "REPEAT x REPEAT"),
        std::string::npos)
        << d.out;
}

// A glTF model needs no scene file; notes go to stderr unless --quiet; --verbose names the camera.
TEST(Cli, RenderGltfDirectlyWithQuietAndVerbose) {
    const std::string duck = (shared_dir() / "models/Duck/Duck.gltf").string();
    if (!fs::exists(duck)) GTEST_SKIP() << "SKIPPED LOUDLY: " << duck << " is missing";
    const fs::path png = out_file("cli_duck.png");
    const CliRun v = softvs("render " + duck + " -o " + png.string() + " --verbose");
    ASSERT_EQ(v.exit_code, 0) << v.err;
    EXPECT_NE(v.err.find("camera \"auto\""), std::string::npos) << v.err;
    EXPECT_EQ(read_image(png).width, 640);
    const CliRun q = softvs("render " + duck + " -o " + png.string() + " --quiet --camera 0");
    ASSERT_EQ(q.exit_code, 0) << q.err;
    EXPECT_TRUE(q.err.empty()) << q.err;
}

// Every shipped model scene renders through the real binary: exit 0, a float image with no NaN and
// the model in view.
class CliModelScene : public ::testing::TestWithParam<const char*> {};
TEST_P(CliModelScene, RendersWithExitZeroAndNoNaN) {
    if (!fs::is_directory(shared_dir() / "models"))
        GTEST_SKIP() << "SKIPPED LOUDLY: shared/models is missing";
    const fs::path exr = out_file(std::string("cli_model_") + GetParam() + ".exr");
    const CliRun r =
        softvs("render " + (source_dir() / "scenes/models" / (std::string(GetParam()) + ".json")).string() +
               " -o " + exr.string() + " --size 320x240 --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const ImageFile img = read_image(exr);
    long covered = 0;
    for (std::size_t i = 0; i < img.pixels.size(); i += 4) {
        for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(img.pixels[i + c])) << "NaN at pixel " << i / 4;
        covered += img.pixels[i] != img.pixels[0] || img.pixels[i + 1] != img.pixels[1] ||
                   img.pixels[i + 2] != img.pixels[2];
    }
    EXPECT_GT(covered, 320 * 240 / 50);
}
INSTANTIATE_TEST_SUITE_P(Shipped, CliModelScene,
                         ::testing::Values("avocado", "box", "box_interleaved", "cameras",
                                           "cesium_milk_truck", "duck", "negative_scale_test",
                                           "non_uniform_scaling_test", "orientation_test", "simple_meshes",
                                           "toy_car", "triangle", "triangle_without_indices"),
                         [](const ::testing::TestParamInfo<const char*>& p) { return test_name(p.param); });

TEST(Cli, TiffAndJpegOutputs) {
    for (const char* ext : {".tif", ".jpg"}) {
        const fs::path out = out_file(std::string("cli_format") + ext);
        const CliRun r = run_captured(std::string(kNoLeakTracer) + SOFTVS_BINARY + " render " +
                                          scene("lesson_nonuniform_sphere.json") + " -o " + out.string(),
                                      out.string() + ".run");
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const ImageFile img = read_image(out);
        EXPECT_EQ(img.width, 320);
        EXPECT_EQ(img.channels, std::string(ext) == ".jpg" ? 3 : 4);
    }
}

// A failed run leaves an existing output file exactly as it was.
TEST(Cli, FailedRunDoesNotClobberExistingOutput) {
    const fs::path out = out_file("cli_keep.png");
    {
        std::ofstream f(out);
        f << "precious";
    }
    const CliRun r = softvs("render " + (source_dir() / "tests/bad_input/unknown_key.json").string() +
                            " -o " + out.string());
    EXPECT_EQ(r.exit_code, 2);
    std::ifstream in(out);
    std::string content;
    in >> content;
    EXPECT_EQ(content, "precious");
}

// An output in a directory that does not exist is refused before any work: exit code 2, nothing
// created.
TEST(Cli, OutputInAMissingDirectoryIsBadInput) {
    const fs::path out = output_dir() / "no_such_dir" / "x.png";
    const CliRun r = softvs("render " + scene("lpbench_sphere.json") + " -o " + out.string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out.parent_path()));
}

// A full disk (here: a file-size limit of 10 KiB, which makes write(2) fail with EFBIG as ENOSPC
// would) fails with exit code 1, names the file, replaces nothing and leaves no temporary file.
TEST(Cli, FailedWriteExitsOneAndKeepsTheOldFile) {
    for (const char* ext : {".png", ".jpg", ".exr", ".tif"}) {
        const fs::path dir = output_dir() / (std::string("cli_full_disk") + ext);
        fs::remove_all(dir);
        fs::create_directories(dir);
        const fs::path out = dir / (std::string("keep") + ext);
        std::ofstream(out) << "precious";
        // The captures are written by the outer shell, outside the limit.
        const CliRun r =
            run_captured("sh -c 'ulimit -f 10; trap \"\" XFSZ; exec " + std::string(SOFTVS_BINARY) +
                             " render " + scene("lpbench_sphere.json") + " -o " + out.string() + "'",
                         dir.string() + "_run");
        EXPECT_EQ(r.exit_code, 1) << ext;
        EXPECT_NE(r.err.find(out.string() + ": writing failed"), std::string::npos) << r.err;
        EXPECT_EQ(slurp(out), "precious") << ext;
        EXPECT_FALSE(has_temporaries(dir)) << ext;
    }
}

// SIGINT or SIGTERM at any moment, rendering or writing: exit 130 or 143 (or 0 when the image was
// already in place), no temporary left, and the old file either untouched or wholly replaced. The
// moments are spread over an uninterrupted run's time on this machine, so that a faster renderer or
// a slower machine (a sanitizer build) still has most runs interrupted.
TEST(Cli, InterruptAtAnyMomentLeavesNoTemporaryAndNoHalfFile) {
    const fs::path dir = output_dir() / "cli_interrupt";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path out = dir / "big.exr";
    const std::string render = std::string(SOFTVS_BINARY) + " render " + scene("lpbench_sphere.json") +
                               " -o " + out.string() +
                               " --size 4096x4096 --threads 2 --repeat 24 2>/dev/null";
    const auto start = std::chrono::steady_clock::now();
    ASSERT_EQ(std::system(render.c_str()), 0);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    int interrupted = 0;
    for (int k = 0; k < 8; ++k) {
        std::ofstream(out) << "precious";
        const char* signal = k % 2 ? "TERM" : "INT";
        // At least 0.15 s: before the scene is loaded the handlers are not installed yet.
        const std::string delay = std::to_string(std::max(0.15, seconds * (0.05 + 0.85 * k / 7)));
        const std::string cmd =
            "sh -c '" + render + " & p=$!; sleep " + delay + "; kill -" + signal + " $p; wait $p'";
        const int status = std::system(cmd.c_str());
        const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        EXPECT_TRUE(code == 0 || code == (k % 2 ? 143 : 130)) << "after " << delay << " s: exit " << code;
        interrupted += code != 0;
        const std::string head = slurp(out).substr(0, 8);
        if (code == 0)
            EXPECT_EQ(head.substr(0, 4), "\x76\x2f\x31\x01") << "not a whole EXR";  // OpenEXR's magic
        else
            EXPECT_EQ(head, "precious") << "after " << delay << " s";
        EXPECT_FALSE(has_temporaries(dir)) << "after " << delay << " s";
    }
    EXPECT_GE(interrupted, 4) << "the renders finished before the signals";
}

}  // namespace
}  // namespace softvs::test
