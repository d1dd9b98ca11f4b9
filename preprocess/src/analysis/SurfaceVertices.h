#pragma once
// Surface triangles index the rings' vertices counted ring by ring; this flattens them once.

#include "citylod/preprocess/CityModel.h"

#include <vector>

namespace citylod::analysis {

inline std::vector<glm::dvec3> flatVertices(const Surface& s) {
    std::vector<glm::dvec3> v;
    for (const auto& ring : s.rings) v.insert(v.end(), ring.begin(), ring.end());
    return v;
}

inline std::vector<glm::dvec2> flatUvs(const Surface& s) {
    std::vector<glm::dvec2> v;
    for (const auto& ring : s.uvs) v.insert(v.end(), ring.begin(), ring.end());
    return v;
}

} // namespace citylod::analysis
