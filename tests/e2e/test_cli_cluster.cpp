// citylod cluster as a user runs it: a generated district with its roads, then the tree and the map.

#include "ImageCompare.h"
#include "RunProcess.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

using namespace citylod::test;
namespace fs = std::filesystem;

TEST(CliCluster, GeneratedDistrictGivesATreeAndAMap) {
    const fs::path dir = fs::path(testOutputDir()) / "cli-cluster";
    fs::remove_all(dir);
    auto gen = runProcess({citylodExe(), "generate", "--buildings", "300", "--seed", "5", "--out", (dir / "city").string()});
    ASSERT_EQ(gen.exitCode, 0) << gen.err;
    auto r = runProcess({citylodExe(), "cluster", (dir / "city" / "city.json").string(), "--roads",
                         (dir / "city" / "roads.geojson").string(), "--out", (dir / "tree.json").string(), "--svg",
                         (dir / "map.svg").string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("300 buildings ->"), std::string::npos) << r.out;
    std::ifstream in(dir / "tree.json");
    const auto tree = nlohmann::json::parse(in, nullptr, false);
    ASSERT_FALSE(tree.is_discarded());
    EXPECT_EQ(tree["format"], "citylod-cluster-tree");
    EXPECT_EQ(tree["buildings"].size(), 300u);
    EXPECT_EQ(tree["fallback"], "");  // the generator's roads give road cells
    const auto& root = tree["nodes"][tree["root"].get<std::size_t>()];
    EXPECT_EQ(root["buildings"].size(), 300u);
    ASSERT_TRUE(fs::exists(dir / "map.svg"));
    std::ifstream svg(dir / "map.svg");
    const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("<svg"), std::string::npos);
    EXPECT_NE(text.find("polyline"), std::string::npos);  // roads drawn
    EXPECT_NE(text.find("<line"), std::string::npos);     // proximity / MST edges drawn
}

TEST(CliCluster, MissingCityIsBadInput) {
    auto r = runProcess({citylodExe(), "cluster", "/nonexistent/city.json", "--out", testOutputDir() + "/x.json"});
    EXPECT_EQ(r.exitCode, 2);
    ASSERT_EQ(lines(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find("/nonexistent/city.json"), std::string::npos);
}
