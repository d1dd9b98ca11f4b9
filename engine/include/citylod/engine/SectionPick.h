#pragma once
// Mouse interaction with section planes and the section box, GL-free so it is unit-tested without a
// window (the viewer's SectionControls calls it): the ray under the cursor, which plane or box face it
// grabs, how far a drag moves that plane along its normal, and planes given by azimuth / tilt / offset
// from a centre (how the viewer holds them, so turning about a grabbed point keeps that point on the plane).
//
// Frames: world metres, z up, as the Camera. Planes are citylod::Plane (n·x + d = 0, kept side >= 0).

#include "citylod/core/Bounds.h"
#include "citylod/engine/Camera.h"
#include "citylod/engine/ViewState.h"

#include <optional>
#include <vector>

namespace citylod {

struct Ray {
    glm::dvec3 origin{0.0};
    glm::dvec3 direction{0.0, 0.0, -1.0};  // unit
    glm::dvec3 at(double t) const { return origin + direction * t; }
};

// The ray from the eye through the cursor at (x, y) in a window of width x height (cursor units with the
// origin top-left, as GLFW reports them; the camera's aspect is width / height, as the renderer uses it).
Ray cursorRay(const Camera& camera, double x, double y, double width, double height);

// Distance along the ray to the plane; nullopt when the ray runs parallel to it or the plane lies behind.
std::optional<double> intersectPlane(const Ray& ray, const Plane& plane);

// Where the ray meets the box: its entry point, or its exit point when the ray starts inside (the face
// seen from inside). `face` follows sectionBoxPlanes (Section.h): 0 +x (max.x), 1 -x, 2 +y, 3 -y, 4 +z,
// 5 -z. nullopt when it misses.
struct BoxHit {
    double t = 0.0;
    int face = 0;
};
std::optional<BoxHit> intersectBox(const Ray& ray, const Box3& box);

// The section plane under the cursor: the nearest of `planes` whose hit point lies inside `bounds` grown by
// `margin` metres and is kept by every other plane (the part of the plane where its cap can show).
struct PlaneHit {
    int plane = -1;
    glm::dvec3 point{0.0};
    double t = 0.0;
};
std::optional<PlaneHit> pickSectionPlane(const Ray& ray, const std::vector<Plane>& planes, const Box3& bounds,
                                         double margin = 0.0);

// Dragging along an axis (a gizmo handle): the signed distance s such that grab + s·axis (axis unit) is the
// point of that line nearest to the cursor ray. nullopt when the ray is (nearly) parallel to the axis, so
// the movement is undefined: the caller keeps the plane where it is.
std::optional<double> dragAlongAxis(const Ray& ray, const glm::dvec3& grab, const glm::dvec3& axis);

// A plane as the viewer holds it: unit normal at azimuth (degrees from +x towards +y) and tilt (degrees
// above the horizon), through center + offset·normal.
glm::dvec3 normalFromAngles(double azimuthDeg, double tiltDeg);
Plane planeFromAngles(double azimuthDeg, double tiltDeg, double offset, const glm::dvec3& center);
// The offset that makes the plane of that normal pass through `point` (turning a plane about a point).
double offsetThrough(double azimuthDeg, double tiltDeg, const glm::dvec3& point, const glm::dvec3& center);
// Azimuth and tilt (degrees) of a unit normal.
glm::dvec2 anglesOf(const glm::dvec3& normal);

// A new plane where the user clicks: through the point where the ray enters `bounds` (or, when it misses,
// the point of the ray nearest their centre), vertical and facing away from the camera (normal = the ray's
// horizontal direction), so what lies between the camera and that point is cut away and the cut faces the
// viewer. A ray looking (almost) straight down gives a horizontal plane keeping what is below the point.
Plane planeFacingAway(const Ray& ray, const Box3& bounds);

} // namespace citylod
