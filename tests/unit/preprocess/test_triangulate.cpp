// triangulateSurface on tiny hand-made polygons. Expected counts follow from Euler's formula for a
// triangulated polygon with n vertices (all used) and h holes: n + 2h - 2 triangles.
#include "citylod/preprocess/Triangulate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace citylod;

namespace {

using Ring = std::vector<glm::dvec3>;

Surface makeSurface(std::vector<Ring> rings) {
    Surface s;
    s.rings = std::move(rings);
    return s;
}

std::vector<glm::dvec3> flatVertices(const Surface& s) {
    std::vector<glm::dvec3> all;
    for (const auto& r : s.rings) all.insert(all.end(), r.begin(), r.end());
    return all;
}

// Sum of triangle areas, and whether every triangle's normal points the same way as `expectedNormal`.
double triangulatedArea(const Surface& s, const glm::dvec3& expectedNormal, bool* allAligned) {
    const auto v = flatVertices(s);
    double area = 0.0;
    *allAligned = true;
    for (const auto& t : s.triangles) {
        const glm::dvec3 n = glm::cross(v.at(t[1]) - v.at(t[0]), v.at(t[2]) - v.at(t[0]));
        area += 0.5 * glm::length(n);
        if (glm::dot(n, expectedNormal) <= 0.0) *allAligned = false;
    }
    return area;
}

} // namespace

TEST(Triangulate, UnitSquareGivesTwoCounterClockwiseTriangles) {
    Surface s = makeSurface({{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}});
    ASSERT_TRUE(triangulateSurface(s));
    EXPECT_EQ(s.triangles.size(), 2u);
    bool aligned = false;
    EXPECT_DOUBLE_EQ(triangulatedArea(s, {0, 0, 1}, &aligned), 1.0);
    EXPECT_TRUE(aligned);  // ring is counter-clockwise seen from +z, so triangles face +z
}

TEST(Triangulate, ClockwiseRingKeepsItsOrientation) {
    // The same square listed clockwise seen from +z faces -z (e.g. a ground surface seen from outside).
    Surface s = makeSurface({{{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}}});
    ASSERT_TRUE(triangulateSurface(s));
    bool aligned = false;
    EXPECT_DOUBLE_EQ(triangulatedArea(s, {0, 0, -1}, &aligned), 1.0);
    EXPECT_TRUE(aligned);
}

TEST(Triangulate, SquareWithSquareHoleGivesEightTriangles) {
    // 8 vertices, 1 hole: 8 + 2 - 2 = 8 triangles; area 9 - 1 = 8 (nothing inside the hole).
    Surface s = makeSurface({{{0, 0, 0}, {3, 0, 0}, {3, 3, 0}, {0, 3, 0}},
                             {{1, 1, 0}, {1, 2, 0}, {2, 2, 0}, {2, 1, 0}}});
    ASSERT_TRUE(triangulateSurface(s));
    EXPECT_EQ(s.triangles.size(), 8u);
    bool aligned = false;
    EXPECT_NEAR(triangulatedArea(s, {0, 0, 1}, &aligned), 8.0, 1e-12);
    EXPECT_TRUE(aligned);
}

TEST(Triangulate, LShapeIsConcaveAndCoversOnlyItsArea) {
    // 2x2 square minus its top-right 1x1 quadrant: area 3, 6 vertices -> 4 triangles. A convex-hull
    // triangulation would give area 3.5, so the area checks that the notch stays empty.
    Surface s = makeSurface({{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}}});
    ASSERT_TRUE(triangulateSurface(s));
    EXPECT_EQ(s.triangles.size(), 4u);
    bool aligned = false;
    EXPECT_NEAR(triangulatedArea(s, {0, 0, 1}, &aligned), 3.0, 1e-12);
    EXPECT_TRUE(aligned);
}

TEST(Triangulate, UShapedVerticalWallIsConcave) {
    // A U in the x-z plane: a 4x3 rectangle minus the 2x2 notch x in [1,3], z in [1,3]; area 12 - 4 = 8,
    // 8 vertices -> 6 triangles. Seen from -y (x right, z up) the ring goes up the left side first, i.e.
    // clockwise, so seen from +y it is counter-clockwise and the triangles must face +y.
    Surface s = makeSurface({{{0, 0, 0}, {0, 0, 3}, {1, 0, 3}, {1, 0, 1}, {3, 0, 1}, {3, 0, 3},
                              {4, 0, 3}, {4, 0, 0}}});
    ASSERT_TRUE(triangulateSurface(s));
    EXPECT_EQ(s.triangles.size(), 6u);
    bool aligned = false;
    EXPECT_NEAR(triangulatedArea(s, {0, 1, 0}, &aligned), 8.0, 1e-12);
    EXPECT_TRUE(aligned);
}

TEST(Triangulate, CollinearVerticesAreKeptAndUsed) {
    // A 2x2 square with a vertex in the middle of every edge: 8 vertices -> 6 triangles, none degenerate.
    Surface s = makeSurface(
        {{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {2, 2, 0}, {1, 2, 0}, {0, 2, 0}, {0, 1, 0}}});
    ASSERT_TRUE(triangulateSurface(s));
    EXPECT_EQ(s.triangles.size(), 6u);
    bool aligned = false;
    EXPECT_NEAR(triangulatedArea(s, {0, 0, 1}, &aligned), 4.0, 1e-12);
    EXPECT_TRUE(aligned);  // a zero-area triangle would fail the strict dot > 0 test
}

TEST(Triangulate, SlightlyNonPlanarRingAtCityCoordinates) {
    // A roof quad 2.6 million metres from the origin with 1 mm of non-planarity (EPSG:2056-like values).
    const glm::dvec3 o(2682000.0, 1247000.0, 450.0);
    Surface s = makeSurface({{o + glm::dvec3(0, 0, 0), o + glm::dvec3(10, 0, 0.001),
                              o + glm::dvec3(10, 8, 0), o + glm::dvec3(0, 8, 0.001)}});
    ASSERT_TRUE(triangulateSurface(s));
    EXPECT_EQ(s.triangles.size(), 2u);
    bool aligned = false;
    EXPECT_NEAR(triangulatedArea(s, {0, 0, 1}, &aligned), 80.0, 1e-3);
    EXPECT_TRUE(aligned);
}

TEST(Triangulate, DegenerateRingsAreRejected) {
    Surface twoVertices = makeSurface({{{0, 0, 0}, {1, 0, 0}}});
    EXPECT_FALSE(triangulateSurface(twoVertices));
    Surface collinear = makeSurface({{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}});
    auto r = triangulateSurface(collinear);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::InvalidInput);
    EXPECT_NE(r.error().message.find("zero area"), std::string::npos) << r.error().message;
    Surface repeated = makeSurface({{{1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}}});
    EXPECT_FALSE(triangulateSurface(repeated));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    Surface notFinite = makeSurface({{{0, 0, 0}, {1, 0, 0}, {1, nan, 0}}});
    auto nf = triangulateSurface(notFinite);
    ASSERT_FALSE(nf);
    EXPECT_NE(nf.error().message.find("non-finite"), std::string::npos);
    Surface empty;
    EXPECT_FALSE(triangulateSurface(empty));
    EXPECT_TRUE(empty.triangles.empty());
}

TEST(Triangulate, SelfIntersectingBowtieIsRejected) {
    // (0,0)-(2,2)-(2,0)-(0,1): edges 0-1 and 2-3 cross at (2/3, 2/3), a vertex not in the input. The
    // lobes differ in size so the signed area (-1) is not zero and the crossing itself must be caught.
    Surface s = makeSurface({{{0, 0, 0}, {2, 2, 0}, {2, 0, 0}, {0, 1, 0}}});
    auto r = triangulateSurface(s);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("intersect"), std::string::npos) << r.error().message;
}

TEST(Triangulate, ModelDropsBadSurfacesWithOneWarningEach) {
    CityModel m;
    Building b;
    b.id = "house-1";
    b.surfaces.push_back(makeSurface({{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}}));
    b.surfaces.push_back(makeSurface({{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}}));
    m.buildings.push_back(b);
    EXPECT_EQ(triangulateModel(m), 1u);
    ASSERT_EQ(m.buildings[0].surfaces.size(), 1u);
    EXPECT_EQ(m.triangleCount(), 2u);
    ASSERT_EQ(m.warnings.size(), 1u);
    EXPECT_NE(m.warnings[0].find("house-1 surface 1"), std::string::npos) << m.warnings[0];
}
