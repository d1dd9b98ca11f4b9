#include "citylod/core/Scene.h"

namespace citylod {

std::size_t Scene::triangleCount() const {
    std::size_t n = 0;
    for (const auto& p : primitives) n += p.triangleCount();
    return n;
}

void Scene::recomputeBounds() {
    bounds = Box3{};
    for (auto& p : primitives) {
        p.bounds = Box3{};
        for (const auto& v : p.positions) p.bounds.extend(p.origin + glm::dvec3(v));
        bounds.extend(p.bounds);
    }
}

void computeFlatNormals(MeshPrimitive& prim) {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec2> uvs;
    std::vector<glm::vec3> normals;
    const bool hasUv = !prim.uvs.empty();
    positions.reserve(prim.indices.size());
    normals.reserve(prim.indices.size());
    if (hasUv) uvs.reserve(prim.indices.size());
    std::vector<std::uint8_t> semantics;
    std::vector<std::uint32_t> featureIds;
    const bool hasSemantics = prim.semantics.size() == prim.positions.size();
    const bool hasFeatures = prim.featureIds.size() == prim.positions.size();
    for (std::size_t t = 0; t + 2 < prim.indices.size(); t += 3) {
        const glm::vec3 a = prim.positions[prim.indices[t]];
        const glm::vec3 b = prim.positions[prim.indices[t + 1]];
        const glm::vec3 c = prim.positions[prim.indices[t + 2]];
        glm::vec3 n = glm::cross(b - a, c - a);
        const float len = glm::length(n);
        n = len > 0.0f ? n / len : glm::vec3(0, 0, 1);
        for (int k = 0; k < 3; ++k) {
            positions.push_back(prim.positions[prim.indices[t + k]]);
            normals.push_back(n);
            if (hasUv) uvs.push_back(prim.uvs[prim.indices[t + k]]);
            if (hasSemantics) semantics.push_back(prim.semantics[prim.indices[t + k]]);
            if (hasFeatures) featureIds.push_back(prim.featureIds[prim.indices[t + k]]);
        }
    }
    prim.positions = std::move(positions);
    prim.normals = std::move(normals);
    prim.uvs = std::move(uvs);
    prim.semantics = std::move(semantics);
    prim.featureIds = std::move(featureIds);
    prim.indices.resize(prim.positions.size());
    for (std::size_t i = 0; i < prim.indices.size(); ++i) prim.indices[i] = std::uint32_t(i);
}

} // namespace citylod
