#pragma once
// Closed hand-made solids for the generalization tests (test_generalize*.cpp) and the morphology benchmark:
// prisms over simple footprints, with exact, known volumes.

#include "citylod/preprocess/Hlod.h"
#include "citylod/preprocess/Triangulate.h"

#include <glm/glm.hpp>

#include <array>
#include <map>
#include <vector>

namespace citylod::test {

// The prism over `ring` (a simple polygon, counter-clockwise seen from above) from z0 to z1 as a closed,
// outward-oriented mesh with welded corners: caps triangulated by the library's CDT, one quad per wall.
// Every vertex gets `feature` and the semantic class of its face (Ground, Roof, Wall).
inline NodeMesh prismMesh(const std::vector<glm::dvec2>& ring, double z0, double z1, std::uint32_t feature = 0) {
    NodeMesh m;
    const auto n = std::uint32_t(ring.size());
    const auto add = [&](glm::dvec3 p, SemanticClass c, glm::vec3 normal) {
        m.positions.push_back(p);
        m.normals.push_back(normal);
        m.uvs.emplace_back(0.0f);
        m.features.push_back(feature);
        m.semantics.push_back(c);
        m.patches.push_back(0);
        return std::uint32_t(m.positions.size() - 1);
    };
    m.patchTable.push_back(MeshPatch{-1, glm::vec3(0.7f)});
    Surface cap;
    cap.rings.emplace_back();
    for (const auto& p : ring) cap.rings[0].emplace_back(p.x, p.y, 0.0);
    if (!triangulateSurface(cap)) return m;
    const std::uint32_t bottom = std::uint32_t(m.positions.size());
    for (const auto& p : ring) add({p.x, p.y, z0}, SemanticClass::Ground, {0, 0, -1});
    const std::uint32_t top = std::uint32_t(m.positions.size());
    for (const auto& p : ring) add({p.x, p.y, z1}, SemanticClass::Roof, {0, 0, 1});
    for (const auto& t : cap.triangles) {
        m.indices.insert(m.indices.end(), {top + t[0], top + t[1], top + t[2]});
        m.indices.insert(m.indices.end(), {bottom + t[0], bottom + t[2], bottom + t[1]});
    }
    for (std::uint32_t i = 0; i < n; ++i) {
        const glm::dvec2 a = ring[i], b = ring[(i + 1) % n];
        const glm::vec3 normal = glm::normalize(glm::vec3(float(b.y - a.y), float(a.x - b.x), 0.0f));
        const std::uint32_t v0 = add({a.x, a.y, z0}, SemanticClass::Wall, normal);
        const std::uint32_t v1 = add({b.x, b.y, z0}, SemanticClass::Wall, normal);
        const std::uint32_t v2 = add({b.x, b.y, z1}, SemanticClass::Wall, normal);
        const std::uint32_t v3 = add({a.x, a.y, z1}, SemanticClass::Wall, normal);
        m.indices.insert(m.indices.end(), {v0, v1, v2, v0, v2, v3});
    }
    return m;
}

inline NodeMesh boxMesh(glm::dvec3 lo, glm::dvec3 hi, std::uint32_t feature = 0) {
    return prismMesh({{lo.x, lo.y}, {hi.x, lo.y}, {hi.x, hi.y}, {lo.x, hi.y}}, lo.z, hi.z, feature);
}

// An 8 x 6 x 4 m block with a notch of width w, 3 m deep, cut into its long side y = 0 through its full
// height, centred at x = 4: a groove the closing by E(t) fills when w < t and keeps when w > t.
inline NodeMesh notchedBlock(double w) {
    const double a = 4.0 - w / 2.0, b = 4.0 + w / 2.0;
    return prismMesh({{0, 0}, {a, 0}, {a, 3}, {b, 3}, {b, 0}, {8, 0}, {8, 6}, {0, 6}}, 0.0, 4.0);
}

// Connected components of a mesh with vertices welded by exact position.
inline std::size_t componentCount(const NodeMesh& m) {
    std::map<std::array<double, 3>, std::uint32_t> weld;
    std::vector<std::uint32_t> id(m.positions.size());
    for (std::size_t i = 0; i < m.positions.size(); ++i)
        id[i] = weld.emplace(std::array<double, 3>{m.positions[i].x, m.positions[i].y, m.positions[i].z}, std::uint32_t(weld.size())).first->second;
    std::vector<std::uint32_t> parent(weld.size());
    for (std::uint32_t i = 0; i < parent.size(); ++i) parent[i] = i;
    const auto find = [&](std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3)
        for (int c = 1; c < 3; ++c) parent[find(id[m.indices[t + std::size_t(c)]])] = find(id[m.indices[t]]);
    std::size_t roots = 0;
    std::vector<bool> used(parent.size(), false);
    for (auto i : m.indices) used[id[i]] = true;
    for (std::uint32_t i = 0; i < parent.size(); ++i) roots += used[i] && find(i) == i;
    return roots;
}

} // namespace citylod::test
