#pragma once
// Axis-aligned boxes and bounding spheres in double precision (world/local metric frames).

#include <glm/glm.hpp>

#include <limits>

namespace citylod {

struct Box3 {
    glm::dvec3 min{std::numeric_limits<double>::infinity()};
    glm::dvec3 max{-std::numeric_limits<double>::infinity()};

    bool empty() const { return min.x > max.x || min.y > max.y || min.z > max.z; }
    void extend(const glm::dvec3& p) {
        min = glm::min(min, p);
        max = glm::max(max, p);
    }
    void extend(const Box3& b) {
        if (b.empty()) return;
        extend(b.min);
        extend(b.max);
    }
    glm::dvec3 center() const { return 0.5 * (min + max); }
    glm::dvec3 size() const { return empty() ? glm::dvec3(0.0) : max - min; }
    // Radius of the sphere through the box corners, centred at center().
    double radius() const { return empty() ? 0.0 : 0.5 * glm::length(max - min); }
};

struct Sphere {
    glm::dvec3 center{0.0};
    double radius = 0.0;
};

} // namespace citylod
