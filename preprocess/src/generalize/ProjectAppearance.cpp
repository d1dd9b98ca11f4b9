// Textures on generalized meshes, projected from the children (issue 6 item 6). Every generalizing
// operator (morphology, voxel, hull, cellblock, roof) builds new geometry with no appearance of its own;
// this gives each of its triangles the source's appearance at the nearest source surface: the texture
// coordinates of the corner's closest point on the source triangle nearest to it (barycentric interpolation
// of that triangle's UVs, closest point after Ericson, Real-Time Collision Detection §5.1.5), with the
// source triangle's MeshPatch. A triangle whose corners land on different patches has no consistent
// parametrisation and is drawn flat in the mean colour of one of them, as QEM does for triangles spanning
// source surfaces (hlod/Simplify.cpp, MeshPatch::flatMean). The atlas builder (tiles/Atlas.cpp) then bakes
// these patches like any other node's. Nearest triangles come from a uniform grid (TriangleGrid.h).

#include "citylod/preprocess/Generalize.h"
#include "citylod/preprocess/Simplify.h"

#include "generalize/TriangleGrid.h"
#include "hlod/ClosestPoint.h"

#include <unordered_map>

namespace citylod {
namespace {

// UV at point p of source triangle t (p on the triangle, so the barycentric weights are in [0, 1]).
glm::vec2 uvAt(const NodeMesh& m, std::uint32_t t, const glm::dvec3& p) {
    const std::uint32_t ia = m.indices[3 * std::size_t(t)], ib = m.indices[3 * std::size_t(t) + 1], ic = m.indices[3 * std::size_t(t) + 2];
    const glm::dvec3 v0 = m.positions[ib] - m.positions[ia], v1 = m.positions[ic] - m.positions[ia], v2 = p - m.positions[ia];
    const double d00 = glm::dot(v0, v0), d01 = glm::dot(v0, v1), d11 = glm::dot(v1, v1);
    const double d20 = glm::dot(v2, v0), d21 = glm::dot(v2, v1);
    const double denom = d00 * d11 - d01 * d01;
    if (!(denom > 0.0)) return m.uvs[ia];  // degenerate source triangle: one corner's UV
    const double wb = (d11 * d20 - d01 * d21) / denom, wc = (d00 * d21 - d01 * d20) / denom;
    const glm::dvec2 uv = glm::dvec2(m.uvs[ia]) * (1.0 - wb - wc) + glm::dvec2(m.uvs[ib]) * wb + glm::dvec2(m.uvs[ic]) * wc;
    return glm::vec2(uv);
}

bool textured(const MeshPatch& p) { return p.texture >= 0 && !p.flatMean; }

} // namespace

void projectAppearance(const NodeMesh& source, NodeMesh& target, const ProjectAppearanceOptions& options) {
    const std::size_t sv = source.positions.size();
    if (source.empty() || target.empty() || source.patchTable.empty() || source.patches.size() != sv || source.uvs.size() != sv)
        return;  // nothing to project from: the class colours stay
    for (auto p : source.patches)
        if (p >= source.patchTable.size()) return;  // not a valid source (Hlod.h: patches index patchTable)
    const std::size_t tv = target.positions.size();
    target.normals.resize(tv, glm::vec3(0.0f, 0.0f, 1.0f));
    target.uvs.resize(tv, glm::vec2(0.0f));
    target.features.resize(tv, 0);
    target.semantics.resize(tv, SemanticClass::Wall);
    target.patches.resize(tv, 0);
    const generalize::TriangleGrid grid(source);

    NodeMesh out;
    out.patchTable = target.patchTable;  // triangles that keep their appearance keep these indices
    std::unordered_map<std::uint32_t, std::uint32_t> plainOf, flatOf;  // source patch -> out patch
    auto patchOf = [&](std::uint32_t sp, bool flat) {
        auto& table = flat ? flatOf : plainOf;
        auto [it, added] = table.try_emplace(sp, std::uint32_t(out.patchTable.size()));
        if (added) {
            MeshPatch p = source.patchTable[sp];
            p.flatMean = p.flatMean || flat;
            out.patchTable.push_back(p);
        }
        return it->second;
    };
    auto sourcePatch = [&](std::uint32_t triangle) { return source.patches[source.indices[3 * std::size_t(triangle)]]; };
    out.positions.reserve(target.indices.size());
    for (std::size_t t = 0; t + 2 < target.indices.size(); t += 3) {
        const std::uint32_t v[3] = {target.indices[t], target.indices[t + 1], target.indices[t + 2]};
        // Triangles that already carry a source texture (kept input, QEM-simplified outliers) stay as they
        // are; the untextured ones (class colours, or kept flat-coloured input, which finds itself) project.
        bool project = true;
        for (auto c : v)
            if (target.patches[c] < target.patchTable.size() && target.patchTable[target.patches[c]].texture >= 0) project = false;
        std::uint32_t patch[3] = {target.patches[v[0]], target.patches[v[1]], target.patches[v[2]]};
        glm::vec2 uv[3] = {target.uvs[v[0]], target.uvs[v[1]], target.uvs[v[2]]};
        if (project) {
            const glm::dvec3 p[3] = {target.positions[v[0]], target.positions[v[1]], target.positions[v[2]]};
            const glm::dvec3 centroid = (p[0] + p[1] + p[2]) / 3.0;
            const glm::dvec3 cr = glm::cross(p[1] - p[0], p[2] - p[0]);
            const double len = glm::length(cr);
            const glm::dvec3 n = len > 0.0 ? cr / len : glm::dvec3(0.0);
            std::uint32_t hitTriangle[3] = {0, 0, 0};
            for (int k = 0; k < 3; ++k) {
                // A corner on a source edge or vertex is equally near to every face there: the nearest
                // triangle is chosen from a point just inside the target triangle (and by facing), the UV is
                // then taken at the corner's own closest point on it, so corners on source vertices get
                // exactly the source's UVs.
                const glm::dvec3 inside = p[k] + (centroid - p[k]) * 1e-3;
                const auto hit = grid.nearest(inside, n, options.normalWeight);
                hitTriangle[k] = hit.triangle;
                const std::size_t s = 3 * std::size_t(hit.triangle);
                const glm::dvec3 at = hlod::closestOnTriangle(p[k], source.positions[source.indices[s]], source.positions[source.indices[s + 1]],
                                                              source.positions[source.indices[s + 2]]);
                uv[k] = uvAt(source, hit.triangle, at);
            }
            const std::uint32_t sp = sourcePatch(hitTriangle[0]);
            if (sourcePatch(hitTriangle[1]) == sp && sourcePatch(hitTriangle[2]) == sp) {
                const std::uint32_t op = patchOf(sp, false);
                for (int k = 0; k < 3; ++k) {
                    patch[k] = op;
                    if (!textured(source.patchTable[sp])) uv[k] = glm::vec2(0.0f);
                }
            } else {
                // Corners on different source surfaces: the centroid's surface, flat in its texture's mean
                // colour (or its own flat colour when untextured).
                const std::uint32_t cp = sourcePatch(grid.nearest(centroid, n, options.normalWeight).triangle);
                const std::uint32_t op = patchOf(cp, textured(source.patchTable[cp]));
                for (int k = 0; k < 3; ++k) patch[k] = op, uv[k] = glm::vec2(0.0f);
            }
        }
        // One vertex per corner: a vertex shared by triangles of different patches or UVs is split here;
        // optimizeForRendering welds the corners whose attributes are all equal again.
        for (int k = 0; k < 3; ++k) {
            out.indices.push_back(std::uint32_t(out.positions.size()));
            out.positions.push_back(target.positions[v[k]]);
            out.normals.push_back(target.normals[v[k]]);
            out.uvs.push_back(uv[k]);
            out.features.push_back(target.features[v[k]]);
            out.semantics.push_back(target.semantics[v[k]]);
            out.patches.push_back(patch[k]);
        }
    }
    optimizeForRendering(out);
    target = std::move(out);
}

} // namespace citylod
