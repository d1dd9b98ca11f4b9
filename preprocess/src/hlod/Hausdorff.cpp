// Sampled two-sided Hausdorff distance between triangle meshes (the geometric error of an HLOD node, as
// in METRO, Cignoni et al. 1998): area-weighted random points plus vertices on one mesh, nearest point on
// the other through a uniform grid of triangle boxes searched in growing shells. Closest point on a
// triangle: Ericson, Real-Time Collision Detection §5.1.5.

#include "citylod/preprocess/Hlod.h"
#include "ClosestPoint.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace citylod {

namespace {
using hlod::closestOnTriangle;

class TriangleGrid {
public:
    explicit TriangleGrid(const NodeMesh& m) : mesh_(m) {
        const Box3 b = m.bounds();
        origin_ = b.min;
        const glm::dvec3 s = b.size();
        const double vol = std::max(s.x, 1e-3) * std::max(s.y, 1e-3) * std::max(s.z, 1e-3);
        cell_ = std::max(std::cbrt(vol / double(std::max<std::size_t>(m.triangleCount(), 1))) * 2.0, 0.25);
        cell_ = std::max(cell_, std::max({s.x, s.y, s.z}) / 256.0);  // bounds the cells a large triangle spans
        for (std::size_t t = 0; t < m.triangleCount(); ++t) {
            Box3 tb;
            for (int k = 0; k < 3; ++k) tb.extend(m.positions[m.indices[3 * t + std::size_t(k)]]);
            const glm::ivec3 lo = cellOf(tb.min), hi = cellOf(tb.max);
            for (int x = lo.x; x <= hi.x; ++x)
                for (int y = lo.y; y <= hi.y; ++y)
                    for (int z = lo.z; z <= hi.z; ++z) cells_[key({x, y, z})].push_back(std::uint32_t(t));
        }
        hi_ = cellOf(b.max);
    }

    double distance(const glm::dvec3& p) const {
        double best2 = std::numeric_limits<double>::infinity();
        const glm::ivec3 c = cellOf(p);
        const int maxShell = std::max({std::abs(c.x) + hi_.x, std::abs(c.y) + hi_.y, std::abs(c.z) + hi_.z}) + 1;
        for (int r = 0; r <= maxShell; ++r) {
            // Every point in shells > r is at least r * cell_ away (minus the cell the point is in).
            const double reach = double(r - 1) * cell_;
            if (reach > 0 && reach * reach > best2) break;
            // Only the surface of the (2r+1)^3 cube: inside rows visit their two end cells only.
            for (int x = c.x - r; x <= c.x + r; ++x)
                for (int y = c.y - r; y <= c.y + r; ++y) {
                    const bool side = std::abs(x - c.x) == r || std::abs(y - c.y) == r;
                    const int zStep = side || r == 0 ? 1 : 2 * r;
                    for (int z = c.z - r; z <= c.z + r; z += zStep) {
                        auto it = cells_.find(key({x, y, z}));
                        if (it == cells_.end()) continue;
                        for (auto t : it->second) {
                            const glm::dvec3 q = closestOnTriangle(p, mesh_.positions[mesh_.indices[3 * t]],
                                                                   mesh_.positions[mesh_.indices[3 * t + 1]],
                                                                   mesh_.positions[mesh_.indices[3 * t + 2]]);
                            const glm::dvec3 d = q - p;
                            best2 = std::min(best2, glm::dot(d, d));
                        }
                    }
                }
        }
        return std::sqrt(best2);
    }

private:
    glm::ivec3 cellOf(const glm::dvec3& p) const {
        return glm::ivec3(glm::floor((p - origin_) / cell_));
    }
    static std::uint64_t key(const glm::ivec3& c) {
        return (std::uint64_t(std::uint32_t(c.x) & 0x1FFFFF) << 42) | (std::uint64_t(std::uint32_t(c.y) & 0x1FFFFF) << 21) |
               std::uint64_t(std::uint32_t(c.z) & 0x1FFFFF);
    }
    const NodeMesh& mesh_;
    glm::dvec3 origin_{0.0};
    double cell_ = 1.0;
    glm::ivec3 hi_{0};
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

// splitmix64: small, fast, reproducible everywhere.
struct Rng {
    std::uint64_t s;
    double next() {
        std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return double((z ^ (z >> 31)) >> 11) * (1.0 / 9007199254740992.0);
    }
};

std::vector<glm::dvec3> samplePoints(const NodeMesh& m, std::size_t samples, std::uint64_t seed) {
    // Vertices (corners are where simplification moves things most), thinned to about `samples`.
    std::vector<glm::dvec3> pts;
    const std::size_t stride = std::max<std::size_t>(1, (m.positions.size() + samples - 1) / std::max<std::size_t>(samples, 1));
    for (std::size_t i = 0; i < m.positions.size(); i += stride) pts.push_back(m.positions[i]);
    const std::size_t n = m.triangleCount();
    std::vector<double> cdf(n);
    double total = 0.0;
    for (std::size_t t = 0; t < n; ++t) {
        const auto& a = m.positions[m.indices[3 * t]];
        total += 0.5 * glm::length(glm::cross(m.positions[m.indices[3 * t + 1]] - a, m.positions[m.indices[3 * t + 2]] - a));
        cdf[t] = total;
    }
    if (!(total > 0.0)) return pts;
    Rng rng{seed};
    for (std::size_t i = 0; i < samples; ++i) {
        const double r = rng.next() * total;
        const std::size_t t = std::size_t(std::lower_bound(cdf.begin(), cdf.end(), r) - cdf.begin());
        const std::size_t tt = std::min(t, n - 1);
        double u = rng.next(), v = rng.next();
        if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
        const auto& a = m.positions[m.indices[3 * tt]];
        pts.push_back(a + u * (m.positions[m.indices[3 * tt + 1]] - a) + v * (m.positions[m.indices[3 * tt + 2]] - a));
    }
    return pts;
}

double oneSided(const NodeMesh& from, const TriangleGrid& to, std::size_t samples, std::uint64_t seed) {
    double worst = 0.0;
    for (const auto& p : samplePoints(from, samples, seed)) worst = std::max(worst, to.distance(p));
    return worst;
}
} // namespace

double sampledHausdorff(const NodeMesh& a, const NodeMesh& b, std::size_t samples, std::uint64_t seed) {
    if (a.empty() && b.empty()) return 0.0;
    if (a.empty()) return glm::length(b.bounds().size());
    if (b.empty()) return glm::length(a.bounds().size());
    const TriangleGrid ga(a), gb(b);
    return std::max(oneSided(a, gb, samples, seed), oneSided(b, ga, samples, seed ^ 0x5bd1e995ull));
}

} // namespace citylod
