// Uniform bucket grid for nearest-triangle queries (see TriangleGrid.h); the closest point per triangle is
// Ericson's (Real-Time Collision Detection §5.1.5, hlod/ClosestPoint.h), the search visits cubic shells of
// cells around the query until no unvisited cell can hold a closer triangle.

#include "generalize/TriangleGrid.h"
#include "hlod/ClosestPoint.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace citylod::generalize {

TriangleGrid::TriangleGrid(const NodeMesh& mesh) : mesh_(&mesh) {
    const std::size_t triangles = mesh.triangleCount();
    if (triangles == 0) return;
    const Box3 box = mesh.bounds();
    const glm::dvec3 ext = glm::max(box.max - box.min, glm::dvec3(1e-3));
    // About one triangle per cell, at most 64 cells per axis.
    cell_ = std::max({std::cbrt(ext.x * ext.y * ext.z / double(triangles)), glm::length(ext) / 64.0, 1e-3});
    lo_ = box.min;
    for (int a = 0; a < 3; ++a) n_[a] = std::max(1, int(std::ceil(ext[a] / cell_)));
    buckets_.resize(std::size_t(n_[0]) * std::size_t(n_[1]) * std::size_t(n_[2]));
    normals_.resize(triangles, glm::dvec3(0.0));
    for (std::size_t t = 0; t < triangles; ++t) {
        const glm::dvec3& a = mesh.positions[mesh.indices[3 * t]];
        const glm::dvec3& b = mesh.positions[mesh.indices[3 * t + 1]];
        const glm::dvec3& c = mesh.positions[mesh.indices[3 * t + 2]];
        const glm::dvec3 cr = glm::cross(b - a, c - a);
        const double len = glm::length(cr);
        if (len > 0.0) normals_[t] = cr / len;
        const glm::dvec3 mn = glm::min(a, glm::min(b, c)), mx = glm::max(a, glm::max(b, c));
        for (int k = clampCell(mn.z, 2); k <= clampCell(mx.z, 2); ++k)
            for (int j = clampCell(mn.y, 1); j <= clampCell(mx.y, 1); ++j)
                for (int i = clampCell(mn.x, 0); i <= clampCell(mx.x, 0); ++i)
                    buckets_[std::size_t(i) + std::size_t(n_[0]) * (std::size_t(j) + std::size_t(n_[1]) * std::size_t(k))]
                        .push_back(std::uint32_t(t));
    }
}

int TriangleGrid::clampCell(double x, int axis) const {
    return std::clamp(int(std::floor((x - lo_[axis]) / cell_)), 0, n_[axis] - 1);
}

const std::vector<std::uint32_t>& TriangleGrid::bucket(int i, int j, int k) const {
    return buckets_[std::size_t(i) + std::size_t(n_[0]) * (std::size_t(j) + std::size_t(n_[1]) * std::size_t(k))];
}

TriangleGrid::Hit TriangleGrid::nearest(const glm::dvec3& q, const glm::dvec3& normal, double normalWeight) const {
    Hit hit;
    if (buckets_.empty()) return hit;
    const NodeMesh& m = *mesh_;
    const int ci = clampCell(q.x, 0), cj = clampCell(q.y, 1), ck = clampCell(q.z, 2);
    // Outside the grid the shell bound is conservative only from the clamped cell; the distance from q to
    // the grid box is added to every shell's lower bound.
    const glm::dvec3 outside = glm::max(glm::max(lo_ - q, q - (lo_ + glm::dvec3(n_[0], n_[1], n_[2]) * cell_)), glm::dvec3(0.0));
    const double outsideDistance = glm::length(outside);
    const int maxShell = std::max({n_[0], n_[1], n_[2]});
    double best = std::numeric_limits<double>::max();
    for (int shell = 0; shell <= maxShell; ++shell) {
        if (best < outsideDistance + double(shell - 1) * cell_) break;
        for (int k = ck - shell; k <= ck + shell; ++k)
            for (int j = cj - shell; j <= cj + shell; ++j)
                for (int i = ci - shell; i <= ci + shell; ++i) {
                    if (std::max({std::abs(i - ci), std::abs(j - cj), std::abs(k - ck)}) != shell) continue;
                    if (i < 0 || j < 0 || k < 0 || i >= n_[0] || j >= n_[1] || k >= n_[2]) continue;
                    for (std::uint32_t s : bucket(i, j, k)) {
                        const glm::dvec3 p = hlod::closestOnTriangle(q, m.positions[m.indices[3 * s]], m.positions[m.indices[3 * s + 1]],
                                                                     m.positions[m.indices[3 * s + 2]]);
                        const double d = glm::length(p - q);
                        const double score = normalWeight > 0.0 ? d + normalWeight * 0.5 * (1.0 - glm::dot(normals_[s], normal)) : d;
                        if (score < best) {
                            best = score;
                            hit.triangle = s;
                            hit.point = p;
                            hit.distance = d;
                            hit.found = true;
                        }
                    }
                }
    }
    return hit;
}

} // namespace citylod::generalize
