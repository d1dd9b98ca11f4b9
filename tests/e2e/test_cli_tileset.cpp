// End-to-end: tilesets through the CLI (render, path, view): the selection completes before the shot,
// a corrupted tile gives one warning and its parent is drawn, paths render as image sequences.
#include "ImageCompare.h"
#include "RunProcess.h"
#include "TestTileset.h"
#include "citylod/core/FileIo.h"
#include "citylod/core/Image.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <cstdlib>
#include <filesystem>

using namespace citylod;
using namespace citylod::test;
namespace fs = std::filesystem;

namespace {
ProcessResult runCitylod(std::vector<std::string> args, bool glContext = true) {
    args.insert(args.begin(), citylodExe());
    ProcessOptions o = glContext ? glContextOptions(180) : ProcessOptions{};
    o.timeoutSeconds = 180;
    o.env.emplace("DISPLAY", std::nullopt);
    o.env.emplace("WAYLAND_DISPLAY", std::nullopt);
    return runProcess(args, o);
}

fs::path makeTileset(const std::string& name, const TestTilesetOptions& options = {}) {
    const fs::path dir = fs::path(testOutputDir()) / name;
    fs::remove_all(dir);
    auto ts = writeTestTileset(dir, options);
    EXPECT_TRUE(ts.ok()) << (ts.ok() ? "" : ts.error().message);
    return dir;
}

const std::string kCamera = "553.6,-377.4,82.6,532,-268,12";
} // namespace

TEST(CliTileset, RenderWaitsForTheCompleteSelection) {
    const fs::path dir = makeTileset("cli-tileset");
    const fs::path shot = fs::path(testOutputDir()) / "cli-tileset.png";
    fs::remove(shot);
    auto r = runCitylod({"render", dir.string(), "--camera", kCamera, "--width", "320", "--height", "240", "--tau",
                         "60", "--debug", "level", "--out", shot.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("selection complete"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("level 0: 16"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("0 loads in flight"), std::string::npos) << r.out;
    auto img = loadImage(shot, 4);
    ASSERT_TRUE(img.ok());
    EXPECT_EQ(img->width, 320);
    // Level 0 is red in the colour-by-level view.
    int red = 0;
    for (int y = 0; y < img->height; ++y)
        for (int x = 0; x < img->width; ++x)
            red += img->at(x, y)[0] > img->at(x, y)[1] + 60 && img->at(x, y)[0] > img->at(x, y)[2] + 60;
    EXPECT_GT(red, 2000);
    // The same tileset through its tileset.json, with the 3D Tiles metric: also fine.
    auto sse = runCitylod({"render", (dir / "tileset.json").string(), "--metric", "sse", "--width", "160", "--height",
                           "120", "--out", (fs::path(testOutputDir()) / "cli-tileset-sse.png").string()});
    EXPECT_EQ(sse.exitCode, 0) << sse.err;
}

TEST(CliTileset, CorruptTileWarnsOnceAndItsParentIsDrawn) {
    const fs::path dir = makeTileset("cli-tileset-corrupt", {.corruptLeaf = 5});
    const fs::path shot = fs::path(testOutputDir()) / "cli-tileset-corrupt.png";
    auto r = runCitylod({"render", dir.string(), "--camera", kCamera, "--width", "320", "--height", "240", "--tau",
                         "60", "--frames", "5", "--out", shot.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    int warnings = 0;
    for (const std::string& line : lines(r.err))
        if (line.find("warn") != std::string::npos) {
            ++warnings;
            EXPECT_NE(line.find("L0_5.glb"), std::string::npos) << line;
        }
    EXPECT_EQ(warnings, 1) << r.err;
    EXPECT_NE(r.out.find("level 0: 12, level 1: 1"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("1 failed"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(shot));
}

TEST(CliTileset, PathThenImageSequence) {
    const fs::path dir = makeTileset("cli-tileset-path");
    const fs::path path = fs::path(testOutputDir()) / "cli-tileset-path.json";
    const fs::path frames = fs::path(testOutputDir()) / "cli-tileset-frames";
    fs::remove_all(frames);
    auto p = runCitylod({"path", dir.string(), "--out", path.string()}, false);
    ASSERT_EQ(p.exitCode, 0) << p.err;
    auto text = readFileBytes(path);
    ASSERT_TRUE(text.ok());
    EXPECT_NE(std::string(text->begin(), text->end()).find("citylod-camera-path"), std::string::npos);
    const fs::path log = fs::path(testOutputDir()) / "cli-tileset-frames.csv";
    auto r = runCitylod({"render", dir.string(), "--path", path.string(), "--frames", "4", "--width", "160",
                         "--height", "120", "--out", frames.string(), "--frame-log", log.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("frame time"), std::string::npos) << r.out;
    for (int i = 0; i < 4; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%05d.png", i);
        EXPECT_TRUE(fs::exists(frames / name)) << name;
    }
    // The frame log: a header and one row per frame, frame numbers in order, 23 columns each (then
    // occluded nodes and triangles, read-back and box-test ms, triangles left out as facing away, index
    // runs, the decoding threads' CPU ms, nodes fading in and out, the share of pixels changed).
    auto csv = readFileBytes(log);
    ASSERT_TRUE(csv.ok());
    const auto rows = lines(std::string(csv->begin(), csv->end()));
    ASSERT_EQ(rows.size(), 5u);
    EXPECT_EQ(rows[0].rfind("frame,path_s,wall_ms,", 0), 0u) << rows[0];
    EXPECT_NE(rows[0].find(",worker_cpu_ms,fading_in,fading_out,changed_share,threshold_scale"), std::string::npos) << rows[0];
    for (int i = 1; i < 5; ++i) {
        EXPECT_EQ(rows[std::size_t(i)].rfind(std::to_string(i - 1) + ",", 0), 0u) << rows[std::size_t(i)];
        EXPECT_EQ(std::count(rows[std::size_t(i)].begin(), rows[std::size_t(i)].end(), ','), 23) << rows[std::size_t(i)];
        // No previous image for the first frame; a share in [0, 1] for the others. Without --frame-budget
        // the threshold factor (the last column) is 1.
        const std::string row = rows[std::size_t(i)];
        const std::size_t last = row.rfind(',');
        EXPECT_EQ(std::stod(row.substr(last + 1)), 1.0) << row;
        const double changed = std::stod(row.substr(row.rfind(',', last - 1) + 1));
        if (i == 1) EXPECT_EQ(changed, -1.0) << row;
        else EXPECT_TRUE(changed >= 0.0 && changed <= 1.0) << row;
    }
}

TEST(CliTileset, RealtimePlaysThePathByTheClock) {
    // --realtime 1: frames are drawn until one second of wall clock has passed, each at the path time equal
    // to the time elapsed, so the logged path times never fall (ms resolution: fast frames may repeat one),
    // stay within the second, start near 0 and end near 1.
    const fs::path dir = makeTileset("cli-tileset-realtime");
    const fs::path path = fs::path(testOutputDir()) / "cli-tileset-realtime.json";
    ASSERT_EQ(runCitylod({"path", dir.string(), "--out", path.string()}, false).exitCode, 0);
    const fs::path log = fs::path(testOutputDir()) / "cli-tileset-realtime.csv";
    auto r = runCitylod({"render", dir.string(), "--path", path.string(), "--realtime", "1", "--no-images", "--width",
                         "96", "--height", "64", "--frame-log", log.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("played in real time"), std::string::npos) << r.out;
    auto csv = readFileBytes(log);
    ASSERT_TRUE(csv.ok());
    const auto rows = lines(std::string(csv->begin(), csv->end()));
    ASSERT_GE(rows.size(), 3u) << "at least two frames in a second";
    double previous = -1.0;
    for (std::size_t i = 1; i < rows.size(); ++i) {
        const double t = std::stod(rows[i].substr(rows[i].find(',') + 1));
        EXPECT_GE(t, previous) << rows[i];
        EXPECT_LE(t, 1.0) << rows[i];
        previous = t;
    }
    EXPECT_LT(std::stod(rows[1].substr(rows[1].find(',') + 1)), 0.5) << rows[1];
    EXPECT_GT(previous, 0.5) << "the last frame is drawn late in the second";
    // Real time does not wait for tiles, and needs a path.
    EXPECT_EQ(runCitylod({"render", dir.string(), "--path", path.string(), "--realtime", "1", "--settle-each"}, false).exitCode, 2);
    EXPECT_EQ(runCitylod({"render", dir.string(), "--realtime", "1"}, false).exitCode, 2);
}

TEST(CliTileset, RealtimeWithAFrameBudgetRaisesTheThresholdAndSaysSo) {
    // Every frame takes longer than 0.01 ms, so the factor grows from 1 on the first frame (nothing to
    // measure yet) at 3 per second of frames (each counted as at most 0.1 s) in ln s, and reaches the cap
    // of 2 (ln 2 = 0.69) after a quarter of a second of frames, well inside the 2 s played; the summary
    // line counts the raised frames. Without --realtime the budget is refused (it would time settling and
    // image writing). Decode pacing rides along: its share reaches the streamer and the summary says it.
    const fs::path dir = makeTileset("cli-tileset-budget");
    const fs::path path = fs::path(testOutputDir()) / "cli-tileset-budget.json";
    ASSERT_EQ(runCitylod({"path", dir.string(), "--out", path.string()}, false).exitCode, 0);
    const fs::path log = fs::path(testOutputDir()) / "cli-tileset-budget.csv";
    auto r = runCitylod({"render", dir.string(), "--path", path.string(), "--realtime", "2", "--no-images", "--width", "96",
                         "--height", "64", "--frame-budget", "0.01", "--frame-budget-max-scale", "2", "--frame-log",
                         log.string(), "--decode-share", "0.5"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("decoding: the worker threads used "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("; paced at 0.5 of a core (--decode-share)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("frame budget 0.01 ms: the threshold was raised on "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("at most 2.00x (tau 240 instead of 120)"), std::string::npos) << r.out;
    auto csv = readFileBytes(log);
    ASSERT_TRUE(csv.ok());
    const auto rows = lines(std::string(csv->begin(), csv->end()));
    ASSERT_GE(rows.size(), 3u);
    const auto factor = [](const std::string& row) { return std::stod(row.substr(row.rfind(',') + 1)); };
    EXPECT_EQ(factor(rows[1]), 1.0) << rows[1];
    EXPECT_NEAR(factor(rows.back()), 2.0, 1e-4) << rows.back();
    EXPECT_EQ(runCitylod({"render", dir.string(), "--frame-budget", "-1"}, false).exitCode, 2);
    const auto refused = runCitylod({"render", dir.string(), "--path", path.string(), "--frames", "2", "--no-images",
                                     "--frame-budget", "40"}, false);
    EXPECT_EQ(refused.exitCode, 2);
    EXPECT_NE(refused.err.find("--frame-budget needs --realtime"), std::string::npos) << refused.err;
}

TEST(CliTileset, SettledPathWithRepeatTimesEveryCamera) {
    // --settle-each --repeat 3: each of the 4 cameras is settled, then drawn 3 more times; one log row and
    // one reported frame time per camera (the median of its 3), and the summary counts 4 frames.
    const fs::path dir = makeTileset("cli-tileset-repeat");
    const fs::path path = fs::path(testOutputDir()) / "cli-tileset-repeat.json";
    ASSERT_EQ(runCitylod({"path", dir.string(), "--out", path.string()}, false).exitCode, 0);
    const fs::path log = fs::path(testOutputDir()) / "cli-tileset-repeat.csv";
    auto r = runCitylod({"render", dir.string(), "--path", path.string(), "--frames", "4", "--settle-each", "--repeat",
                         "3", "--no-images", "--width", "96", "--height", "64", "--frame-log", log.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("4 frames"), std::string::npos) << r.out;
    auto csv = readFileBytes(log);
    ASSERT_TRUE(csv.ok());
    EXPECT_EQ(lines(std::string(csv->begin(), csv->end())).size(), 5u) << "a header and one row per camera";
    // --repeat times a held, settled camera: without --settle-each, or out of range, it is bad input.
    EXPECT_EQ(runCitylod({"render", dir.string(), "--path", path.string(), "--repeat", "3", "--no-images"}, false).exitCode, 2);
    EXPECT_EQ(runCitylod({"render", dir.string(), "--path", path.string(), "--settle-each", "--repeat", "0"}, false).exitCode, 2);
}

TEST(CliTileset, BadOptionsAreBadInput) {
    const fs::path dir = makeTileset("cli-tileset-bad");
    auto r = runCitylod({"render", dir.string(), "--metric", "meters"}, false);
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find("--metric meters"), std::string::npos) << r.err;
    auto missing = runCitylod({"render", (dir / "nope.json").string()}, false);
    EXPECT_EQ(missing.exitCode, 2);
    EXPECT_EQ(lines(missing.err).size(), 1u) << missing.err;
    auto model = runCitylod({"render", "builtin:boxes", "--path", "x.json"}, false);
    EXPECT_EQ(model.exitCode, 2);
    auto occlusion = runCitylod({"render", dir.string(), "--occlusion", "maybe"}, false);
    EXPECT_EQ(occlusion.exitCode, 2);
    EXPECT_NE(occlusion.err.find("--occlusion maybe: expected on or off"), std::string::npos) << occlusion.err;
}

TEST(CliTileset, ViewUnderXvfbShowsTheTilesetWithItsPanel) {
    if (!fs::exists("/usr/bin/xvfb-run")) GTEST_SKIP() << "xvfb-run not installed (apt-get install xvfb xauth)";
    const fs::path dir = makeTileset("cli-tileset-view");
    const fs::path shot = fs::path(testOutputDir()) / "view-tileset-xvfb.png";
    const fs::path rec = fs::path(testOutputDir()) / "view-tileset-record.json";
    fs::remove(shot);
    fs::remove(rec);
    const ProcessOptions o = glContextOptions(180);
    auto r = runProcess({"/usr/bin/xvfb-run", "-a", "-s", "-screen 0 800x600x24", citylodExe(), "view", dir.string(),
                         "--width", "400", "--height", "300", "--frames", "60", "--debug", "level", "--screenshot",
                         shot.string(), "--record", rec.string()},
                        o);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto img = loadImage(shot, 4);
    ASSERT_TRUE(img.ok());
    EXPECT_EQ(img->width, 400);
    // Tiles in level colours (saturated pixels), and the dark ImGui panel in the top-left corner.
    int saturated = 0, dark = 0;
    for (int y = 0; y < img->height; ++y)
        for (int x = 0; x < img->width; ++x) {
            const std::uint8_t* p = img->at(x, y);
            const int mx = std::max({p[0], p[1], p[2]}), mn = std::min({p[0], p[1], p[2]});
            saturated += mx > 80 && mx - mn > 60;
            dark += x < 100 && y < 100 && mx < 70;
        }
    EXPECT_GT(saturated, 300);
    EXPECT_GT(dark, 1000) << "ImGui panel";
    EXPECT_TRUE(fs::exists(rec)) << r.err;
}
