// OcclusionBuffer (engine/include/citylod/engine/OcclusionBuffer.h) on hand-made depth images. The camera
// looks down -z from the origin with a 90-degree field of view on a square viewport, so the world point
// (x, y, -z) lands at pixel ((x/z + 1)/2 * W, (y/z + 1)/2 * H) and its depth is fixed by z alone: the
// tests build boxes and "drawn" depth at chosen distances and know where each box falls.
#include "citylod/engine/OcclusionBuffer.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

using namespace citylod;

namespace {

constexpr int kSize = 64;
constexpr double kNear = 1.0, kFar = 1000.0;

glm::dmat4 clipFromWorld() {
    // View = identity: the eye at the origin looking down -z, y up.
    return glm::perspective(glm::radians(90.0), 1.0, kNear, kFar);
}

// Window depth of a point at distance z in front of the eye (GL: (ndc.z + 1) / 2).
float depthAt(double z) {
    const glm::dvec4 c = clipFromWorld() * glm::dvec4(0.0, 0.0, -z, 1.0);
    return float(c.z / c.w * 0.5 + 0.5);
}

OrientedBox box(glm::dvec3 center, glm::dvec3 half) {
    OrientedBox b;
    b.center = center;
    b.halfAxes = glm::dmat3(glm::dvec3(half.x, 0, 0), glm::dvec3(0, half.y, 0), glm::dvec3(0, 0, half.z));
    return b;
}

// Depth image: far plane (1) everywhere, `z` inside the pixel rectangle [x0, x1) x [y0, y1).
std::vector<float> depthImage(int x0, int y0, int x1, int y1, double z) {
    std::vector<float> d(kSize * kSize, 1.0f);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) d[std::size_t(y * kSize + x)] = depthAt(z);
    return d;
}

} // namespace

TEST(OcclusionBuffer, BoxBehindAWallIsHiddenInFrontOfItVisible) {
    OcclusionBuffer ob;
    ob.build(depthImage(0, 0, kSize, kSize, 10.0), kSize, kSize, clipFromWorld());  // a wall at 10 m
    // A 2 m cube at 20-22 m straight ahead: behind the wall.
    EXPECT_FALSE(ob.mayBeVisible(box({0, 0, -21}, {1, 1, 1})));
    // The same cube at 5-7 m: in front of the wall.
    EXPECT_TRUE(ob.mayBeVisible(box({0, 0, -6}, {1, 1, 1})));
    // A cube that reaches through the wall (8-12 m): its nearest point is in front.
    EXPECT_TRUE(ob.mayBeVisible(box({0, 0, -10}, {1, 1, 2})));
    // Spheres are tested as their cubes.
    EXPECT_FALSE(ob.mayBeVisible(glm::dvec3(0, 0, -30), 2.0));
}

TEST(OcclusionBuffer, AGapInTheWallKeepsTheBoxVisible) {
    // The wall covers the left half only (pixels x < 32). A 2 m cube at x = -10 m, 39-41 m away, projects
    // to x = (x/z + 1)/2 * 64 between 23.0 and 25.0 px: behind the wall. The mirrored cube at x = +10 m
    // projects to 39.0-41.0 px, where nothing is drawn.
    OcclusionBuffer ob;
    ob.build(depthImage(0, 0, 32, kSize, 10.0), kSize, kSize, clipFromWorld());
    EXPECT_FALSE(ob.mayBeVisible(box({-10, 0, -40}, {1, 1, 1})));
    EXPECT_TRUE(ob.mayBeVisible(box({10, 0, -40}, {1, 1, 1})));
    // A cube straddling the edge of the wall (30.8-33.2 px) sees past it.
    EXPECT_TRUE(ob.mayBeVisible(box({0, 0, -40}, {1.5, 1, 1})));
}

TEST(OcclusionBuffer, OneRowOfSkyAboveAThinBoxIsEnough) {
    // A wide, flat box 99-101 m away (40 m wide, 2 m tall): x from 25.5 to 38.5 px, y from 31.7 to
    // 32.3 px, so rows 31 and 32 are the only ones it can reach (with half a pixel of rounding margin).
    // A wall over rows 28..33 hides it; one that stops below row 32 (row 32 shows the far plane) does
    // not. The pyramid level is chosen by the number of cells, not by the longer side: 4 cells across
    // its width would be 4-pixel cells reaching rows 28..35.
    const OrientedBox flat = box({0, 0, -100}, {20, 1, 1});
    OcclusionBuffer covered, gap;
    covered.build(depthImage(0, 28, kSize, 34, 50.0), kSize, kSize, clipFromWorld());
    gap.build(depthImage(0, 28, kSize, 32, 50.0), kSize, kSize, clipFromWorld());
    EXPECT_FALSE(covered.mayBeVisible(flat));
    EXPECT_TRUE(gap.mayBeVisible(flat));
}

TEST(OcclusionBuffer, BoxesReachingTheEyeSideAndUnbuiltBuffersAreVisible) {
    OcclusionBuffer ob;
    EXPECT_TRUE(ob.mayBeVisible(box({0, 0, -21}, {1, 1, 1}))) << "nothing read back yet";
    ob.build(depthImage(0, 0, kSize, kSize, 10.0), kSize, kSize, clipFromWorld());
    // A box from 0.5 m to 40 m crosses the near plane (1 m): no bound on its depth.
    EXPECT_TRUE(ob.mayBeVisible(box({0, 0, -20.25}, {1, 1, 19.75})));
    // A box behind the eye.
    EXPECT_TRUE(ob.mayBeVisible(box({0, 0, 20}, {1, 1, 1})));
}

namespace {
// A triangle spanning [x0, x0 + 2] x [y0, y0 + 2] at height z (corner heights z, z, z + dz).
void addTriangle(MeshPrimitive& p, glm::vec3 at, float dz) {
    const auto base = std::uint32_t(p.positions.size());
    p.positions.insert(p.positions.end(), {at, at + glm::vec3(2, 0, 0), at + glm::vec3(0, 2, dz)});
    p.indices.insert(p.indices.end(), {base, base + 1, base + 2});
}
} // namespace

TEST(OcclusionBuffer, OccludeeTreeLeavesContainEveryTriangleAndSplitAGroup) {
    // Two 2 m triangles 100 m apart in x: 102 m of content cut into columns no narrower than 8 m gives an
    // 8 x 8 grid (12.75 m columns; 16 would be 6.4 m), so they land in different columns: two leaves,
    // each holding its triangle's three corners, and a root holding both.
    Scene s;
    MeshPrimitive p;
    p.origin = {1000.0, 2000.0, 0.0};
    addTriangle(p, {0, 0, 0}, 5);
    addTriangle(p, {100, 0, 0}, 7);
    s.primitives.push_back(p);
    s.recomputeBounds();
    const OccludeeTree tree = occludeeTree(s);
    const std::vector<Box3> leaves = tree.leaves();
    ASSERT_EQ(leaves.size(), 2u);
    for (const glm::vec3& v : p.positions) {
        const glm::dvec3 w = p.origin + glm::dvec3(v);
        int inside = 0;
        for (const Box3& b : leaves)
            inside += (w.x >= b.min.x && w.x <= b.max.x && w.y >= b.min.y && w.y <= b.max.y && w.z >= b.min.z && w.z <= b.max.z);
        EXPECT_EQ(inside, 1) << "vertex " << w.x << "," << w.y << "," << w.z;
    }
    // Both leaves are 2 m wide: the air between the triangles belongs to neither. The root is everything.
    for (const Box3& b : leaves) EXPECT_NEAR(b.size().x, 2.0, 1e-9);
    EXPECT_NEAR(tree.boxes[0].size().x, 102.0, 1e-9);
    EXPECT_NEAR(tree.boxes[0].max.z, 7.0, 1e-9);
    EXPECT_TRUE(occludeeTree(Scene{}).empty());
}

TEST(OcclusionBuffer, ATileIsHiddenOnlyWhenAllItsLeavesAre) {
    // In the test camera's frame (looking down -z): a triangle 40 m away at x = -11..-9 (behind a wall
    // over the left half of the image, see AGapInTheWallKeepsTheBoxVisible) and one at x = 9..11 (open).
    OcclusionBuffer leftWall, fullWall;
    leftWall.build(depthImage(0, 0, 32, kSize, 10.0), kSize, kSize, clipFromWorld());
    fullWall.build(depthImage(0, 0, kSize, kSize, 10.0), kSize, kSize, clipFromWorld());
    const auto tileOf = [](std::initializer_list<glm::vec3> corners) {
        Scene s;
        MeshPrimitive p;
        for (const glm::vec3& c : corners) addTriangle(p, c, 0);
        s.primitives.push_back(p);
        s.recomputeBounds();
        return occludeeTree(s);
    };
    const OccludeeTree left = tileOf({{-11, -1, -40}}), both = tileOf({{-11, -1, -40}, {9, -1, -40}});
    EXPECT_FALSE(treeMayBeVisible(leftWall, left));
    // The root box of `both` spans the gap, so only its right leaf decides: visible.
    EXPECT_TRUE(treeMayBeVisible(leftWall, both));
    EXPECT_FALSE(treeMayBeVisible(fullWall, both));
    EXPECT_TRUE(treeMayBeVisible(leftWall, OccludeeTree{})) << "no boxes: nothing known, so visible";
}

TEST(OcclusionBuffer, ABoxOutsideTheViewportIsHidden) {
    // Nothing drawn at all (far plane everywhere), so only the viewport can hide: a cube 40 m ahead at
    // x = -100 m projects to x = (-100/40 + 1)/2 * 64 = -48 px (and -50.4..-45.7 over its size): no pixel.
    // The same cube at x = -41 m reaches 0.4 px (its far corner, 41 m away), inside column 0: visible.
    OcclusionBuffer empty;
    empty.build(std::vector<float>(kSize * kSize, 1.0f), kSize, kSize, clipFromWorld());
    EXPECT_FALSE(empty.mayBeVisible(box({-100, 0, -40}, {1, 1, 1})));
    EXPECT_TRUE(empty.mayBeVisible(box({-41, 0, -40}, {1, 1, 1})));
    EXPECT_TRUE(empty.mayBeVisible(box({0, 0, -40}, {1, 1, 1})));
}

TEST(OccludeeTree, SortedIndicesMakeEveryNodeOneRunAndKeepEachTriangle) {
    // (No lower bound on triangles per leaf here: 0.) Four 2 m triangles at the corners of a 100 m square,
    // in an order that is not the tree's: the 8 x 8
    // grid puts each in its own corner column, so the tree has four leaves under two levels of inner
    // nodes. After sorting, each leaf's run in the index buffer holds exactly its own triangle (checked by
    // the corner position), the root's run is the whole buffer, and the multiset of triangles, with their
    // winding (index order within the triangle), is unchanged.
    MeshPrimitive p;
    for (glm::vec3 at : {glm::vec3(100, 100, 0), glm::vec3(0, 0, 0), glm::vec3(100, 0, 0), glm::vec3(0, 100, 0)})
        addTriangle(p, at, 3);
    std::vector<std::uint32_t> indices = p.indices;
    Box3 bounds;
    for (const glm::vec3& v : p.positions) bounds.extend(glm::dvec3(v));
    const OccludeeMesh mesh{glm::dvec3(0.0), p.positions, &indices};
    const OccludeeTree tree = occludeeTreeSortingIndices(std::span<const OccludeeMesh>(&mesh, 1), bounds, 32, 8.0, 0);
    ASSERT_TRUE(tree.hasRuns());
    ASSERT_EQ(tree.leafOrder.size(), 4u);
    EXPECT_EQ(tree.primitives, 1u);
    // All four face the same way (one facing class), so every node has one run.
    ASSERT_EQ(tree.primitiveRuns(0, 0).size(), 1u);
    EXPECT_EQ(tree.primitiveRuns(0, 0)[0].first, 0u);
    EXPECT_EQ(tree.primitiveRuns(0, 0)[0].count, 12u);
    EXPECT_EQ(tree.nodeTriangles(0), 4u);
    for (std::uint32_t leaf : tree.leafOrder) {
        ASSERT_EQ(tree.primitiveRuns(leaf, 0).size(), 1u) << "leaf " << leaf;
        const IndexRun r = tree.primitiveRuns(leaf, 0)[0];
        ASSERT_EQ(r.count, 3u) << "leaf " << leaf;
        const glm::vec3 corner = p.positions[indices[r.first]];
        const Box3& b = tree.boxes[leaf];
        EXPECT_NEAR(b.min.x, corner.x, 1e-6);
        EXPECT_NEAR(b.min.y, corner.y, 1e-6);
    }
    // Each triangle's indices stay together and in order: the triangles {4k, 4k+1, 4k+2}... are
    // {3k, 3k+1, 3k+2} of the input, so every sorted triangle starts at a multiple of 3 and counts up.
    std::vector<std::uint32_t> starts;
    for (std::size_t t = 0; t < indices.size(); t += 3) {
        EXPECT_EQ(indices[t] % 3, 0u);
        EXPECT_EQ(indices[t + 1], indices[t] + 1);
        EXPECT_EQ(indices[t + 2], indices[t] + 2);
        starts.push_back(indices[t]);
    }
    std::sort(starts.begin(), starts.end());
    EXPECT_EQ(starts, (std::vector<std::uint32_t>{0, 3, 6, 9}));
    // Leaves in depth-first order give runs that touch: all four merge into the root's one run.
    std::vector<IndexRun> runs;
    appendLeafRuns(tree, tree.leafOrder, 0, runs);
    ASSERT_EQ(runs.size(), 1u);
    EXPECT_EQ(runs[0].first, 0u);
    EXPECT_EQ(runs[0].count, 12u);
    // Two leaves that are not neighbours in that order stay two runs.
    runs.clear();
    const std::uint32_t firstAndLast[] = {tree.leafOrder[0], tree.leafOrder[3]};
    appendLeafRuns(tree, firstAndLast, 0, runs);
    EXPECT_EQ(runs.size(), 2u);
}

TEST(OccludeeTree, VisibleLeavesAreThoseNotBehindTheWall) {
    // The camera of the tests above: a wall at 10 m over the left half of the image. A tile with one
    // triangle behind the wall (x = -11..-9 m, 40 m away) and one in the open (x = 9..11 m): only the
    // open one's leaf is visible, so only its three indices would be drawn. With the whole wall both are
    // hidden; before any read-back (nothing known) both leaves are returned.
    MeshPrimitive p;
    addTriangle(p, {-11, -1, -40}, 0);
    addTriangle(p, {9, -1, -40}, 0);
    std::vector<std::uint32_t> indices = p.indices;
    Box3 bounds;
    for (const glm::vec3& v : p.positions) bounds.extend(glm::dvec3(v));
    const OccludeeMesh mesh{glm::dvec3(0.0), p.positions, &indices};
    const OccludeeTree tree = occludeeTreeSortingIndices(std::span<const OccludeeMesh>(&mesh, 1), bounds, 32, 8.0, 0);
    OcclusionBuffer leftWall, fullWall, unbuilt;
    leftWall.build(depthImage(0, 0, 32, kSize, 10.0), kSize, kSize, clipFromWorld());
    fullWall.build(depthImage(0, 0, kSize, kSize, 10.0), kSize, kSize, clipFromWorld());
    std::vector<std::uint32_t> leaves;
    visibleLeaves(leftWall, tree, leaves);
    ASSERT_EQ(leaves.size(), 1u);
    ASSERT_EQ(tree.primitiveRuns(leaves[0], 0).size(), 1u);
    const IndexRun r = tree.primitiveRuns(leaves[0], 0)[0];
    ASSERT_EQ(r.count, 3u);
    EXPECT_GT(p.positions[indices[r.first]].x, 0.0f) << "the open triangle";
    leaves.clear();
    visibleLeaves(fullWall, tree, leaves);
    EXPECT_TRUE(leaves.empty());
    visibleLeaves(unbuilt, tree, leaves);
    EXPECT_EQ(leaves.size(), 2u);
}
