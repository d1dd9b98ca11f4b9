// Attribute transfer for generalized meshes: the nearest source triangle (through a uniform bucket grid)
// gives each output triangle its semantic class and feature id; colours then come per class.

#include "generalize/Attributes.h"
#include "hlod/ClosestPoint.h"

#include "citylod/preprocess/Generalize.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace citylod::generalize {
namespace {

using hlod::closestOnTriangle;

struct TriangleGrid {
    glm::dvec3 lo{0.0};
    double cell = 1.0;
    int n[3] = {1, 1, 1};
    std::vector<std::vector<std::uint32_t>> buckets;
    int clampCell(double x, int axis) const { return std::clamp(int(std::floor((x - lo[axis]) / cell)), 0, n[axis] - 1); }
};

} // namespace

void transferAttributes(const NodeMesh& source, NodeMesh& target) {
    target.semantics.assign(target.positions.size(), SemanticClass::Wall);
    target.features.assign(target.positions.size(), 0);
    const std::size_t triangles = source.triangleCount();
    if (triangles > 0 && !target.empty()) {
        TriangleGrid grid;
        const Box3 box = source.bounds();
        const glm::dvec3 ext = glm::max(box.max - box.min, glm::dvec3(1e-3));
        // About one triangle per cell, at most 64 cells per axis.
        grid.cell = std::max({std::cbrt(ext.x * ext.y * ext.z / double(triangles)), glm::length(ext) / 64.0, 1e-3});
        grid.lo = box.min;
        for (int a = 0; a < 3; ++a) grid.n[a] = std::max(1, int(std::ceil(ext[a] / grid.cell)));
        grid.buckets.resize(std::size_t(grid.n[0]) * std::size_t(grid.n[1]) * std::size_t(grid.n[2]));
        const auto bucket = [&](int i, int j, int k) -> std::vector<std::uint32_t>& {
            return grid.buckets[std::size_t(i) + std::size_t(grid.n[0]) * (std::size_t(j) + std::size_t(grid.n[1]) * std::size_t(k))];
        };
        for (std::size_t t = 0; t < triangles; ++t) {
            glm::dvec3 mn(std::numeric_limits<double>::max()), mx(std::numeric_limits<double>::lowest());
            for (int c = 0; c < 3; ++c) {
                mn = glm::min(mn, source.positions[source.indices[3 * t + std::size_t(c)]]);
                mx = glm::max(mx, source.positions[source.indices[3 * t + std::size_t(c)]]);
            }
            for (int k = grid.clampCell(mn.z, 2); k <= grid.clampCell(mx.z, 2); ++k)
                for (int j = grid.clampCell(mn.y, 1); j <= grid.clampCell(mx.y, 1); ++j)
                    for (int i = grid.clampCell(mn.x, 0); i <= grid.clampCell(mx.x, 0); ++i) bucket(i, j, k).push_back(std::uint32_t(t));
        }
        const int maxShell = std::max({grid.n[0], grid.n[1], grid.n[2]});
        for (std::size_t t = 0; t + 2 < target.indices.size(); t += 3) {
            const glm::dvec3 q = (target.positions[target.indices[t]] + target.positions[target.indices[t + 1]] +
                                  target.positions[target.indices[t + 2]]) / 3.0;
            const int ci = grid.clampCell(q.x, 0), cj = grid.clampCell(q.y, 1), ck = grid.clampCell(q.z, 2);
            // Outside the grid the shell bound is conservative only from the clamped cell; the distance
            // from q to the grid box is added to every shell's lower bound.
            const glm::dvec3 outside = glm::max(glm::max(grid.lo - q, q - (grid.lo + glm::dvec3(grid.n[0], grid.n[1], grid.n[2]) * grid.cell)), glm::dvec3(0.0));
            const double outsideDistance = glm::length(outside);
            double best = std::numeric_limits<double>::max();
            std::uint32_t bestTriangle = 0;
            for (int shell = 0; shell <= maxShell; ++shell) {
                if (best < outsideDistance + double(shell - 1) * grid.cell) break;
                for (int k = ck - shell; k <= ck + shell; ++k)
                    for (int j = cj - shell; j <= cj + shell; ++j)
                        for (int i = ci - shell; i <= ci + shell; ++i) {
                            if (std::max({std::abs(i - ci), std::abs(j - cj), std::abs(k - ck)}) != shell) continue;
                            if (i < 0 || j < 0 || k < 0 || i >= grid.n[0] || j >= grid.n[1] || k >= grid.n[2]) continue;
                            for (std::uint32_t s : bucket(i, j, k)) {
                                const glm::dvec3 p = closestOnTriangle(q, source.positions[source.indices[3 * s]],
                                                                       source.positions[source.indices[3 * s + 1]],
                                                                       source.positions[source.indices[3 * s + 2]]);
                                const double d = glm::length(p - q);
                                if (d < best) {
                                    best = d;
                                    bestTriangle = s;
                                }
                            }
                        }
            }
            const std::uint32_t sv = source.indices[3 * bestTriangle];
            for (int c = 0; c < 3; ++c) {
                const std::uint32_t v = target.indices[t + std::size_t(c)];
                if (sv < source.semantics.size()) target.semantics[v] = source.semantics[sv];
                if (sv < source.features.size()) target.features[v] = source.features[sv];
            }
        }
    }
    applyClassColours(target);
}

} // namespace citylod::generalize
