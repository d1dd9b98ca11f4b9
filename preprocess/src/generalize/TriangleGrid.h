#pragma once
// Internal: a uniform bucket grid over a mesh's triangles for nearest-triangle queries, shared by the
// attribute transfer (Attributes.cpp) and the texture projection (ProjectAppearance.cpp) of generalized
// meshes. About one triangle per cell (at most 64 cells per axis), so a query visits a few cells: linear-ish
// in the node's size, which matters because every generalized node of a district runs it.

#include "citylod/preprocess/Hlod.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace citylod::generalize {

class TriangleGrid {
public:
    // Buckets every triangle of `mesh` (which must outlive the grid) by its box.
    explicit TriangleGrid(const NodeMesh& mesh);

    struct Hit {
        std::uint32_t triangle = 0;   // index into mesh.indices / 3
        glm::dvec3 point{0.0};        // the closest point on it
        double distance = 0.0;        // |point - q|, metres
        bool found = false;           // false only for a mesh without triangles
    };
    // The triangle nearest to q. With normalWeight > 0 and a unit `normal`, the score is
    // distance + normalWeight * (1 - dot(triangle normal, normal)) / 2 (metres), so a triangle facing the
    // same way wins ties and near-ties; the shell search stays exact because the score is never below the
    // distance. Degenerate triangles count as perpendicular.
    Hit nearest(const glm::dvec3& q, const glm::dvec3& normal = glm::dvec3(0.0), double normalWeight = 0.0) const;

private:
    int clampCell(double x, int axis) const;
    const std::vector<std::uint32_t>& bucket(int i, int j, int k) const;

    const NodeMesh* mesh_;
    glm::dvec3 lo_{0.0};
    double cell_ = 1.0;
    int n_[3] = {1, 1, 1};
    std::vector<std::vector<std::uint32_t>> buckets_;
    std::vector<glm::dvec3> normals_;  // unit per triangle, zero when degenerate
};

} // namespace citylod::generalize
