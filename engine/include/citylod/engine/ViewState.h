#pragma once
// What tile selection needs to know about the camera, in double precision and free of GL: eye, viewing
// direction, vertical field of view, viewport and near/far planes; plus the six-plane view frustum.

#include "citylod/core/Bounds.h"
#include "citylod/core/Tileset.h"

#include <glm/glm.hpp>

#include <array>
#include <limits>

namespace citylod {

struct Camera;

// Contract: forward and up are non-zero and not parallel (they need not be unit length or orthogonal:
// up is re-orthogonalised against forward); 0 < fovyRadians < pi; viewport sizes > 0; 0 < nearPlane <
// farPlane (farPlane may be infinite: then there is no far plane).
struct ViewState {
    glm::dvec3 eye{0.0};
    glm::dvec3 forward{0.0, 1.0, 0.0};
    glm::dvec3 up{0.0, 0.0, 1.0};
    double fovyRadians = 0.785398163397448;  // 45 degrees
    int viewportWidth = 1280;
    int viewportHeight = 720;
    double nearPlane = 0.5;
    double farPlane = std::numeric_limits<double>::infinity();

    bool valid() const;
    double aspect() const { return static_cast<double>(viewportWidth) / static_cast<double>(viewportHeight); }
};

// The view of a citylod::Camera (looking from eye to target) on a viewport of the given size.
ViewState viewFromCamera(const Camera& camera, int viewportWidth, int viewportHeight);

// Plane n·x + d = 0 with n of unit length; the inside is n·x + d >= 0.
struct Plane {
    glm::dvec3 normal{0.0, 0.0, 1.0};
    double d = 0.0;
    double signedDistance(const glm::dvec3& p) const { return glm::dot(normal, p) + d; }
};

// The view frustum as inward-facing planes: left, right, bottom, top, near and (when finite) far.
// Tests are conservative: a volume reported outside is entirely outside one plane; a volume reported
// inside may still miss the frustum near its corners (a standard plane test, cheap and never culls
// anything visible).
struct Frustum {
    std::array<Plane, 6> planes{};
    int planeCount = 0;

    bool intersects(const Sphere& sphere) const;
    bool intersects(const OrientedBox& box) const;
};

Frustum makeFrustum(const ViewState& view);

} // namespace citylod
