// Conflation by small-triangle removal: Zhang et al., "A cognition-based method for clustering and
// generalizing 3D building models with textures" (seed 002), §3.6, eq. 6: Δs = δ · ΣS_i / n.
// Collapse mode (ours, the default) removes the same triangles by collapsing their shortest edge, so the
// neighbours close the gap instead of leaving a crack (see Conflate.h).

#include "citylod/preprocess/Conflate.h"
#include "PositionHash.h"

#include <algorithm>
#include <numeric>
#include <unordered_map>

namespace citylod {

namespace {
using PosHash = hlod::PositionHash;

double triangleArea(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    return 0.5 * glm::length(glm::cross(b - a, c - a));
}
} // namespace

ConflateResult conflate(const NodeMesh& mesh, const ConflateOptions& options) {
    ConflateResult result;
    const std::size_t triangles = mesh.triangleCount();
    if (triangles == 0) {
        result.mesh = mesh;
        return result;
    }
    std::vector<double> area(triangles);
    double sum = 0.0;
    for (std::size_t t = 0; t < triangles; ++t) {
        area[t] = triangleArea(mesh.positions[mesh.indices[3 * t]], mesh.positions[mesh.indices[3 * t + 1]],
                               mesh.positions[mesh.indices[3 * t + 2]]);
        sum += area[t];
    }
    result.threshold = options.delta * sum / double(triangles);
    std::vector<std::uint32_t> small;
    for (std::size_t t = 0; t < triangles; ++t)
        if (area[t] < result.threshold) small.push_back(std::uint32_t(t));
    result.smallTriangles = small.size();
    // Steps (1)-(3): sorted by area, smallest first.
    std::stable_sort(small.begin(), small.end(), [&](std::uint32_t a, std::uint32_t b) { return area[a] < area[b]; });

    result.mesh = mesh;
    NodeMesh& out = result.mesh;
    if (options.mode == ConflateMode::Remove) {
        std::vector<bool> drop(triangles, false);
        for (auto t : small) drop[t] = true;
        std::vector<std::uint32_t> kept;
        kept.reserve(mesh.indices.size());
        for (std::size_t t = 0; t < triangles; ++t)
            if (!drop[t]) kept.insert(kept.end(), mesh.indices.begin() + std::ptrdiff_t(3 * t), mesh.indices.begin() + std::ptrdiff_t(3 * t + 3));
        out.indices = std::move(kept);
        result.removedTriangles = small.size();
        out.compact();
        return result;
    }

    // Collapse mode: weld by exact position; union-find over welded ids; positions of representatives.
    std::unordered_map<glm::dvec3, std::uint32_t, PosHash> weld;
    std::vector<std::uint32_t> wid(mesh.positions.size());
    std::vector<glm::dvec3> wpos;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        auto [it, inserted] = weld.emplace(mesh.positions[i], std::uint32_t(wpos.size()));
        if (inserted) wpos.push_back(mesh.positions[i]);
        wid[i] = it->second;
    }
    std::vector<std::uint32_t> rep(wpos.size());
    std::iota(rep.begin(), rep.end(), 0u);
    auto find = [&](std::uint32_t x) {
        while (rep[x] != x) x = rep[x] = rep[rep[x]];
        return x;
    };
    std::vector<std::vector<std::uint32_t>> incident(wpos.size());  // triangles per representative
    for (std::size_t t = 0; t < triangles; ++t)
        for (int k = 0; k < 3; ++k) incident[wid[mesh.indices[3 * t + std::size_t(k)]]].push_back(std::uint32_t(t));
    auto corner = [&](std::size_t t, int k) { return find(wid[mesh.indices[3 * t + std::size_t(k)]]); };
    auto alive = [&](std::size_t t) {
        const auto a = corner(t, 0), b = corner(t, 1), c = corner(t, 2);
        return a != b && b != c && a != c;
    };
    // Moving `from` onto `to` must not flip or flatten a triangle around `from` that survives the collapse.
    auto collapseOk = [&](std::uint32_t from, std::uint32_t to) {
        for (auto t : incident[from]) {
            std::uint32_t c[3] = {corner(t, 0), corner(t, 1), corner(t, 2)};
            if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;  // already gone
            if (c[0] == to || c[1] == to || c[2] == to) continue;        // degenerates with this collapse
            glm::dvec3 p[3], q[3];
            for (int k = 0; k < 3; ++k) {
                p[k] = wpos[c[k]];
                q[k] = c[k] == from ? wpos[to] : p[k];
            }
            const glm::dvec3 n0 = glm::cross(p[1] - p[0], p[2] - p[0]);
            const glm::dvec3 n1 = glm::cross(q[1] - q[0], q[2] - q[0]);
            if (glm::dot(n0, n1) <= 0.0) return false;
        }
        return true;
    };
    for (auto t : small) {
        if (!alive(t)) continue;  // already collapsed by a neighbour's collapse
        std::uint32_t c[3] = {corner(t, 0), corner(t, 1), corner(t, 2)};
        if (triangleArea(wpos[c[0]], wpos[c[1]], wpos[c[2]]) >= result.threshold) continue;  // grew: keep it
        int best = 0;
        double bestLen = std::numeric_limits<double>::infinity();
        for (int e = 0; e < 3; ++e) {
            const double len = glm::length(wpos[c[(e + 1) % 3]] - wpos[c[e]]);
            if (len < bestLen) bestLen = len, best = e;
        }
        std::uint32_t a = c[best], b = c[(best + 1) % 3];
        if (!collapseOk(b, a)) {
            std::swap(a, b);
            if (!collapseOk(b, a)) {
                ++result.skippedCollapses;
                continue;
            }
        }
        rep[b] = a;  // b now lives at a
        incident[a].insert(incident[a].end(), incident[b].begin(), incident[b].end());
        incident[b].clear();
        incident[b].shrink_to_fit();
    }
    for (std::size_t i = 0; i < out.positions.size(); ++i) out.positions[i] = wpos[find(wid[i])];
    std::vector<std::uint32_t> kept;
    kept.reserve(out.indices.size());
    for (std::size_t t = 0; t < triangles; ++t) {
        if (!alive(t)) continue;
        kept.insert(kept.end(), out.indices.begin() + std::ptrdiff_t(3 * t), out.indices.begin() + std::ptrdiff_t(3 * t + 3));
    }
    result.removedTriangles = triangles - kept.size() / 3;
    out.indices = std::move(kept);
    out.compact();
    return result;
}

} // namespace citylod
