#include "citylod/engine/ViewState.h"

#include "citylod/engine/Camera.h"

#include <cmath>

namespace citylod {

bool ViewState::valid() const {
    const auto finite3 = [](const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
    if (!finite3(eye) || !finite3(forward) || !finite3(up)) return false;
    if (glm::length(forward) == 0.0 || glm::length(glm::cross(forward, up)) <= 1e-12 * glm::length(forward) * glm::length(up))
        return false;
    return fovyRadians > 0.0 && fovyRadians < 3.14159265358979 && viewportWidth > 0 && viewportHeight > 0 &&
           nearPlane > 0.0 && std::isfinite(nearPlane) && farPlane > nearPlane;
}

ViewState viewFromCamera(const Camera& camera, int viewportWidth, int viewportHeight) {
    ViewState v;
    v.eye = camera.eye;
    v.forward = camera.target - camera.eye;
    v.up = camera.up;
    v.fovyRadians = glm::radians(camera.fovyDegrees);
    v.viewportWidth = viewportWidth;
    v.viewportHeight = viewportHeight;
    v.nearPlane = camera.nearPlane;
    v.farPlane = camera.farPlane;
    return v;
}

Frustum makeFrustum(const ViewState& view) {
    const glm::dvec3 f = glm::normalize(view.forward);
    const glm::dvec3 r = glm::normalize(glm::cross(f, view.up));
    const glm::dvec3 u = glm::cross(r, f);
    const double tanY = std::tan(0.5 * view.fovyRadians);
    const double tanX = tanY * view.aspect();
    // A point p (relative to the eye) with depth z = p·f is inside the left plane when p·r >= -z·tanX,
    // i.e. p·(r + f·tanX) >= 0; likewise for the other sides.
    Frustum fr;
    const auto add = [&](const glm::dvec3& n, const glm::dvec3& through) {
        const glm::dvec3 unit = glm::normalize(n);
        fr.planes[static_cast<std::size_t>(fr.planeCount++)] = Plane{unit, -glm::dot(unit, through)};
    };
    add(r + f * tanX, view.eye);
    add(-r + f * tanX, view.eye);
    add(u + f * tanY, view.eye);
    add(-u + f * tanY, view.eye);
    add(f, view.eye + f * view.nearPlane);
    if (std::isfinite(view.farPlane)) add(-f, view.eye + f * view.farPlane);
    return fr;
}

bool Frustum::intersects(const Sphere& sphere) const {
    for (int i = 0; i < planeCount; ++i)
        if (planes[static_cast<std::size_t>(i)].signedDistance(sphere.center) < -sphere.radius) return false;
    return true;
}

bool Frustum::intersects(const OrientedBox& box) const {
    for (int i = 0; i < planeCount; ++i) {
        const Plane& p = planes[static_cast<std::size_t>(i)];
        // Half-extent of the box along the plane normal.
        const double extent = std::abs(glm::dot(p.normal, box.halfAxes[0])) + std::abs(glm::dot(p.normal, box.halfAxes[1])) +
                              std::abs(glm::dot(p.normal, box.halfAxes[2]));
        if (p.signedDistance(box.center) < -extent) return false;
    }
    return true;
}

} // namespace citylod
