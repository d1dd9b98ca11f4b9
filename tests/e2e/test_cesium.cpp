// CesiumJS as a test client: citylod's tilesets opened in CesiumJS (npm `cesium`) in headless Chromium
// (Debian `chromium`, driven by npm `playwright-core`), with no imagery, no terrain and no network
// (tests/e2e/cesium/run_cesium.js serves everything on loopback and aborts any other request).
// Asserted: no tile failed, triangles are drawn, a view close to a building selects deeper tiles than
// the view of the whole tileset (our geometric errors make Cesium refine), the screenshot shows the
// model; for Zurich, the tileset centre Cesium reports is within 1 m of PROJ's lon/lat for it.
// Skipped (with the reason) only when node, chromium or the npm packages are missing; tools/run test
// installs all three.
#include "ImageCompare.h"
#include "RunProcess.h"
#include "citylod/core/Image.h"
#include "citylod/core/Tileset.h"
#include "citylod/preprocess/Georeference.h"
#include "citylod/preprocess/Readers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>

using namespace citylod;
using namespace citylod::test;
namespace fs = std::filesystem;

namespace {

// <build>/npm, where tools/run installs the npm packages (the CLI is <build>/tools/citylod/citylod).
fs::path npmDir() { return fs::path(citylodExe()).parent_path().parent_path().parent_path() / "npm"; }

struct Browser {
    std::string node, chromium, skipReason;
};

Browser findBrowser() {
    Browser b;
    b.node = findOnPath("node");
    b.chromium = findOnPath("chromium");
    if (b.node.empty()) b.skipReason = "node is not on PATH (Debian nodejs)";
    else if (b.chromium.empty()) b.skipReason = "chromium is not on PATH (Debian chromium; tools/run installs it)";
    else
        for (const char* pkg : {"cesium", "playwright-core"})
            if (!fs::exists(npmDir() / "node_modules" / pkg)) {
                b.skipReason = std::string("npm package ") + pkg + " is not installed in " + npmDir().string() +
                               " (tools/run test installs it)";
                break;
            }
    return b;
}

ProcessResult runCli(std::vector<std::string> args) {
    args.insert(args.begin(), citylodExe());
    return runProcess(args, ProcessOptions{.timeoutSeconds = 300, .env = {}});
}

// Runs the browser test on a built tileset; the parsed RESULT object (null on failure, with the reason).
nlohmann::json openInCesium(const Browser& b, const fs::path& tileset, const fs::path& shot) {
    const fs::path script = fs::path(CITYLOD_SOURCE_DIR) / "tests" / "e2e" / "cesium" / "run_cesium.js";
    fs::remove(shot);
    ProcessOptions o;
    o.timeoutSeconds = 150;
    o.env.emplace("DISPLAY", std::nullopt);
    auto r = runProcess({b.node, script.string(), "--npm", npmDir().string(), "--chromium", b.chromium, "--tileset",
                         tileset.string(), "--shot", shot.string()},
                        o);
    const auto at = r.out.find("RESULT ");
    EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
    if (r.exitCode != 0 || at == std::string::npos) return nullptr;
    return nlohmann::json::parse(r.out.substr(at + 7, r.out.find('\n', at) - at - 7), nullptr, false);
}

// What every tileset must show in Cesium.
void expectGoodView(const nlohmann::json& r, const fs::path& shot) {
    ASSERT_TRUE(r.is_object());
    EXPECT_TRUE(r["webgl2"].get<bool>());
    EXPECT_TRUE(r["failed"].empty()) << r["failed"].dump();
    EXPECT_EQ(r["blockedRequests"].get<int>(), 0) << "Cesium tried to reach the network";
    EXPECT_TRUE(r["consoleErrors"].empty()) << r["consoleErrors"].dump();
    EXPECT_GT(r["far"]["triangles"].get<double>(), 0.0);
    EXPECT_GT(r["near"]["triangles"].get<double>(), 0.0);
    // Cesium refines by our geometric errors: close to a building it draws deeper tiles than from afar.
    EXPECT_GT(r["near"]["maxDepth"].get<int>(), r["far"]["maxDepth"].get<int>()) << r.dump();
    EXPECT_GT(r["pixels"].get<int>(), 2000) << "the near view shows (almost) nothing of the model";
    // The screenshot is not empty: some pixels differ from the bare globe colour (40, 60, 90) and black.
    auto img = loadImage(shot, 4);
    ASSERT_TRUE(img.ok()) << img.error().message;
    int model = 0;
    for (int y = 0; y < img->height; ++y)
        for (int x = 0; x < img->width; ++x) {
            const auto* p = img->at(x, y);
            const bool globe = std::abs(p[0] - 40) < 12 && std::abs(p[1] - 60) < 12 && std::abs(p[2] - 90) < 12;
            model += !globe && (p[0] > 8 || p[1] > 8 || p[2] > 8);
        }
    EXPECT_GT(model, 2000) << shot;
}

} // namespace

TEST(CesiumJs, GeneratedDistrictLoadsAndRefines) {
    const Browser b = findBrowser();
    if (!b.skipReason.empty()) GTEST_SKIP() << b.skipReason;
    const fs::path dir = processScratchDir("cesium-district");
    fs::remove_all(dir);
    auto gen = runCli({"-q", "generate", "--buildings", "80", "--seed", "5", "--out", (dir / "city").string()});
    ASSERT_EQ(gen.exitCode, 0) << gen.err;
    auto build = runCli({"-q", "build", (dir / "city" / "city.json").string(), "--roads",
                          (dir / "city" / "roads.geojson").string(), "--out", (dir / "tiles").string()});
    ASSERT_EQ(build.exitCode, 0) << build.err;
    const fs::path shot = fs::path(testOutputDir()) / "cesium-district.png";
    const auto r = openInCesium(b, dir / "tiles", shot);
    expectGoodView(r, shot);
}

TEST(CesiumJs, ZurichSitsWherePROJPutsIt) {
    const Browser b = findBrowser();
    if (!b.skipReason.empty()) GTEST_SKIP() << b.skipReason;
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cjio-testdata/zurich/zurich_subset_lod2.json");
    const fs::path dir = processScratchDir("cesium-zurich");
    fs::remove_all(dir);
    auto build = runCli({"-q", "build", file, "--out", (dir / "tiles").string()});
    ASSERT_EQ(build.exitCode, 0) << build.err;
    const fs::path shot = fs::path(testOutputDir()) / "cesium-zurich.png";
    const auto r = openInCesium(b, dir / "tiles", shot);
    expectGoodView(r, shot);
    ASSERT_TRUE(r.is_object());

    // The model centre (the root box centre, local frame) in EPSG:2056 through PROJ.
    auto model = readCityModel(file);
    ASSERT_TRUE(model.ok()) << model.error().message;
    ASSERT_EQ(model->epsg, 2056);
    auto tree = readTileset(dir / "tiles" / "tileset.json");
    ASSERT_TRUE(tree.ok()) << tree.error().message;
    const glm::dvec3 centre = tree->nodes[tree->root].boundingVolume.box.center;
    auto proj = projectToLonLat(2056, model->origin + centre);
    ASSERT_TRUE(proj.ok()) << proj.error().message;
    constexpr double deg = std::numbers::pi / 180.0;
    const double lon = r["centre"]["lon"].get<double>(), lat = r["centre"]["lat"].get<double>();
    const double north = (lat - proj->y) * deg * 6.371e6, east = (lon - proj->x) * deg * 6.371e6 * std::cos(lat * deg);
    EXPECT_LT(std::hypot(east, north), 1.0) << "Cesium: " << lon << ", " << lat << "; PROJ: " << proj->x << ", " << proj->y;
}
