// End-to-end: `citylod build --operator` (issue 6) puts the named generalization operators on their levels
// and refuses a bad policy with exit code 2 and a message naming the entry.

#include "RunProcess.h"

#include "ImageCompare.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

using namespace citylod::test;
namespace fs = std::filesystem;

namespace {
const fs::path& inputDir() {
    static const fs::path d = [] {
        const fs::path p = fs::path(processScratchDir("e2e_generalize"));
        fs::remove_all(p);
        auto r = runProcess({citylodExe(), "generate", "-n", "40", "--interiors", "0", "--texture-size", "32", "--out", (p / "in").string()});
        EXPECT_EQ(r.exitCode, 0) << r.err;
        return p;
    }();
    return d;
}
} // namespace

TEST(CliGeneralize, OperatorPolicyReachesTheTileset) {
    const fs::path in = inputDir() / "in", out = inputDir() / "hull";
    auto r = runProcess({citylodExe(), "build", (in / "city.json").string(), "--roads", (in / "roads.geojson").string(), "--out",
                         out.string(), "--leaf-texels", "4096", "--operator", "level2=hull,level3=cellblock"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::ifstream f(out / "tileset.json");
    std::stringstream text;
    text << f.rdbuf();
    // The tile writer records each node's operator in extras.citylod.operator; a 40-building district has
    // level-2 and level-3 nodes, so both names appear (and the default's name stays on level 1).
    EXPECT_NE(text.str().find("\"hull\""), std::string::npos);
    EXPECT_NE(text.str().find("\"cellblock\""), std::string::npos);
    EXPECT_NE(text.str().find("\"conflate+qem\""), std::string::npos);
}

TEST(CliGeneralize, ProjectedTexturesOnHullsPassTheKhronosValidator) {
    // Level 2 as convex hulls with the children's textures projected onto them (the default appearance):
    // their atlases and UVs are baked like any node's, so every GLB must still be valid glTF (as
    // CliBuild.EveryGlbPassesTheKhronosValidator checks for the default operator), and the hull tiles must
    // now carry textures: the tileset is larger than the same build with flat class colours.
    const fs::path in = inputDir() / "in", out = inputDir() / "hull_projected", flat = inputDir() / "hull_class";
    auto r = runProcess({citylodExe(), "build", (in / "city.json").string(), "--roads", (in / "roads.geojson").string(), "--out",
                         out.string(), "--leaf-texels", "4096", "--operator", "level2=hull"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto c = runProcess({citylodExe(), "build", (in / "city.json").string(), "--roads", (in / "roads.geojson").string(), "--out",
                         flat.string(), "--leaf-texels", "4096", "--operator", "level2=hull", "--generalized-appearance", "class"});
    ASSERT_EQ(c.exitCode, 0) << c.err;
    const auto bytes = [](const fs::path& dir) {
        std::uintmax_t n = 0;
        for (const auto& e : fs::directory_iterator(dir / "tiles"))
            if (e.path().extension() == ".glb") n += e.file_size();
        return n;
    };
    EXPECT_GT(bytes(out), bytes(flat));
    const GlbValidation v = validateGlbFolder((out / "tiles").string());
    if (!v.skipReason.empty()) GTEST_SKIP() << v.skipReason;
    EXPECT_EQ(v.result.exitCode, 0) << v.result.out << v.result.err;
    EXPECT_NE(v.result.out.find("invalid 0"), std::string::npos) << v.result.out;
    EXPECT_EQ(v.result.out.find("validated 0 "), std::string::npos) << v.result.out;
}

TEST(CliGeneralize, BadPolicyIsBadInput) {
    const fs::path in = inputDir() / "in";
    auto r = runProcess({citylodExe(), "build", (in / "city.json").string(), "--out", (inputDir() / "bad").string(), "--operator",
                         "level2=blur"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("--operator: 'level2=blur'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("unknown operator 'blur'"), std::string::npos) << r.err;
}

TEST(CliGeneralize, RoofOperatorAtLevelOneAndDrawnAtThatLevel) {
    // `--operator level1=roof` names the level-1 nodes "roof:2" (g = 2^1 m); rendering with
    // --max-draw-level 1 and a huge --tau then draws nothing above level 1 (every node at the coarsest level
    // it may use), which is how docs/images/generalize-block-levels.png shows one block per level.
    const fs::path in = inputDir() / "in", out = inputDir() / "roof";
    auto r = runProcess({citylodExe(), "build", (in / "city.json").string(), "--roads", (in / "roads.geojson").string(), "--out",
                         out.string(), "--leaf-texels", "4096", "--operator", "level1=roof"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::ifstream f(out / "tileset.json");
    std::stringstream text;
    text << f.rdbuf();
    EXPECT_NE(text.str().find("\"roof:2\""), std::string::npos);
    auto shot = runProcess({citylodExe(), "render", out.string(), "--max-draw-level", "1", "--tau", "100000", "--width", "160",
                            "--height", "120", "-o", (inputDir() / "roof.png").string()},
                           glContextOptions());
    ASSERT_EQ(shot.exitCode, 0) << shot.err;
    EXPECT_NE(shot.out.find("level 1:"), std::string::npos) << shot.out;
    EXPECT_EQ(shot.out.find("level 2:"), std::string::npos) << shot.out;
    EXPECT_EQ(shot.out.find("level 3:"), std::string::npos) << shot.out;
}

TEST(CliGeneralize, AggregateFromLevelTwoUpReachesEveryUpperLevelAndPassesTheValidator) {
    // `level2+=aggregate:3` puts the footprint aggregation on level 2 and every level above it (the tile
    // writer records "aggregate:3" for each), level 1 keeps the default; the prisms get the children's
    // projected textures and must still be valid glTF.
    const fs::path in = inputDir() / "in", out = inputDir() / "aggregate";
    auto r = runProcess({citylodExe(), "build", (in / "city.json").string(), "--roads", (in / "roads.geojson").string(), "--out",
                         out.string(), "--leaf-texels", "4096", "--operator", "level2+=aggregate:3"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::ifstream f(out / "tileset.json");
    const auto tileset = nlohmann::json::parse(f, nullptr, false);
    ASSERT_FALSE(tileset.is_discarded());
    std::map<int, std::set<std::string>> operatorsByLevel;
    std::function<void(const nlohmann::json&)> walk = [&](const nlohmann::json& tile) {
        if (tile.contains("extras") && tile["extras"].contains("citylod")) {
            const auto& e = tile["extras"]["citylod"];
            if (e.contains("level") && e.contains("operator"))
                operatorsByLevel[e["level"].get<int>()].insert(e["operator"].get<std::string>());
        }
        if (tile.contains("children"))
            for (const auto& c : tile["children"]) walk(c);
    };
    walk(tileset["root"]);
    ASSERT_GE(operatorsByLevel.size(), 3u);  // leaves, level 1 and at least level 2
    EXPECT_EQ(operatorsByLevel[1], std::set<std::string>{"conflate+qem"});
    for (const auto& [level, names] : operatorsByLevel)
        if (level >= 2) EXPECT_EQ(names, std::set<std::string>{"aggregate:3"}) << "level " << level;
    const GlbValidation v = validateGlbFolder((out / "tiles").string());
    if (!v.skipReason.empty()) GTEST_SKIP() << v.skipReason;
    EXPECT_EQ(v.result.exitCode, 0) << v.result.out << v.result.err;
    EXPECT_NE(v.result.out.find("invalid 0"), std::string::npos) << v.result.out;
}
