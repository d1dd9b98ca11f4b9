// Cursor rays, plane and box-face picking, axis drags and angle-held planes for the viewer's section
// handles (SectionPick.h). Closest points between a line and a ray and the slab test for boxes are the
// textbook ones (Ericson, Real-Time Collision Detection, §5.1.8 and §5.3.3).
#include "citylod/engine/SectionPick.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace citylod {

Ray cursorRay(const Camera& camera, double x, double y, double width, double height) {
    const double w = std::max(width, 1.0), h = std::max(height, 1.0);
    const glm::dvec3 f = glm::normalize(camera.target - camera.eye);
    const glm::dvec3 r = glm::normalize(glm::cross(f, camera.up));
    const glm::dvec3 u = glm::cross(r, f);
    const double tanY = std::tan(glm::radians(camera.fovyDegrees) * 0.5);
    const double nx = 2.0 * x / w - 1.0, ny = 1.0 - 2.0 * y / h;  // NDC of the cursor (y up)
    return Ray{camera.eye, glm::normalize(f + r * (nx * tanY * (w / h)) + u * (ny * tanY))};
}

std::optional<double> intersectPlane(const Ray& ray, const Plane& plane) {
    const double denom = glm::dot(plane.normal, ray.direction);
    if (std::abs(denom) < 1e-12) return std::nullopt;
    const double t = -plane.signedDistance(ray.origin) / denom;
    if (t < 0.0) return std::nullopt;
    return t;
}

std::optional<BoxHit> intersectBox(const Ray& ray, const Box3& box) {
    if (box.empty()) return std::nullopt;
    double tNear = -std::numeric_limits<double>::infinity(), tFar = std::numeric_limits<double>::infinity();
    int nearFace = -1, farFace = -1;
    for (int a = 0; a < 3; ++a) {
        const double o = ray.origin[a], d = ray.direction[a];
        if (std::abs(d) < 1e-15) {
            if (o < box.min[a] || o > box.max[a]) return std::nullopt;
            continue;
        }
        // Face numbering of sectionBoxPlanes: 2a is the max face of axis a, 2a + 1 its min face.
        double t0 = (box.min[a] - o) / d, t1 = (box.max[a] - o) / d;
        int f0 = 2 * a + 1, f1 = 2 * a;
        if (t0 > t1) std::swap(t0, t1), std::swap(f0, f1);
        if (t0 > tNear) tNear = t0, nearFace = f0;
        if (t1 < tFar) tFar = t1, farFace = f1;
        if (tNear > tFar) return std::nullopt;
    }
    if (tFar < 0.0) return std::nullopt;  // behind the ray
    if (tNear >= 0.0 && nearFace >= 0) return BoxHit{tNear, nearFace};
    if (farFace < 0) return std::nullopt;
    return BoxHit{tFar, farFace};  // the origin is inside: the face seen from within
}

std::optional<PlaneHit> pickSectionPlane(const Ray& ray, const std::vector<Plane>& planes, const Box3& bounds,
                                         double margin) {
    std::optional<PlaneHit> best;
    Box3 grown = bounds;
    if (!grown.empty()) grown.min -= glm::dvec3(margin), grown.max += glm::dvec3(margin);
    for (std::size_t i = 0; i < planes.size(); ++i) {
        const auto t = intersectPlane(ray, planes[i]);
        if (!t || (best && *t >= best->t)) continue;
        const glm::dvec3 p = ray.at(*t);
        if (!grown.empty() && (glm::any(glm::lessThan(p, grown.min)) || glm::any(glm::greaterThan(p, grown.max))))
            continue;
        bool kept = true;
        const double eps = 1e-9 * (1.0 + glm::length(p));
        for (std::size_t j = 0; j < planes.size() && kept; ++j)
            kept = j == i || planes[j].signedDistance(p) >= -eps;
        if (kept) best = PlaneHit{int(i), p, *t};
    }
    return best;
}

std::optional<double> dragAlongAxis(const Ray& ray, const glm::dvec3& grab, const glm::dvec3& axis) {
    // Minimise |grab + s·a - (o + t·d)|: with w = grab - o and b = a·d, s = (b (d·w) - a·w) / (1 - b²).
    const glm::dvec3 a = glm::normalize(axis), d = ray.direction, w = grab - ray.origin;
    const double b = glm::dot(a, d);
    const double denom = 1.0 - b * b;
    if (denom < 1e-6) return std::nullopt;  // the axis points (almost) along the view ray
    return (b * glm::dot(d, w) - glm::dot(a, w)) / denom;
}

glm::dvec3 normalFromAngles(double azimuthDeg, double tiltDeg) {
    const double az = glm::radians(azimuthDeg), tilt = glm::radians(tiltDeg);
    return {std::cos(tilt) * std::cos(az), std::cos(tilt) * std::sin(az), std::sin(tilt)};
}

Plane planeFromAngles(double azimuthDeg, double tiltDeg, double offset, const glm::dvec3& center) {
    const glm::dvec3 n = normalFromAngles(azimuthDeg, tiltDeg);
    return Plane{n, -glm::dot(n, center + n * offset)};
}

double offsetThrough(double azimuthDeg, double tiltDeg, const glm::dvec3& point, const glm::dvec3& center) {
    return glm::dot(normalFromAngles(azimuthDeg, tiltDeg), point - center);
}

glm::dvec2 anglesOf(const glm::dvec3& normal) {
    const glm::dvec3 n = glm::normalize(normal);
    const double horizontal = std::hypot(n.x, n.y);
    const double az = horizontal > 1e-12 ? std::atan2(n.y, n.x) : 0.0;
    return {glm::degrees(az), glm::degrees(std::atan2(n.z, horizontal))};
}

Plane planeFacingAway(const Ray& ray, const Box3& bounds) {
    glm::dvec3 point = ray.origin;
    if (auto hit = intersectBox(ray, bounds)) {
        point = ray.at(hit->t);
    } else if (!bounds.empty()) {
        point = ray.at(std::max(0.0, glm::dot(bounds.center() - ray.origin, ray.direction)));
    }
    glm::dvec3 n(ray.direction.x, ray.direction.y, 0.0);
    // Looking (almost) straight down: a horizontal plane that keeps what lies below the point.
    n = glm::length(n) > 0.2 ? glm::normalize(n) : glm::dvec3(0.0, 0.0, ray.direction.z < 0.0 ? -1.0 : 1.0);
    return Plane{n, -glm::dot(n, point)};
}

} // namespace citylod
