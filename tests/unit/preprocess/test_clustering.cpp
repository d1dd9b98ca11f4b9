// Texture classes, landmarks, Gestalt grouping and the cluster tree on hand-made facts and graphs (the
// proximity graph and road cells are tested on their own; here they are given).

#include "citylod/preprocess/Clustering.h"

#include <gtest/gtest.h>

#include <set>

using namespace citylod;

namespace {

// A square building of side `s` centred at (x, y), `h` high, roof of hue `hue`.
BuildingFacts facts(int id, double x, double y, double h, double hue = 0.0, double s = 8.0) {
    BuildingFacts f;
    f.building = id;
    f.centroid = {x, y};
    f.height = h;
    f.topZ = h;
    f.footprintArea = s * s;
    f.footprint = {{{{x - s / 2, y - s / 2}, {x + s / 2, y - s / 2}, {x + s / 2, y + s / 2}, {x - s / 2, y + s / 2}}, {}}};
    f.roof.hueMean = hue;
    f.roof.saturationMean = 0.8;
    f.roof.valueMean = 0.6;
    f.roof.hueDeviation = 5.0;
    f.roof.fromTexture = true;
    return f;
}

ProximityGraph graphOf(std::vector<int> buildings, std::vector<ProximityEdge> edges) {
    ProximityGraph g;
    g.buildings = std::move(buildings);
    for (auto& e : edges)
        if (e.a > e.b) std::swap(e.a, e.b);
    std::sort(edges.begin(), edges.end(), [](auto& x, auto& y) { return std::pair(x.a, x.b) < std::pair(y.a, y.b); });
    g.edges = std::move(edges);
    return g;
}

std::vector<int> iota(int n) {
    std::vector<int> v(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) v[std::size_t(i)] = i;
    return v;
}

std::set<int> groupOf(const GestaltResult& r, int b) {
    for (const auto& g : r.groups)
        if (std::find(g.begin(), g.end(), b) != g.end()) return {g.begin(), g.end()};
    return {};
}

} // namespace

TEST(TextureClasses, RedAndBlueRoofsAreTwoClasses) {
    std::vector<BuildingFacts> f;
    for (int i = 0; i < 12; ++i) f.push_back(facts(i, i * 10.0, 0, 10, i < 6 ? 2.0 * (i % 3) : 240.0 + 2.0 * (i % 3)));
    const auto c = classifyRoofTextures(f, iota(12));
    for (int i = 1; i < 6; ++i) EXPECT_EQ(c[std::size_t(i)], c[0]);
    for (int i = 7; i < 12; ++i) EXPECT_EQ(c[std::size_t(i)], c[6]);
    EXPECT_NE(c[0], c[6]);
}

TEST(TextureClasses, OneTextureWithNoiseIsOneClass) {
    // Hues 0..8 degrees: the same roof texture sampled with small differences, not different styles.
    std::vector<BuildingFacts> f;
    for (int i = 0; i < 12; ++i) f.push_back(facts(i, i * 10.0, 0, 10, double(i % 5) * 2.0));
    const auto c = classifyRoofTextures(f, iota(12));
    for (int v : c) EXPECT_EQ(v, 0);
}

TEST(TextureClasses, SameSeedSameClasses) {
    std::vector<BuildingFacts> f;
    for (int i = 0; i < 30; ++i) f.push_back(facts(i, i * 10.0, 0, 10, double((i * 37) % 360)));
    EXPECT_EQ(classifyRoofTextures(f, iota(30)), classifyRoofTextures(f, iota(30)));
}

TEST(Landmarks, TowerAmongLowBuildingsIsALandmark) {
    // Six 10 m buildings in a chain and a 50 m tower in the middle: its neighbours average 10 m, 40 m less.
    std::vector<BuildingFacts> f;
    for (int i = 0; i < 7; ++i) f.push_back(facts(i, i * 10.0, 0, i == 3 ? 50.0 : 10.0));
    std::vector<ProximityEdge> edges;
    for (int i = 0; i + 1 < 7; ++i) edges.push_back({i, i + 1, 2.0, 1});
    const auto g = graphOf(iota(7), edges);
    const auto l = detectLandmarks(f, iota(7), g);
    for (int i = 0; i < 7; ++i) EXPECT_EQ(l[std::size_t(i)], i == 3) << i;
}

TEST(Landmarks, LowBuildingBetweenTowersOnlyWithTheAbsoluteRule) {
    std::vector<BuildingFacts> f{facts(0, 0, 0, 40), facts(1, 10, 0, 8), facts(2, 20, 0, 40)};
    const auto g = graphOf(iota(3), {{0, 1, 2.0, 1}, {1, 2, 2.0, 1}});
    EXPECT_FALSE(detectLandmarks(f, iota(3), g)[1]);
    LandmarkOptions abs;
    abs.absoluteDifference = true;
    EXPECT_TRUE(detectLandmarks(f, iota(3), g, abs)[1]);
}

TEST(Gestalt, TwoRowsAcrossAStreetAreTwoGroups) {
    // Rows of five at y = 0 and y = 20, 10 m apart along x: within-row gaps 2 m, across 12 m. The MST
    // links the rows once; walking a row, that link turns 90 degrees, more than the 60 degree cut.
    std::vector<BuildingFacts> f;
    std::vector<ProximityEdge> edges;
    for (int row = 0; row < 2; ++row)
        for (int i = 0; i < 5; ++i) f.push_back(facts(row * 5 + i, i * 10.0, row * 20.0, 10));
    for (int row = 0; row < 2; ++row)
        for (int i = 0; i + 1 < 5; ++i) edges.push_back({row * 5 + i, row * 5 + i + 1, 2.0, 3});
    for (int i = 0; i < 5; ++i) edges.push_back({i, 5 + i, 12.0, 2});
    const auto g = graphOf(iota(10), edges);
    const auto r = gestaltGroups(f, g, std::vector<int>(10, 0), std::vector<bool>(10, false));
    ASSERT_EQ(r.groups.size(), 2u);
    EXPECT_EQ(groupOf(r, 0), (std::set<int>{0, 1, 2, 3, 4}));
    EXPECT_EQ(groupOf(r, 9), (std::set<int>{5, 6, 7, 8, 9}));
}

TEST(Gestalt, DifferentRoofClassesSplitARow) {
    std::vector<BuildingFacts> f;
    std::vector<ProximityEdge> edges;
    for (int i = 0; i < 6; ++i) f.push_back(facts(i, i * 10.0, 0, 10));
    for (int i = 0; i + 1 < 6; ++i) edges.push_back({i, i + 1, 2.0, 3});
    const auto g = graphOf(iota(6), edges);
    const auto split = gestaltGroups(f, g, {0, 0, 0, 1, 1, 1}, std::vector<bool>(6, false));
    EXPECT_EQ(split.groups.size(), 2u);
    const auto whole = gestaltGroups(f, g, std::vector<int>(6, 0), std::vector<bool>(6, false));
    EXPECT_EQ(whole.groups.size(), 1u);
}

TEST(Gestalt, LandmarkStaysAlone) {
    std::vector<BuildingFacts> f;
    std::vector<ProximityEdge> edges;
    for (int i = 0; i < 5; ++i) f.push_back(facts(i, i * 10.0, 0, i == 2 ? 50.0 : 10.0));
    for (int i = 0; i + 1 < 5; ++i) edges.push_back({i, i + 1, 2.0, 3});
    const auto r = gestaltGroups(f, graphOf(iota(5), edges), std::vector<int>(5, 0), {false, false, true, false, false});
    EXPECT_EQ(groupOf(r, 2), (std::set<int>{2}));
    EXPECT_EQ(groupOf(r, 0), (std::set<int>{0, 1}));
}

TEST(Gestalt, LargeRowsAreSplitToTheGroupBound) {
    std::vector<BuildingFacts> f;
    std::vector<ProximityEdge> edges;
    for (int i = 0; i < 30; ++i) f.push_back(facts(i, i * 10.0, 0, 10));
    for (int i = 0; i + 1 < 30; ++i) edges.push_back({i, i + 1, 2.0 + (i == 14 ? 1.0 : 0.0), 3});
    GestaltOptions o;
    o.maxGroupSize = 20;
    const auto r = gestaltGroups(f, graphOf(iota(30), edges), std::vector<int>(30, 0), std::vector<bool>(30, false), o);
    ASSERT_EQ(r.groups.size(), 2u);
    for (const auto& g : r.groups) EXPECT_LE(g.size(), 20u);
    EXPECT_EQ(groupOf(r, 14), groupOf(r, 0));  // cut at the longest edge (14-15)
}

namespace {
// For every level L, the nodes at or below L whose parent is above L must partition the buildings.
void expectPartitionAtEveryLevel(const ClusterTree& t, std::size_t buildingCount) {
    for (int level = 0; level < t.levels; ++level) {
        std::vector<int> count(buildingCount, 0);
        for (const auto& n : t.nodes) {
            const bool cut = n.level <= level && (n.parent < 0 || t.nodes[std::size_t(n.parent)].level > level);
            if (cut)
                for (int b : n.buildings) ++count[std::size_t(b)];
        }
        for (std::size_t b = 0; b < buildingCount; ++b) EXPECT_EQ(count[b], 1) << "building " << b << " level " << level;
    }
}
} // namespace

TEST(ClusterTree, CellsOverGroupsAndLandmarkStaysALeafUpToTheCell) {
    // Two finest cells (west, east) inside one coarse cell. West: a group {0,1,2} and the landmark 3;
    // east: group {4,5}.
    std::vector<BuildingFacts> f;
    for (int i = 0; i < 6; ++i) f.push_back(facts(i, i < 4 ? i * 10.0 : 100.0 + i * 10.0, 0, i == 3 ? 60.0 : 10.0));
    RoadCellHierarchy cells;
    RoadCellPartition fine;
    fine.maxHierarchy = 3;
    fine.cellOfBuilding = {0, 0, 0, 0, 1, 1};
    fine.cells.resize(2);
    RoadCellPartition coarse;
    coarse.maxHierarchy = 1;
    coarse.cellOfBuilding = {0, 0, 0, 0, 0, 0};
    coarse.cells.resize(1);
    cells.levels = {fine, coarse};
    const std::vector<bool> landmark{false, false, false, true, false, false};
    const ClusterTree t = buildClusterTree(f, {{0, 1, 2}, {3}, {4, 5}}, landmark, cells, {}, ClusterOptions{});
    expectPartitionAtEveryLevel(t, 6);
    const ClusterNode& tower = t.nodes[std::size_t(t.leafOfBuilding[3])];
    ASSERT_GE(tower.parent, 0);
    EXPECT_EQ(t.nodes[std::size_t(tower.parent)].level, 2);  // its parent is the west cell, not a group
    EXPECT_TRUE(tower.landmark);
    EXPECT_EQ(t.nodes[std::size_t(t.root)].buildings.size(), 6u);
    EXPECT_TRUE(t.fallback.empty());
}

TEST(ClusterTree, FanOutIsBounded) {
    std::vector<BuildingFacts> f;
    std::vector<std::vector<int>> groups;
    for (int i = 0; i < 100; ++i) {
        f.push_back(facts(i, (i % 10) * 20.0, (i / 10) * 20.0, 10));
        groups.push_back({i});
    }
    ClusterOptions o;
    o.tree.maxChildren = 8;
    const ClusterTree t = buildClusterTree(f, groups, std::vector<bool>(100, false), {}, {}, o);
    for (const auto& n : t.nodes) EXPECT_LE(n.children.size(), 8u);
    expectPartitionAtEveryLevel(t, 100);
    EXPECT_FALSE(t.fallback.empty());  // no roads, no proximity: says it used a spatial split
}

TEST(ClusterTree, WithoutRoadsSingleLinkBuildsLevels) {
    // Two tight clusters 200 m apart: single-link at 15/40/100 m joins within each, not across.
    std::vector<BuildingFacts> f;
    std::vector<ProximityEdge> prox;
    std::vector<std::vector<int>> groups;
    for (int i = 0; i < 8; ++i) {
        f.push_back(facts(i, (i < 4 ? 0.0 : 200.0) + (i % 4) * 30.0, 0, 10));
        groups.push_back({i});
        if (i % 4) prox.push_back({i - 1, i, 22.0, 1});
    }
    const ClusterTree t = buildClusterTree(f, groups, std::vector<bool>(8, false), {}, prox, ClusterOptions{});
    expectPartitionAtEveryLevel(t, 8);
    EXPECT_NE(t.fallback.find("single-link"), std::string::npos);
    const auto& root = t.nodes[std::size_t(t.root)];
    ASSERT_EQ(root.children.size(), 2u);
    EXPECT_EQ(t.nodes[std::size_t(root.children[0])].buildings.size(), 4u);
}
