// GL-free parts of the benchmark harness (citylod bench): image metrics, power-law fits, run summaries and
// report writing. Expected values are worked out by hand in the comments.

#include "citylod/engine/bench/BenchReport.h"
#include "citylod/engine/bench/ImageMetrics.h"
#include "citylod/engine/bench/Scaling.h"
#include "citylod/engine/Camera.h"
#include "citylod/engine/ViewState.h"
#include "test_lod_fakes.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <sstream>
#include <vector>

using namespace citylod;
using namespace citylod::bench;

namespace {
// A deterministic textured image: smooth gradients plus a hashed per-pixel pattern, so shifting it changes
// local structure everywhere.
Image textured(int w, int h, int shift = 0) {
    Image im = makeImage(w, h, 4, 255);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int sx = x + shift;
            std::uint32_t v = std::uint32_t(sx) * 2654435761u ^ std::uint32_t(y) * 40503u;
            v ^= v >> 13;
            std::uint8_t* p = im.at(x, y);
            p[0] = std::uint8_t((sx * 3 + (v & 63)) & 255);
            p[1] = std::uint8_t((y * 5 + ((v >> 6) & 63)) & 255);
            p[2] = std::uint8_t(((sx / 4 + y / 4) % 2) * 200 + 20);
        }
    return im;
}

FrameRecord frame(int i, double ms, std::uint64_t triangles) {
    FrameRecord f;
    f.frame = i;
    f.pathTime = i * 0.5;
    f.wallMs = ms;
    f.cpuMs = ms / 2;
    f.triangles = triangles;
    f.draws = triangles / 10;
    f.nodesPerLevel = {std::uint32_t(i + 1), 2};
    return f;
}
} // namespace

TEST(BenchImageMetrics, IdenticalImagesHaveSsimOneAndNoError) {
    const Image a = textured(64, 48);
    auto d = compareImages(a, a, 0);
    ASSERT_TRUE(d.ok());
    EXPECT_NEAR(d->ssim, 1.0, 1e-9);  // mu_x = mu_y, sigma_x = sigma_y = sigma_xy: both factors are 1
    EXPECT_EQ(d->meanAbsoluteError, 0.0);
    EXPECT_EQ(d->shareOverTolerance, 0.0);
}

TEST(BenchImageMetrics, ShiftedImageHasLowerSsim) {
    // The same pattern moved by 3 pixels: means stay similar, local correlation drops, so SSIM < 1.
    const Image a = textured(64, 48), b = textured(64, 48, 3);
    auto d = compareImages(a, b, 16);
    ASSERT_TRUE(d.ok());
    EXPECT_LT(d->ssim, 0.9);
    EXPECT_GT(d->ssim, -1.0);
    EXPECT_GT(d->meanAbsoluteError, 1.0);
    EXPECT_GT(d->shareOverTolerance, 0.1);
}

TEST(BenchImageMetrics, MaeAndShareByHand) {
    // 10x10 black images, one pixel white in b: MAE = 3 * 255 / (3 * 100) = 2.55; 1 of 100 pixels differs.
    Image a = makeImage(10, 10, 4, 0), b = makeImage(10, 10, 4, 0);
    for (int c = 0; c < 3; ++c) b.at(4, 5)[c] = 255;
    auto d = compareImages(a, b, 16);
    ASSERT_TRUE(d.ok());
    EXPECT_NEAR(d->meanAbsoluteError, 2.55, 1e-12);
    EXPECT_DOUBLE_EQ(d->shareOverTolerance, 0.01);
    EXPECT_LT(d->ssim, 1.0);
    // A difference of exactly the tolerance does not count ("exceeds").
    Image c = makeImage(10, 10, 4, 0);
    c.at(0, 0)[1] = 16;
    EXPECT_DOUBLE_EQ(compareImages(a, c, 16)->shareOverTolerance, 0.0);
    // pixelDifference is the same per-pixel part without SSIM (left at 1), and refuses other sizes.
    auto p = pixelDifference(a, b, 16);
    ASSERT_TRUE(p.ok());
    EXPECT_NEAR(p->meanAbsoluteError, 2.55, 1e-12);
    EXPECT_DOUBLE_EQ(p->shareOverTolerance, 0.01);
    EXPECT_DOUBLE_EQ(p->ssim, 1.0);
    EXPECT_FALSE(pixelDifference(a, makeImage(10, 9, 4, 0), 16).ok());
}

TEST(BenchImageMetrics, ConstantImagesOfDifferentBrightness) {
    // Flat images: variances 0, so SSIM = (2 mx my + C1) / (mx^2 + my^2 + C1) with mx = 100, my = 120.
    Image a = makeImage(20, 20, 3, 100), b = makeImage(20, 20, 3, 120);
    const double c1 = (0.01 * 255) * (0.01 * 255);
    const double expected = (2.0 * 100 * 120 + c1) / (100.0 * 100 + 120.0 * 120 + c1);
    EXPECT_NEAR(compareImages(a, b, 0)->ssim, expected, 1e-4);
}

TEST(BenchImageMetrics, SizeMismatchIsAnError) {
    auto d = compareImages(makeImage(4, 4, 4), makeImage(5, 4, 4), 0);
    ASSERT_FALSE(d.ok());
    EXPECT_NE(d.error().message.find("4x4 vs 5x4"), std::string::npos);
}

TEST(BenchImageMetrics, DownscaleAveragesAndSheetLaysOutWithGaps) {
    // 4x4 checker of 0 and 255: every 2x2 block averages (2 * 255 + 2) / 4 = 128 (rounded).
    Image c = makeImage(4, 4, 1);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) c.at(x, y)[0] = (x + y) % 2 ? 255 : 0;
    const Image s = downscale(c, 2);
    ASSERT_EQ(s.width, 2);
    ASSERT_EQ(s.height, 2);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 2; ++x) EXPECT_EQ(s.at(x, y)[0], 128);
    // Two rows of two 10x5 tiles, 4 px gaps: 4 + 10 + 4 + 10 + 4 = 32 wide, 4 + 5 + 4 + 5 + 4 = 22 high.
    std::vector<std::vector<Image>> rows(2, std::vector<Image>(2, makeImage(10, 5, 4, 7)));
    const Image sheet = contactSheet(rows, 4);
    EXPECT_EQ(sheet.width, 32);
    EXPECT_EQ(sheet.height, 22);
    EXPECT_EQ(sheet.at(0, 0)[0], 255);   // gap is white
    EXPECT_EQ(sheet.at(4, 4)[0], 7);     // first tile starts after the gap
    EXPECT_EQ(sheet.at(14, 4)[0], 255);  // gap between the columns
}

TEST(BenchScaling, ExactPowerLawIsRecovered) {
    // y = 3 x^1.5 at x = 1000, 4000, 16000: log-log is a line of slope 1.5 through log 3.
    const std::vector<double> x{1000, 4000, 16000};
    std::vector<double> y;
    for (double v : x) y.push_back(3.0 * std::pow(v, 1.5));
    auto f = fitPowerLaw(x, y);
    ASSERT_TRUE(f.ok());
    EXPECT_NEAR(f->exponent, 1.5, 1e-9);
    EXPECT_NEAR(f->coefficient, 3.0, 1e-6);
    EXPECT_NEAR(f->r2, 1.0, 1e-12);
}

TEST(BenchScaling, NoisySeriesFitsBetweenAndBadInputFails) {
    // Doubling x: y 10, 19, 42, 80: slopes log2(1.9), log2(2.21), log2(1.90) average near 1.
    const std::vector<double> x{1, 2, 4, 8}, y{10, 19, 42, 80};
    auto f = fitPowerLaw(x, y);
    ASSERT_TRUE(f.ok());
    EXPECT_GT(f->exponent, 0.9);
    EXPECT_LT(f->exponent, 1.1);
    EXPECT_LT(f->r2, 1.0);
    EXPECT_FALSE(fitPowerLaw(std::vector<double>{1}, std::vector<double>{1}).ok());
    EXPECT_FALSE(fitPowerLaw(std::vector<double>{1, 2}, std::vector<double>{1, 0}).ok());
    EXPECT_FALSE(fitPowerLaw(std::vector<double>{2, 2}, std::vector<double>{1, 3}).ok());
}

TEST(BenchReport, PairRatiosAreMediansOfPerFrameRatios) {
    // base / run per frame: 10/5 = 2, 20/10 = 2, 30/10 = 3 -> median 2 (the ratio of means would be 2.4).
    std::vector<FrameRecord> base{frame(0, 10, 0), frame(1, 20, 0), frame(2, 30, 0)};
    std::vector<FrameRecord> run{frame(0, 5, 0), frame(1, 10, 0), frame(2, 10, 0)};
    EXPECT_DOUBLE_EQ(*medianPairRatio(base, run), 2.0);
    EXPECT_FALSE(medianPairRatio({}, run).has_value());
}

TEST(BenchReport, SummariesCsvAndJsonAgree) {
    BenchReport r;
    r.meta.width = 100;
    r.meta.height = 50;
    r.meta.frames = 4;
    RunResult full;
    full.config = {"full", "all leaves", RunKind::FullDetail, 120.0};
    RunResult lod;
    lod.config = {"tau120", "lod", RunKind::Lod, 120.0};
    for (int i = 0; i < 4; ++i) {
        full.frames.push_back(frame(i, 40.0, 1000));
        lod.frames.push_back(frame(i, 10.0 + i, 100));  // 10, 11, 12, 13 ms
    }
    r.runs = {full, lod};
    r.fidelity.push_back({"tau120", {{0, 0.0, {2.0, 0.1, 0.9}}, {2, 1.0, {4.0, 0.3, 0.7}}}});
    r.calibration = {true, 1000000, 10.0, 1e8, 16, 10.0, 1e7};

    const RunSummary s = summarizeRun(r, 1);
    EXPECT_DOUBLE_EQ(s.frameMs.median, 11.5);
    EXPECT_NEAR(s.medianFps, 1000.0 / 11.5, 1e-9);
    // Ratios 40/10, 40/11, 40/12, 40/13: median = (40/11 + 40/12) / 2.
    EXPECT_NEAR(*s.speedupVsFull, (40.0 / 11 + 40.0 / 12) / 2, 1e-9);
    EXPECT_FALSE(s.speedupVsConflation.has_value());
    EXPECT_DOUBLE_EQ(*s.meanSsim, 0.8);
    EXPECT_DOUBLE_EQ(*s.minSsim, 0.7);
    EXPECT_DOUBLE_EQ(*s.meanMae, 3.0);
    // 100 x 50 pixels / 11.5 ms = 434,783 pixels/s of 1e7.
    EXPECT_NEAR(*s.fillRateShare, 5000.0 / 0.0115 / 1e7, 1e-9);

    const std::string csv = framesCsv(r);
    std::istringstream lines(csv);
    std::string line;
    int rows = 0;
    std::getline(lines, line);
    EXPECT_EQ(line.rfind("run,frame,path_time_s,frame_ms", 0), 0u);
    while (std::getline(lines, line)) ++rows;
    EXPECT_EQ(rows, 8);  // 4 frames x 2 runs

    const auto j = nlohmann::json::parse(reportJson(r));
    ASSERT_EQ(j["runs"].size(), 2u);
    EXPECT_EQ(j["runs"][1]["name"], "tau120");
    EXPECT_DOUBLE_EQ(j["runs"][1]["frame_ms"]["median"].get<double>(), 11.5);
    EXPECT_TRUE(j["runs"][0]["speedup_vs_full"].is_null());
    EXPECT_DOUBLE_EQ(j["runs"][1]["ssim_mean"].get<double>(), 0.8);

    const std::string md = reportMarkdown(r, {}, "");
    EXPECT_NE(md.find("| tau120 |"), std::string::npos);
    EXPECT_NE(md.find("median >= 30 FPS at tau=120"), std::string::npos);
    // 10..13 ms: median 11.5, limit 34.5, none over.
    EXPECT_NE(md.find("no frame over 3x the median frame time: 0 of 4 frames over 34.50 ms (slowest 13.00 ms) - **met**"),
              std::string::npos);
    // One 40 ms frame: median of 10, 11, 12, 40 is 11.5 again, and 40 > 34.5 fails the strict form while
    // p99 (the nearest rank of 4 is the slowest) fails too.
    r.runs[1].frames[3].wallMs = 40.0;
    const std::string slow = reportMarkdown(r, {}, "");
    EXPECT_NE(slow.find("no frame over 3x the median frame time: 1 of 4 frames over 34.50 ms (slowest 40.00 ms) - **not met**"),
              std::string::npos);
}

// The baselines' selector option: maxDrawLevel refines every node above it, whatever its size on screen.

TEST(BenchBaselines, MaxDrawLevelLimitsTheCut) {
    const LodTree tree = test::makeFakeCity({});  // 3x3 blocks, levels 0 (leaves) .. 5 (root)
    std::vector<TileState> resident(tree.nodes.size(), TileState::Resident);
    Camera cam;  // far above the city: at tau = 120 the plain selector draws coarse nodes
    cam.eye = {384.0, -3000.0, 3000.0};
    cam.target = {384.0, 384.0, 0.0};
    cam.farPlane = 20000.0;
    const ViewState view = viewFromCamera(cam, 640, 360);
    std::size_t leaves = 0;
    for (const LodNode& n : tree.nodes) leaves += n.childCount == 0;

    auto maxLevelDrawn = [&](const LodOptions& o, std::size_t& drawn) {
        LodSelector sel(tree, o);
        LodSelection out;
        sel.select(view, resident, 0, out);
        drawn = out.draw.size();
        int m = 0;
        for (auto n : out.draw) m = std::max<int>(m, tree.nodes[n].level);
        return m;
    };
    std::size_t drawn = 0;
    LodOptions plain;
    EXPECT_GT(maxLevelDrawn(plain, drawn), 1);  // the far view uses generalized levels
    LodOptions conflation;
    conflation.maxDrawLevel = 1;
    EXPECT_LE(maxLevelDrawn(conflation, drawn), 1);
    LodOptions full;
    full.maxDrawLevel = 0;
    full.cull = false;
    EXPECT_EQ(maxLevelDrawn(full, drawn), 0);
    EXPECT_EQ(drawn, leaves);  // brute force: every leaf
}
