// Roof primitives, neighbour rules (seed 003 §6.2-6.3): connecting pieces where gabled / hipped wings meet,
// one continuous ridge over a row of cells, common heights. Inputs are unions of generator-built pitched
// houses (citylod generate's roof geometry), so the roof the union has is known exactly.

#include "GeneralizeShapes.h"

#include "ImageCompare.h"

#include "citylod/preprocess/CloseVolumes.h"
#include "citylod/preprocess/Generalize.h"
#include "citylod/preprocess/Generate.h"
#include "citylod/preprocess/Hlod.h"
#include "citylod/preprocess/Readers.h"
#include "citylod/preprocess/Triangulate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

using namespace citylod;
using citylod::test::boxMesh;

namespace {

// A generator-built rectangular house: footprint x0..x1 by y0..y1, ridge (gabled) or long axis (hipped)
// along x when alongX, else along y; eaves at `eave`, ridge `rise` above them.
NodeMesh house(gen::RoofShape roof, glm::dvec2 lo, glm::dvec2 hi, bool alongX, double eave, double rise, std::uint32_t feature = 0) {
    gen::DistrictPlan plan;
    gen::PlannedBuilding b;
    b.id = "H";
    b.roof = roof;
    b.footprint = {{{lo.x, lo.y}, {hi.x, lo.y}, {hi.x, hi.y}, {lo.x, hi.y}}};
    b.center = 0.5 * (lo + hi);
    b.axis = alongX ? glm::dvec2(1, 0) : glm::dvec2(0, 1);
    b.width = alongX ? hi.x - lo.x : hi.y - lo.y;
    b.depth = alongX ? hi.y - lo.y : hi.x - lo.x;
    b.eaveHeight = eave;
    b.roofHeight = rise;
    plan.buildings.push_back(b);
    NodeMesh m;
    m.patchTable.push_back(MeshPatch{});
    const auto objects = gen::buildFeature(plan, 0);  // kept alive: the loop below reads into it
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

// Wall triangles lying in the vertical plane x = at (planeX false: y = at) with the other coordinate
// between a and b.
int wallTrianglesOn(const NodeMesh& m, bool planeX, double at, double a, double b) {
    int n = 0;
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        if (m.semantics[m.indices[t]] != SemanticClass::Wall) continue;
        bool on = true;
        for (int c = 0; c < 3; ++c) {
            const glm::dvec3 p = m.positions[m.indices[t + std::size_t(c)]];
            const double u = planeX ? p.x : p.y, v = planeX ? p.y : p.x;
            on = on && std::abs(u - at) < 1e-6 && v > a - 1e-6 && v < b + 1e-6;
        }
        n += on;
    }
    return n;
}

const RoofMatch* roofOfCellAt(const RoofGeneralization& r, glm::dvec2 p) {
    for (std::size_t i = 0; i < r.buildingCells.size(); ++i) {
        const auto& poly = r.cells[std::size_t(r.buildingCells[i])].polygon;
        bool in = true;
        for (std::size_t k = 0; k < poly.size(); ++k) {
            const glm::dvec2 a = poly[k], b = poly[(k + 1) % poly.size()];
            in = in && (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) > 0.0;
        }
        if (in) return &r.roofs[i];
    }
    return nullptr;
}

// Both cells' roofs along the segment a -> b (their shared side) at 41 points: the largest difference.
double profileGap(const RoofMatch& x, const RoofMatch& y, glm::dvec2 a, glm::dvec2 b) {
    double gap = 0.0;
    for (int i = 0; i <= 40; ++i) {
        const glm::dvec2 p = a + (b - a) * (double(i) / 40.0);
        gap = std::max(gap, std::abs(x.heightAt(p) - y.heightAt(p)));
    }
    return gap;
}

void expectClosed(const NodeMesh& m, const char* what) {
    const MeshCheck c = checkMesh(m);
    EXPECT_TRUE(c.closedAndOriented()) << what;
    EXPECT_GT(signedVolume(m), 0.0) << what;
}

} // namespace

TEST(RoofConnecting, GabledLShapeGetsACornerPieceWhoseRidgesMeet) {
    // An L of two gabled wings, 20 x 8 m along x and 8 x 20 m along y, eaves 6 m, ridges 10 m (slope 1),
    // overlapping in the corner square 0..8 x 0..8: the union's roof there is the higher of the two gables,
    // max(min(y, 8 - y), min(x, 8 - x)) above the eaves — a cross-gabled corner, both ridges running
    // through to the outer walls and crossing at (4, 4). The decomposition gives the two arms and the
    // corner. The arms stay gabled; the corner's own best primitive (a gable along one wing) gets half its
    // samples wrong, the connecting piece all of them. The arms' ridges end at (8, 4) and (4, 8) at 10 m,
    // where the corner's ridges begin: along both shared sides the profiles agree, so no wall stands on
    // them, and the solid is exactly the union: 2 · 1280 m³ - the corner counted twice (the lower of the
    // two gables: 8·8·6 + a pyramid 8·8·4/3 = 469.33 m³) = 2090.67 m³.
    NodeMesh l = house(gen::RoofShape::Gabled, {0, 0}, {20, 8}, true, 6.0, 4.0);
    l.append(house(gen::RoofShape::Gabled, {0, 0}, {8, 20}, false, 6.0, 4.0));
    auto r = roofPrimitiveGeneralize(l);
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->roofs.size(), 3u);
    const RoofMatch *armA = roofOfCellAt(*r, {14, 4}), *armB = roofOfCellAt(*r, {4, 14}), *corner = roofOfCellAt(*r, {4, 4});
    ASSERT_TRUE(armA && armB && corner);
    EXPECT_STREQ(roofPrimitiveName(armA->type), "gabled");
    EXPECT_STREQ(roofPrimitiveName(armB->type), "gabled");
    EXPECT_STREQ(roofPrimitiveName(corner->type), "connecting");
    EXPECT_EQ(corner->wings.size(), 2u);
    EXPECT_GT(corner->slopeScore, 0.95);  // samples on the hip and valley lines may take either face
    // Ridge ends meet: the same height on both sides of each shared side, 10 m at its midpoint.
    EXPECT_LT(profileGap(*armA, *corner, {8, 0}, {8, 8}), 1e-6);
    EXPECT_LT(profileGap(*armB, *corner, {0, 8}, {8, 8}), 1e-6);
    EXPECT_NEAR(armA->heightAt({8, 4}), 10.0, 1e-6);
    EXPECT_NEAR(corner->heightAt({8, 4}), 10.0, 1e-6);
    EXPECT_NEAR(armB->heightAt({4, 8}), 10.0, 1e-6);
    EXPECT_NEAR(corner->heightAt({4, 4}), 10.0, 1e-6);  // the ridges cross
    expectClosed(r->mesh, "gabled L");
    EXPECT_EQ(wallTrianglesOn(r->mesh, true, 8.0, 0.0, 8.0), 0);
    EXPECT_EQ(wallTrianglesOn(r->mesh, false, 8.0, 0.0, 8.0), 0);
    EXPECT_NEAR(signedVolume(r->mesh), 2560.0 - (384.0 + 256.0 / 3.0), 0.05);

    // Without the neighbour rules the corner is a gable along one wing: the other wing's gable stands as a
    // wall on its shared side and the roof misses the union's shape.
    RoofPrimitiveOptions plain;
    plain.neighbourRules = false;
    auto p = roofPrimitiveGeneralize(l, plain);
    ASSERT_TRUE(p.ok());
    expectClosed(p->mesh, "gabled L without rules");
    EXPECT_GT(wallTrianglesOn(p->mesh, true, 8.0, 0.0, 8.0) + wallTrianglesOn(p->mesh, false, 8.0, 0.0, 8.0), 0);
}

TEST(RoofConnecting, HippedLShapeGetsAHippedCornerAndOpenArms) {
    // The same L from two hipped wings (hips at both ends). In the corner the union's roof is the higher
    // of the two, max(min(y, 8 - y, x), min(x, 8 - x, y)): a hip from the outer corner (0, 0) and a valley
    // from the inner one (8, 8) up to (4, 4), where the ridges meet. On the arms the other wing is below the
    // eaves, so each arm is hipped at its far end and open towards the corner: one roof per wing running
    // into the connecting piece. Volume: two hipped wings (960 m³ walls + 16 m² · 12 m ridge + 85.33 m³ of
    // hip ends each) less the corner counted twice (469.33 m³) = 2005.33 m³.
    NodeMesh l = house(gen::RoofShape::Hipped, {0, 0}, {20, 8}, true, 6.0, 4.0);
    l.append(house(gen::RoofShape::Hipped, {0, 0}, {8, 20}, false, 6.0, 4.0));
    auto r = roofPrimitiveGeneralize(l);
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->roofs.size(), 3u);
    const RoofMatch *armA = roofOfCellAt(*r, {14, 4}), *armB = roofOfCellAt(*r, {4, 14}), *corner = roofOfCellAt(*r, {4, 4});
    ASSERT_TRUE(armA && armB && corner);
    EXPECT_STREQ(roofPrimitiveName(armA->type), "hipped");
    EXPECT_STREQ(roofPrimitiveName(armB->type), "hipped");
    EXPECT_STREQ(roofPrimitiveName(corner->type), "connecting");
    EXPECT_GT(corner->slopeScore, 0.95);  // samples on the hip and valley lines may take either face
    EXPECT_NEAR(armA->heightAt({20, 4}), 6.0, 1e-6);  // hipped far end: eave height at the wall
    EXPECT_NEAR(armA->heightAt({8, 4}), 10.0, 1e-6);  // open towards the corner: the ridge runs in
    EXPECT_LT(profileGap(*armA, *corner, {8, 0}, {8, 8}), 1e-6);
    EXPECT_LT(profileGap(*armB, *corner, {0, 8}, {8, 8}), 1e-6);
    EXPECT_NEAR(corner->heightAt({0, 0}), 6.0, 1e-6);  // the hip starts at the outer corner's eaves
    EXPECT_NEAR(corner->heightAt({4, 4}), 10.0, 1e-6);
    expectClosed(r->mesh, "hipped L");
    EXPECT_EQ(wallTrianglesOn(r->mesh, true, 8.0, 0.0, 8.0), 0);
    EXPECT_EQ(wallTrianglesOn(r->mesh, false, 8.0, 0.0, 8.0), 0);
    EXPECT_NEAR(signedVolume(r->mesh), 2.0 * (960.0 + 192.0 + 256.0 / 3.0) - (384.0 + 256.0 / 3.0), 0.05);
}

TEST(RoofConnecting, TJunctionSideRidgeMeetsTheMainRidge) {
    // A T: a gabled main house 30 x 8 m along x (eaves 6 m, ridge 10 m at y = 4) and a gabled side wing
    // 8 x 16 m along y over x = 11..19 whose roof runs from y = 20 into the main roof up to the main ridge
    // (its gable wall at y = 4, hidden inside the main house, is left out so that it makes no facade
    // plane). In the junction cell 11..19 x 0..8 the union's roof is the main gable, with the side wing's
    // roof above it north of the ridge: two valleys from (11, 8) and (19, 8) up to (15, 4). That is the
    // connecting piece "main wing straight through + side wing ending in a hip at the far side":
    // max(min(y, 8 - y), min(x - 11, 19 - x, y)). Volume: 1920 + 1024 m³ less the overlap 11..19 x 4..8
    // (192 m³ to the eaves + 42.67 m³ under both roofs) = 2709.33 m³.
    NodeMesh t = house(gen::RoofShape::Gabled, {0, 0}, {30, 8}, true, 6.0, 4.0);
    NodeMesh side = house(gen::RoofShape::Gabled, {11, 4}, {19, 20}, false, 6.0, 4.0);
    std::vector<std::uint32_t> kept;
    for (std::size_t i = 0; i + 2 < side.indices.size(); i += 3) {
        bool hidden = true;
        for (int c = 0; c < 3; ++c) hidden = hidden && std::abs(side.positions[side.indices[i + std::size_t(c)]].y - 4.0) < 1e-9;
        if (!hidden) kept.insert(kept.end(), side.indices.begin() + std::ptrdiff_t(i), side.indices.begin() + std::ptrdiff_t(i + 3));
    }
    side.indices = kept;
    t.append(side);
    auto r = roofPrimitiveGeneralize(t);
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->roofs.size(), 4u);
    const RoofMatch *west = roofOfCellAt(*r, {5, 4}), *east = roofOfCellAt(*r, {25, 4}), *wing = roofOfCellAt(*r, {15, 14}),
                    *joint = roofOfCellAt(*r, {15, 4});
    ASSERT_TRUE(west && east && wing && joint);
    EXPECT_STREQ(roofPrimitiveName(west->type), "gabled");
    EXPECT_STREQ(roofPrimitiveName(east->type), "gabled");
    EXPECT_STREQ(roofPrimitiveName(wing->type), "gabled");
    EXPECT_STREQ(roofPrimitiveName(joint->type), "connecting");
    EXPECT_EQ(joint->wings.size(), 2u);
    EXPECT_NEAR(joint->heightAt({15, 4}), 10.0, 1e-6);  // the side ridge ends on the main ridge
    EXPECT_NEAR(joint->heightAt({15, 1}), 7.0, 1e-6);   // south of it only the main roof
    EXPECT_LT(profileGap(*west, *joint, {11, 0}, {11, 8}), 1e-6);
    EXPECT_LT(profileGap(*east, *joint, {19, 0}, {19, 8}), 1e-6);
    EXPECT_LT(profileGap(*wing, *joint, {11, 8}, {19, 8}), 1e-6);
    expectClosed(r->mesh, "T");
    EXPECT_EQ(wallTrianglesOn(r->mesh, true, 11.0, 0.0, 8.0), 0);
    EXPECT_EQ(wallTrianglesOn(r->mesh, true, 19.0, 0.0, 8.0), 0);
    EXPECT_EQ(wallTrianglesOn(r->mesh, false, 8.0, 11.0, 19.0), 0);
    EXPECT_NEAR(signedVolume(r->mesh), 1920.0 + 1024.0 - 192.0 - 128.0 / 3.0, 0.05);
}

TEST(RoofConnecting, CrossOfTwoGabledHousesGetsACrossPiece) {
    // Two gabled houses 24 x 8 m crossing at right angles (eaves 6 m, ridges 10 m), one along x over
    // y = 8..16, one along y over x = 8..16: in the middle square the union's roof is the higher of the two
    // gables, both running straight through (a cross: two wings without ends). The four arms are single
    // cells, gabled at the outer wall and open into the cross. Volume 2 · (1152 + 384) m³ less the middle
    // counted twice (384 m³ + the 85.33 m³ pyramid under both roofs) = 2602.67 m³.
    NodeMesh x = house(gen::RoofShape::Gabled, {0, 8}, {24, 16}, true, 6.0, 4.0);
    x.append(house(gen::RoofShape::Gabled, {8, 0}, {16, 24}, false, 6.0, 4.0));
    auto r = roofPrimitiveGeneralize(x);
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->roofs.size(), 5u);
    const RoofMatch* middle = roofOfCellAt(*r, {12, 12});
    ASSERT_TRUE(middle);
    EXPECT_STREQ(roofPrimitiveName(middle->type), "connecting");
    EXPECT_EQ(middle->wings.size(), 2u);
    for (const auto& wing : middle->wings) EXPECT_EQ(wing.size(), 2u);  // straight through: no end line
    EXPECT_NEAR(middle->heightAt({12, 12}), 10.0, 1e-6);
    const glm::dvec2 arms[4][3] = {{{4, 12}, {8, 8}, {8, 16}}, {{20, 12}, {16, 8}, {16, 16}}, {{12, 4}, {8, 8}, {16, 8}}, {{12, 20}, {8, 16}, {16, 16}}};
    for (const auto& arm : arms) {
        const RoofMatch* a = roofOfCellAt(*r, arm[0]);
        ASSERT_TRUE(a);
        EXPECT_STREQ(roofPrimitiveName(a->type), "gabled");
        EXPECT_LT(profileGap(*a, *middle, arm[1], arm[2]), 1e-6);
        EXPECT_NEAR(a->heightAt(0.5 * (arm[1] + arm[2])), 10.0, 1e-6);  // the ridges meet the cross's
    }
    expectClosed(r->mesh, "cross");
    for (double at : {8.0, 16.0}) {
        EXPECT_EQ(wallTrianglesOn(r->mesh, true, at, 8.0, 16.0), 0) << at;
        EXPECT_EQ(wallTrianglesOn(r->mesh, false, at, 8.0, 16.0), 0) << at;
    }
    EXPECT_NEAR(signedVolume(r->mesh), 3072.0 - 384.0 - 256.0 / 3.0, 0.05);
}

TEST(RoofConnecting, RowOfTwoEqualCellsBecomesOneRidge) {
    // A hipped house 24 x 10 m (eaves 6 m, ridge 11 m: slope 1, ridge from x = 5 to 19) with a flat 3 m
    // annex behind its east half: the annex's west wall puts a plane at x = 12, which cuts the house into
    // two equal 12 x 10 m cells. Each half alone fits neither a gable nor a four-sided hip (one of its ends
    // is wrong either way); as one chain along the ridge, hipped at both free ends, the two cells carry the
    // house's own roof: one ridge at 11 m straight across x = 12, no wall there, and the volume of the
    // input (1440 + 14 · 25 + 500/3 m³ for the house, 216 m³ for the annex = 2172.67 m³).
    NodeMesh m = house(gen::RoofShape::Hipped, {0, 0}, {24, 10}, true, 6.0, 5.0);
    m.append(boxMesh({12, 10, 0}, {24, 16, 3}));
    auto r = roofPrimitiveGeneralize(m);
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->roofs.size(), 3u);
    const RoofMatch *west = roofOfCellAt(*r, {6, 5}), *east = roofOfCellAt(*r, {18, 5}), *annex = roofOfCellAt(*r, {18, 13});
    ASSERT_TRUE(west && east && annex);
    EXPECT_STREQ(roofPrimitiveName(west->type), "hipped");
    EXPECT_STREQ(roofPrimitiveName(east->type), "hipped");
    EXPECT_STREQ(roofPrimitiveName(annex->type), "flat");
    ASSERT_EQ(west->wings.size(), 1u);
    EXPECT_EQ(west->wings[0].size(), 4u);  // the chain's two eave lines and two hip ends
    for (double x : {5.0, 8.0, 12.0, 16.0, 19.0}) {
        EXPECT_NEAR(west->heightAt({x, 5}), 11.0, 1e-6) << x;  // the ridge, as the function over the chain
        EXPECT_NEAR(east->heightAt({x, 5}), 11.0, 1e-6) << x;
    }
    EXPECT_LT(profileGap(*west, *east, {12, 0}, {12, 10}), 1e-6);
    EXPECT_GT(west->slopeScore, 0.95);
    expectClosed(r->mesh, "hipped row");
    EXPECT_EQ(wallTrianglesOn(r->mesh, true, 12.0, 0.0, 10.0), 0);
    double ridge = 0.0;
    for (const glm::dvec3& p : r->mesh.positions) ridge = std::max(ridge, p.z);
    EXPECT_NEAR(ridge, 11.0, 1e-6);
    EXPECT_NEAR(signedVolume(r->mesh), 1440.0 + 350.0 + 500.0 / 3.0 + 216.0, 0.05);

    // Per cell (no neighbour rules) each half hips or gables on its own: a seam at x = 12.
    RoofPrimitiveOptions plain;
    plain.neighbourRules = false;
    auto p = roofPrimitiveGeneralize(m, plain);
    ASSERT_TRUE(p.ok());
    expectClosed(p->mesh, "hipped row without rules");
    ASSERT_EQ(p->roofs.size(), 3u);
    const RoofMatch *pw = roofOfCellAt(*p, {6, 5}), *pe = roofOfCellAt(*p, {18, 5});
    ASSERT_TRUE(pw && pe);
    // The per-cell gables run to the cell ends, at a ridge height that averages the hips in (10.14 m).
    EXPECT_GT(std::abs(pw->heightAt({12, 5}) - 11.0), 0.5);
    EXPECT_GT(std::abs(pe->heightAt({12, 5}) - 11.0), 0.5);
}

TEST(RoofConnecting, SimilarNeighbourRidgesGetOneHeight) {
    // Two gabled halves of one row, 10 x 10 m each, ridge along x, eaves 6.0 and 6.3 m, ridge 4 m above
    // (their gable walls at x = 10 make the plane between them). The 0.3 m step is below g/2 = 1 m: one
    // ridge, both halves fitted together at the mean eave height 6.15 m (equal sample counts), no step wall
    // at x = 10. Volume 20·10·6.15 + 20·10·4/2 = 1630 m³.
    NodeMesh m = house(gen::RoofShape::Gabled, {0, 0}, {10, 10}, true, 6.0, 4.0);
    m.append(house(gen::RoofShape::Gabled, {10, 0}, {20, 10}, true, 6.3, 4.0));
    auto r = roofPrimitiveGeneralize(m);
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->roofs.size(), 2u);
    for (const RoofMatch& roof : r->roofs) {
        EXPECT_STREQ(roofPrimitiveName(roof.type), "gabled");
        EXPECT_NEAR(roof.eaveZ, 6.15, 1e-6);
        EXPECT_NEAR(roof.heightAt({10, 5}), 10.15, 1e-6);
    }
    expectClosed(r->mesh, "two halves");
    EXPECT_EQ(wallTrianglesOn(r->mesh, true, 10.0, 0.0, 10.0), 0);
    EXPECT_NEAR(signedVolume(r->mesh), 1630.0, 0.05);

    // A 3 m step (above g/2) is a real one: the halves keep their own heights and the step wall.
    NodeMesh tall = house(gen::RoofShape::Gabled, {0, 0}, {10, 10}, true, 6.0, 4.0);
    tall.append(house(gen::RoofShape::Gabled, {10, 0}, {20, 10}, true, 9.0, 4.0));
    auto t = roofPrimitiveGeneralize(tall);
    ASSERT_TRUE(t.ok());
    expectClosed(t->mesh, "step");
    EXPECT_GT(wallTrianglesOn(t->mesh, true, 10.0, 0.0, 10.0), 0);
}

TEST(RoofConnecting, ZurichLod2WithNeighbourRules) {
    // Real LoD2 buildings (cjio-testdata Zürich), closed first as citylod build does: with the neighbour
    // rules every output is still closed and consistently oriented.
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cjio-testdata/zurich/zurich_subset_lod2.json");
    auto model = readCityModel(file);
    ASSERT_TRUE(model) << model.error().message;
    closeOpenVolumes(*model);
    std::map<RoofPrimitive, int> types;
    std::size_t out = 0, plainOut = 0;
    RoofPrimitiveOptions plain;
    plain.neighbourRules = false;
    for (std::size_t i = 0; i < model->buildings.size(); ++i) {
        const NodeMesh mesh = buildingMesh(*model, i);
        if (mesh.empty()) continue;
        auto r = roofPrimitiveGeneralize(mesh);
        auto p = roofPrimitiveGeneralize(mesh, plain);
        ASSERT_TRUE(r.ok() && p.ok()) << model->buildings[i].id;
        EXPECT_TRUE(checkMesh(r->mesh).closedAndOriented()) << model->buildings[i].id;
        EXPECT_GT(signedVolume(r->mesh), 0.0) << model->buildings[i].id;
        out += r->mesh.triangleCount();
        plainOut += p->mesh.triangleCount();
        for (const RoofMatch& m : r->roofs) ++types[m.type];
    }
    fprintf(stderr, "zurich: %zu triangles (%zu without rules); flat %d shed %d gabled %d hipped %d connecting %d\n", out, plainOut,
            types[RoofPrimitive::Flat], types[RoofPrimitive::Shed], types[RoofPrimitive::Gabled], types[RoofPrimitive::Hipped], types[RoofPrimitive::Connecting]);
}
