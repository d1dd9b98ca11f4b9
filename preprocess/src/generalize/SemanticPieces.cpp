// Components of the `semantic` operator (SemanticOperator.cpp, seed 000 §3.1: a building as a collection of
// closed components): the pieces of a node's mesh and the test whether a piece bounds solids.

#include "generalize/SemanticPieces.h"

#include "citylod/preprocess/Generalize.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace citylod::generalize {
namespace {

// Whether directed segments cancel as 1-chains: on every carrying line the signed coverage (+w from a to
// b) is zero everywhere. A T-junction leaves the long edge on one side and the short edges of the other
// side's split on the same line: they cancel though no two are the same welded edge. Lines are keyed by
// direction (1e-6) and foot point (0.1 mm), so nearly collinear edges that land in different keys count as
// open (the conservative answer).
bool segmentsCancel(std::vector<std::pair<std::pair<glm::dvec3, glm::dvec3>, int>> segments) {
    using Key = std::array<long long, 6>;
    std::map<Key, std::vector<std::pair<double, int>>> lines;  // line -> (parameter, coverage change)
    for (auto& [ends, w] : segments) {
        auto [a, b] = ends;
        glm::dvec3 d = b - a;
        const double len = glm::length(d);
        if (!(len > 0.0)) continue;
        d /= len;
        const double lead = std::abs(d.x) > 1e-9 ? d.x : std::abs(d.y) > 1e-9 ? d.y : d.z;
        if (lead < 0.0) {  // canonical direction: flip the segment and its weight
            d = -d;
            std::swap(a, b);
            w = -w;
        }
        const glm::dvec3 foot = a - glm::dot(a, d) * d;
        const Key key{std::llround(d.x * 1e6), std::llround(d.y * 1e6), std::llround(d.z * 1e6),
                      std::llround(foot.x * 1e4), std::llround(foot.y * 1e4), std::llround(foot.z * 1e4)};
        lines[key].push_back({glm::dot(a, d), w});
        lines[key].push_back({glm::dot(b, d), -w});
    }
    for (auto& [key, events] : lines) {
        std::sort(events.begin(), events.end());
        int coverage = 0;
        for (std::size_t i = 0; i < events.size(); ++i) {
            coverage += events[i].second;
            const bool gap = i + 1 < events.size() && events[i + 1].first - events[i].first > 1e-6;
            if (coverage != 0 && gap) return false;
        }
        if (coverage != 0) return false;
    }
    return true;
}

} // namespace

std::vector<std::vector<std::size_t>> edgeConnectedPieces(const NodeMesh& mesh) {
    std::map<std::array<double, 3>, std::uint32_t> weld;
    std::vector<std::uint32_t> id(mesh.positions.size());
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const auto& p = mesh.positions[i];
        id[i] = weld.emplace(std::array<double, 3>{p.x, p.y, p.z}, std::uint32_t(weld.size())).first->second;
    }
    const std::size_t n = mesh.triangleCount();
    std::vector<std::size_t> parent(n);
    for (std::size_t i = 0; i < n; ++i) parent[i] = i;
    const auto find = [&](std::size_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    // Edge -> the triangles using it. A manifold edge (two triangles) joins them. An edge of more triangles
    // joins only the triangles of one feature: two buildings touching along an edge (row houses) stay two
    // pieces, while the BuildingParts of one building that share a wall face stay one.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::size_t>> edges;
    const auto featureOf = [&](std::size_t t) {
        const std::uint32_t v = mesh.indices[3 * t];
        return v < mesh.features.size() ? mesh.features[v] : 0u;
    };
    for (std::size_t t = 0; t < n; ++t)
        for (int e = 0; e < 3; ++e) {
            const std::uint32_t a = id[mesh.indices[3 * t + std::size_t(e)]], b = id[mesh.indices[3 * t + std::size_t((e + 1) % 3)]];
            if (a != b) edges[{std::min(a, b), std::max(a, b)}].push_back(t);
        }
    for (const auto& [edge, users] : edges) {
        if (users.size() == 2) parent[find(users[0])] = find(users[1]);
        else
            for (std::size_t i = 1; i < users.size(); ++i)
                for (std::size_t j = 0; j < i; ++j)
                    if (featureOf(users[i]) == featureOf(users[j])) {
                        parent[find(users[i])] = find(users[j]);
                        break;
                    }
    }
    std::map<std::size_t, std::size_t> pieceOf;  // root -> piece index, in order of first triangle
    std::vector<std::vector<std::size_t>> pieces;
    for (std::size_t t = 0; t < n; ++t) {
        const auto [it, added] = pieceOf.emplace(find(t), pieces.size());
        if (added) pieces.emplace_back();
        pieces[it->second].push_back(t);
    }
    return pieces;
}

// The listed triangles with every attribute, vertices renumbered, only the patches they use (a copy of the
// whole table per piece would multiply the node's patch table by its piece count at every append).
NodeMesh subMesh(const NodeMesh& mesh, const std::vector<std::size_t>& triangles) {
    NodeMesh out;
    std::map<std::uint32_t, std::uint32_t> patchRemap;
    const auto patchOf = [&](std::uint32_t v) -> std::uint32_t {
        const std::uint32_t p = v < mesh.patches.size() && mesh.patches[v] < mesh.patchTable.size() ? mesh.patches[v] : 0u;
        const auto [it, added] = patchRemap.emplace(p, std::uint32_t(out.patchTable.size()));
        if (added) out.patchTable.push_back(p < mesh.patchTable.size() ? mesh.patchTable[p] : MeshPatch{});
        return it->second;
    };
    std::vector<std::int64_t> remap(mesh.positions.size(), -1);
    for (std::size_t t : triangles)
        for (int c = 0; c < 3; ++c) {
            const std::uint32_t v = mesh.indices[3 * t + std::size_t(c)];
            if (remap[v] < 0) {
                remap[v] = std::int64_t(out.positions.size());
                out.positions.push_back(mesh.positions[v]);
                out.normals.push_back(v < mesh.normals.size() ? mesh.normals[v] : glm::vec3(0, 0, 1));
                out.uvs.push_back(v < mesh.uvs.size() ? mesh.uvs[v] : glm::vec2(0.0f));
                out.features.push_back(v < mesh.features.size() ? mesh.features[v] : 0u);
                out.semantics.push_back(v < mesh.semantics.size() ? mesh.semantics[v] : SemanticClass::Other);
                out.patches.push_back(patchOf(v));
            }
            out.indices.push_back(std::uint32_t(remap[v]));
        }
    return out;
}

// True when `piece` bounds a union of solids: every edge (corners welded by exact position) is traversed as
// often in one direction as in the other, or the unbalanced ones cancel along their lines (T-junctions:
// segmentsCancel), and the volume is positive. Weaker than checkMesh (rasterize only needs consistent
// winding numbers): parts of one building that share a wall face (four triangles on its edges, the shared
// faces back to back) and LoD2 parts glued with T-junctions pass.
bool boundsSolids(const NodeMesh& piece) {
    std::map<std::array<double, 3>, std::uint32_t> weld;
    std::vector<std::uint32_t> id(piece.positions.size());
    std::vector<glm::dvec3> at;
    for (std::size_t i = 0; i < piece.positions.size(); ++i) {
        const auto& p = piece.positions[i];
        const auto [it, added] = weld.emplace(std::array<double, 3>{p.x, p.y, p.z}, std::uint32_t(weld.size()));
        if (added) at.push_back(p);
        id[i] = it->second;
    }
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> balance;  // +1 per use low -> high, -1 per high -> low
    for (std::size_t t = 0; t + 2 < piece.indices.size(); t += 3)
        for (int e = 0; e < 3; ++e) {
            const std::uint32_t a = id[piece.indices[t + std::size_t(e)]], b = id[piece.indices[t + std::size_t((e + 1) % 3)]];
            if (a != b) balance[{std::min(a, b), std::max(a, b)}] += a < b ? 1 : -1;
        }
    if (balance.empty()) return false;
    std::vector<std::pair<std::pair<glm::dvec3, glm::dvec3>, int>> open;
    for (const auto& [edge, sum] : balance)
        if (sum != 0) open.push_back({{at[edge.first], at[edge.second]}, sum});
    return (open.empty() || segmentsCancel(std::move(open))) && signedVolume(piece) > 0.0;
}

} // namespace citylod::generalize
