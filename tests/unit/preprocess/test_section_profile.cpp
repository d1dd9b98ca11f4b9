// Exact CPU profiles (SectionProfile.h) on boxes and rooms of known size: areas to 1e-6 relative, holes,
// open solids reported as chains, planes through vertices and faces, and the scene/city adapters.
#include "../../section/SectionScenes.h"
#include "citylod/preprocess/SectionProfile.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace citylod;

namespace {

std::vector<SectionSolid> solidsOf(const Scene& s) { return sectionSolids(s); }

ProfilePlane plane(glm::dvec3 n, double d) {
    const double len = glm::length(n);
    return ProfilePlane{n / len, d / len};
}

double totalArea(const SectionProfile& p, SemanticClass c) {
    double a = 0;
    for (const auto& poly : p.polygons)
        if (poly.cls == c) a += poly.area;
    return a;
}

} // namespace

// A 20 x 12 x 8 box cut at x = 0.3 gives its 12 x 8 cross-section: 96 m2.
TEST(SectionProfile, AxisCutOfABoxHasItsFaceArea) {
    Scene s;
    test::addSectionBox(s, {-10, -6, 0}, {10, 6, 8}, SemanticClass::Wall, 0);
    const SectionProfile p = sectionProfile(solidsOf(s), plane({1, 0, 0}, -0.3));
    ASSERT_EQ(p.polygons.size(), 1u);
    EXPECT_NEAR(p.polygons[0].area, 96.0, 96.0 * 1e-6);
    EXPECT_EQ(p.polygons[0].outer.size(), 4u);
    EXPECT_TRUE(p.openChains.empty());
    for (const auto& q : p.polygons[0].outer) EXPECT_NEAR(q.x, 0.3, 1e-9);
}

// A cube of side 6 cut through its centre by the vertical plane with normal (1,1,0)/sqrt2 gives a
// rectangle of width 6 sqrt2 (the face diagonal) and height 6: 36 sqrt2 m2.
TEST(SectionProfile, ObliqueCutOfACubeIsTheDiagonalRectangle) {
    Scene s;
    test::addSectionBox(s, {0, 0, 0}, {6, 6, 6}, SemanticClass::Wall, 0);
    // n.x + d = 0 through the centre (3,3,3): d = -(3+3)/sqrt2 after normalising (1,1,0,-6).
    const SectionProfile p = sectionProfile(solidsOf(s), plane({1, 1, 0}, -6.0));
    ASSERT_EQ(p.polygons.size(), 1u);
    EXPECT_NEAR(p.polygons[0].area, 36.0 * std::sqrt(2.0), 36.0 * std::sqrt(2.0) * 1e-6);
    // That plane also runs exactly along two vertical edges, (6,0,z) and (0,6,z): the perturbation rule
    // still gives one closed rectangle. The plane x + y + z = 6 passes exactly through three vertices,
    // (6,0,0), (0,6,0), (0,0,6): an equilateral triangle of side 6 sqrt2, area sqrt3/4 * 72 = 18 sqrt3.
    EXPECT_TRUE(p.openChains.empty());
    const SectionProfile q = sectionProfile(solidsOf(s), plane({1, 1, 1}, -6.0));
    ASSERT_EQ(q.polygons.size(), 1u);
    EXPECT_TRUE(q.openChains.empty());
    EXPECT_EQ(q.polygons[0].outer.size(), 3u);
    EXPECT_NEAR(q.polygons[0].area, 18.0 * std::sqrt(3.0), 18.0 * std::sqrt(3.0) * 1e-6);
    // A tilted plane z = x/2 + 1 through the cube: a parallelogram whose area is the projected square
    // (6 x 6 = 36, its shadow on z = 0 as long as it stays inside) divided by cos(tilt) = 2/sqrt5.
    const SectionProfile r = sectionProfile(solidsOf(s), plane({-0.5, 0, 1}, -1.0));
    ASSERT_EQ(r.polygons.size(), 1u);
    EXPECT_NEAR(r.polygons[0].area, 36.0 * std::sqrt(5.0) / 2.0, 36.0 * std::sqrt(5.0) / 2.0 * 1e-6);
}

// Building body with a room inside: two features, each with its own class, id and area; the body's
// polygon is its whole cross-section (the room is a separate volume inside it, painted over it).
TEST(SectionProfile, RoomInsideBodyKeepsClassesAndAreas) {
    Scene s;
    test::addSectionBox(s, {-10, -6, 0}, {10, 6, 8}, SemanticClass::Wall, 0);
    test::addSectionBox(s, {-8, -4, 1}, {8, 4, 7}, SemanticClass::InteriorWall, 0);
    const auto solids = solidsOf(s);
    ASSERT_EQ(solids.size(), 2u);
    const SectionProfile p = sectionProfile(solids, plane({0, 1, 0}, -1.0));  // y = -1
    ASSERT_EQ(p.polygons.size(), 2u);
    EXPECT_NEAR(totalArea(p, SemanticClass::Wall), 20.0 * 8.0, 160.0 * 1e-6);
    EXPECT_NEAR(totalArea(p, SemanticClass::Room), 16.0 * 6.0, 96.0 * 1e-6);
    for (const auto& poly : p.polygons)
        EXPECT_EQ(poly.depth, poly.cls == SemanticClass::Room ? 1 : 0) << poly.id;
}

// One solid with an outer shell and an inverted inner shell (a void): a polygon with one hole.
TEST(SectionProfile, InnerShellBecomesAHole) {
    Scene s;
    test::addSectionBox(s, {0, 0, 0}, {10, 10, 10}, SemanticClass::Wall, 0);
    test::addSectionBox(s, {2, 3, 4}, {5, 7, 8}, SemanticClass::Wall, 0);
    MeshPrimitive& inner = s.primitives[1];
    for (std::size_t t = 0; t + 2 < inner.indices.size(); t += 3) std::swap(inner.indices[t + 1], inner.indices[t + 2]);
    SectionSolid solid;
    for (const auto& prim : s.primitives) {
        const auto base = std::uint32_t(solid.positions.size());
        for (const auto& q : prim.positions) solid.positions.push_back(prim.origin + glm::dvec3(q));
        for (std::size_t t = 0; t + 2 < prim.indices.size(); t += 3)
            solid.triangles.push_back({base + prim.indices[t], base + prim.indices[t + 1], base + prim.indices[t + 2]});
    }
    const SectionProfile p = sectionProfile({solid}, plane({0, 0, 1}, -6.0));  // z = 6
    ASSERT_EQ(p.polygons.size(), 1u);
    ASSERT_EQ(p.polygons[0].holes.size(), 1u);
    EXPECT_NEAR(p.polygons[0].area, 100.0 - 3.0 * 4.0, 88.0 * 1e-6);
}

// A box without its top is open: a horizontal cut closes (the walls go all round), a vertical cut
// through the missing face ends twice, giving one open chain and no polygon.
TEST(SectionProfile, OpenSolidIsReportedNotFilled) {
    Scene s;
    test::addSectionBox(s, {0, 0, 0}, {4, 4, 4}, SemanticClass::Wall, 0, 5);
    const SectionProfile closedCut = sectionProfile(solidsOf(s), plane({0, 0, 1}, -2.0));
    EXPECT_EQ(closedCut.polygons.size(), 1u);
    EXPECT_EQ(closedCut.openSolids, 0u);
    const SectionProfile openCut = sectionProfile(solidsOf(s), plane({1, 0, 0}, -2.0));
    EXPECT_TRUE(openCut.polygons.empty());
    EXPECT_EQ(openCut.openSolids, 1u);
    ASSERT_EQ(openCut.openChains.size(), 1u);
    EXPECT_EQ(openCut.openChains[0].points.size(), 4u);  // up the -y wall, along the floor, up the +y wall
}

// A cut exactly through vertices and a face: the plane z = 0 carries the bottom face. Vertices on the
// plane count as kept, so the box touches the plane without being cut (no sliver polygon, no chain).
TEST(SectionProfile, PlaneThroughAFaceCutsNothing) {
    Scene s;
    test::addSectionBox(s, {0, 0, 0}, {4, 4, 4}, SemanticClass::Wall, 0);
    const SectionProfile p = sectionProfile(solidsOf(s), plane({0, 0, 1}, 0.0));
    EXPECT_TRUE(p.polygons.empty());
    EXPECT_TRUE(p.openChains.empty());
}

TEST(SectionProfile, OutputsNameClassIdAndArea) {
    Scene s;
    test::addSectionBox(s, {-8, -4, 1}, {8, 4, 7}, SemanticClass::InteriorWall, 3);
    const SectionProfile p = sectionProfile(solidsOf(s), plane({1, 0, 0}, 0.0));
    const std::string geo = profileToGeoJson(p);
    EXPECT_NE(geo.find("\"class\": \"room\""), std::string::npos) << geo;
    EXPECT_NE(geo.find("\"area\": 48.0"), std::string::npos) << geo;
    EXPECT_NE(geo.find("feature 3 part 0"), std::string::npos);
    const std::string svg = profileToSvg(p);
    EXPECT_NE(svg.find("<path"), std::string::npos);
    EXPECT_NE(svg.find("room feature 3 part 0 area 48.000000"), std::string::npos) << svg;
}
