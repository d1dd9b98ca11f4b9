// Pixel-bounded node budgets: the smallest buildings of a coarse node are left out once per-feature QEM
// is at its floor. The bound follows the pixel metric of seed 002 (eq. 7: a node is drawn while its
// projected diameter is at most tau); the contract is in citylod/preprocess/FeatureBudget.h.
#include "citylod/preprocess/FeatureBudget.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

namespace citylod {

std::size_t nodeTriangleCap(double tau, double hysteresis, double trianglesPerPixel) {
    const double d = tau * (1.0 + hysteresis);
    const double pixels = std::numbers::pi / 4.0 * d * d;
    return std::max<std::size_t>(1, std::size_t(std::floor(trianglesPerPixel * pixels)));
}

FeatureDropResult dropSmallestFeatures(NodeMesh& mesh, std::size_t maxTriangles) {
    FeatureDropResult result;
    if (maxTriangles == 0 || mesh.triangleCount() <= maxTriangles) return result;
    struct Feature {
        std::uint32_t id = 0;
        std::size_t triangles = 0;
        Box3 box;
        bool keep = false;
    };
    std::vector<Feature> features;
    std::unordered_map<std::uint32_t, std::size_t> slot;
    std::vector<std::size_t> triangleFeature(mesh.triangleCount());
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const std::uint32_t f = mesh.features[mesh.indices[3 * t]];
        auto [it, added] = slot.try_emplace(f, features.size());
        if (added) features.push_back(Feature{f});
        Feature& ft = features[it->second];
        ++ft.triangles;
        for (int k = 0; k < 3; ++k) ft.box.extend(mesh.positions[mesh.indices[3 * t + std::size_t(k)]]);
        triangleFeature[t] = it->second;
    }
    std::vector<std::size_t> order(features.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        const double da = glm::length(features[a].box.size()), db = glm::length(features[b].box.size());
        if (da != db) return da > db;
        return features[a].id < features[b].id;
    });
    std::size_t kept = 0;
    for (std::size_t rank = 0; rank < order.size(); ++rank) {
        Feature& f = features[order[rank]];
        if (rank == 0 || kept + f.triangles <= maxTriangles) {
            f.keep = true;
            kept += f.triangles;
        }
    }
    std::vector<std::uint32_t> indices;
    indices.reserve(3 * kept);
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        if (!features[triangleFeature[t]].keep) continue;
        indices.insert(indices.end(), mesh.indices.begin() + std::ptrdiff_t(3 * t), mesh.indices.begin() + std::ptrdiff_t(3 * t + 3));
    }
    for (const Feature& f : features)
        if (!f.keep) {
            ++result.droppedFeatures;
            result.droppedTriangles += f.triangles;
        }
    mesh.indices = std::move(indices);
    mesh.compact();
    return result;
}

} // namespace citylod
