// Roof primitives (seed 003): facade planes, snapping, the 50 % overlap test, the matcher on generated
// buildings whose roofs are known (citylod generate's plan), and closed output for every generated shape.

#include "GeneralizeShapes.h"
#include "ImageCompare.h"

#include "citylod/preprocess/CloseVolumes.h"
#include "citylod/preprocess/Generalize.h"
#include "citylod/preprocess/Generate.h"
#include "citylod/preprocess/Readers.h"
#include "citylod/preprocess/Triangulate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>
#include <numbers>

using namespace citylod;
using citylod::test::boxMesh;
using citylod::test::prismMesh;

namespace {

// The Building solid of a generated building as a NodeMesh (surfaces triangulated, vertices per surface).
NodeMesh generatedMesh(const gen::DistrictPlan& plan, std::size_t index, std::uint32_t feature) {
    NodeMesh m;
    m.patchTable.push_back(MeshPatch{});
    const auto objects = gen::buildFeature(plan, index);
    for (const gen::GenSurface& s : objects.front().solids.at(0)) {
        Surface surface;
        surface.rings = s.rings;
        if (!triangulateSurface(surface)) continue;
        const auto base = std::uint32_t(m.positions.size());
        for (const auto& ring : s.rings)
            for (const glm::dvec3& p : ring) {
                m.positions.push_back(p);
                m.normals.emplace_back(0, 0, 1);
                m.uvs.emplace_back(0.0f);
                m.features.push_back(feature);
                m.semantics.push_back(s.semantic);
                m.patches.push_back(0);
            }
        for (const auto& t : surface.triangles) m.indices.insert(m.indices.end(), {base + t[0], base + t[1], base + t[2]});
    }
    return m;
}

double angleBetween(glm::dvec2 a, glm::dvec2 b) {
    return std::acos(std::clamp(std::abs(glm::dot(a, b)), 0.0, 1.0)) * 180.0 / std::numbers::pi;
}

FacadePlane plane(double degrees, double offset, double importance) {
    FacadePlane p;
    const double r = degrees * std::numbers::pi / 180.0;
    p.normal = {std::cos(r), std::sin(r)};
    p.centroid = offset * p.normal;
    p.offset = offset;
    p.importance = importance;
    return p;
}

void expectClosed(const NodeMesh& m, const std::string& what) {
    const MeshCheck c = checkMesh(m);
    EXPECT_TRUE(c.closedAndOriented()) << what << ": boundary " << c.boundaryEdges << ", non-manifold " << c.nonManifoldEdges
                                       << ", inconsistent " << c.inconsistentEdges << ", degenerate " << c.degenerateTriangles;
    EXPECT_GT(signedVolume(m), 0.0) << what;
}

} // namespace

TEST(RoofPrimitives, BoxGivesFourFacadePlanesAndOneBuildingCell) {
    // A 20 x 10 x 6 m box: four walls, each its own buffer (they are 10 and 20 m apart, more than g = 2),
    // importance = wall area (120 m² for the long sides, 60 m² for the short ones). The four planes cut
    // the box of twice the footprint's size into 3 x 3 cells; only the middle one overlaps the footprint.
    const NodeMesh box = boxMesh({0, 0, 0}, {20, 10, 6});
    std::vector<FacadePlane> planes = facadePlanes(box);
    ASSERT_EQ(planes.size(), 4u);
    EXPECT_NEAR(planes[0].importance, 120.0, 1e-9);
    EXPECT_NEAR(planes[3].importance, 60.0, 1e-9);
    snapFacadePlanes(planes);
    const auto cells = decomposeGroundPlan(box, planes);
    EXPECT_EQ(cells.size(), 9u);
    int building = 0;
    for (const GroundCell& c : cells) {
        if (!c.building) continue;
        ++building;
        EXPECT_NEAR(c.overlap, 1.0, 1e-9);
    }
    EXPECT_EQ(building, 1);
}

TEST(RoofPrimitives, FacadeDetailNarrowerThanGIsMergedIntoTheBigWall) {
    // A 20 x 10 x 6 m block with a 4 m wide notch, 1.5 m deep, in its north side. The notch's back wall
    // (y = 8.5) and its two 1.5 m side walls lie inside the buffer of the north wall (y = 10) grown to
    // g = 2, so they make no planes of their own: 4 planes. The north plane is the area-weighted average of
    // the parallel walls in its buffer: (16 m · 10 + 4 m · 8.5) / 20 m = 9.7.
    const NodeMesh notched = prismMesh({{0, 0}, {20, 0}, {20, 10}, {12, 10}, {12, 8.5}, {8, 8.5}, {8, 10}, {0, 10}}, 0.0, 6.0);
    std::vector<FacadePlane> planes = facadePlanes(notched);
    ASSERT_EQ(planes.size(), 4u);
    bool north = false;
    for (const FacadePlane& p : planes)
        if (std::abs(p.normal.y) > 0.99 && p.centroid.y > 5.0) {
            north = true;
            EXPECT_NEAR(std::abs(p.offset), 9.7, 1e-9);
        }
    EXPECT_TRUE(north);
    // With g = 1 the notch (1.5 m deep) is larger than g and keeps its planes.
    RoofPrimitiveOptions fine;
    fine.distance = 1.0;
    EXPECT_GT(facadePlanes(notched, fine).size(), 4u);
}

TEST(RoofPrimitives, SnappingThresholds) {
    // Against the most important plane (normal along x): 29° off is made parallel (< 30°), 31° is not;
    // 81° (9° short of a right angle, < 10°) is made rectangular, 79° is not. Snapping rotates a plane about
    // its centroid, so the snapped plane still passes through it.
    for (const auto& [degrees, parallel, rectangular] :
         std::vector<std::tuple<double, bool, bool>>{{29.0, true, false}, {31.0, false, false}, {81.0, false, true}, {79.0, false, false}}) {
        std::vector<FacadePlane> planes{plane(0.0, 0.0, 100.0), plane(degrees, 20.0, 10.0)};
        const glm::dvec2 centroid = planes[1].centroid;
        snapFacadePlanes(planes);
        ASSERT_EQ(planes.size(), 2u) << degrees;
        const double a = angleBetween(planes[0].normal, planes[1].normal);
        if (parallel) EXPECT_NEAR(a, 0.0, 1e-9) << degrees;
        else if (rectangular) EXPECT_NEAR(a, 90.0, 1e-9) << degrees;
        else EXPECT_NEAR(a, degrees, 1e-9) << degrees;
        EXPECT_NEAR(glm::dot(planes[1].normal, centroid), planes[1].offset, 1e-9) << degrees;
    }
    // Two parallel planes 1.5 m apart (less than g = 2 m): the less important one goes.
    std::vector<FacadePlane> close{plane(0.0, 0.0, 100.0), plane(10.0, 1.5, 10.0)};
    snapFacadePlanes(close);
    EXPECT_EQ(close.size(), 1u);
}

TEST(RoofPrimitives, SkewedFacadeSnapsToARightAngle) {
    // A 20 x 10 m footprint whose east wall leans 7° off the perpendicular (its top corner is 10·tan 7° =
    // 1.23 m further east). 7° < 10°, so the plane becomes perpendicular to the long walls: the building cell
    // is a rectangle, every corner a right angle.
    const double lean = 10.0 * std::tan(7.0 * std::numbers::pi / 180.0);
    const NodeMesh skewed = prismMesh({{0, 0}, {20, 0}, {20 + lean, 10}, {0, 10}}, 0.0, 6.0);
    auto r = roofPrimitiveGeneralize(skewed);
    ASSERT_TRUE(r.ok()) << r.error().message;
    for (std::size_t i = 1; i < r->planes.size(); ++i) {
        const double a = angleBetween(r->planes[0].normal, r->planes[i].normal);
        EXPECT_TRUE(std::abs(a) < 1e-9 || std::abs(a - 90.0) < 1e-9) << a;
    }
    ASSERT_EQ(r->buildingCells.size(), 1u);
    const auto& cell = r->cells[std::size_t(r->buildingCells[0])].polygon;
    ASSERT_EQ(cell.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
        const glm::dvec2 d0 = cell[(i + 1) % 4] - cell[i], d1 = cell[(i + 2) % 4] - cell[(i + 1) % 4];
        EXPECT_NEAR(glm::dot(glm::normalize(d0), glm::normalize(d1)), 0.0, 1e-9);
    }
    expectClosed(r->mesh, "skewed");
}

TEST(RoofPrimitives, OverlapTestKeepsCellsWithAtLeastHalfInside) {
    // The 20 x 10 box with planes x = 0, y = 0, y = 10 and one at x = 12 plus one at x = 27 (the box of
    // twice the footprint ends at x = 30): the cell 12..27 holds 8 of its 15 m inside the footprint
    // (53 % >= 50 %: building). Moving the planes to x = 14 and x = 29 leaves 6 of 15 m (40 %: not).
    const NodeMesh box = boxMesh({0, 0, 0}, {20, 10, 6});
    for (const auto& [x0, x1, expected, share] :
         std::vector<std::tuple<double, double, bool, double>>{{12.0, 27.0, true, 8.0 / 15.0}, {14.0, 29.0, false, 6.0 / 15.0}}) {
        const std::vector<FacadePlane> planes{plane(180.0, 0.0, 60), plane(-90.0, 0.0, 120), plane(90.0, 10.0, 120),
                                              plane(0.0, x0, 10), plane(0.0, x1, 10)};
        const auto cells = decomposeGroundPlan(box, planes);
        bool found = false;
        for (const GroundCell& c : cells) {
            double lo = 1e9, hi = -1e9, ylo = 1e9, yhi = -1e9;
            for (const glm::dvec2& p : c.polygon) {
                lo = std::min(lo, p.x);
                hi = std::max(hi, p.x);
                ylo = std::min(ylo, p.y);
                yhi = std::max(yhi, p.y);
            }
            if (std::abs(lo - x0) > 1e-9 || std::abs(hi - x1) > 1e-9 || std::abs(ylo) > 1e-9 || std::abs(yhi - 10.0) > 1e-9) continue;
            found = true;
            EXPECT_NEAR(c.overlap, share, 1e-4) << x0;
            EXPECT_EQ(c.building, expected) << x0;
        }
        EXPECT_TRUE(found) << x0;
    }
}

TEST(RoofPrimitives, MatcherFindsTheGeneratorsRoofs) {
    // citylod generate plans each building's roof (flat, shed, gabled, hipped on rectangles): its
    // rectangle gives one building cell, and the matcher must name the planned roof with the planned eave
    // and ridge heights (sampling on 0.5 m, fitted by least squares; the roofs are exact planes, so the fit
    // is exact up to the samples). Pyramids are hipped roofs on a square.
    gen::GenerateConfig config;
    config.buildings = 400;
    config.seed = 21;
    config.interiors = 0;
    auto plan = gen::planDistrict(config);
    ASSERT_TRUE(plan.ok());
    std::map<RoofPrimitive, int> tested;
    for (std::size_t i = 0; i < plan->buildings.size(); ++i) {
        const gen::PlannedBuilding& b = plan->buildings[i];
        if (b.landmark || (b.shape != gen::FootprintShape::Rectangle && b.shape != gen::FootprintShape::Rotated)) continue;
        RoofPrimitive expected = RoofPrimitive::Flat;
        switch (b.roof) {
        case gen::RoofShape::Flat: expected = RoofPrimitive::Flat; break;
        case gen::RoofShape::Shed: expected = RoofPrimitive::Shed; break;
        case gen::RoofShape::Gabled: expected = RoofPrimitive::Gabled; break;
        case gen::RoofShape::Hipped:
        case gen::RoofShape::Pyramid: expected = RoofPrimitive::Hipped; break;
        default: continue;
        }
        if (tested[expected] >= 6) continue;
        ++tested[expected];
        const NodeMesh mesh = generatedMesh(*plan, i, 7);
        auto r = roofPrimitiveGeneralize(mesh);
        ASSERT_TRUE(r.ok()) << b.id << ": " << r.error().message;
        ASSERT_EQ(r->roofs.size(), 1u) << b.id;
        const RoofMatch& roof = r->roofs[0];
        EXPECT_EQ(roofPrimitiveName(roof.type), std::string(roofPrimitiveName(expected))) << b.id << " planned " << gen::toString(b.roof);
        EXPECT_NEAR(roof.eaveZ, b.eaveHeight, 0.05) << b.id;
        double ridge = roof.eaveZ;
        for (const glm::dvec3& p : r->mesh.positions) ridge = std::max(ridge, p.z);
        EXPECT_NEAR(ridge, b.totalHeight(), 0.1) << b.id;
        expectClosed(r->mesh, b.id);
        // Same solid: the volumes agree (the primitive is the planned roof on the planned rectangle).
        EXPECT_NEAR(signedVolume(r->mesh), signedVolume(mesh), 0.01 * signedVolume(mesh)) << b.id;
        for (std::uint32_t f : r->mesh.features) EXPECT_EQ(f, 7u);
    }
    for (RoofPrimitive p : {RoofPrimitive::Flat, RoofPrimitive::Shed, RoofPrimitive::Gabled, RoofPrimitive::Hipped})
        EXPECT_GE(tested[p], 3) << "the plan has too few " << roofPrimitiveName(p) << " roofs to test";
}

TEST(RoofPrimitives, EveryGeneratedBuildingGivesAClosedMesh) {
    // Every footprint (L, U, courtyard, circle towers) and roof (mansard, dome, ...) of a generated plan:
    // the output must be closed and consistently oriented, with wall, roof and ground classes.
    gen::GenerateConfig config;
    config.buildings = 150;
    config.seed = 5;
    config.interiors = 0;
    auto plan = gen::planDistrict(config);
    ASSERT_TRUE(plan.ok());
    for (std::size_t i = 0; i < plan->buildings.size(); ++i) {
        const NodeMesh mesh = generatedMesh(*plan, i, std::uint32_t(i));
        auto r = roofPrimitiveGeneralize(mesh);
        ASSERT_TRUE(r.ok()) << plan->buildings[i].id << ": " << r.error().message;
        expectClosed(r->mesh, plan->buildings[i].id + " " + std::string(gen::toString(plan->buildings[i].shape)));
        std::set<SemanticClass> classes(r->mesh.semantics.begin(), r->mesh.semantics.end());
        EXPECT_TRUE(classes.count(SemanticClass::Wall) && classes.count(SemanticClass::Roof) && classes.count(SemanticClass::Ground))
            << plan->buildings[i].id;
    }
}

TEST(RoofPrimitives, StepsBetweenCellsBecomeWalls) {
    // Two touching boxes of one building, 20 x 10 x 6 m and 10 x 10 x 12 m: two flat cells at 6 and 12 m and
    // a 6 m step wall between them; the union's volume is 200·6 + 100·12 = 2400 m³.
    NodeMesh two = boxMesh({0, 0, 0}, {20, 10, 6});
    two.append(boxMesh({20, 0, 0}, {30, 10, 12}));
    auto r = roofPrimitiveGeneralize(two);
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r->roofs.size(), 2u);
    expectClosed(r->mesh, "step");
    EXPECT_NEAR(signedVolume(r->mesh), 2400.0, 1e-6);

    // A gabled house (eaves 6 m, ridge 10 m along x) with a flat 8 m annex against its gable: the gable's
    // profile (6 -> 10 -> 6 m) crosses the annex's 8 m at y = 2.5 and y = 7.5, so the wall above the annex
    // changes sides there. The union is closed; its volume is 20·10·6 + 20·10·4/2 + 6·10·8 = 2080 m³.
    gen::DistrictPlan plan;
    gen::PlannedBuilding b;
    b.id = "G";
    b.roof = gen::RoofShape::Gabled;
    b.footprint = {{{0, 0}, {20, 0}, {20, 10}, {0, 10}}};
    b.center = {10, 5};
    b.width = 20;
    b.depth = 10;
    b.eaveHeight = 6;
    b.roofHeight = 4;
    plan.buildings.push_back(b);
    NodeMesh gabled = generatedMesh(plan, 0, 3);
    NodeMesh annex = boxMesh({20, 0, 0}, {26, 10, 8}, 3);
    gabled.append(annex);
    auto g = roofPrimitiveGeneralize(gabled);
    ASSERT_TRUE(g.ok());
    ASSERT_EQ(g->roofs.size(), 2u);
    int gables = 0, flats = 0;
    for (const RoofMatch& m : g->roofs) {
        gables += m.type == RoofPrimitive::Gabled;
        flats += m.type == RoofPrimitive::Flat;
    }
    EXPECT_EQ(gables, 1);
    EXPECT_EQ(flats, 1);
    expectClosed(g->mesh, "gable + annex");
    EXPECT_NEAR(signedVolume(g->mesh), 2080.0, 1.0);
}

TEST(RoofPrimitives, OperatorGeneralizesEveryBuildingOfANode) {
    // Two buildings (features 0 and 1) under one level-1 node: each becomes its own closed roof-primitive
    // mesh; the features stay; the spec's parameter is the generalisation distance.
    const NodeMesh a = prismMesh({{0, 0}, {20, 0}, {20, 10}, {12, 10}, {12, 9}, {8, 9}, {8, 10}, {0, 10}}, 0.0, 6.0, 0);
    const NodeMesh b = boxMesh({40, 0, 0}, {50, 10, 9}, 1);
    const NodeMesh* children[] = {&a, &b};
    auto op = makeNamedOperator("roof", 1, HlodOptions{});
    ASSERT_TRUE(op.ok()) << op.error().message;
    EXPECT_EQ(op->name, "roof:2");
    OperatorInput in;
    in.level = 1;
    in.children = children;
    auto m = op->apply(in);
    ASSERT_TRUE(m.ok()) << m.error().message;
    expectClosed(*m, "operator");
    EXPECT_EQ(citylod::test::componentCount(*m), 2u);
    std::set<std::uint32_t> features(m->features.begin(), m->features.end());
    EXPECT_EQ(features, (std::set<std::uint32_t>{0u, 1u}));
    // The 1 m notch is below g: the first building becomes a plain box (12 triangles; its north plane
    // averages the walls at y = 10 and the notch's back at y = 9: (16 · 10 + 4 · 9) / 20 = 9.8) and the
    // second stays a box: 24 triangles against the input's 40.
    EXPECT_EQ(m->triangleCount(), 24u);
    EXPECT_NEAR(m->bounds().max.y, 10.0, 1e-9);  // the second box reaches y = 10
    double firstNorth = -1e9;
    for (std::size_t v = 0; v < m->positions.size(); ++v)
        if (m->features[v] == 0) firstNorth = std::max(firstNorth, m->positions[v].y);
    EXPECT_NEAR(firstNorth, 9.8, 1e-9);
    EXPECT_LT(m->triangleCount(), a.triangleCount() + b.triangleCount());

    EXPECT_TRUE(makeNamedOperator("roof:4", 1, HlodOptions{}).ok());
    for (const char* bad : {"roof:0", "roof:-1", "roof:x", "roof:2m"}) EXPECT_FALSE(makeNamedOperator(bad, 1, HlodOptions{}).ok()) << bad;
    EXPECT_FALSE(roofPrimitiveGeneralize(a, RoofPrimitiveOptions{0.0}).ok());
}

TEST(RoofPrimitives, ZurichLod2BuildingsGiveClosedSimplerMeshes) {
    // Real LoD2 buildings (cjio-testdata Zürich, 49 buildings of 161 parts, pitched and flat roof parts,
    // slightly non-vertical walls), closed first as citylod build does: the outputs must be closed and
    // consistently oriented and, at g = 2 m, have less than half the input's triangles; both pitched and
    // flat primitives occur.
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cjio-testdata/zurich/zurich_subset_lod2.json");
    auto model = readCityModel(file);
    ASSERT_TRUE(model) << model.error().message;
    closeOpenVolumes(*model);  // as citylod build does
    std::size_t in = 0, out = 0, closed = 0;
    std::map<RoofPrimitive, int> types;
    for (std::size_t i = 0; i < model->buildings.size(); ++i) {
        const NodeMesh mesh = buildingMesh(*model, i);
        if (mesh.empty()) continue;
        auto r = roofPrimitiveGeneralize(mesh);
        ASSERT_TRUE(r.ok()) << model->buildings[i].id << ": " << r.error().message;
        in += mesh.triangleCount();
        out += r->mesh.triangleCount();
        closed += checkMesh(r->mesh).closedAndOriented() && signedVolume(r->mesh) > 0.0;
        EXPECT_TRUE(checkMesh(r->mesh).closedAndOriented()) << model->buildings[i].id;
        for (const RoofMatch& m : r->roofs) ++types[m.type];
    }
    // One building has four cells meeting at a corner whose pitched roofs alternate high-low-high-low by
    // 13 cm there; without flattenAlternatingCorners its union would touch itself along a vertical edge.
    EXPECT_EQ(closed, model->buildings.size());
    EXPECT_LT(out, in / 2);  // 5795 -> 1704 triangles at g = 2 m
    EXPECT_GT(types[RoofPrimitive::Gabled], 0);
    EXPECT_GT(types[RoofPrimitive::Flat], 0);
}

TEST(RoofPrimitives, AlternatingCornerHeightsAreResolved) {
    // Four 10 x 10 m boxes around the corner (10, 10) at 10, 6, 10 and 6 m: the two 10 m boxes would touch
    // along the vertical edge from 6 to 10 m at that corner, four walls on one edge. The steps (4 m) are
    // above g/2, so levelling neighbours does not join them; the corner rule gives the four flat cells
    // their area-weighted mean height, 8 m, and the union is one closed 20 x 20 x 8 m block (3200 m³).
    NodeMesh m = boxMesh({0, 0, 0}, {10, 10, 10});
    m.append(boxMesh({10, 0, 0}, {20, 10, 6}));
    m.append(boxMesh({10, 10, 0}, {20, 20, 10}));
    m.append(boxMesh({0, 10, 0}, {10, 20, 6}));
    auto r = roofPrimitiveGeneralize(m);
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r->roofs.size(), 4u);
    for (const RoofMatch& roof : r->roofs) EXPECT_NEAR(roof.eaveZ, 8.0, 1e-9);
    expectClosed(r->mesh, "alternating corner");
    EXPECT_NEAR(signedVolume(r->mesh), 3200.0, 1e-6);

    // A 0.3 m step (below g/2 = 1 m) between two equal flat cells is levelled to their mean, 9.85 m.
    NodeMesh low = boxMesh({0, 0, 0}, {10, 10, 10});
    low.append(boxMesh({10, 0, 0}, {20, 10, 9.7}));
    auto l = roofPrimitiveGeneralize(low);
    ASSERT_TRUE(l.ok());
    ASSERT_EQ(l->roofs.size(), 2u);
    for (const RoofMatch& roof : l->roofs) EXPECT_NEAR(roof.eaveZ, 9.85, 1e-9);
    expectClosed(l->mesh, "levelled step");
}
