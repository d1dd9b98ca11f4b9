// The HLOD tileset read back with core's 3D Tiles reader (Tileset.h): every building exactly once at every
// level, errors monotonic, triangles falling, content GLBs matching their tiles; real data builds.

#include "test_hlod_fixture.h"

#include "ImageCompare.h"
#include "citylod/core/Geodesy.h"
#include "citylod/core/GltfSceneReader.h"
#include "citylod/core/Tileset.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

using namespace citylod;
namespace fs = std::filesystem;

namespace {
TileTree readBack(const hlodtest::BuiltInfo& b) {
    auto t = readTileset(b.out / "tileset.json");
    EXPECT_TRUE(t.ok()) << (t.ok() ? "" : t.error().message);
    return t ? std::move(*t) : TileTree{};
}
} // namespace

TEST(HlodTiles, EveryBuildingExactlyOnceAtEveryLevel) {
    const auto& b = hlodtest::builtDistrict();
    ASSERT_TRUE(b.ok);
    const TileTree tiles = readBack(b);
    ASSERT_FALSE(tiles.nodes.empty());
    int maxLevel = 0;
    for (const auto& n : tiles.nodes) maxLevel = std::max(maxLevel, n.citylod->level);
    std::vector<std::uint64_t> cutTriangles;
    for (int level = 0; level <= maxLevel; ++level) {
        // The cut at `level`: tiles at or below it whose parent is above it (or the root). Drawing the cut
        // shows the district at that level; k-d split nodes share their parent's level and are inside it.
        std::map<std::string, int> seen;
        std::uint64_t triangles = 0;
        for (const auto& n : tiles.nodes) {
            if (n.citylod->level > level) continue;
            if (n.parent >= 0 && tiles.nodes[std::size_t(n.parent)].citylod->level <= level) continue;
            for (const auto& id : n.citylod->buildingIds) ++seen[id];
            triangles += n.citylod->triangleCount;
        }
        // Triangle count falls level by level.
        if (!cutTriangles.empty()) EXPECT_LE(triangles, cutTriangles.back()) << "level " << level;
        cutTriangles.push_back(triangles);
        EXPECT_EQ(seen.size(), b.buildingIds.size()) << "level " << level;
        for (const auto& [id, count] : seen) EXPECT_EQ(count, 1) << id << " at level " << level;
    }
    EXPECT_LT(cutTriangles.back(), cutTriangles.front());
}

TEST(HlodTiles, ErrorMonotonicAndTrianglesFall) {
    const auto& b = hlodtest::builtDistrict();
    ASSERT_TRUE(b.ok);
    const TileTree tiles = readBack(b);
    ASSERT_FALSE(tiles.nodes.empty());
    bool someReduction = false;
    for (const auto& n : tiles.nodes) {
        if (n.children.empty()) {
            EXPECT_EQ(n.geometricError, 0.0);
            continue;
        }
        std::uint64_t childTriangles = 0;
        for (auto c : n.children) {
            EXPECT_GE(n.geometricError, tiles.nodes[c].geometricError);
            childTriangles += tiles.nodes[c].citylod->triangleCount;
        }
        EXPECT_LE(n.citylod->triangleCount, childTriangles);
        someReduction |= n.citylod->triangleCount < childTriangles;
    }
    EXPECT_TRUE(someReduction);
    EXPECT_GT(tiles.nodes[tiles.root].geometricError, 0.0);
}

TEST(HlodTiles, TilesetRoundTripMatchesContent) {
    const auto& b = hlodtest::builtDistrict();
    ASSERT_TRUE(b.ok);
    const TileTree tiles = readBack(b);
    EXPECT_EQ(tiles.nodes.size(), b.clusterNodes);
    std::size_t total = 0;
    for (auto l : b.levelNodes) total += l;
    EXPECT_EQ(total, tiles.nodes.size());
    // Every content GLB loads, has the triangle count of its extras and lies inside the tile's box.
    for (std::uint32_t i = 0; i < tiles.nodes.size(); ++i) {
        const TileNode& n = tiles.nodes[i];
        if (n.contentUri.empty()) continue;
        auto scene = readGltfScene(tiles.contentPath(i));
        ASSERT_TRUE(scene.ok()) << scene.error().message;
        EXPECT_EQ(scene->triangleCount(), n.citylod->triangleCount);
        const auto& box = n.boundingVolume.box;
        for (int k = 0; k < 3; ++k) {
            EXPECT_GE(scene->bounds.min[k], box.center[k] - box.halfAxes[k][k] - 1e-3) << i;
            EXPECT_LE(scene->bounds.max[k], box.center[k] + box.halfAxes[k][k] + 1e-3) << i;
        }
    }
    // The district names its CRS (UTM 33N), so the root transform places it on the globe: local (0, 0, 0)
    // goes to an ECEF point on the WGS84 surface (Georeference.h; tests/unit/preprocess/test_georeference.cpp).
    EXPECT_TRUE(nearEllipsoidSurface(glm::dvec3(tiles.nodes[tiles.root].transform[3])));
}

TEST(HlodTilesData, ZurichBuilds) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cjio-testdata/zurich/zurich_subset_lod2.json");
    const auto b = hlodtest::buildRealFile(file, "zurich", 128 * 128);
    ASSERT_TRUE(b.ok);
    EXPECT_EQ(readBack(b).nodes.size(), b.clusterNodes);
    EXPECT_GT(b.levelNodes.size(), 1u);
}

TEST(HlodTilesData, FzkHausLeafKeepsItsTextures) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/fzk-haus-lod2-textured/01-FZK-Haus-LoD2-Tex-no-Storey-CG30-V01_formatted.json");
    const auto b = hlodtest::buildRealFile(file, "fzk", 512 * 512);
    ASSERT_TRUE(b.ok);
    ASSERT_EQ(b.leafNodes.size(), 1u);
    auto scene = readGltfScene(b.out / "tiles" / (std::to_string(b.leafNodes[0]) + ".glb"));
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    ASSERT_EQ(scene->textures.size(), 1u);
    ASSERT_FALSE(scene->textures[0].image.empty());
    // Baked from real facade/roof photos, not a flat colour: the atlas has texture (varied texels).
    const Image& img = scene->textures[0].image;
    std::set<int> values;
    for (int y = 0; y < img.height; y += 7)
        for (int x = 0; x < img.width; x += 7) values.insert(img.at(x, y)[0] / 8);
    EXPECT_GT(values.size(), 8u);
    EXPECT_EQ(b.missingTextureWarnings, 0u);
}

TEST(HlodTilesData, RotterdamBuildsWithMissingTextureWarnings) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cjio-testdata/rotterdam/rotterdam_subset.json");
    const auto b = hlodtest::buildRealFile(file, "rotterdam", 128 * 128);
    ASSERT_TRUE(b.ok);
    EXPECT_EQ(readBack(b).nodes.size(), b.clusterNodes);
    EXPECT_GT(b.missingTextureWarnings, 0u);
}
