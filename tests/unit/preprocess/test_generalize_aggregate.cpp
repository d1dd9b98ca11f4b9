// Footprint aggregation (aggregateFootprints, Generalize.h) on hand-made rectangles whose groups, outlines,
// heights and volumes are known in closed form.

#include "GeneralizeShapes.h"

#include "citylod/preprocess/Generalize.h"

#include <gtest/gtest.h>

#include <algorithm>

using namespace citylod;

namespace {

FootprintPolygon rect(double x0, double y0, double x1, double y1) {
    return FootprintPolygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};
}

AggregateBuilding building(int id, FootprintPolygon footprint, double height, double groundZ = 0.0, bool landmark = false) {
    AggregateBuilding b;
    b.building = id;
    b.footprint = {std::move(footprint)};
    b.height = height;
    b.groundZ = groundZ;
    b.landmark = landmark;
    return b;
}

AggregateOptions within(double distance) {
    AggregateOptions o;
    o.distance = distance;
    return o;
}

std::vector<std::vector<int>> sortedGroups(std::vector<std::vector<int>> groups) {
    for (auto& g : groups) std::sort(g.begin(), g.end());
    std::sort(groups.begin(), groups.end());
    return groups;
}

} // namespace

TEST(FootprintAggregation, TwoHousesAcrossANarrowGapBecomeOneBox) {
    // 10 x 10 m squares 1 m apart, both 10 m tall, closing distance 2 m: dilated by 1 m they overlap, so
    // the closing fills the gap and gives back the 21 x 10 m rectangle; its prism is one box: 12 triangles
    // (2 + 2 caps, 8 walls) where the two houses had 24, volume 21 · 10 · 10 = 2100 m³.
    const std::vector<AggregateBuilding> in{building(0, rect(0, 0, 10, 10), 10), building(1, rect(11, 0, 21, 10), 10)};
    auto r = aggregateFootprints(in, within(2.0));
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(sortedGroups(r->groups), (std::vector<std::vector<int>>{{0, 1}}));
    EXPECT_TRUE(r->apart.empty());
    EXPECT_EQ(r->mesh.triangleCount(), 12u);
    EXPECT_TRUE(checkMesh(r->mesh).closedAndOriented());
    EXPECT_NEAR(signedVolume(r->mesh), 2100.0, 0.5);
    const Box3 box = r->mesh.bounds();
    EXPECT_NEAR(box.min.x, 0.0, 1e-3);
    EXPECT_NEAR(box.max.x, 21.0, 1e-3);
    EXPECT_NEAR(box.max.y, 10.0, 1e-3);
}

TEST(FootprintAggregation, AGapWiderThanTheDistanceStaysOpen) {
    // The same houses 3 m apart: the gap is wider than the 2 m closing distance, so each stays its own box
    // (two groups, 2 x 12 triangles, 2 x 1000 m³).
    const std::vector<AggregateBuilding> in{building(0, rect(0, 0, 10, 10), 10), building(1, rect(13, 0, 23, 10), 10)};
    auto r = aggregateFootprints(in, within(2.0));
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(sortedGroups(r->groups), (std::vector<std::vector<int>>{{0}, {1}}));
    EXPECT_EQ(r->mesh.triangleCount(), 24u);
    EXPECT_TRUE(checkMesh(r->mesh).closedAndOriented());
    EXPECT_NEAR(signedVolume(r->mesh), 2000.0, 0.5);
}

TEST(FootprintAggregation, HeightIsTheAreaWeightedMeanOfTheTopsOverTheLowestGround) {
    // 100 m² 10 m tall on ground 0 and 200 m² 13 m tall on ground -1, touching: the heights span 3 m, within
    // 0.25 · 13 = 3.25 m, so they join. The prism starts at the lowest ground (-1) and its top is the
    // area-weighted mean of the tops, (100 · 10 + 200 · 12) / 300 = 11.333 m, so the roof stays where the
    // roofs were whatever the ground does.
    const std::vector<AggregateBuilding> in{building(0, rect(0, 0, 10, 10), 10.0, 0.0), building(1, rect(10, 0, 30, 10), 13.0, -1.0)};
    auto r = aggregateFootprints(in, within(1.0));
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r->groups.size(), 1u);
    const Box3 box = r->mesh.bounds();
    EXPECT_NEAR(box.min.z, -1.0, 1e-9);
    EXPECT_NEAR(box.max.z, (100.0 * 10.0 + 200.0 * 12.0) / 300.0, 1e-9);
    // The larger member names the prism.
    EXPECT_EQ(r->groups.front().front(), 1);
    for (auto f : r->mesh.features) EXPECT_EQ(f, 1u);
}

TEST(FootprintAggregation, ATowerNeverJoinsTheHousesBesideIt) {
    // Houses of 10 m with a 40 m tower between them, 1 m gaps: 40 - 10 = 30 m is beyond max(2, 0.25 · 40)
    // = 10 m, so the tower stays alone; the two houses are 12 m apart, so they stay apart as well.
    const std::vector<AggregateBuilding> in{building(0, rect(0, 0, 10, 10), 10), building(1, rect(11, 0, 21, 10), 40),
                                            building(2, rect(22, 0, 32, 10), 10)};
    auto r = aggregateFootprints(in, within(2.0));
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(sortedGroups(r->groups), (std::vector<std::vector<int>>{{0}, {1}, {2}}));
}

TEST(FootprintAggregation, SmallHeightStepsCannotChainIntoOneGroup) {
    // Five touching-apart houses (1 m gaps) at 10, 12, 14, 16, 18 m. Pair by pair every step is 2 m, within
    // the tolerance, but the rule bounds the whole group: {10, 12} spans 2 <= max(2, 3); adding 14 would
    // span 4 > max(2, 3.5), so the next group starts there: {14, 16, 18} spans 4 <= max(2, 4.5).
    std::vector<AggregateBuilding> in;
    for (int i = 0; i < 5; ++i) in.push_back(building(i, rect(11.0 * i, 0, 11.0 * i + 10, 10), 10.0 + 2.0 * i));
    auto r = aggregateFootprints(in, within(2.0));
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(sortedGroups(r->groups), (std::vector<std::vector<int>>{{0, 1}, {2, 3, 4}}));
    EXPECT_TRUE(checkMesh(r->mesh).closedAndOriented());
}

TEST(FootprintAggregation, LandmarksAndBuildingsWithoutFootprintStayApart) {
    std::vector<AggregateBuilding> in{building(0, rect(0, 0, 10, 10), 10), building(1, rect(10.5, 0, 20, 10), 10, 0.0, true)};
    AggregateBuilding empty;
    empty.building = 7;
    empty.height = 5;
    in.push_back(empty);
    in.push_back(building(8, rect(0, 0, 0, 10), 5));  // no area
    auto r = aggregateFootprints(in, within(2.0));
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->apart, (std::vector<int>{1, 7, 8}));
    EXPECT_EQ(sortedGroups(r->groups), (std::vector<std::vector<int>>{{0}}));
}

TEST(FootprintAggregation, OutlinesAreSimplifiedWithinTheTolerance) {
    // A 20 x 10 m rectangle whose long south edge has a 0.3 m bump in the middle (6 vertices): the closing
    // keeps the bump (it only adds), Douglas–Peucker within d / 2 = 1 m removes it, so the prism is a box.
    FootprintPolygon bumpy{{{0, 0}, {9, 0}, {10, -0.3}, {11, 0}, {20, 0}, {20, 10}, {0, 10}}, {}};
    std::vector<AggregateBuilding> in{building(0, bumpy, 8)};
    auto r = aggregateFootprints(in, within(2.0));
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->mesh.triangleCount(), 12u);
    // With a 0.1 m tolerance the bump stays: 7 outline vertices, 5 + 5 cap and 14 wall triangles.
    AggregateOptions fine = within(2.0);
    fine.tolerance = 0.1;
    auto kept = aggregateFootprints(in, fine);
    ASSERT_TRUE(kept.ok());
    EXPECT_EQ(kept->mesh.triangleCount(), 24u);
    EXPECT_TRUE(checkMesh(kept->mesh).closedAndOriented());
}

TEST(FootprintAggregation, NarrowCourtyardsCloseAndWideOnesStay) {
    // A 40 x 40 m block around a courtyard: 20 x 20 m stays a hole (volume (1600 - 400) · 10); a 1 m wide
    // light well is narrower than d = 2 m and is filled (volume 1600 · 10).
    FootprintPolygon wide = rect(0, 0, 40, 40);
    wide.holes.push_back({{10, 10}, {10, 30}, {30, 30}, {30, 10}});
    FootprintPolygon narrow = rect(0, 0, 40, 40);
    narrow.holes.push_back({{10, 10}, {10, 30}, {11, 30}, {11, 10}});
    auto a = aggregateFootprints(std::vector<AggregateBuilding>{building(0, wide, 10)}, within(2.0));
    auto b = aggregateFootprints(std::vector<AggregateBuilding>{building(0, narrow, 10)}, within(2.0));
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_NEAR(signedVolume(a->mesh), 12000.0, 1.0);
    EXPECT_TRUE(checkMesh(a->mesh).closedAndOriented());
    EXPECT_NEAR(signedVolume(b->mesh), 16000.0, 1.0);
}

TEST(FootprintAggregation, AHouseInsideAnotherFootprintIsAtDistanceZero) {
    // A kiosk standing in a courtyard 5 m from every wall has distance 5 to the ring around it, not 0:
    // with d = 2 they stay apart. One standing on the block (inside its outer ring, no hole) is at 0.
    FootprintPolygon block = rect(0, 0, 40, 40);
    block.holes.push_back({{10, 10}, {10, 30}, {30, 30}, {30, 10}});
    auto apart = aggregateFootprints(
        std::vector<AggregateBuilding>{building(0, block, 10), building(1, rect(15, 15, 25, 25), 9)}, within(2.0));
    ASSERT_TRUE(apart.ok());
    EXPECT_EQ(apart->groups.size(), 2u);
    auto joined = aggregateFootprints(
        std::vector<AggregateBuilding>{building(0, rect(0, 0, 40, 40), 10), building(1, rect(15, 15, 25, 25), 9)}, within(2.0));
    ASSERT_TRUE(joined.ok());
    EXPECT_EQ(joined->groups.size(), 1u);
}

TEST(FootprintAggregation, BadOptionsAreInvalidInput) {
    const std::vector<AggregateBuilding> in{building(0, rect(0, 0, 10, 10), 10)};
    EXPECT_FALSE(aggregateFootprints(in, within(0.0)).ok());
    EXPECT_FALSE(aggregateFootprints(in, within(-1.0)).ok());
    AggregateOptions o = within(2.0);
    o.heightTolerance = -0.1;
    auto r = aggregateFootprints(in, o);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::InvalidInput);
}

TEST(FootprintAggregation, CallersPairsReplaceTheSweep) {
    // Three houses in a row with 1 m gaps. The caller's graph (e.g. the proximity graph, which a road
    // between 1 and 2 would cut) lists only 0-1 and a 1-2 pair whose gap is above the distance: so 0 and 1
    // join, 2 stays alone, although the sweep would have put all three in one group.
    const std::vector<AggregateBuilding> in{building(0, rect(0, 0, 10, 10), 10), building(1, rect(11, 0, 21, 10), 10),
                                            building(2, rect(22, 0, 32, 10), 10)};
    const std::vector<AggregatePair> pairs{{0, 1, 1.0}, {1, 2, 5.0}, {2, 2, 0.0}, {0, 9, 0.0}};
    auto given = aggregateFootprints(in, pairs, within(2.0));
    ASSERT_TRUE(given.ok());
    EXPECT_EQ(sortedGroups(given->groups), (std::vector<std::vector<int>>{{0, 1}, {2}}));
    auto swept = aggregateFootprints(in, within(2.0));
    ASSERT_TRUE(swept.ok());
    EXPECT_EQ(sortedGroups(swept->groups), (std::vector<std::vector<int>>{{0, 1, 2}}));
}

namespace {

// A child's box as a level-1 node would hand it up: a textured roof (texture 0, red when the image is
// missing; UVs from x and y) and flat grey walls and ground.
NodeMesh colouredBox(glm::dvec3 lo, glm::dvec3 hi, std::uint32_t feature) {
    NodeMesh m = test::boxMesh(lo, hi, feature);
    m.patchTable = {MeshPatch{0, glm::vec3(0.8f, 0.1f, 0.1f)}, MeshPatch{-1, glm::vec3(0.5f)}};
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        const bool roof = m.semantics[v] == SemanticClass::Roof;
        m.patches[v] = roof ? 0u : 1u;
        m.uvs[v] = roof ? glm::vec2(float(m.positions[v].x / 40.0), float(m.positions[v].y / 40.0)) : glm::vec2(0.0f);
    }
    return m;
}

BuildingFacts factsOf(int building, FootprintPolygon footprint, double height) {
    BuildingFacts f;
    f.building = building;
    f.footprintArea = 100.0;
    f.footprint = {std::move(footprint)};
    f.groundZ = 0.0;
    f.topZ = height;
    f.height = height;
    return f;
}

} // namespace

TEST(AggregateOperator, MergesNeighboursKeepsLandmarksAndGivesRoofsTheRoofColour) {
    // Houses 0 (100 m², 10 m) and 1 (120 m², 12 m) 1 m apart, a landmark 2 one metre further. The node
    // spans 34 x 10 x 12 m (diagonal 37.4 m); at tau 10 a pixel is 37.4 / 11 = 3.4 m there, so aggregate:1
    // closes the 1 m gap: the houses become one 12-triangle box whose top is their area-weighted mean,
    // (100 · 10 + 120 · 12) / 220 = 11.09 m, named after the larger house; the landmark keeps its own 12
    // triangles; the children had 36. The merged roof takes the roofs' appearance (texture 0; flat in its
    // mean colour, since each roof triangle spans both houses' roofs, which are different source surfaces)
    // and the walls the walls' grey.
    ClusteringResult clustering;
    clustering.facts = {factsOf(0, rect(0, 0, 10, 10), 10), factsOf(1, rect(11, 0, 23, 10), 12), factsOf(2, rect(24, 0, 34, 10), 11)};
    clustering.landmark = {false, false, true};
    clustering.proximity = {ProximityEdge{0, 1, 1.0, 2}, ProximityEdge{1, 2, 1.0, 2}};
    clustering.tree.levels = 4;
    GeneralizeContext context;
    context.clustering = &clustering;
    context.tau = 10.0;
    auto op = makeNamedOperator("aggregate:1", 3, HlodOptions{}, context);
    ASSERT_TRUE(op.ok()) << op.error().message;
    EXPECT_EQ(op->name, "aggregate:1");
    const NodeMesh a = colouredBox({0, 0, 0}, {10, 10, 10}, 0), b = colouredBox({11, 0, 0}, {23, 10, 12}, 1),
                   c = colouredBox({24, 0, 0}, {34, 10, 11}, 2);
    const NodeMesh* children[] = {&a, &b, &c};
    OperatorInput in;
    in.level = 3;
    in.children = children;
    in.buildings = {0, 1, 2};
    auto mesh = op->apply(in);
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    EXPECT_EQ(mesh->triangleCount(), 24u);
    EXPECT_TRUE(checkMesh(*mesh).closedAndOriented());
    std::size_t landmarkTriangles = 0, roofTriangles = 0;
    for (std::size_t t = 0; t < mesh->triangleCount(); ++t) {
        const std::uint32_t v = mesh->indices[3 * t];
        if (mesh->features[v] == 2) {
            ++landmarkTriangles;
            continue;
        }
        EXPECT_EQ(mesh->features[v], 1u);
        const glm::vec3 colour = mesh->patchTable[mesh->patches[v]].color;
        const bool roof = mesh->semantics[v] == SemanticClass::Roof;
        const MeshPatch& patch = mesh->patchTable[mesh->patches[v]];
        if (roof) {
            ++roofTriangles;
            EXPECT_NEAR(mesh->positions[v].z, 2440.0 / 220.0, 1e-9);
            EXPECT_EQ(patch.texture, 0) << "triangle " << t;
        }
        EXPECT_NEAR(colour.x, roof ? 0.8f : 0.5f, 1e-6) << "triangle " << t << (roof ? " (roof)" : " (wall/ground)");
    }
    EXPECT_EQ(landmarkTriangles, 12u);
    EXPECT_EQ(roofTriangles, 2u);
}
