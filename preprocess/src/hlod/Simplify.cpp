// QEM simplification (Garland & Heckbert 1997, as implemented by meshoptimizer's meshopt_simplify) of node
// meshes to a per-level triangle budget, with attribute transfer for flat-shaded, textured meshes
// (see Simplify.h), and meshoptimizer's vertex cache / fetch ordering.

#include "citylod/preprocess/Simplify.h"
#include "PositionHash.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <cstring>
#include <unordered_map>

namespace citylod {

namespace {
using PosHash = hlod::PositionHash;

// One vertex with every attribute, without padding, so byte-wise comparison (meshopt) means equality.
struct Packed {
    double px, py, pz;
    float nx, ny, nz;
    float u, v;
    std::uint32_t feature, patch, semantic;
};
static_assert(sizeof(Packed) == 56);

Packed pack(const NodeMesh& m, std::size_t i) {
    Packed p;
    std::memset(&p, 0, sizeof p);
    p.px = m.positions[i].x, p.py = m.positions[i].y, p.pz = m.positions[i].z;
    p.nx = m.normals[i].x, p.ny = m.normals[i].y, p.nz = m.normals[i].z;
    p.u = m.uvs[i].x, p.v = m.uvs[i].y;
    p.feature = m.features[i], p.patch = m.patches[i], p.semantic = std::uint32_t(m.semantics[i]);
    return p;
}

void unpack(const std::vector<Packed>& vs, NodeMesh& m) {
    const std::size_t n = vs.size();
    m.positions.resize(n), m.normals.resize(n), m.uvs.resize(n), m.features.resize(n), m.semantics.resize(n),
        m.patches.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Packed& p = vs[i];
        m.positions[i] = {p.px, p.py, p.pz};
        m.normals[i] = {p.nx, p.ny, p.nz};
        m.uvs[i] = {p.u, p.v};
        m.features[i] = p.feature, m.patches[i] = p.patch, m.semantics[i] = SemanticClass(p.semantic);
    }
}

// Welds identical vertices and orders for the vertex cache and fetch.
void weldAndOptimize(std::vector<Packed>& corners, std::vector<std::uint32_t>& indices) {
    std::vector<unsigned int> remap(corners.size());
    const std::size_t unique = meshopt_generateVertexRemap(remap.data(), indices.empty() ? nullptr : indices.data(),
                                                           indices.size(), corners.data(), corners.size(), sizeof(Packed));
    std::vector<Packed> vertices(unique);
    meshopt_remapVertexBuffer(vertices.data(), corners.data(), corners.size(), sizeof(Packed), remap.data());
    meshopt_remapIndexBuffer(indices.data(), indices.empty() ? nullptr : indices.data(), indices.size(), remap.data());
    meshopt_optimizeVertexCache(indices.data(), indices.data(), indices.size(), unique);
    std::vector<Packed> fetched(unique);
    const std::size_t used = meshopt_optimizeVertexFetch(fetched.data(), indices.data(), indices.size(), vertices.data(),
                                                         unique, sizeof(Packed));
    fetched.resize(used);
    corners = std::move(fetched);
}
} // namespace

void optimizeForRendering(NodeMesh& mesh) {
    if (mesh.empty()) return;
    std::vector<Packed> vs(mesh.vertexCount());
    for (std::size_t i = 0; i < vs.size(); ++i) vs[i] = pack(mesh, i);
    std::vector<std::uint32_t> indices = mesh.indices;
    weldAndOptimize(vs, indices);
    unpack(vs, mesh);
    mesh.indices = std::move(indices);
}

NodeMesh extractFeature(const NodeMesh& mesh, std::uint32_t feature) {
    NodeMesh part = mesh;
    part.indices.clear();
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
        if (mesh.features[mesh.indices[t]] == feature)
            part.indices.insert(part.indices.end(), mesh.indices.begin() + std::ptrdiff_t(t), mesh.indices.begin() + std::ptrdiff_t(t + 3));
    part.compact();
    return part;
}

std::vector<FeaturePart> splitByFeature(const NodeMesh& mesh) {
    std::vector<std::uint32_t> features;
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) features.push_back(mesh.features[mesh.indices[t]]);
    std::vector<std::uint32_t> sorted = features;
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    std::unordered_map<std::uint32_t, std::uint32_t> partOf;
    std::vector<FeaturePart> parts(sorted.size());
    for (std::size_t k = 0; k < sorted.size(); ++k) {
        partOf[sorted[k]] = std::uint32_t(k);
        parts[k].feature = sorted[k];
    }
    constexpr auto kNone = std::uint32_t(-1);
    // Vertex -> (part, local index); a vertex shared by triangles of two features is copied into both.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> local(mesh.vertexCount(), {kNone, kNone});
    std::vector<std::unordered_map<std::uint32_t, std::uint32_t>> patchLocal(parts.size());
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t pi = partOf[features[t / 3]];
        FeaturePart& part = parts[pi];
        NodeMesh& m = part.mesh;
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = mesh.indices[t + std::size_t(k)];
            if (local[v].first != pi) {
                const std::uint32_t gp = mesh.patches[v];
                auto [it, added] = patchLocal[pi].try_emplace(gp, std::uint32_t(m.patchTable.size()));
                if (added) {
                    m.patchTable.push_back(mesh.patchTable[gp]);
                    part.globalPatch.push_back(gp);
                }
                m.positions.push_back(mesh.positions[v]);
                m.normals.push_back(mesh.normals[v]);
                m.uvs.push_back(mesh.uvs[v]);
                m.features.push_back(mesh.features[v]);
                m.semantics.push_back(mesh.semantics[v]);
                m.patches.push_back(it->second);
                local[v] = {pi, std::uint32_t(m.positions.size() - 1)};
            }
            m.indices.push_back(local[v].second);
        }
    }
    return parts;
}

namespace {
SimplifyResult simplifyWhole(const NodeMesh& mesh, const SimplifyOptions& options);
}

SimplifyResult simplifyMesh(const NodeMesh& mesh, const SimplifyOptions& options) {
    if (!options.perFeature || mesh.triangleCount() <= options.targetTriangles) return simplifyWhole(mesh, options);
    const Box3 box = mesh.bounds();
    const double extent = std::max({box.size().x, box.size().y, box.size().z});
    const double absLimit = options.maxRelativeError * extent;
    const double share = double(options.targetTriangles) / double(std::max<std::size_t>(mesh.triangleCount(), 1));
    SimplifyResult result;
    result.mesh.patchTable = mesh.patchTable;
    for (FeaturePart& fp : splitByFeature(mesh)) {
        NodeMesh& part = fp.mesh;
        const Box3 pb = part.bounds();
        const double pe = std::max({pb.size().x, pb.size().y, pb.size().z, 1e-6});
        SimplifyOptions po = options;
        po.perFeature = false;
        po.targetTriangles = std::max<std::size_t>(std::min(part.triangleCount(), options.minTrianglesPerFeature),
                                                   std::size_t(share * double(part.triangleCount())));
        po.maxRelativeError = std::min(1.0, absLimit / pe);
        SimplifyResult r = simplifyWhole(part, po);
        result.absoluteError = std::max(result.absoluteError, r.absoluteError);
        const auto base = std::uint32_t(result.mesh.positions.size());
        NodeMesh& m = result.mesh;
        m.positions.insert(m.positions.end(), r.mesh.positions.begin(), r.mesh.positions.end());
        m.normals.insert(m.normals.end(), r.mesh.normals.begin(), r.mesh.normals.end());
        m.uvs.insert(m.uvs.end(), r.mesh.uvs.begin(), r.mesh.uvs.end());
        m.features.insert(m.features.end(), r.mesh.features.begin(), r.mesh.features.end());
        m.semantics.insert(m.semantics.end(), r.mesh.semantics.begin(), r.mesh.semantics.end());
        // The part's patches back to the shared table; flat variants it added get slots at our end.
        std::vector<std::uint32_t> toOurs = fp.globalPatch;
        for (std::size_t k = fp.globalPatch.size(); k < r.mesh.patchTable.size(); ++k) {
            toOurs.push_back(std::uint32_t(m.patchTable.size()));
            m.patchTable.push_back(r.mesh.patchTable[k]);
        }
        for (auto p : r.mesh.patches) m.patches.push_back(toOurs[p]);
        for (auto i : r.mesh.indices) m.indices.push_back(base + i);
    }
    result.relativeError = extent > 0 ? result.absoluteError / extent : 0.0;
    return result;
}

namespace {
SimplifyResult simplifyWhole(const NodeMesh& mesh, const SimplifyOptions& options) {
    SimplifyResult result;
    if (mesh.triangleCount() <= options.targetTriangles || mesh.empty()) {
        result.mesh = mesh;
        return result;
    }
    // Weld by position; remember which input vertices sit at each welded position.
    std::unordered_map<glm::dvec3, std::uint32_t, PosHash> weld;
    std::vector<std::uint32_t> wid(mesh.vertexCount());
    std::vector<glm::dvec3> wpos;
    std::vector<std::vector<std::uint32_t>> at;
    for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
        auto [it, inserted] = weld.emplace(mesh.positions[i], std::uint32_t(wpos.size()));
        if (inserted) {
            wpos.push_back(mesh.positions[i]);
            at.emplace_back();
        }
        wid[i] = it->second;
        at[it->second].push_back(std::uint32_t(i));
    }
    const Box3 box = mesh.bounds();
    const glm::dvec3 c = box.center();
    std::vector<float> fpos(wpos.size() * 3);
    for (std::size_t i = 0; i < wpos.size(); ++i)
        for (int k = 0; k < 3; ++k) fpos[3 * i + std::size_t(k)] = float(wpos[i][k] - c[k]);
    std::vector<std::uint32_t> windices(mesh.indices.size());
    for (std::size_t i = 0; i < windices.size(); ++i) windices[i] = wid[mesh.indices[i]];
    std::vector<std::uint32_t> out(windices.size());
    float error = 0.0f;
    const std::size_t n = meshopt_simplify(out.data(), windices.data(), windices.size(), fpos.data(), wpos.size(),
                                           3 * sizeof(float), options.targetTriangles * 3, float(options.maxRelativeError),
                                           options.lockBorders ? unsigned(meshopt_SimplifyLockBorder) : 0u, &error);
    out.resize(n);
    result.relativeError = error;
    result.absoluteError = double(error) * double(meshopt_simplifyScale(fpos.data(), wpos.size(), 3 * sizeof(float)));

    // Attribute transfer: per corner, the input vertex at that position whose normal best matches the face.
    // A triangle whose corners come from different patches (source surfaces) has no consistent UVs: it gets
    // a flat variant of its first corner's patch (the texture's mean colour), appended to the table once.
    result.mesh.patchTable = mesh.patchTable;
    std::unordered_map<std::uint32_t, std::uint32_t> flatVariant;
    auto flatOf = [&](std::uint32_t patch) {
        auto [it, added] = flatVariant.try_emplace(patch, std::uint32_t(result.mesh.patchTable.size()));
        if (added) {
            MeshPatch flat = mesh.patchTable[patch];
            flat.flatMean = true;
            result.mesh.patchTable.push_back(flat);
        }
        return it->second;
    };
    std::vector<Packed> corners;
    std::vector<std::uint32_t> indices;
    corners.reserve(n);
    for (std::size_t t = 0; t + 2 < n; t += 3) {
        const glm::dvec3 p0 = wpos[out[t]], p1 = wpos[out[t + 1]], p2 = wpos[out[t + 2]];
        const glm::dvec3 cr = glm::cross(p1 - p0, p2 - p0);
        const double len = glm::length(cr);
        if (!(len > 0.0)) continue;
        const glm::vec3 fn = glm::vec3(cr / len);
        std::uint32_t chosen[3];
        for (int k = 0; k < 3; ++k) {
            float best = -2.0f;
            for (auto v : at[out[t + std::size_t(k)]]) {
                float d = glm::dot(mesh.normals[v], fn);
                if (k > 0 && mesh.patches[v] == mesh.patches[chosen[0]]) d += 0.5f;  // stay on one patch
                if (d > best) best = d, chosen[k] = v;
            }
        }
        const std::uint32_t patch = mesh.patches[chosen[0]];
        const bool onePatch = mesh.patches[chosen[1]] == patch && mesh.patches[chosen[2]] == patch;
        const bool textured = mesh.patchTable[patch].texture >= 0 && !mesh.patchTable[patch].flatMean;
        for (int k = 0; k < 3; ++k) {
            Packed pv = pack(mesh, chosen[k]);
            pv.nx = fn.x, pv.ny = fn.y, pv.nz = fn.z;
            pv.patch = onePatch || !textured ? patch : flatOf(patch);  // one appearance per triangle
            if (!onePatch && textured) pv.u = pv.v = 0.0f;
            indices.push_back(std::uint32_t(corners.size()));
            corners.push_back(pv);
        }
    }
    weldAndOptimize(corners, indices);
    unpack(corners, result.mesh);
    result.mesh.indices = std::move(indices);
    return result;
}
} // namespace

} // namespace citylod
