// Road cells (seed 001 §21.3.1.1) on tiny hand-made street layouts whose faces can be counted by eye,
// plus a smoke test on Vienna's real streets.

#include "ImageCompare.h"
#include "citylod/preprocess/RoadCells.h"
#include "citylod/preprocess/RoadNetwork.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

using namespace citylod;

namespace {

Road road(std::vector<glm::dvec2> points, int hierarchy) {
    Road r;
    r.points = std::move(points);
    r.hierarchy = hierarchy;
    return r;
}

BuildingFacts at(double x, double y, int index) {
    BuildingFacts f;
    f.building = index;
    f.centroid = {x, y};
    return f;
}

double ringArea(const std::vector<glm::dvec2>& ring) {
    double a = 0.0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const glm::dvec2 p = ring[i], q = ring[(i + 1) % ring.size()];
        a += p.x * q.y - q.x * p.y;
    }
    return 0.5 * a;
}

// A square ring road (hierarchy 1) around [-100, 100]^2 and two residential streets (hierarchy 3)
// along x = 0 and y = 0 that overshoot the ring by 20 m (the overshoots are antennas of the outer face).
std::vector<Road> crossLayout() {
    return {road({{-100, -100}, {100, -100}, {100, 100}, {-100, 100}, {-100, -100}}, 1),
            road({{0, -120}, {0, 120}}, 3), road({{-120, 0}, {120, 0}}, 3)};
}

// Two buildings per quadrant and one outside the ring.
std::vector<BuildingFacts> crossBuildings() {
    std::vector<BuildingFacts> facts;
    const double q[4][2] = {{50, 50}, {-50, 50}, {-50, -50}, {50, -50}};
    for (auto& c : q) {
        facts.push_back(at(c[0], c[1], int(facts.size())));
        facts.push_back(at(c[0] * 0.5, c[1] * 1.5, int(facts.size())));
    }
    facts.push_back(at(300, 10, int(facts.size())));
    return facts;
}

TEST(RoadCells, CrossInsideRingGivesFourCellsAndOneCoarseParent) {
    const auto facts = crossBuildings();
    auto result = buildRoadCells(crossLayout(), facts);
    ASSERT_TRUE(result.ok()) << result.error().message;
    const RoadCellHierarchy& h = *result;
    // Thresholds 1000 (all roads) and 2 (the ring only) differ; 1 repeats the ring and 0 selects nothing,
    // so both are skipped: two levels.
    ASSERT_EQ(h.levels.size(), 2u);
    const RoadCellPartition& fine = h.levels[0];
    const RoadCellPartition& coarse = h.levels[1];
    EXPECT_EQ(fine.maxHierarchy, 3);
    EXPECT_EQ(coarse.maxHierarchy, 1);

    // The two streets cut the 200 x 200 square into four 100 x 100 quadrants, plus the outer face.
    ASSERT_EQ(fine.cells.size(), 5u);
    EXPECT_TRUE(fine.cells[0].unbounded);
    EXPECT_TRUE(fine.cells[0].boundary.outer.empty());
    for (std::size_t c = 1; c < fine.cells.size(); ++c) {
        EXPECT_FALSE(fine.cells[c].unbounded);
        EXPECT_NEAR(ringArea(fine.cells[c].boundary.outer), 10000.0, 1e-6);  // counter-clockwise, so > 0
        EXPECT_TRUE(fine.cells[c].boundary.holes.empty());
        // Both buildings of a quadrant share its cell, and the cell holds nothing else.
        ASSERT_EQ(fine.cells[c].buildings.size(), 2u);
        const int a = fine.cells[c].buildings[0], b = fine.cells[c].buildings[1];
        EXPECT_EQ(a / 2, b / 2);
    }
    // The outer face's hole is the ring road (the antennas are not part of it): clockwise, 200 x 200.
    ASSERT_EQ(fine.cells[0].boundary.holes.size(), 1u);
    EXPECT_NEAR(ringArea(fine.cells[0].boundary.holes[0]), -40000.0, 1e-6);
    EXPECT_EQ(fine.cells[0].buildings, std::vector<int>{8});

    // Every building lands in exactly one cell per level, and cellOfBuilding agrees with the cell lists.
    for (const RoadCellPartition& level : h.levels) {
        std::multiset<int> seen;
        for (std::size_t c = 0; c < level.cells.size(); ++c)
            for (int b : level.cells[c].buildings) {
                seen.insert(b);
                EXPECT_EQ(level.cellOfBuilding[std::size_t(b)], int(c));
            }
        EXPECT_EQ(seen.size(), facts.size());
        EXPECT_EQ(std::set<int>(seen.begin(), seen.end()).size(), facts.size());
    }

    // Only the ring: one bounded cell, the parent of all four quadrants; outside stays outside.
    ASSERT_EQ(coarse.cells.size(), 2u);
    EXPECT_NEAR(ringArea(coarse.cells[1].boundary.outer), 40000.0, 1e-6);
    EXPECT_EQ(coarse.cells[1].buildings.size(), 8u);
    for (std::size_t c = 1; c < fine.cells.size(); ++c) EXPECT_EQ(fine.cells[c].parent, 1);
    EXPECT_EQ(fine.cells[0].parent, 0);
    for (const RoadCell& c : coarse.cells) EXPECT_EQ(c.parent, -1);
}

TEST(RoadCells, DeadEndAndIsolatedStreetDoNotSplitACell) {
    // A dead end from the ring's south side to the centre, and a short street that touches nothing:
    // both have the same face on either side, so the square stays one cell without holes.
    std::vector<Road> roads = {road({{-100, -100}, {100, -100}, {100, 100}, {-100, 100}, {-100, -100}}, 3),
                               road({{0, -100}, {0, 0}}, 3), road({{30, 30}, {60, 40}, {70, 70}}, 3)};
    std::vector<BuildingFacts> facts = {at(-50, 0, 0), at(50, 0, 1), at(10, -50, 2)};
    auto result = buildRoadCells(roads, facts);
    ASSERT_TRUE(result.ok());
    ASSERT_EQ(result->levels.size(), 1u);
    const RoadCellPartition& p = result->levels[0];
    ASSERT_EQ(p.cells.size(), 2u);
    EXPECT_NEAR(ringArea(p.cells[1].boundary.outer), 40000.0, 1e-6);
    EXPECT_EQ(p.cells[1].boundary.outer.size(), 5u);  // 4 corners + the dead end's foot on the south side
    EXPECT_TRUE(p.cells[1].boundary.holes.empty());
    EXPECT_EQ(p.cells[1].buildings, (std::vector<int>{0, 1, 2}));
}

TEST(RoadCells, IslandBlockBecomesAHole) {
    // A closed loop inside the ring, not connected to it: the ring's face gets one clockwise hole and
    // the loop's inside is its own cell.
    std::vector<Road> roads = {road({{-100, -100}, {100, -100}, {100, 100}, {-100, 100}, {-100, -100}}, 3),
                               road({{-10, -10}, {10, -10}, {10, 10}, {-10, 10}, {-10, -10}}, 3)};
    auto result = buildRoadCells(roads, {at(0, 0, 0), at(50, 50, 1)});
    ASSERT_TRUE(result.ok());
    const RoadCellPartition& p = result->levels.at(0);
    ASSERT_EQ(p.cells.size(), 3u);
    int ringCell = -1, islandCell = -1;
    for (std::size_t c = 1; c < 3; ++c)
        (std::abs(ringArea(p.cells[c].boundary.outer) - 40000.0) < 1e-6 ? ringCell : islandCell) = int(c);
    ASSERT_GE(ringCell, 1);
    ASSERT_GE(islandCell, 1);
    ASSERT_EQ(p.cells[std::size_t(ringCell)].boundary.holes.size(), 1u);
    EXPECT_NEAR(ringArea(p.cells[std::size_t(ringCell)].boundary.holes[0]), -400.0, 1e-6);
    EXPECT_EQ(p.cellOfBuilding, (std::vector<int>{islandCell, ringCell}));
}

TEST(RoadCells, NearlyConcurrentStreetsLeaveNoSliverCell) {
    // A diagonal through the cross passes 1 mm above the crossing at the origin: the three streets
    // bound a triangle of about 1 mm. The diagonal halves the south-west and north-east quadrants
    // (6 blocks); the sliver joins a neighbour instead of becoming a 7th cell.
    std::vector<Road> roads = crossLayout();
    roads.push_back(road({{-100, -99.999}, {100, 100.001}}, 3));
    auto result = buildRoadCells(roads, {});
    ASSERT_TRUE(result.ok());
    const RoadCellPartition& p = result->levels.at(0);
    EXPECT_EQ(p.cells.size(), 7u);
    double total = 0.0;
    for (const RoadCell& c : p.cells) {
        if (c.unbounded) continue;
        const double a = ringArea(c.boundary.outer);
        EXPECT_GT(a, 4000.0);  // half quadrants and quadrants only
        total += a;
    }
    EXPECT_NEAR(total, 40000.0, 0.01);
}

TEST(RoadCells, NoRoadsGiveAnEmptyHierarchy) {
    auto result = buildRoadCells({}, {at(0, 0, 0)});
    ASSERT_TRUE(result.ok());
    EXPECT_TRUE(result->levels.empty());
    // Roads that collapse to a point under the snap tolerance are no roads either.
    auto collapsed = buildRoadCells({road({{0, 0}, {0.1, 0.1}}, 3), road({{5, 5}}, 3)}, {at(0, 0, 0)});
    ASSERT_TRUE(collapsed.ok());
    EXPECT_TRUE(collapsed->levels.empty());
}

TEST(RoadCells, OddInputDoesNotBreakTheArrangement) {
    // A single road: only the outer face, which holds every building.
    auto single = buildRoadCells({road({{0, 0}, {100, 0}}, 3)}, {at(5, 5, 0), at(-5, -5, 1)});
    ASSERT_TRUE(single.ok());
    ASSERT_EQ(single->levels.at(0).cells.size(), 1u);
    EXPECT_EQ(single->levels[0].cells[0].buildings.size(), 2u);

    // The cross layout with every road given twice, one overlapping street piece with a duplicated
    // point, a stub leaving the ring outwards (an antenna), and a new street in the south-east quadrant
    // whose ends stop 0.3 m short of the ring and 0.2 m short of the east-west street: the 0.5 m snap
    // closes both undershoots, so that quadrant splits in two and there are 5 bounded cells + outside.
    std::vector<Road> roads = crossLayout();
    for (const Road& r : crossLayout()) roads.push_back(r);
    roads.push_back(road({{0, -50}, {0, -50}, {0, 50}}, 3));
    roads.push_back(road({{-100, 50}, {-100.3, 50}}, 3));
    roads.push_back(road({{70, -99.7}, {70, -0.2}}, 3));
    auto result = buildRoadCells(roads, crossBuildings());
    ASSERT_TRUE(result.ok());
    const RoadCellPartition& p = result->levels.at(0);
    ASSERT_EQ(p.cells.size(), 6u);
    double bounded = 0.0;
    for (const RoadCell& c : p.cells) bounded += c.unbounded ? 0.0 : ringArea(c.boundary.outer);
    EXPECT_NEAR(bounded, 40000.0, 1.0);  // the cells still tile the square (up to the 0.1 m overshoots)
    // Both south-east buildings, (50, -50) and (25, -75), lie west of x = 70: still one cell, of
    // 70 x 100 m; the 30 x 100 m strip east of the new street is empty.
    EXPECT_EQ(p.cellOfBuilding[6], p.cellOfBuilding[7]);
    EXPECT_NEAR(ringArea(p.cells[std::size_t(p.cellOfBuilding[6])].boundary.outer), 7000.0, 1.0);
    int strips = 0;
    for (const RoadCell& c : p.cells)
        if (!c.unbounded && std::abs(ringArea(c.boundary.outer) - 3000.0) < 1.0 && c.buildings.empty()) ++strips;
    EXPECT_EQ(strips, 1);

    // Non-finite coordinates are the one invalid input.
    auto bad = buildRoadCells({road({{0, 0}, {std::numeric_limits<double>::quiet_NaN(), 1}}, 3)}, {});
    ASSERT_FALSE(bad.ok());
    EXPECT_EQ(bad.error().code, ErrorCode::InvalidInput);
}

TEST(RoadCells, ViennaStreets) {
    CITYLOD_REQUIRE_SHARED_FILE(path, "roads/vienna/vienna-streets.geojson");
    auto model = readRoadsGeoJson(path);
    ASSERT_TRUE(model.ok()) << model.error().message;
    // A building every 50 m over the streets' extent, so every level has something to locate.
    Box3 box;
    for (const Road& r : model->roads)
        for (glm::dvec2 p : r.points) box.extend(glm::dvec3(p, 0.0));
    std::vector<BuildingFacts> facts;
    for (double x = box.min.x; x < box.max.x; x += 50.0)
        for (double y = box.min.y; y < box.max.y; y += 50.0) facts.push_back(at(x, y, int(facts.size())));

    const auto start = std::chrono::steady_clock::now();
    auto result = buildRoadCells(model->roads, facts);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(result.ok()) << result.error().message;
    ASSERT_GE(result->levels.size(), 2u);
    std::string summary;
    for (std::size_t l = 0; l < result->levels.size(); ++l) {
        const RoadCellPartition& p = result->levels[l];
        summary += " level " + std::to_string(l) + " (hierarchy <= " + std::to_string(p.maxHierarchy) +
                   "): " + std::to_string(p.cells.size()) + " cells;";
        if (l > 0) {
            EXPECT_LT(p.cells.size(), result->levels[l - 1].cells.size());  // coarser: fewer cells
        }
        std::size_t located = 0;
        for (const RoadCell& c : p.cells) located += c.buildings.size();
        EXPECT_EQ(located, facts.size());
    }
    // Parents nest: a building's cell at level l+1 is the parent of its cell at level l.
    for (std::size_t l = 0; l + 1 < result->levels.size(); ++l)
        for (std::size_t b = 0; b < facts.size(); b += 97)
            EXPECT_EQ(result->levels[l].cells[std::size_t(result->levels[l].cellOfBuilding[b])].parent,
                      result->levels[l + 1].cellOfBuilding[b]);
    std::printf("vienna: %zu roads, %zu points located, %.3f s:%s\n", model->roads.size(), facts.size(), seconds,
                summary.c_str());
}

} // namespace
