// End-to-end: `citylod section` (exact profiles) and `citylod render --section / --section-box`.
#include "ImageCompare.h"
#include "RunProcess.h"
#include "citylod/core/FileIo.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <map>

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

void expectBadInput(const ProcessResult& r, const std::string& mustMention) {
    EXPECT_EQ(r.exitCode, 2) << "stderr: " << r.err;
    const auto errLines = lines(r.err);
    ASSERT_EQ(errLines.size(), 1u) << r.err;
    EXPECT_NE(errLines[0].find(mustMention), std::string::npos) << errLines[0];
}
} // namespace

// The LoD4 building cut horizontally at z = 114.5: its room and body polygons with areas; the GeoJSON
// carries class, id and area per polygon, and the closing step reports the virtual surfaces it added.
TEST(CliSection, Lod4BuildingProfileAsGeoJson) {
    CITYLOD_REQUIRE_SHARED_FILE(path, "citygml/citygml4j/lod4_building_v2.gml");
    const fs::path dir = processScratchDir("cli_section");
    fs::create_directories(dir);
    const fs::path out = dir / "profile.geojson";
    auto r = runCitylod({"section", path, "--plane", "0,0,1,-114.5", "-o", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("virtual surfaces"), std::string::npos) << r.out;
    auto bytes = readFileBytes(out);
    ASSERT_TRUE(bytes.ok());
    const auto doc = nlohmann::json::parse(bytes->begin(), bytes->end());
    std::map<std::string, double> area;
    for (const auto& f : doc["features"])
        if (f["geometry"]["type"] == "Polygon") area[f["properties"]["class"].get<std::string>()] += f["properties"]["area"].get<double>();
    EXPECT_GT(area["room"], 10.0);
    EXPECT_GT(area["wall"], area["room"]) << "the body's cut contains the room's";
    auto svg = runCitylod({"section", path, "--plane", "1,0,0,0", "-o", (dir / "profile.svg").string()});
    EXPECT_EQ(svg.exitCode, 0) << svg.err;
    EXPECT_TRUE(fs::exists(dir / "profile.svg"));
}

TEST(CliSection, BadPlaneAndOutputAreBadInput) {
    expectBadInput(runCitylod({"section", "builtin:boxes", "--plane", "0,0,0,1", "-o", "x.svg"}), "normal is zero");
    expectBadInput(runCitylod({"section", "a.gml", "--plane", "0,0,1,1", "-o", "x.png"}), ".svg, .geojson");
    expectBadInput(runCitylod({"render", "builtin:boxes", "--section", "plane:1,2", "-o", "x.png"}), "expected 4");
    expectBadInput(runCitylod({"render", "builtin:boxes", "--section-box", "0,0,0,1,1,-1", "-o", "x.png"}), "min z");
}

// Headless render of the builtin boxes cut by a plane and by a box: the run reports the caps.
TEST(CliSection, RenderWithSectionPlaneAndBox) {
    const fs::path dir = processScratchDir("cli_section_render");
    fs::create_directories(dir);
    auto r = runCitylod({"render", "builtin:boxes", "--section", "plane:1,0,0,0", "--width", "160", "--height", "120", "-o",
                         (dir / "plane.png").string()},
                        glContextOptions());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("section: 1 planes"), std::string::npos) << r.out;
    auto b = runCitylod({"render", "builtin:boxes", "--section-box", "-5,-5,0,5,5,3", "--width", "160", "--height", "120",
                         "-o", (dir / "box.png").string()},
                        glContextOptions());
    ASSERT_EQ(b.exitCode, 0) << b.err;
    EXPECT_NE(b.out.find("section: 6 planes"), std::string::npos) << b.out;
}
