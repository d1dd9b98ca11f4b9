// Proximity graph (seed 002 §3.2) on tiny hand-made footprint layouts whose neighbours are known.

#include "citylod/preprocess/ProximityGraph.h"

#include <gtest/gtest.h>

#include <limits>
#include <numeric>
#include <set>
#include <utility>

using namespace citylod;

namespace {

// An axis-aligned rectangular footprint (counter-clockwise) for building `index`.
BuildingFacts box(double x0, double y0, double x1, double y1, int index) {
    BuildingFacts f;
    f.building = index;
    f.footprint = {FootprintPolygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}}};
    f.centroid = {0.5 * (x0 + x1), 0.5 * (y0 + y1)};
    return f;
}

std::vector<int> all(const std::vector<BuildingFacts>& facts) {
    std::vector<int> ids(facts.size());
    std::iota(ids.begin(), ids.end(), 0);
    return ids;
}

std::set<std::pair<int, int>> pairsOf(const ProximityGraph& g) {
    std::set<std::pair<int, int>> s;
    for (const ProximityEdge& e : g.edges) s.emplace(e.a, e.b);
    return s;
}

const ProximityEdge* edge(const ProximityGraph& g, int a, int b) {
    for (const ProximityEdge& e : g.edges)
        if (e.a == a && e.b == b) return &e;
    return nullptr;
}

Road street(std::vector<glm::dvec2> points) {
    Road r;
    r.points = std::move(points);
    return r;
}

// Row north of y = 0: buildings 0..3, 10 x 10 m, 5 m apart, at y 5..15; row south: 4..7 at y -15..-5.
std::vector<BuildingFacts> twoRows() {
    std::vector<BuildingFacts> facts;
    for (int row = 0; row < 2; ++row)
        for (int i = 0; i < 4; ++i) {
            const double x = 15.0 * i, y = row == 0 ? 5.0 : -15.0;
            facts.push_back(box(x, y, x + 10.0, y + 10.0, int(facts.size())));
        }
    return facts;
}

TEST(ProximityGraph, StreetSeparatesTwoRows) {
    const auto facts = twoRows();
    // The street runs along y = 0 well past both ends of the rows, so every triangle spanning the
    // 10 m between the rows meets it; inside a row neighbours face each other across a 5 m gap.
    const ProximityGraph g = buildProximityGraph(facts, all(facts), {street({{-50, 0}, {110, 0}})});
    const std::set<std::pair<int, int>> expected = {{0, 1}, {1, 2}, {2, 3}, {4, 5}, {5, 6}, {6, 7}};
    EXPECT_EQ(pairsOf(g), expected);
    for (const ProximityEdge& e : g.edges) {
        EXPECT_NEAR(e.gap, 5.0, 1e-9);  // wall to wall
        EXPECT_GE(e.bridgeTriangles, 2);  // the 5 x 10 m gap is at least two triangles
    }
    EXPECT_EQ(g.buildings.size(), 8u);

    // The same layout without the street links the rows too (so the street is what cuts them): each
    // building faces the one across at 10 m.
    const ProximityGraph open = buildProximityGraph(facts, all(facts), {});
    EXPECT_TRUE(pairsOf(open).count({0, 4}));
    EXPECT_TRUE(pairsOf(open).count({3, 7}));
    ASSERT_NE(edge(open, 0, 4), nullptr);
    EXPECT_NEAR(edge(open, 0, 4)->gap, 10.0, 1e-9);
}

TEST(ProximityGraph, HiddenBuildingIsNotLinkedPastTheOneInFront) {
    // N (north, 0) and H (south, 2) are 30 m wide; F (1, in front of H) is 10 m wide between them:
    //   N: [0,30] x [12,20]     F: [10,20] x [0,8]     H: [0,30] x [-12,-4]
    // Along x = 0 the corners N(0,12) and H(0,-4) see each other past F (the hull edge x = 0), so a
    // CDT edge joins them; but the only triangle on that edge has its third corner on F, so it touches
    // three buildings and is not a bridge (seed 002 Fig. 4). The same holds at x = 30. Everything else
    // between N and H is screened by F: F links to both, N and H stay unlinked.
    std::vector<BuildingFacts> facts = {box(0, 12, 30, 20, 0), box(10, 0, 20, 8, 1), box(0, -12, 30, -4, 2)};
    const ProximityGraph g = buildProximityGraph(facts, all(facts), {});
    const std::set<std::pair<int, int>> expected = {{0, 1}, {1, 2}};
    EXPECT_EQ(pairsOf(g), expected);
    ASSERT_NE(edge(g, 0, 1), nullptr);
    EXPECT_NEAR(edge(g, 0, 1)->gap, 4.0, 1e-9);  // F's top wall y = 8 to N's bottom wall y = 12
    EXPECT_NEAR(edge(g, 1, 2)->gap, 4.0, 1e-9);

    // Without F, N and H face each other directly across 16 m.
    const ProximityGraph noF = buildProximityGraph(facts, {0, 2}, {});
    ASSERT_NE(edge(noF, 0, 2), nullptr);
    EXPECT_NEAR(edge(noF, 0, 2)->gap, 16.0, 1e-9);
}

TEST(ProximityGraph, TouchingAndOverlappingFootprintsHaveGapZero) {
    // 0 and 1 share the wall x = 10 (and its two corners); 2 overlaps 1 by 2 m; 3 touches 2 with a
    // corner on the middle of 2's wall (no shared vertex); 4 is 200 m away, beyond maxGap = 60 m.
    std::vector<BuildingFacts> facts = {box(0, 0, 10, 10, 0), box(10, 0, 20, 10, 1), box(18, 0, 30, 10, 2),
                                        box(30, 5, 40, 12, 3), box(230, 0, 240, 10, 4)};
    const ProximityGraph g = buildProximityGraph(facts, all(facts), {});
    for (auto [a, b] : {std::pair{0, 1}, std::pair{1, 2}, std::pair{2, 3}}) {
        const ProximityEdge* e = edge(g, a, b);
        ASSERT_NE(e, nullptr) << a << "-" << b;
        EXPECT_EQ(e->gap, 0.0) << a << "-" << b;
    }
    for (const ProximityEdge& e : g.edges) EXPECT_NE(e.b, 4) << "building 4 is 190 m from everything";

    // A larger maxGap links the far building to its nearest neighbour, 3, across 190 m.
    ProximityOptions wide;
    wide.maxGap = 500.0;
    const ProximityGraph w = buildProximityGraph(facts, all(facts), {}, wide);
    ASSERT_NE(edge(w, 3, 4), nullptr);
    EXPECT_NEAR(edge(w, 3, 4)->gap, 190.0, 1e-9);
}

TEST(ProximityGraph, BuildingInsideAnother) {
    // A small building inside the courtyard of a ring building is its neighbour (courtyard triangles
    // are free space: nesting level 2), and one standing fully inside another footprint touches it.
    BuildingFacts ring = box(0, 0, 40, 40, 0);
    ring.footprint[0].holes = {{{10, 10}, {10, 30}, {30, 30}, {30, 10}}};
    std::vector<BuildingFacts> facts = {ring, box(15, 15, 25, 25, 1), box(2, 2, 6, 6, 2)};
    const ProximityGraph g = buildProximityGraph(facts, all(facts), {});
    ASSERT_NE(edge(g, 0, 1), nullptr);
    EXPECT_NEAR(edge(g, 0, 1)->gap, 5.0, 1e-9);
    ASSERT_NE(edge(g, 0, 2), nullptr);
    EXPECT_EQ(edge(g, 0, 2)->gap, 0.0);
    EXPECT_EQ(edge(g, 1, 2), nullptr);  // 2 is inside 0's wall mass, out of 1's sight
}

TEST(ProximityGraph, OddInputGivesNoCrash) {
    EXPECT_TRUE(buildProximityGraph({}, {}, {}).edges.empty());
    std::vector<BuildingFacts> facts = {box(0, 0, 10, 10, 0), BuildingFacts{}, box(0, 0, 10, 10, 2)};
    // Building 1 has no footprint; 0 and 2 are the same square (all corners shared): gap 0.
    // Out-of-range and repeated indices are ignored; the NaN vertex is dropped.
    facts[2].footprint[0].outer.push_back({std::numeric_limits<double>::quiet_NaN(), 3.0});
    const ProximityGraph g = buildProximityGraph(facts, {0, 1, 2, 2, 7, -1}, {street({{5, 5}})});
    EXPECT_EQ(g.buildings, (std::vector<int>{0, 1, 2}));
    ASSERT_EQ(g.edges.size(), 1u);
    EXPECT_EQ(g.edges[0].a, 0);
    EXPECT_EQ(g.edges[0].b, 2);
    EXPECT_EQ(g.edges[0].gap, 0.0);
    // A degenerate footprint (all points equal) and a single building.
    std::vector<BuildingFacts> odd = {box(0, 0, 0, 0, 0), box(5, 5, 8, 8, 1)};
    EXPECT_TRUE(buildProximityGraph(odd, {0, 1}, {}).edges.size() <= 1u);
    EXPECT_TRUE(buildProximityGraph(odd, {1}, {}).edges.empty());
}

} // namespace
