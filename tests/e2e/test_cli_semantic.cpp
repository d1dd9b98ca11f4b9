// End-to-end: `citylod build --operator level1=semantic` (semantic merging, seed 000 §4.2–4.4) on a small
// generated district with detail (window openings and ledges: buildings of several closed parts), and
// `--taxonomy` refusing a bad file with exit code 2 and a message naming the file and the JSON pointer.

#include "RunProcess.h"

#include "ImageCompare.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace citylod::test;
namespace fs = std::filesystem;

namespace {
const fs::path& inputDir() {
    static const fs::path d = [] {
        const fs::path p = fs::path(processScratchDir("e2e_semantic"));
        fs::remove_all(p);
        auto r = runProcess({citylodExe(), "generate", "-n", "30", "--detail", "--interiors", "0", "--texture-size", "32", "--out",
                             (p / "in").string()});
        EXPECT_EQ(r.exitCode, 0) << r.err;
        return p;
    }();
    return d;
}

std::string readText(const fs::path& file) {
    std::ifstream f(file);
    std::stringstream text;
    text << f.rdbuf();
    return text.str();
}
} // namespace

TEST(CliSemantic, SemanticAtLevelOnePassesTheKhronosValidator) {
    // The level-1 nodes are named "semantic:0.5" in extras.citylod.operator, and their GLBs (merged parts
    // with projected textures, baked into atlases like any node) are valid glTF.
    const fs::path in = inputDir() / "in", out = inputDir() / "semantic";
    auto r = runProcess({citylodExe(), "build", (in / "city.json").string(), "--roads", (in / "roads.geojson").string(), "--out",
                         out.string(), "--leaf-texels", "4096", "--operator", "level1=semantic:0.5"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(readText(out / "tileset.json").find("\"semantic:0.5\""), std::string::npos);
    const GlbValidation v = validateGlbFolder((out / "tiles").string());
    if (!v.skipReason.empty()) GTEST_SKIP() << v.skipReason;
    EXPECT_EQ(v.result.exitCode, 0) << v.result.out << v.result.err;
    EXPECT_NE(v.result.out.find("invalid 0"), std::string::npos) << v.result.out;
    EXPECT_EQ(v.result.out.find("validated 0 "), std::string::npos) << v.result.out;
}

TEST(CliSemantic, CustomTaxonomyIsAccepted) {
    // A user taxonomy replaces the default one; the build runs through with it.
    const fs::path in = inputDir() / "in", out = inputDir() / "custom", taxonomy = inputDir() / "taxonomy.json";
    std::ofstream(taxonomy) << R"({"parents": {"WallSurface": "Shell", "RoofSurface": "Shell", "GroundSurface": "Shell",
                                               "Window": "Shell", "BuildingInstallation": "Shell"}})";
    auto r = runProcess({citylodExe(), "build", (in / "city.json").string(), "--out", out.string(), "--leaf-texels", "4096",
                         "--operator", "level1=semantic", "--taxonomy", taxonomy.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(readText(out / "tileset.json").find("\"semantic:1\""), std::string::npos);
}

TEST(CliSemantic, BadTaxonomyIsBadInputNamingFileAndPointer) {
    // A parent that is not a string: exit 2, the message names the file and /parents/Window. A missing
    // file is bad input too, named.
    const fs::path in = inputDir() / "in", taxonomy = inputDir() / "bad_taxonomy.json";
    std::ofstream(taxonomy) << R"({"parents": {"WallSurface": "BuildingPart", "Window": 3}})";
    auto r = runProcess({citylodExe(), "build", (in / "city.json").string(), "--out", (inputDir() / "bad").string(), "--operator",
                         "level1=semantic", "--taxonomy", taxonomy.string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find(taxonomy.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("/parents/Window"), std::string::npos) << r.err;
    const fs::path missing = inputDir() / "no_such_taxonomy.json";
    auto m = runProcess({citylodExe(), "build", (in / "city.json").string(), "--out", (inputDir() / "bad2").string(), "--operator",
                         "level1=semantic", "--taxonomy", missing.string()});
    EXPECT_EQ(m.exitCode, 2);
    EXPECT_NE(m.err.find(missing.string()), std::string::npos) << m.err;
}
