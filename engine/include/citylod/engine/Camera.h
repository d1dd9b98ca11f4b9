#pragma once
// Perspective camera in double precision (world frame: metres, z up). The renderer builds camera-relative
// matrices from it: each mesh's origin minus the eye is taken in double before anything becomes float.

#include "citylod/core/Bounds.h"
#include "citylod/core/Result.h"

#include <glm/glm.hpp>

#include <string>

namespace citylod {

struct Camera {
    glm::dvec3 eye{0.0, -10.0, 5.0};
    glm::dvec3 target{0.0};
    glm::dvec3 up{0.0, 0.0, 1.0};
    double fovyDegrees = 45.0;  // vertical field of view
    double nearPlane = 0.5;     // metres
    double farPlane = 10000.0;  // metres

    // View matrix with the eye at the origin (rotation only): what camera-relative rendering uses.
    glm::dmat4 rotationView() const;
    // Full view matrix (eye translation included); for CPU-side work such as culling.
    glm::dmat4 view() const;
    glm::dmat4 projection(double aspect) const;
};

// A camera that sees the whole box from the south-west, 30 degrees above the horizon, with near and far
// planes fitted to the box so depth precision is not wasted.
Camera frameBox(const Box3& box, double aspect, double fovyDegrees = 45.0);

// Sets near and far so the box lies between them (near never below 5 cm or far/10^4).
void fitDepthRange(Camera& camera, const Box3& box);

// Parses "ex,ey,ez,tx,ty,tz[,ux,uy,uz]" (metres, world frame) for --camera options.
Result<Camera> parseCamera(const std::string& text, const Camera& base);

} // namespace citylod
