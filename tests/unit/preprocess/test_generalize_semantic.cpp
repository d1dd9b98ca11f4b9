// Semantic relationships and merging (seed 000 §4.2–4.4) on hand-made roof tiles and a timber board.

#include "GeneralizeShapes.h"

#include "citylod/preprocess/Generalize.h"

#include <gtest/gtest.h>

using namespace citylod;
using citylod::test::boxMesh;
using citylod::test::componentCount;

namespace {
Taxonomy roofTaxonomy() {
    auto t = parseTaxonomy(R"({"parents": {"Tile": "RoofSurface", "Board": "RoofSurface", "RoofSurface": "BuildingPart",
                                           "WallSurface": "BuildingPart", "BuildingPart": "Building"}})", "test");
    EXPECT_TRUE(t.ok());
    return t.ok() ? *t : Taxonomy{};
}
} // namespace

TEST(SemanticMerge, TilesOfOneMaterialMergeATouchingBoardDoesNot) {
    // Three 1 x 1 x 0.1 m tiles 0.05 m apart (joints < t = 0.2 m), material 0, and a timber board (material
    // 1) lying right against the last tile. Masonry merges the tiles into one closed part named Tile (the
    // LCA of Tile, Tile, Tile); the board, of another material, stays its own part although it touches.
    std::vector<SemanticComponent> parts;
    for (int i = 0; i < 3; ++i) parts.push_back({boxMesh({i * 1.05, 0, 0}, {i * 1.05 + 1.0, 1, 0.1}), 0, "Tile"});
    parts.push_back({boxMesh({3.1, 0, 0}, {3.6, 1, 0.1}), 1, "Board"});
    SemanticMergeOptions o;
    o.t = 0.2;
    auto merged = semanticMerge(parts, roofTaxonomy(), o);
    ASSERT_TRUE(merged.ok()) << merged.error().message;
    ASSERT_EQ(merged->size(), 2u);
    const MergedComponent& tiles = merged->at(0).members.size() == 3 ? merged->at(0) : merged->at(1);
    const MergedComponent& board = merged->at(0).members.size() == 3 ? merged->at(1) : merged->at(0);
    EXPECT_EQ(tiles.members, (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(tiles.semantic, "Tile");
    EXPECT_EQ(componentCount(tiles.mesh), 1u);
    EXPECT_TRUE(checkMesh(tiles.mesh).closedAndOriented());
    // The closing fills the two 0.05 m joints: 3.1 x 1 x 0.1 = 0.31 m³.
    EXPECT_NEAR(signedVolume(tiles.mesh), 0.31, 1e-6);
    EXPECT_EQ(board.members, (std::vector<int>{3}));
    EXPECT_EQ(board.material, 1);
    EXPECT_TRUE(checkMesh(board.mesh).closedAndOriented());
}

TEST(SemanticMerge, FarPartsStayApartAndMixedClassesGetTheirAncestor) {
    // A wall and a tile of one material 0.1 m apart (< t = 0.2) merge into BuildingPart (the LCA of
    // WallSurface and Tile); a tile 1 m away does not merge.
    std::vector<SemanticComponent> parts{{boxMesh({0, 0, 0}, {2, 0.2, 2}), 0, "WallSurface"},
                                         {boxMesh({0, 0.3, 0}, {2, 0.5, 0.2}), 0, "Tile"},
                                         {boxMesh({0, 1.5, 0}, {2, 1.7, 0.2}), 0, "Tile"}};
    SemanticMergeOptions o;
    o.t = 0.2;
    auto merged = semanticMerge(parts, roofTaxonomy(), o);
    ASSERT_TRUE(merged.ok());
    ASSERT_EQ(merged->size(), 2u);
    for (const auto& m : *merged) {
        if (m.members.size() == 2) EXPECT_EQ(m.semantic, "BuildingPart");
        else EXPECT_EQ(m.semantic, "Tile");
    }
}

TEST(SemanticMerge, TaxonomyErrors) {
    EXPECT_FALSE(parseTaxonomy("{", "t.json").ok());
    auto cycle = parseTaxonomy(R"({"parents": {"A": "B", "B": "A"}})", "t.json");
    ASSERT_FALSE(cycle.ok());
    EXPECT_NE(cycle.error().message.find("cycle"), std::string::npos);
    EXPECT_NE(cycle.error().message.find("t.json"), std::string::npos);
    auto bad = parseTaxonomy(R"({"parents": {"A": 3}})", "t.json");
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("/parents/A"), std::string::npos);
    EXPECT_EQ(roofTaxonomy().lowestCommonAncestor({"Tile", "WallSurface"}), "BuildingPart");
    EXPECT_EQ(roofTaxonomy().lowestCommonAncestor({"Tile", "Unknown"}), "");
}
