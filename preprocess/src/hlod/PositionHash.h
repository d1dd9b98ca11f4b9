#pragma once
// Hash of an exact double position, for welding identical vertices (conflation, simplification).

#include <glm/glm.hpp>

#include <functional>

namespace citylod::hlod {

struct PositionHash {
    std::size_t operator()(const glm::dvec3& p) const {
        std::size_t h = std::hash<double>()(p.x);
        h = h * 1000003u ^ std::hash<double>()(p.y);
        return h * 1000003u ^ std::hash<double>()(p.z);
    }
};

} // namespace citylod::hlod
