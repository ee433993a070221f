// reliability_test — the pieces that keep bad input from doing harm, one behaviour a test: sizes and
// limits, the JSON guards, the .glb container, the memory estimate against what a render really
// allocates, and the output set's all-or-nothing commit.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "rasterizer/sanitizers.hpp"
#include "scenes/gltf_container.hpp"
#include "scenes/json_locate.hpp"
#include "scenes/render.hpp"
#include "test_util.hpp"
#include "tools/output_files.hpp"

namespace softvs::test {
namespace {

namespace fs = std::filesystem;
using scenes::excerpt;
using scenes::find_nesting_deeper_than;
using scenes::locate_json;

fs::path fresh_dir(const std::string& name) {
    const fs::path d = output_dir() / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

TEST(Limits, ParseBytesTakesBinarySuffixesAndRefusesOverflow) {
    std::uint64_t v = 0;
    EXPECT_TRUE(scenes::parse_bytes("4096", v) && v == 4096);
    EXPECT_TRUE(scenes::parse_bytes("8G", v) && v == (std::uint64_t(8) << 30));
    EXPECT_TRUE(scenes::parse_bytes("512M", v) && v == (std::uint64_t(512) << 20));
    EXPECT_TRUE(scenes::parse_bytes("3KiB", v) && v == 3072);
    EXPECT_FALSE(scenes::parse_bytes("", v));
    EXPECT_FALSE(scenes::parse_bytes("G", v));
    EXPECT_FALSE(scenes::parse_bytes("1Q", v));
    EXPECT_FALSE(scenes::parse_bytes("-1", v));
    EXPECT_FALSE(scenes::parse_bytes("17179869184G", v));  // 2^34 GiB = 2^64 bytes
}

TEST(Limits, BudgetSaturatesAndNamesTheFlag) {
    scenes::MemoryBudget b(1000);
    b.charge(600, "a");
    try {
        b.charge(~std::uint64_t(0), "model.gltf: accessors[1]");
        FAIL() << "no LimitError";
    } catch (const scenes::LimitError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("model.gltf: accessors[1]: needs about 16 EiB"), std::string::npos) << m;
        EXPECT_NE(m.find("--max-memory"), std::string::npos) << m;
    }
    EXPECT_EQ(scenes::saturating_mul(std::uint64_t(1) << 40, std::uint64_t(1) << 40), ~std::uint64_t(0));
}

TEST(JsonGuards, NestingIsFoundWithoutRecursionAndStringsDoNotCount) {
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    EXPECT_EQ(find_nesting_deeper_than(deep, 64), 64u);
    EXPECT_EQ(find_nesting_deeper_than(R"({"a": "[[[[[[[[", "b": [[1]]})", 3), std::string::npos);
    EXPECT_EQ(find_nesting_deeper_than(R"({"a": "\"[[[", "b": [[1]]})", 3), std::string::npos);
    EXPECT_EQ(find_nesting_deeper_than(R"({"b": [[1]]})", 2), 7u);
}

TEST(JsonGuards, LocateSkipsDeepValuesBomAndDecodesEscapedKeys) {
    const std::string deep = "{\"x\": " + std::string(50000, '[') + std::string(50000, ']') + ",\n \"y\": 5}";
    EXPECT_EQ(locate_json(deep, {std::string("y")}).line, 2);
    EXPECT_EQ(locate_json(deep, {std::string("y")}).column, 7);
    const std::string bom = "\xEF\xBB\xBF{\"a\":\n  {\"b\": 1}}";
    EXPECT_EQ(locate_json(bom, {std::string("a"), std::string("b")}).line, 2);
    EXPECT_EQ(locate_json(bom, {std::string("a"), std::string("b")}).column, 9);
    const std::string escaped = "{\"\\u0064ifuse\": 1,\n \"\\ud83d\\ude00\": [0, 7]}";
    EXPECT_EQ(locate_json(escaped, {std::string("difuse")}, true).column, 2);
    const auto smiley = locate_json(escaped, {std::string("\xF0\x9F\x98\x80"), std::size_t(1)});
    EXPECT_EQ(smiley.line, 2);
    EXPECT_EQ(smiley.column, 22);
}

TEST(JsonGuards, ExcerptCutsLongValuesAndSaysHowLong) {
    EXPECT_EQ(excerpt("short"), "short");
    const std::string cut = excerpt(std::string(100000, 'A'), 10);
    EXPECT_EQ(cut, "AAAAAAAAAA... (100000 characters)");
}

// A GLB of one JSON chunk and one BIN chunk, with the BIN chunk's length field set to `bin_claim`.
std::string glb(std::uint32_t bin_claim, std::uint32_t bin_bytes) {
    std::string json = R"({"asset":{"version":"2.0"}})";
    while (json.size() % 4) json += ' ';
    auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    const std::string body = u32(std::uint32_t(json.size())) + "JSON" + json + u32(bin_claim) +
                             std::string("BIN\0", 4) + std::string(bin_bytes, '\0');
    return "glTF" + u32(2) + u32(std::uint32_t(12 + body.size())) + body;
}

TEST(GlbContainer, EveryChunkHeaderIncludedMustLieInsideTheFile) {
    EXPECT_NO_THROW(scenes::check_glb(glb(16, 16), "ok.glb"));
    for (std::uint32_t over : {4u, 8u, 12u, 0x7ffffff0u}) {
        try {
            scenes::check_glb(glb(16 + over, 16), "over.glb");
            ADD_FAILURE() << "accepted a BIN chunk " << over << " bytes past the end";
        } catch (const scenes::SceneError& e) {
            EXPECT_NE(std::string(e.what()).find("over.glb: not a valid .glb file: chunk 1"),
                      std::string::npos)
                << e.what();
        }
    }
    EXPECT_THROW(scenes::check_glb(glb(16, 16).substr(0, 19), "short.glb"), scenes::SceneError);
    EXPECT_THROW(scenes::check_glb("glTF" + std::string(16, '\0'), "v0.glb"), scenes::SceneError);
}

// Peak resident memory of a child process that loads and renders `scene`, in bytes above what a
// child that only loads it uses.
std::int64_t render_rss_growth(const scenes::Scene& scene, const scenes::RenderOptions& opt) {
    auto child_peak = [&](bool render) -> std::int64_t {
        const pid_t pid = fork();
        if (pid == 0) {
            if (render) scenes::render_scene(scene, opt);
            _exit(0);
        }
        int status = 0;
        struct rusage ru {};
        wait4(pid, &status, 0, &ru);
        return std::int64_t(ru.ru_maxrss) * 1024;
    };
    return child_peak(true) - child_peak(false);
}

// The estimate is an upper bound of what a render allocates, and not a wild one: it is what the
// limit is checked against, so too low lets a render exhaust memory, too high refuses good ones.
// (It counts every triangle as kept at twice its vector's size; here half are culled, and setup
// drops tiny ones that cover no pixel centre.)
TEST(MemoryEstimate, BoundsTheRealPeakWithinAFactorOfFive) {
    if (kUnderAddressSanitizer) GTEST_SKIP() << "ASan's shadow memory and quarantine make RSS meaningless";
    const scenes::Scene scene = scenes::load_scene(source_dir() / "scenes/stress_1m.json");
    scenes::RenderOptions opt;
    opt.width = 1920, opt.height = 1080, opt.threads = 2;
    const std::uint64_t estimate = scenes::estimate_memory(scene, opt).total();
    const std::int64_t grown = render_rss_growth(scene, opt);
    EXPECT_GE(std::int64_t(estimate), grown) << scenes::estimate_memory(scene, opt).to_string();
    EXPECT_LE(std::int64_t(estimate), 5 * grown) << scenes::estimate_memory(scene, opt).to_string();
    opt.max_memory = estimate - 1;
    EXPECT_THROW(scenes::render_scene(scene, opt), scenes::LimitError);
}

TEST(OutputSet, CommitsEveryOutputOrRestoresTheOldOnes) {
    const fs::path dir = fresh_dir("output_set_rollback");
    std::ofstream(dir / "a.png") << "old-a";
    std::ofstream(dir / "b.png") << "old-b";
    {
        OutputSet out;
        const std::size_t a = out.add(dir / "a.png"), b = out.add(dir / "b.png");
        out.write(a, "new-a");
        out.write(b, "new-b");
        // b's rename will fail: a non-empty directory stands where it goes.
        fs::remove(dir / "b.png");
        fs::create_directory(dir / "b.png");
        std::ofstream(dir / "b.png" / "x") << "x";
        EXPECT_THROW(out.commit(), WriteError);
    }
    EXPECT_EQ(slurp(dir / "a.png"), "old-a");
    EXPECT_FALSE(has_temporaries(dir));
}

TEST(OutputSet, CommitReplacesAllAndKeepsPermissions) {
    const fs::path dir = fresh_dir("output_set_commit");
    std::ofstream(dir / "a.png") << "old-a";
    fs::permissions(dir / "a.png", fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    {
        OutputSet out;
        const std::size_t a = out.add(dir / "a.png"), b = out.add(dir / "new.png");
        out.write(a, "new-a");
        out.write(b, "new-b");
        out.commit();
    }
    EXPECT_EQ(slurp(dir / "a.png"), "new-a");
    EXPECT_EQ(slurp(dir / "new.png"), "new-b");
    EXPECT_EQ(fs::status(dir / "a.png").permissions() & fs::perms::all,
              fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    EXPECT_FALSE(has_temporaries(dir));
}

TEST(OutputSet, NothingChangesWhenTheSetIsAbandoned) {
    const fs::path dir = fresh_dir("output_set_abandon");
    std::ofstream(dir / "a.png") << "old-a";
    {
        OutputSet out;
        out.write(out.add(dir / "a.png"), "new-a");
    }  // an exception between write and commit: the destructor cleans up
    EXPECT_EQ(slurp(dir / "a.png"), "old-a");
    EXPECT_FALSE(has_temporaries(dir));
}

TEST(OutputSet, RefusesInputsDuplicatesAndNonRegularFilesByIdentity) {
    const fs::path dir = fresh_dir("output_set_refuse");
    std::ofstream(dir / "scene.png") << "{}";
    scenes::FileId id;
    ASSERT_TRUE(scenes::regular_file_id(dir / "scene.png", id));
    fs::create_hard_link(dir / "scene.png", dir / "hard.png");
    fs::create_symlink(dir / "scene.png", dir / "soft.png");
    fs::create_symlink("/dev/null", dir / "null.png");
    {
        OutputSet out({id});
        EXPECT_THROW(out.add(dir / "hard.png"), OutputError);  // the input under another name
        EXPECT_THROW(out.add(dir / "soft.png"), OutputError);
        EXPECT_THROW(out.add(dir / "null.png"), OutputError);
        EXPECT_THROW(out.add(dir / "no_such_dir" / "x.png"), OutputError);
    }
    OutputSet two;
    two.add(dir / "x.png");
    EXPECT_THROW(two.add(dir / "." / "x.png"), OutputError);
    EXPECT_TRUE(fs::is_symlink(dir / "null.png"));
}

TEST(OutputSet, ASymlinkKeepsPointingAtTheReplacedFile) {
    const fs::path dir = fresh_dir("output_set_symlink");
    std::ofstream(dir / "real.png") << "old";
    fs::create_symlink("real.png", dir / "link.png");
    OutputSet out;
    out.write(out.add(dir / "link.png"), "new");
    out.commit();
    EXPECT_TRUE(fs::is_symlink(dir / "link.png"));
    EXPECT_EQ(slurp(dir / "real.png"), "new");
}

TEST(OutputSet, ALongNameStillGetsATemporary) {
    const fs::path dir = fresh_dir("output_set_long");
    const fs::path file = dir / (std::string(251, 'n') + ".png");  // 255 bytes: a directory entry's most
    OutputSet out;
    out.write(out.add(file), "bytes");
    out.commit();
    EXPECT_EQ(slurp(file), "bytes");
}

}  // namespace
}  // namespace softvs::test
