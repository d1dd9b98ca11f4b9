#pragma once
// Hand-built scenes for the section tests: axis-aligned boxes with outward-facing (counter-clockwise seen
// from outside) faces, a semantic class and a feature id per box, so the expected cuts are known exactly.
#include "citylod/core/Scene.h"
#include "citylod/core/Semantics.h"

namespace citylod::test {

// Appends a box [lo, hi] as one primitive (4 vertices per face). `skipFace` in 0..5 (-x, +x, -y, +y,
// -z, +z) leaves that face out, making the box open.
inline void addSectionBox(Scene& scene, const glm::dvec3& lo, const glm::dvec3& hi, SemanticClass semantic,
                          std::uint32_t feature, int skipFace = -1) {
    MeshPrimitive p;
    p.origin = 0.5 * (lo + hi);
    const auto corner = [&](int i) {
        return glm::vec3(glm::dvec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z) - p.origin);
    };
    // Faces as corner indices, counter-clockwise seen from outside.
    const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    const glm::vec3 normals[6] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
    for (int f = 0; f < 6; ++f) {
        if (f == skipFace) continue;
        const auto base = std::uint32_t(p.positions.size());
        for (int k = 0; k < 4; ++k) {
            p.positions.push_back(corner(faces[f][k]));
            p.normals.push_back(normals[f]);
            p.semantics.push_back(std::uint8_t(semantic));
            p.featureIds.push_back(feature);
        }
        p.indices.insert(p.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
    p.bounds.extend(lo);
    p.bounds.extend(hi);
    scene.primitives.push_back(std::move(p));
    scene.recomputeBounds();
}

} // namespace citylod::test
