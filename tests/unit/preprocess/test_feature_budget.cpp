// FeatureBudget: the pixel bound on a node's triangles and leaving out the smallest buildings.
#include "citylod/preprocess/FeatureBudget.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

using namespace citylod;

namespace {
// An axis-aligned box of side `size` at x = `x` as 12 triangles of feature `feature` (8 corners).
void appendBox(NodeMesh& m, double x, double size, std::uint32_t feature) {
    const auto base = std::uint32_t(m.positions.size());
    for (int i = 0; i < 8; ++i) {
        m.positions.push_back({x + ((i & 1) ? size : 0.0), (i & 2) ? size : 0.0, (i & 4) ? size : 0.0});
        m.normals.push_back({0, 0, 1});
        m.uvs.push_back({0, 0});
        m.features.push_back(feature);
        m.semantics.push_back(SemanticClass::Wall);
        m.patches.push_back(0);
    }
    const std::uint32_t faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto& f : faces)
        for (std::uint32_t v : f) m.indices.push_back(base + v);
}
} // namespace

TEST(FeatureBudget, CapIsHalfATrianglePerCoveredPixel) {
    // tau = 120 px with 10 % hysteresis: drawn up to 132 px across, a disc of pi/4 * 132^2 = 13,684.8
    // pixels; half a triangle per pixel is 6,842.
    EXPECT_EQ(nodeTriangleCap(120.0), std::size_t(std::floor(0.5 * std::numbers::pi / 4.0 * 132.0 * 132.0)));
    EXPECT_EQ(nodeTriangleCap(120.0), 6842u);
    // Doubling tau quadruples the pixels, hence the cap.
    EXPECT_NEAR(double(nodeTriangleCap(240.0)) / double(nodeTriangleCap(120.0)), 4.0, 1e-3);
    EXPECT_GE(nodeTriangleCap(0.01), 1u);
}

TEST(FeatureBudget, LeavesOutTheSmallestBuildingsFirst) {
    // Four boxes of 12 triangles, sides 1, 4, 2 and 8 m. A cap of 30 triangles holds two boxes: the two
    // largest (8 m: feature 3, 4 m: feature 1) stay, the 2 m and 1 m ones go.
    NodeMesh m;
    m.patchTable.resize(1);
    appendBox(m, 0.0, 1.0, 0);
    appendBox(m, 10.0, 4.0, 1);
    appendBox(m, 20.0, 2.0, 2);
    appendBox(m, 30.0, 8.0, 3);
    const FeatureDropResult r = dropSmallestFeatures(m, 30);
    EXPECT_EQ(r.droppedFeatures, 2u);
    EXPECT_EQ(r.droppedTriangles, 24u);
    EXPECT_EQ(m.triangleCount(), 24u);
    EXPECT_EQ(m.vertexCount(), 16u);  // compacted: the dropped boxes' corners are gone
    std::set<std::uint32_t> left(m.features.begin(), m.features.end());
    EXPECT_EQ(left, (std::set<std::uint32_t>{1, 3}));
    for (std::uint32_t i : m.indices) EXPECT_LT(i, m.vertexCount());
}

TEST(FeatureBudget, UnderTheCapOrNoCapChangesNothing) {
    NodeMesh m;
    m.patchTable.resize(1);
    appendBox(m, 0.0, 1.0, 0);
    appendBox(m, 10.0, 2.0, 1);
    EXPECT_EQ(dropSmallestFeatures(m, 24).droppedFeatures, 0u);  // exactly at the cap
    EXPECT_EQ(dropSmallestFeatures(m, 0).droppedFeatures, 0u);   // 0: no bound
    EXPECT_EQ(m.triangleCount(), 24u);
}

TEST(FeatureBudget, TheLargestBuildingStaysEvenAboveTheCap) {
    // One 12-triangle box and a cap of 5: nothing smaller to leave out, and an empty node would be a hole.
    NodeMesh m;
    m.patchTable.resize(1);
    appendBox(m, 0.0, 3.0, 7);
    appendBox(m, 10.0, 1.0, 8);
    const FeatureDropResult r = dropSmallestFeatures(m, 5);
    EXPECT_EQ(r.droppedFeatures, 1u);
    EXPECT_EQ(m.triangleCount(), 12u);
    EXPECT_EQ(m.features.front(), 7u);
}
