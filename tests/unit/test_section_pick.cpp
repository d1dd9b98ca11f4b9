// Section handles without GL: cursor rays, plane and box-face picking, axis drags and planes held as
// azimuth / tilt / offset (what the viewer's mouse interaction computes; SectionPick.h).
#include "citylod/engine/Section.h"
#include "citylod/engine/SectionPick.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace citylod;

namespace {
// Pixel (top-left origin) where the camera projects a world point, with the renderer's own matrices.
glm::dvec2 project(const Camera& c, const glm::dvec3& p, double w, double h) {
    const glm::dvec4 clip = c.projection(w / h) * c.view() * glm::dvec4(p, 1.0);
    const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
    return {(ndc.x * 0.5 + 0.5) * w, (0.5 - ndc.y * 0.5) * h};
}

Camera lookingNorth() {
    Camera c;
    c.eye = {0, -20, 5};
    c.target = {0, 0, 5};
    c.fovyDegrees = 60.0;
    return c;
}
} // namespace

TEST(SectionPick, CursorRayProjectsBackOntoTheCursor) {
    // Any point along the ray through a pixel must project onto that pixel (the ray inverts the camera).
    Camera c;
    c.eye = {3, -7, 12};
    c.target = {10, 4, 1};
    c.fovyDegrees = 50.0;
    const double w = 800, h = 500;
    for (const glm::dvec2 px : {glm::dvec2(400, 250), glm::dvec2(10, 20), glm::dvec2(790, 480), glm::dvec2(123, 456)}) {
        const Ray r = cursorRay(c, px.x, px.y, w, h);
        EXPECT_NEAR(glm::length(r.direction), 1.0, 1e-12);
        for (double t : {1.0, 25.0}) {
            const glm::dvec2 back = project(c, r.at(t), w, h);
            EXPECT_NEAR(back.x, px.x, 1e-6);
            EXPECT_NEAR(back.y, px.y, 1e-6);
        }
    }
    // The centre pixel looks straight at the target.
    const Ray centre = cursorRay(c, w / 2, h / 2, w, h);
    EXPECT_NEAR(glm::dot(centre.direction, glm::normalize(c.target - c.eye)), 1.0, 1e-12);
}

TEST(SectionPick, PlaneAndBoxIntersections) {
    const Ray r{{0, -20, 5}, {0, 1, 0}};
    // The plane y = 3 (n = +y, d = -3) is 23 m ahead; one behind the origin is not hit, nor a parallel one.
    EXPECT_NEAR(*intersectPlane(r, Plane{{0, 1, 0}, -3.0}), 23.0, 1e-12);
    EXPECT_FALSE(intersectPlane(r, Plane{{0, 1, 0}, 30.0}).has_value());
    EXPECT_FALSE(intersectPlane(r, Plane{{1, 0, 0}, 0.0}).has_value());
    Box3 box;
    box.extend({-5, -5, 0});
    box.extend({5, 5, 10});
    // From outside the ray enters through the -y face (face 3) at y = -5, 15 m ahead.
    auto in = intersectBox(r, box);
    ASSERT_TRUE(in.has_value());
    EXPECT_NEAR(in->t, 15.0, 1e-12);
    EXPECT_EQ(in->face, 3);
    // From inside it leaves through the +y face (face 2), the one seen from within.
    auto out = intersectBox(Ray{{0, 0, 5}, {0, 1, 0}}, box);
    ASSERT_TRUE(out.has_value());
    EXPECT_NEAR(out->t, 5.0, 1e-12);
    EXPECT_EQ(out->face, 2);
    // Looking down from above enters through the top (+z, face 4); a ray passing beside the box misses.
    auto top = intersectBox(Ray{{1, 1, 50}, {0, 0, -1}}, box);
    ASSERT_TRUE(top.has_value());
    EXPECT_EQ(top->face, 4);
    EXPECT_NEAR(top->t, 40.0, 1e-12);
    EXPECT_FALSE(intersectBox(Ray{{8, -20, 5}, {0, 1, 0}}, box).has_value());
    // Face numbers are those of sectionBoxPlanes: the plane of the face hit passes through the hit point.
    const auto planes = sectionBoxPlanes(box);
    EXPECT_NEAR(planes[std::size_t(in->face)].signedDistance(r.at(in->t)), 0.0, 1e-12);
    EXPECT_NEAR(planes[std::size_t(top->face)].signedDistance(glm::dvec3(1, 1, 10)), 0.0, 1e-12);
}

TEST(SectionPick, PicksTheNearestPlaneWhereItsCapCanShow) {
    Box3 bounds;
    bounds.extend({-10, -10, 0});
    bounds.extend({10, 10, 20});
    const Camera cam = lookingNorth();
    const Ray r = cursorRay(cam, 400, 300, 800, 600);  // straight ahead, along +y at z = 5
    // Plane A: y = -2 keeping y >= -2; plane B: y = 4 keeping y <= 4. A is nearer and kept by B: A wins.
    std::vector<Plane> planes = {Plane{{0, 1, 0}, 2.0}, Plane{{0, -1, 0}, 4.0}};
    auto hit = pickSectionPlane(r, planes, bounds);
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->plane, 0);
    EXPECT_NEAR(hit->point.y, -2.0, 1e-9);
    // When B cuts away the part of A under the cursor (B keeps y >= 6, so A at y = -2 is cut), the cursor
    // grabs B instead.
    planes[1] = Plane{{0, 1, 0}, -6.0};
    hit = pickSectionPlane(r, planes, bounds);
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->plane, 1);
    // Outside the model's bounds nothing is grabbed (a plane far beyond the model), unless within margin.
    const std::vector<Plane> far = {Plane{{0, 1, 0}, -13.0}};
    EXPECT_FALSE(pickSectionPlane(r, far, bounds).has_value());
    EXPECT_TRUE(pickSectionPlane(r, far, bounds, 5.0).has_value());
}

TEST(SectionPick, DraggingAlongTheNormalFollowsTheCursor) {
    // A plane x = 0 grabbed at (0, 0, 5), seen from the south; the cursor moves to where the world point
    // (3, 0, 5) appears: the nearest point of the normal line to the new ray is (3, 0, 5), so s = 3.
    const Camera cam = lookingNorth();
    const glm::dvec3 grab(0, 0, 5);
    const glm::dvec2 px = project(cam, {3, 0, 5}, 800, 600);
    const Ray r = cursorRay(cam, px.x, px.y, 800, 600);
    auto s = dragAlongAxis(r, grab, {1, 0, 0});
    ASSERT_TRUE(s.has_value());
    EXPECT_NEAR(*s, 3.0, 1e-9);
    // Along the view direction the drag is undefined (a handle pointing at the eye).
    EXPECT_FALSE(dragAlongAxis(Ray{{0, -20, 5}, {0, 1, 0}}, grab, {0, 1, 0}).has_value());
}

TEST(SectionPick, AngleHeldPlanesTurnAboutTheGrabbedPoint) {
    const glm::dvec3 center(100, 200, 10);
    // Azimuth 90, tilt 0: normal +y; offset 5 puts the plane at y = 205.
    const Plane p = planeFromAngles(90.0, 0.0, 5.0, center);
    EXPECT_NEAR(p.normal.y, 1.0, 1e-12);
    EXPECT_NEAR(p.signedDistance({0, 205, 0}), 0.0, 1e-9);
    // Turned by 30 degrees and tilted by 20 about a point on it: that point stays on the plane.
    const glm::dvec3 pivot(104, 205, 13);
    ASSERT_NEAR(p.signedDistance(pivot), 0.0, 1e-9);
    const double offset = offsetThrough(120.0, 20.0, pivot, center);
    const Plane q = planeFromAngles(120.0, 20.0, offset, center);
    EXPECT_NEAR(q.signedDistance(pivot), 0.0, 1e-9);
    EXPECT_NEAR(glm::length(q.normal), 1.0, 1e-12);
    const glm::dvec2 angles = anglesOf(q.normal);
    EXPECT_NEAR(angles.x, 120.0, 1e-9);
    EXPECT_NEAR(angles.y, 20.0, 1e-9);
}

TEST(SectionPick, ANewPlaneCutsAwayWhatLiesBetweenTheCameraAndTheClick) {
    Box3 bounds;
    bounds.extend({-10, -10, 0});
    bounds.extend({10, 10, 20});
    const Camera cam = lookingNorth();
    const Plane p = planeFacingAway(cursorRay(cam, 400, 300, 800, 600), bounds);
    // Vertical, through the box's -y face where the ray enters (y = -10), keeping what lies beyond it.
    EXPECT_NEAR(p.normal.z, 0.0, 1e-12);
    EXPECT_NEAR(p.signedDistance({0, -10, 5}), 0.0, 1e-9);
    EXPECT_LT(p.signedDistance(cam.eye), 0.0) << "the camera's side is cut away";
    EXPECT_GT(p.signedDistance({0, 0, 5}), 0.0) << "the model beyond the click is kept";
    // Looking straight down: a horizontal plane that keeps what is below.
    Camera down;
    down.eye = {0, 0, 100};
    down.target = {0, 0, 0};
    down.up = {0, 1, 0};
    const Plane h = planeFacingAway(cursorRay(down, 400, 300, 800, 600), bounds);
    EXPECT_NEAR(h.normal.z, -1.0, 1e-12);
    EXPECT_NEAR(h.signedDistance({0, 0, 20}), 0.0, 1e-9);
    EXPECT_GT(h.signedDistance({0, 0, 5}), 0.0);
}
