// End-to-end: the citylod executable as a user runs it. Bad input must give one clear line on stderr
// and exit code 2; no crash (these also run under the sanitizer build).

#include "ImageCompare.h"
#include "RunProcess.h"
#include "citylod/core/FileIo.h"
#include "citylod/core/Image.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>

using namespace citylod;
using namespace citylod::test;
namespace fs = std::filesystem;

namespace {
ProcessResult runCitylod(std::vector<std::string> args, ProcessOptions o = {}) {
    args.insert(args.begin(), citylodExe());
    o.env.emplace("DISPLAY", std::nullopt);
    o.env.emplace("WAYLAND_DISPLAY", std::nullopt);
    return runProcess(args, o);
}

ProcessOptions withGlContext() { return glContextOptions(); }

void expectBadInput(const ProcessResult& r, const std::string& mustMention) {
    EXPECT_EQ(r.exitCode, 2) << "stderr: " << r.err;
    EXPECT_EQ(r.signal, 0);
    const auto errLines = lines(r.err);
    ASSERT_EQ(errLines.size(), 1u) << "expected exactly one line on stderr, got:\n" << r.err;
    EXPECT_NE(errLines[0].find("error"), std::string::npos) << errLines[0];
    EXPECT_NE(errLines[0].find(mustMention), std::string::npos) << errLines[0];
}
} // namespace

TEST(Cli, HelpExplainsEveryCommand) {
    auto r = runCitylod({"--help"});
    EXPECT_EQ(r.exitCode, 0);
    for (const char* cmd : {"render", "view", "inspect"}) {
        EXPECT_NE(r.out.find(cmd), std::string::npos) << cmd;
        auto sub = runCitylod({cmd, "--help"});
        EXPECT_EQ(sub.exitCode, 0) << cmd;
        EXPECT_NE(sub.out.find("Usage"), std::string::npos) << cmd;
    }
}

TEST(Cli, UnknownOptionIsBadInput) {
    auto r = runCitylod({"render", "--no-such-option"});
    EXPECT_EQ(r.exitCode, 2);
}

TEST(Cli, NumberOptionsNameTheirBoundInAShortMessage) {
    // CLI11's own NonNegativeNumber printed its range out to DBL_MAX (over 300 digits); ours names the bound.
    struct Case {
        const char *option, *value, *need;
    };
    for (const Case& c : {Case{"--fog", "-1", ">= 0"}, Case{"--fog", "abc", ">= 0"}, Case{"--warmup", "-2", ">= 0"},
                          Case{"--settle-timeout", "0", "> 0"}, Case{"--fog", "1e400", ">= 0"}}) {
        auto r = runCitylod({"render", "builtin:boxes", c.option, c.value});
        EXPECT_EQ(r.exitCode, 2) << c.option << " " << c.value;
        EXPECT_NE(r.err.find(std::string(c.option) + ": must be a number " + c.need + ", not '" + c.value + "'"), std::string::npos)
            << r.err;
        EXPECT_LT(r.err.size(), 200u) << r.err;
    }
}

TEST(Cli, RenderBuiltinWritesPngAndTimings) {
    const fs::path out = fs::path(testOutputDir()) / "cli-boxes.png";
    fs::remove(out);
    auto r = runCitylod({"render", "builtin:boxes", "--out", out.string(), "--width", "200", "--height", "120",
                         "--frames", "3"},
                        withGlContext());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("frame time over 3 frames"), std::string::npos) << r.out;
    auto img = loadImage(out);
    ASSERT_TRUE(img.ok());
    EXPECT_EQ(img->width, 200);
    EXPECT_EQ(img->height, 120);
}

TEST(Cli, RenderRailwayShowsTexturedScene) {
    CITYLOD_REQUIRE_SHARED_FILE(path, "gltf/railway-textured/railway.glb");
    const fs::path out = fs::path(testOutputDir()) / "cli-railway.png";
    auto r = runCitylod({"render", path, "--out", out.string(), "--width", "320", "--height", "180"}, withGlContext());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("26797 triangles"), std::string::npos) << r.out;
    auto img = loadImage(out, 4);
    ASSERT_TRUE(img.ok());
    // Not just sky: some pixels are strongly coloured (the water and the textured hills).
    int colourful = 0;
    for (int y = 0; y < img->height; ++y)
        for (int x = 0; x < img->width; ++x) {
            const auto* p = img->at(x, y);
            if (std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 60) ++colourful;
        }
    EXPECT_GT(colourful, 200);
}

TEST(Cli, MissingFileIsOneLineAndExit2) {
    expectBadInput(runCitylod({"render", "/nonexistent/city.glb", "--out", testOutputDir() + "/x.png"}),
                   "/nonexistent/city.glb");
}

TEST(Cli, NonGltfFileIsOneLineAndExit2) {
    const fs::path notGltf = fs::path(testOutputDir()) / "not-a-model.glb";
    ASSERT_TRUE(writeFileAtomic(notGltf, std::string_view("This is a README, not a model.\n")).ok());
    expectBadInput(runCitylod({"render", notGltf.string(), "--out", testOutputDir() + "/x.png"}), "not a glTF");
}

TEST(Cli, TruncatedGlbIsOneLineAndExit2) {
    CITYLOD_REQUIRE_SHARED_FILE(path, "gltf/railway-textured/railway.glb");
    auto bytes = readFileBytes(path);
    ASSERT_TRUE(bytes.ok());
    bytes->resize(bytes->size() / 2);
    const fs::path cut = fs::path(testOutputDir()) / "railway-truncated.glb";
    ASSERT_TRUE(writeFileAtomic(cut, *bytes).ok());
    expectBadInput(runCitylod({"render", cut.string(), "--out", testOutputDir() + "/x.png"}), "truncated");
}

TEST(Cli, OutOfRangeAccessorIsOneLineAndExit2) {
    CITYLOD_REQUIRE_SHARED_FILE(path, "gltf/cesium-native-gltf/CesiumGltfContent/cubeSomeBadIndices.glb");
    expectBadInput(runCitylod({"render", path, "--out", testOutputDir() + "/x.png"}), "out of range");
}

TEST(Cli, InspectPrintsCountsAsTableAndJson) {
    CITYLOD_REQUIRE_SHARED_FILE(path, "gltf/railway-textured/railway.glb");
    auto table = runCitylod({"inspect", path});
    ASSERT_EQ(table.exitCode, 0) << table.err;
    EXPECT_NE(table.out.find("26797"), std::string::npos);
    EXPECT_NE(table.out.find("28 loaded, 0 missing"), std::string::npos) << table.out;
    auto json = runCitylod({"inspect", path, "--json"});
    ASSERT_EQ(json.exitCode, 0);
    EXPECT_NE(json.out.find("\"triangles\": 26797"), std::string::npos) << json.out;
}

TEST(Cli, ViewWithoutDisplaySaysSo) {
    auto r = runCitylod({"view", "builtin:boxes"});
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("no display"), std::string::npos) << r.err;
}

TEST(Cli, ViewUnderXvfbTakesAScreenshot) {
    if (!fs::exists("/usr/bin/xvfb-run")) GTEST_SKIP() << "xvfb-run not installed (apt-get install xvfb xauth)";
    const fs::path shot = fs::path(testOutputDir()) / "view-xvfb.png";
    fs::remove(shot);
    ProcessOptions o = withGlContext();
    o.timeoutSeconds = 120;
    auto r = runProcess({"/usr/bin/xvfb-run", "-a", "-s", "-screen 0 800x600x24", citylodExe(), "view",
                         "builtin:boxes", "--width", "320", "--height", "240", "--frames", "5", "--screenshot",
                         shot.string()},
                        o);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto img = loadImage(shot, 4);
    ASSERT_TRUE(img.ok());
    EXPECT_EQ(img->width, 320);
    // The builtin scene's checker ground is green: some clearly green pixels must be there.
    int green = 0;
    for (int y = 0; y < img->height; ++y)
        for (int x = 0; x < img->width; ++x)
            if (img->at(x, y)[1] > img->at(x, y)[0] + 20 && img->at(x, y)[1] > img->at(x, y)[2] + 20) ++green;
    EXPECT_GT(green, 100);
}

namespace {
// A w x h RGBA image of one grey, optionally with a square of another value.
Image greyImage(int w, int h, std::uint8_t grey) { return makeImage(w, h, 4, grey); }
void fill(Image& img, int x0, int y0, int size, std::uint8_t value) {
    for (int y = y0; y < y0 + size; ++y)
        for (int x = x0; x < x0 + size; ++x)
            for (int c = 0; c < 3; ++c) img.pixels[(std::size_t(y) * std::size_t(img.width) + std::size_t(x)) * 4 + std::size_t(c)] = value;
}
nlohmann::json compareJson(const std::vector<std::string>& extra) {
    std::vector<std::string> args{"compare"};
    args.insert(args.end(), extra.begin(), extra.end());
    args.push_back("--json");
    auto r = runCitylod(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return r.exitCode == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}
} // namespace

TEST(Cli, CompareMeasuresWhatChangedAndTheScaleForgivesPixelDetail) {
    const fs::path dir = fs::path(testOutputDir()) / "compare";
    fs::create_directories(dir);
    // Reference: 64 x 64 grey 128. "block": the same with a 16 x 16 white square, aligned to 4-pixel blocks:
    // 256 of 4096 pixels (6.25 %) differ by 127 in R, G and B, so the mean absolute error over pixels and
    // channels is 127 · 256 / 4096 = 7.9375, and box-averaging by 4 keeps both numbers (the square stays
    // whole blocks). "checker": every pixel black or white in a checkerboard: all pixels differ by 127.5
    // on average at full resolution, but every 4 x 4 block averages to 127.5, i.e. the reference's grey
    // within rounding, so at --scale 4 no pixel is over the tolerance and the error is at most 1.
    Image reference = greyImage(64, 64, 128), block = reference, checker = reference;
    fill(block, 16, 16, 16, 255);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) fill(checker, x, y, 1, (x + y) % 2 ? 255 : 0);
    const std::string ref = (dir / "ref.png").string(), blk = (dir / "block.png").string(), chk = (dir / "checker.png").string();
    ASSERT_TRUE(writePng(ref, reference).ok());
    ASSERT_TRUE(writePng(blk, block).ok());
    ASSERT_TRUE(writePng(chk, checker).ok());

    const auto same = compareJson({ref, ref});
    EXPECT_DOUBLE_EQ(same.value("ssim", 0.0), 1.0);
    EXPECT_DOUBLE_EQ(same.value("mean_absolute_error", -1.0), 0.0);

    const auto b1 = compareJson({ref, blk});
    EXPECT_NEAR(b1.value("share_over_tolerance", 0.0), 0.0625, 1e-9);
    EXPECT_NEAR(b1.value("mean_absolute_error", 0.0), 7.9375, 1e-6);
    EXPECT_LT(b1.value("ssim", 1.0), 0.99);
    const auto b4 = compareJson({ref, blk, "--scale", "4"});
    EXPECT_EQ(b4.value("width", 0), 16);
    EXPECT_NEAR(b4.value("share_over_tolerance", 0.0), 0.0625, 1e-9);
    EXPECT_NEAR(b4.value("mean_absolute_error", 0.0), 7.9375, 1e-6);

    const auto c1 = compareJson({ref, chk});
    EXPECT_NEAR(c1.value("share_over_tolerance", 0.0), 1.0, 1e-9);
    EXPECT_GT(c1.value("mean_absolute_error", 0.0), 127.0);
    const auto c4 = compareJson({ref, chk, "--scale", "4"});
    EXPECT_DOUBLE_EQ(c4.value("share_over_tolerance", 1.0), 0.0);
    EXPECT_LE(c4.value("mean_absolute_error", 9.0), 1.0);
    EXPECT_GT(c4.value("ssim", 0.0), 0.99);

    // The heat map: black where the pictures agree, bright inside the square.
    const fs::path heat = dir / "heat.png";
    fs::remove(heat);
    auto r = runCitylod({"compare", ref, blk, "--heatmap", heat.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("SSIM"), std::string::npos) << r.out;
    auto img = loadImage(heat, 4);
    ASSERT_TRUE(img.ok());
    ASSERT_EQ(img->width, 64);
    auto at = [&](int x, int y, int c) { return int(img->pixels[(std::size_t(y) * 64 + std::size_t(x)) * 4 + std::size_t(c)]); };
    EXPECT_EQ(at(2, 2, 0) + at(2, 2, 1) + at(2, 2, 2), 0);
    EXPECT_GT(at(24, 24, 0), 200);
}

TEST(Cli, CompareRejectsPicturesOfDifferentSizesAndMissingFiles) {
    const fs::path dir = fs::path(testOutputDir()) / "compare-bad";
    fs::create_directories(dir);
    const std::string a = (dir / "a.png").string(), b = (dir / "b.png").string();
    ASSERT_TRUE(writePng(a, greyImage(32, 16, 100)).ok());
    ASSERT_TRUE(writePng(b, greyImage(16, 16, 100)).ok());
    expectBadInput(runCitylod({"compare", a, b}), "16x16 but");
    expectBadInput(runCitylod({"compare", a, (dir / "none.png").string()}), "none.png");
    expectBadInput(runCitylod({"compare", a, a, "--scale", "20"}), "larger than the images");
}
