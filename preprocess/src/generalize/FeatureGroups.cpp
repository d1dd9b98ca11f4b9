// Spatial groups of features for the grid-based operators: buildings whose boxes, grown by `reach`, do not
// touch cannot interact, so each group gets its own (smaller) grid.

#include "generalize/FeatureGroups.h"

#include <algorithm>
#include <map>

namespace citylod::generalize {

std::vector<NodeMesh> splitByFeatureGroups(const NodeMesh& mesh, double reach) {
    std::map<std::uint32_t, Box3> boxes;
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
        for (int c = 0; c < 3; ++c) {
            const std::uint32_t v = mesh.indices[t + std::size_t(c)];
            const std::uint32_t f = v < mesh.features.size() ? mesh.features[v] : 0u;
            auto [it, added] = boxes.try_emplace(f, Box3{mesh.positions[v], mesh.positions[v]});
            it->second.min = glm::min(it->second.min, mesh.positions[v]);
            it->second.max = glm::max(it->second.max, mesh.positions[v]);
        }
    std::vector<std::uint32_t> ids;
    std::vector<Box3> grown;
    for (const auto& [f, b] : boxes) {
        ids.push_back(f);
        grown.push_back(Box3{b.min - glm::dvec3(reach), b.max + glm::dvec3(reach)});
    }
    std::vector<std::size_t> parent(ids.size());
    for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = i;
    const auto find = [&](std::size_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    // Sweep along x: boxes sorted by min x, each tested against those still open.
    std::vector<std::size_t> order(ids.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t l, std::size_t r) { return grown[l].min.x < grown[r].min.x; });
    for (std::size_t a = 0; a < order.size(); ++a)
        for (std::size_t b = a + 1; b < order.size() && grown[order[b]].min.x <= grown[order[a]].max.x; ++b) {
            const Box3& p = grown[order[a]];
            const Box3& q = grown[order[b]];
            if (p.min.y <= q.max.y && q.min.y <= p.max.y && p.min.z <= q.max.z && q.min.z <= p.max.z)
                parent[find(order[a])] = find(order[b]);
        }
    std::map<std::uint32_t, std::size_t> groupOf;
    std::map<std::size_t, std::size_t> groupIndex;
    for (std::size_t i = 0; i < ids.size(); ++i) groupOf[ids[i]] = groupIndex.try_emplace(find(i), groupIndex.size()).first->second;
    std::vector<NodeMesh> parts(groupIndex.size());
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t v0 = mesh.indices[t];
        NodeMesh& part = parts[groupOf[v0 < mesh.features.size() ? mesh.features[v0] : 0u]];
        for (int c = 0; c < 3; ++c) {
            const std::uint32_t v = mesh.indices[t + std::size_t(c)];
            part.indices.push_back(std::uint32_t(part.positions.size()));
            part.positions.push_back(mesh.positions[v]);
            part.features.push_back(v < mesh.features.size() ? mesh.features[v] : 0u);
            part.semantics.push_back(v < mesh.semantics.size() ? mesh.semantics[v] : SemanticClass::Wall);
        }
    }
    return parts;
}

} // namespace citylod::generalize
