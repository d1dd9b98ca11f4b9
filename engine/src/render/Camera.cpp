#include "citylod/engine/Camera.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace citylod {

glm::dmat4 Camera::rotationView() const { return glm::lookAt(glm::dvec3(0.0), target - eye, up); }
glm::dmat4 Camera::view() const { return glm::lookAt(eye, target, up); }
glm::dmat4 Camera::projection(double aspect) const {
    return glm::perspective(glm::radians(fovyDegrees), aspect, nearPlane, farPlane);
}

Camera frameBox(const Box3& box, double aspect, double fovyDegrees) {
    Camera c;
    c.fovyDegrees = fovyDegrees;
    if (box.empty()) return c;
    const double elevation = glm::radians(30.0), azimuth = glm::radians(-135.0);  // from the south-west
    const glm::dvec3 dir(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                         std::sin(elevation));  // from the target towards the eye
    const glm::dvec3 right = glm::normalize(glm::cross(-dir, c.up));
    const glm::dvec3 upv = glm::cross(right, -dir);
    const double tanY = std::tan(glm::radians(fovyDegrees) * 0.5);
    const double tanX = tanY * aspect;
    // The smallest distance at which every box corner is inside the frustum: a corner q (relative to the
    // centre) sits at depth d - q.dir, so it fits when d >= |q.right| / tanX + q.dir (and likewise for up).
    double distance = 0.0;
    for (int i = 0; i < 8; ++i) {
        const glm::dvec3 corner((i & 1) ? box.max.x : box.min.x, (i & 2) ? box.max.y : box.min.y,
                                (i & 4) ? box.max.z : box.min.z);
        const glm::dvec3 q = corner - box.center();
        distance = std::max(distance, std::abs(glm::dot(q, right)) / tanX + glm::dot(q, dir));
        distance = std::max(distance, std::abs(glm::dot(q, upv)) / tanY + glm::dot(q, dir));
    }
    distance = std::max(distance * 1.08, 1e-3);
    c.target = box.center();
    c.eye = c.target + dir * distance;
    fitDepthRange(c, box);
    return c;
}

void fitDepthRange(Camera& c, const Box3& box) {
    if (box.empty()) return;
    const double r = std::max(box.radius(), 1e-3);
    const double d = glm::length(box.center() - c.eye);
    c.farPlane = d + r * 1.1;
    // Inside or near the box the near plane must be small; far away it may grow (depth precision).
    c.nearPlane = std::max(d - r * 1.1, std::max(c.farPlane * 1e-4, 0.05));
}

Result<Camera> parseCamera(const std::string& text, const Camera& base) {
    std::vector<double> v;
    std::stringstream ss(text);
    for (std::string item; std::getline(ss, item, ',');) {
        try {
            std::size_t used = 0;
            v.push_back(std::stod(item, &used));
            if (used != item.size()) throw std::invalid_argument(item);
        } catch (const std::exception&) {
            return makeError(ErrorCode::InvalidInput, "--camera: '" + item + "' is not a number");
        }
        if (!std::isfinite(v.back())) return makeError(ErrorCode::InvalidInput, "--camera: values must be finite");
    }
    if (v.size() != 6 && v.size() != 9)
        return makeError(ErrorCode::InvalidInput, "--camera: expected ex,ey,ez,tx,ty,tz[,ux,uy,uz], got " +
                                                      std::to_string(v.size()) + " numbers");
    Camera c = base;
    c.eye = {v[0], v[1], v[2]};
    c.target = {v[3], v[4], v[5]};
    if (v.size() == 9) c.up = {v[6], v[7], v[8]};
    if (glm::length(c.target - c.eye) <= 0.0) return makeError(ErrorCode::InvalidInput, "--camera: eye equals target");
    if (glm::length(glm::cross(c.target - c.eye, c.up)) <= 1e-12)
        return makeError(ErrorCode::InvalidInput, "--camera: view direction is parallel to up");
    return c;
}

} // namespace citylod
