// End-to-end: `citylod bench` and `citylod bench-build` on a small generated district, as a user runs
// them. The assertions are on well-formed output only (report fields, one CSV row per frame, PNGs that
// decode, SSIM in [0, 1], full detail drawing at least as many nodes as LoD), never on timings: speed is
// measured by the bench itself, not asserted (docs/benchmarks.md).

#include "ImageCompare.h"
#include "RunProcess.h"

#include "citylod/core/FileIo.h"
#include "citylod/core/Image.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

using namespace citylod;
using namespace citylod::test;
namespace fs = std::filesystem;

namespace {
constexpr int kFrames = 100;

// A 200-building district with small textures, built once per process.
const fs::path& tileset() {
    static const fs::path t = [] {
        const fs::path p = fs::path(processScratchDir("e2e_bench"));
        fs::remove_all(p);
        auto g = runProcess({citylodExe(), "-q", "generate", "-n", "200", "--interiors", "0", "--texture-size", "64", "--out",
                             (p / "in").string()});
        EXPECT_EQ(g.exitCode, 0) << g.err;
        auto b = runProcess({citylodExe(), "-q", "build", (p / "in" / "city.json").string(), "--roads",
                             (p / "in" / "roads.geojson").string(), "--out", (p / "tiles").string(), "--leaf-texels", "65536"});
        EXPECT_EQ(b.exitCode, 0) << b.err;
        return p / "tiles";
    }();
    return t;
}

nlohmann::json readJson(const fs::path& p) {
    auto bytes = readFileBytes(p);
    EXPECT_TRUE(bytes.ok()) << p;
    if (!bytes) return {};
    return nlohmann::json::parse(std::string(bytes->begin(), bytes->end()));
}

std::vector<std::vector<std::string>> readCsv(const fs::path& p) {
    std::ifstream in(p);
    std::vector<std::vector<std::string>> rows;
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::stringstream ss(line);
        std::string c;
        while (std::getline(ss, c, ',')) cells.push_back(c);
        if (!line.empty() && line.back() == ',') cells.emplace_back();
        rows.push_back(cells);
    }
    return rows;
}
} // namespace

TEST(CliBench, SmallDistrictWritesACompleteReport) {
    const fs::path out = fs::path(processScratchDir("e2e_bench")) / "report";
    fs::remove_all(out);
    auto r = runProcess({citylodExe(), "bench", tileset().string(), "--frames", std::to_string(kFrames), "--warmup", "3",
                         "--width", "320", "--height", "180", "--thresholds", "60,400", "--fidelity-samples", "3",
                         "--out", out.string()},
                        glContextOptions(600));
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;

    const auto j = readJson(out / "report.json");
    ASSERT_TRUE(j.contains("runs"));
    ASSERT_EQ(j["runs"].size(), 4u);  // full, conflation, tau60, tau400
    std::map<std::string, nlohmann::json> runs;
    for (const auto& run : j["runs"]) runs[run["name"].get<std::string>()] = run;
    for (const char* name : {"full", "conflation", "tau60", "tau400"}) {
        ASSERT_TRUE(runs.count(name)) << name;
        const auto& run = runs[name];
        EXPECT_EQ(run["frames"].get<int>(), kFrames) << name;
        for (const char* k : {"mean", "median", "p95", "p99"}) EXPECT_GT(run["frame_ms"][k].get<double>(), 0.0) << name << k;
        EXPECT_LE(run["frame_ms"]["median"].get<double>(), run["frame_ms"]["p99"].get<double>()) << name;
        EXPECT_GT(run["median_fps"].get<double>(), 0.0) << name;
        EXPECT_TRUE(run["time_to_full_detail_after_jump"].contains("ms")) << name;
    }
    EXPECT_TRUE(runs["full"]["speedup_vs_full"].is_null());
    EXPECT_GT(runs["tau400"]["speedup_vs_full"].get<double>(), 0.0);
    EXPECT_GT(runs["tau400"]["speedup_vs_conflation"].get<double>(), 0.0);
    EXPECT_TRUE(j["calibration"]["measured"].get<bool>());
    EXPECT_GT(j["calibration"]["triangles_per_second"].get<double>(), 0.0);
    EXPECT_GT(j["calibration"]["pixels_per_second"].get<double>(), 0.0);

    // Fidelity: every sample of every non-reference run has SSIM in [0, 1] and a non-negative error.
    ASSERT_EQ(j["fidelity"].size(), 3u);
    for (const auto& f : j["fidelity"]) {
        ASSERT_EQ(f["samples"].size(), 3u);
        for (const auto& s : f["samples"]) {
            EXPECT_GE(s["ssim"].get<double>(), 0.0);
            EXPECT_LE(s["ssim"].get<double>(), 1.0);
            EXPECT_GE(s["mae"].get<double>(), 0.0);
            EXPECT_GE(s["share_over_tolerance"].get<double>(), 0.0);
            EXPECT_LE(s["share_over_tolerance"].get<double>(), 1.0);
        }
    }

    // frames.csv: a header and one row per frame of every run, every row as wide as the header.
    const auto csv = readCsv(out / "frames.csv");
    ASSERT_EQ(csv.size(), std::size_t(1 + 4 * kFrames));
    ASSERT_GE(csv[0].size(), 10u);
    EXPECT_EQ(csv[0][0], "run");
    std::size_t drawsCol = 0;
    for (std::size_t c = 0; c < csv[0].size(); ++c)
        if (csv[0][c] == "draws") drawsCol = c;
    ASSERT_GT(drawsCol, 0u);
    std::map<std::string, std::vector<long>> draws;
    for (std::size_t i = 1; i < csv.size(); ++i) {
        ASSERT_EQ(csv[i].size(), csv[0].size()) << "row " << i;
        draws[csv[i][0]].push_back(std::stol(csv[i][drawsCol]));
    }
    // Full detail draws every leaf each frame; a LoD cut never draws more nodes than there are leaves.
    for (const char* name : {"conflation", "tau60", "tau400"}) {
        ASSERT_EQ(draws[name].size(), std::size_t(kFrames));
        for (int f = 0; f < kFrames; ++f) EXPECT_GE(draws["full"][std::size_t(f)], draws[name][std::size_t(f)]) << name << f;
    }

    // Every picture decodes: plots, level shots, the worst-frames sheet.
    std::vector<fs::path> pngs = {out / "plots" / "frametime.png", out / "plots" / "triangles.png", out / "plots" / "tau.png",
                                  out / "images" / "worst-frames.png", out / "images" / "levels-tau60-overview.png",
                                  out / "images" / "levels-tau400-street.png"};
    for (const fs::path& p : pngs) {
        auto im = loadImage(p);
        ASSERT_TRUE(im.ok()) << p << ": " << (im ? "" : im.error().message);
        EXPECT_GT(im->width, 100) << p;
    }
    auto md = readFileBytes(out / "report.md");
    ASSERT_TRUE(md.ok());
    const std::string text(md->begin(), md->end());
    for (const char* s : {"## Runs", "## Targets", "plots/frametime.png", "images/worst-frames.png", "## Calibration"})
        EXPECT_NE(text.find(s), std::string::npos) << s;
}

TEST(CliBench, BadInputIsReportedWithExitCodeTwo) {
    const fs::path scratch = fs::path(processScratchDir("e2e_bench_bad"));
    auto missing = runProcess({citylodExe(), "bench", (scratch / "nope").string(), "--out", (scratch / "o").string()});
    EXPECT_EQ(missing.exitCode, 2);
    EXPECT_NE(missing.err.find("nope"), std::string::npos) << missing.err;
    auto baseline = runProcess({citylodExe(), "bench", tileset().string(), "--baselines", "everything", "--out",
                                (scratch / "o").string()});
    EXPECT_EQ(baseline.exitCode, 2);
    EXPECT_NE(baseline.err.find("--baselines everything"), std::string::npos) << baseline.err;
}

TEST(CliBench, BuildScalingReportsStagesAndExponents) {
    const fs::path out = fs::path(processScratchDir("e2e_bench_build"));
    fs::remove_all(out);
    auto r = runProcess({citylodExe(), "-q", "bench-build", "--buildings", "12,24", "--texture-size", "32", "--interiors",
                         "0", "--out", out.string()},
                        ProcessOptions{300, {}});
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    const auto j = readJson(out / "report.json");
    ASSERT_EQ(j["sizes"].size(), 2u);
    EXPECT_EQ(j["sizes"][0]["buildings"].get<int>(), 12);
    EXPECT_EQ(j["sizes"][1]["buildings"].get<int>(), 24);
    for (const auto& s : j["sizes"]) {
        EXPECT_GT(s["build_process_s"].get<double>(), 0.0);
        EXPECT_GT(s["build_peak_rss_mib"].get<double>(), 1.0);
        EXPECT_GT(s["nodes"].get<int>(), 0);
    }
    // Two sizes with positive process times always fit; the exponent itself is a measurement, not asserted.
    ASSERT_TRUE(j["exponents"]["build_process"].is_object());
    EXPECT_TRUE(std::isfinite(j["exponents"]["build_process"]["b"].get<double>()));
    EXPECT_TRUE(fs::exists(out / "report.md"));
    EXPECT_FALSE(fs::exists(out / "tiles-24"));  // removed unless --keep
}
