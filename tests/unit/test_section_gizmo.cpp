// Drawn section handles without GL (SectionGizmo.h): the plane ∩ box polygon on axis and oblique planes
// against hand-computed corners, convex clipping, and the line batches the viewer and `citylod render
// --section-handles` draw.
#include "citylod/engine/SectionGizmo.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace citylod;

namespace {
Box3 box(glm::dvec3 lo, glm::dvec3 hi) {
    Box3 b;
    b.min = lo;
    b.max = hi;
    return b;
}

Plane plane(glm::dvec3 n, double d) {
    const double len = glm::length(n);
    return Plane{n / len, d / len};
}

// True when `got` is `want` up to a cyclic shift (the starting corner is arbitrary, the order is not).
bool sameCycle(const std::vector<glm::dvec3>& got, const std::vector<glm::dvec3>& want, double tol = 1e-12) {
    if (got.size() != want.size()) return false;
    for (std::size_t shift = 0; shift < got.size(); ++shift) {
        bool all = true;
        for (std::size_t i = 0; i < got.size() && all; ++i)
            all = glm::distance(got[(i + shift) % got.size()], want[i]) <= tol;
        if (all) return true;
    }
    return false;
}

// Vector area (½ Σ p_i × p_i+1): its length is the area, its direction the normal of a counter-clockwise
// polygon.
glm::dvec3 vectorArea(const std::vector<glm::dvec3>& poly) {
    glm::dvec3 a(0.0);
    for (std::size_t i = 0; i < poly.size(); ++i) a += glm::cross(poly[i], poly[(i + 1) % poly.size()]);
    return 0.5 * a;
}

bool hasSegment(const std::vector<glm::dvec3>& segs, glm::dvec3 a, glm::dvec3 b, double tol = 1e-9) {
    for (std::size_t i = 0; i + 1 < segs.size(); i += 2)
        if ((glm::distance(segs[i], a) < tol && glm::distance(segs[i + 1], b) < tol) ||
            (glm::distance(segs[i], b) < tol && glm::distance(segs[i + 1], a) < tol))
            return true;
    return false;
}
} // namespace

TEST(SectionGizmo, AxisPlaneCutsARectangleOrderedAboutTheNormal) {
    // x = 2 (n = +x, d = -2) through [0,4]x[0,2]x[0,1]: the rectangle y in [0,2], z in [0,1] at x = 2.
    // Counter-clockwise about +x means y turns into z: (y,z) = (0,0) (2,0) (2,1) (0,1).
    const auto poly = planeBoxPolygon(plane({1, 0, 0}, -2), box({0, 0, 0}, {4, 2, 1}));
    EXPECT_TRUE(sameCycle(poly, {{2, 0, 0}, {2, 2, 0}, {2, 2, 1}, {2, 0, 1}})) << poly.size();
    // The same plane facing the other way (keeps x <= 2) gives the reverse order.
    const auto flipped = planeBoxPolygon(plane({-1, 0, 0}, 2), box({0, 0, 0}, {4, 2, 1}));
    EXPECT_TRUE(sameCycle(flipped, {{2, 0, 1}, {2, 2, 1}, {2, 2, 0}, {2, 0, 0}}));
}

TEST(SectionGizmo, ObliquePlaneCutsAHexagonOrATriangle) {
    const Box3 cube = box({0, 0, 0}, {1, 1, 1});
    // x + y + z = 1.5 meets the unit cube in the regular hexagon through the edge midpoints (one coordinate
    // 1, one 0.5, one 0); its side is |(1,.5,0) - (1,0,.5)| = sqrt(0.5), its area 3 sqrt(3)/2 · 0.5.
    const Plane p = plane({1, 1, 1}, -1.5);
    const auto hex = planeBoxPolygon(p, cube);
    ASSERT_EQ(hex.size(), 6u);
    for (std::size_t i = 0; i < 6; ++i) {
        EXPECT_NEAR(p.signedDistance(hex[i]), 0.0, 1e-12);
        EXPECT_NEAR(glm::distance(hex[i], hex[(i + 1) % 6]), std::sqrt(0.5), 1e-12) << "corners in order";
    }
    const glm::dvec3 area = vectorArea(hex);
    EXPECT_NEAR(glm::length(area), 1.5 * std::sqrt(3.0) * 0.5, 1e-12);
    EXPECT_GT(glm::dot(area, p.normal), 0.0) << "counter-clockwise seen from the kept side";
    EXPECT_TRUE(std::find_if(hex.begin(), hex.end(), [](const glm::dvec3& q) {
                    return glm::distance(q, glm::dvec3(1, 0.5, 0)) < 1e-12;
                }) != hex.end());
    // x + y + z = 0.5 cuts the corner at the origin off: the triangle (0.5,0,0) (0,0.5,0) (0,0,0.5).
    const auto tri = planeBoxPolygon(plane({1, 1, 1}, -0.5), cube);
    EXPECT_TRUE(sameCycle(tri, {{0.5, 0, 0}, {0, 0.5, 0}, {0, 0, 0.5}}));
}

TEST(SectionGizmo, PlaneOnAFaceGivesTheFaceAndAMissGivesNothing) {
    const Box3 cube = box({0, 0, 0}, {1, 1, 1});
    // z = 1 lies on the top face: its four corners (each found once although it ends three edges).
    EXPECT_TRUE(sameCycle(planeBoxPolygon(plane({0, 0, 1}, -1), cube), {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}));
    EXPECT_TRUE(planeBoxPolygon(plane({1, 0, 0}, -5), cube).empty()) << "x = 5 misses";
    EXPECT_TRUE(planeBoxPolygon(plane({1, 1, 1}, 0), cube).empty()) << "touches the corner (0,0,0) only";
    EXPECT_TRUE(planeBoxPolygon(plane({1, 1, 0}, 0), cube).empty()) << "touches the edge x = y = 0 only";
    EXPECT_TRUE(planeBoxPolygon(plane({1, 0, 0}, 0), Box3{}).empty()) << "empty box";
}

TEST(SectionGizmo, ClipPolygonKeepsTheKeptSide) {
    const std::vector<glm::dvec3> square{{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
    // Keep x >= 1: the right half, order kept.
    EXPECT_TRUE(sameCycle(clipPolygon(square, plane({1, 0, 0}, -1)), {{1, 0, 0}, {2, 0, 0}, {2, 2, 0}, {1, 2, 0}}));
    EXPECT_TRUE(clipPolygon(square, plane({1, 0, 0}, -3)).empty()) << "all of it cut away";
    EXPECT_EQ(clipPolygon(square, plane({1, 0, 0}, 1)).size(), 4u) << "all of it kept";
}

TEST(SectionGizmo, PlaneHandlesAreOutlinesClippedByTheOtherPlanesWithArrows) {
    // Bounds [0,10]x[0,10]x[0,10]; plane A keeps x >= 5, plane B keeps z <= 4 (n = -z, d = 4).
    const Box3 bounds = box({0, 0, 0}, {10, 10, 10});
    SectionState s;
    s.planes = {plane({1, 0, 0}, -5), plane({0, 0, -1}, 4)};
    s.handles = true;
    s.activeHandle = 1;
    const auto batches = sectionHandleLines(s, bounds);
    ASSERT_EQ(batches.size(), 2u);
    EXPECT_EQ(batches[0].color, kHandleColor);
    EXPECT_EQ(batches[1].color, kActiveHandleColor);
    const auto& a = batches[0].segments;
    // A's outline x = 5 is clipped by B to z <= 4: its top edge is at z = 4, not 10.
    EXPECT_TRUE(hasSegment(a, {5, 10, 4}, {5, 0, 4}) || hasSegment(a, {5, 0, 4}, {5, 10, 4}));
    EXPECT_FALSE(hasSegment(a, {5, 0, 10}, {5, 10, 10}));
    // A's arrow: from the outline's centre (5, 5, 2) along +x, 12 % of the bounds' largest side.
    EXPECT_TRUE(hasSegment(a, {5, 5, 2}, {6.2, 5, 2}));
    // B (the active one) is outlined on z = 4 over x >= 5 only, and its arrow points down.
    const auto& b = batches[1].segments;
    EXPECT_TRUE(hasSegment(b, {5, 0, 4}, {10, 0, 4}));
    EXPECT_FALSE(hasSegment(b, {0, 0, 4}, {5, 0, 4}));
    EXPECT_TRUE(hasSegment(b, {7.5, 5, 4}, {7.5, 5, 2.8}));
    for (const auto& batch : batches) EXPECT_EQ(batch.segments.size() % 2, 0u);

    // Nothing to draw: no planes, or a plane missing the bounds.
    EXPECT_TRUE(sectionHandleLines(SectionState{}, bounds).empty());
    SectionState miss;
    miss.planes = {plane({1, 0, 0}, -50)};
    EXPECT_TRUE(sectionHandleLines(miss, bounds).empty());
}

TEST(SectionGizmo, BoxHandlesAreTwelveEdgesAndFaceMarksWithTheActiveFaceHighlighted) {
    SectionState s;
    s.box = box({-2, -1, 0}, {2, 1, 3});
    s.planes = sectionBoxPlanes(*s.box);
    s.activeHandle = 4;  // +z, the top face
    const auto batches = sectionHandleLines(s, box({-10, -10, 0}, {10, 10, 5}));
    ASSERT_EQ(batches.size(), 2u);
    const auto& edges = batches[0].segments;
    EXPECT_TRUE(hasSegment(edges, {-2, -1, 0}, {2, -1, 0}));
    EXPECT_TRUE(hasSegment(edges, {2, 1, 0}, {2, 1, 3}));
    EXPECT_TRUE(hasSegment(edges, {-2, 1, 3}, {2, 1, 3}));
    // 12 edges + 5 inactive face marks (4 square sides + 1 tick each) = 37 segments.
    EXPECT_EQ(edges.size(), 2u * (12 + 5 * 5));
    // The +x face mark: half size min(5 % of 4, 20 % of min(2, 3)) = 0.2, tick outwards 0.4 long.
    EXPECT_TRUE(hasSegment(edges, {2, 0, 1.5}, {2.4, 0, 1.5}));
    EXPECT_TRUE(hasSegment(edges, {2, -0.2, 1.3}, {2, 0.2, 1.3}) || hasSegment(edges, {2, 0.2, 1.3}, {2, -0.2, 1.3}));
    // The active top face: its mark, tick up and its own outline in the highlight colour.
    const auto& top = batches[1].segments;
    EXPECT_EQ(batches[1].color, kActiveHandleColor);
    EXPECT_TRUE(hasSegment(top, {0, 0, 3}, {0, 0, 3.4}));
    EXPECT_TRUE(hasSegment(top, {-2, -1, 3}, {2, -1, 3}));
    EXPECT_EQ(top.size(), 2u * (5 + 4));
}
