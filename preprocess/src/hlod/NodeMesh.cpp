// Node meshes: leaf meshes from buildings, union, compaction, bounds and the closedness measure used to
// compare conflation modes (seed 002 §3.6–3.7; see Hlod.h).

#include "citylod/preprocess/Hlod.h"
#include "citylod/preprocess/SectionProfile.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace citylod {

namespace {
// Flat colours for untextured surfaces without a material, linear RGB (brick walls, dark roofs, grey ground).
glm::vec3 defaultColor(SemanticClass c) {
    switch (c) {
    case SemanticClass::Roof: return {0.30f, 0.12f, 0.09f};
    case SemanticClass::Wall: return {0.62f, 0.58f, 0.52f};
    case SemanticClass::Ground: return {0.25f, 0.25f, 0.25f};
    case SemanticClass::Window: return {0.10f, 0.14f, 0.20f};
    case SemanticClass::Door: return {0.20f, 0.12f, 0.07f};
    default: return {0.6f, 0.6f, 0.6f};
    }
}

glm::dvec3 newellNormal(const std::vector<glm::dvec3>& ring) {
    glm::dvec3 n(0.0);
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const glm::dvec3& a = ring[i];
        const glm::dvec3& b = ring[(i + 1) % ring.size()];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    const double len = glm::length(n);
    return len > 0.0 ? n / len : glm::dvec3(0.0, 0.0, 1.0);
}

struct PosHash {
    std::size_t operator()(const glm::dvec3& p) const {
        std::size_t h = std::hash<double>()(p.x);
        h = h * 1000003u ^ std::hash<double>()(p.y);
        return h * 1000003u ^ std::hash<double>()(p.z);
    }
};
} // namespace

Box3 NodeMesh::bounds() const {
    Box3 b;
    for (const auto& p : positions) b.extend(p);
    return b;
}

void NodeMesh::append(const NodeMesh& o) {
    const auto base = std::uint32_t(positions.size());
    const auto patchBase = std::uint32_t(patchTable.size());
    positions.insert(positions.end(), o.positions.begin(), o.positions.end());
    normals.insert(normals.end(), o.normals.begin(), o.normals.end());
    uvs.insert(uvs.end(), o.uvs.begin(), o.uvs.end());
    features.insert(features.end(), o.features.begin(), o.features.end());
    semantics.insert(semantics.end(), o.semantics.begin(), o.semantics.end());
    for (auto p : o.patches) patches.push_back(p + patchBase);
    patchTable.insert(patchTable.end(), o.patchTable.begin(), o.patchTable.end());
    for (auto i : o.indices) indices.push_back(i + base);
}

void NodeMesh::compact() {
    constexpr auto kUnused = std::uint32_t(-1);
    std::vector<std::uint32_t> remap(positions.size(), kUnused);
    std::uint32_t next = 0;
    for (auto& i : indices) {
        if (remap[i] == kUnused) remap[i] = next++;
        i = remap[i];
    }
    auto squeeze = [&](auto& v) {
        std::remove_reference_t<decltype(v)> out(next);
        for (std::size_t k = 0; k < remap.size(); ++k)
            if (remap[k] != kUnused) out[remap[k]] = v[k];
        v = std::move(out);
    };
    squeeze(positions);
    squeeze(normals);
    squeeze(uvs);
    squeeze(features);
    squeeze(semantics);
    squeeze(patches);
}

NodeMesh buildingMesh(const CityModel& model, std::size_t buildingIndex) {
    NodeMesh mesh;
    const Building& b = model.buildings.at(buildingIndex);
    for (const Surface& s : b.surfaces) {
        if (s.triangles.empty() || s.rings.empty()) continue;
        MeshPatch patch;
        const bool textured = s.texture >= 0 && std::size_t(s.texture) < model.textures.size() && s.uvs.size() == s.rings.size();
        patch.texture = textured ? s.texture : -1;
        patch.volume = sectionFeatureOf(b, s);
        if (s.material >= 0 && std::size_t(s.material) < model.materials.size())
            patch.color = model.materials[std::size_t(s.material)].diffuse;
        else
            patch.color = defaultColor(s.semantic);
        const auto patchIndex = std::uint32_t(mesh.patchTable.size());
        mesh.patchTable.push_back(patch);
        const glm::vec3 n = glm::vec3(newellNormal(s.rings[0]));
        // Surfaces of constructive elements (slabs, interior walls: VolumeKind::Wall) carry the structure
        // class Wall in the tiles, so a section cap through them reads "building structure" and not
        // "room" (their faces are interior-wall/floor/ceiling surfaces like a room's; capClass, Section.h).
        const bool structure = s.volume >= 0 && std::size_t(s.volume) < b.volumes.size() &&
                               b.volumes[std::size_t(s.volume)].kind == VolumeKind::Wall;
        const SemanticClass semantic = structure ? SemanticClass::Wall : s.semantic;
        const auto base = std::uint32_t(mesh.positions.size());
        std::uint32_t count = 0;
        for (std::size_t r = 0; r < s.rings.size(); ++r) {
            for (std::size_t v = 0; v < s.rings[r].size(); ++v) {
                mesh.positions.push_back(s.rings[r][v]);
                mesh.normals.push_back(n);
                glm::vec2 uv(0.0f);
                if (textured && v < s.uvs[r].size()) uv = glm::vec2(s.uvs[r][v]);
                mesh.uvs.push_back(uv);
                mesh.features.push_back(std::uint32_t(buildingIndex));
                mesh.semantics.push_back(semantic);
                mesh.patches.push_back(patchIndex);
                ++count;
            }
        }
        for (const auto& t : s.triangles) {
            if (t[0] >= count || t[1] >= count || t[2] >= count) continue;  // triangulation guarantees; be safe
            mesh.indices.insert(mesh.indices.end(), {base + t[0], base + t[1], base + t[2]});
        }
    }
    return mesh;
}

std::size_t boundaryEdgeCount(const NodeMesh& mesh) {
    std::unordered_map<glm::dvec3, std::uint32_t, PosHash> weld;
    std::vector<std::uint32_t> id(mesh.positions.size());
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        id[i] = weld.emplace(mesh.positions[i], std::uint32_t(weld.size())).first->second;
    std::unordered_map<std::uint64_t, int> edges;
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        for (int e = 0; e < 3; ++e) {
            std::uint32_t a = id[mesh.indices[t + std::size_t(e)]], b = id[mesh.indices[t + std::size_t((e + 1) % 3)]];
            if (a == b) continue;
            if (a > b) std::swap(a, b);
            ++edges[(std::uint64_t(a) << 32) | b];
        }
    }
    return std::size_t(std::count_if(edges.begin(), edges.end(), [](const auto& kv) { return kv.second == 1; }));
}

Sphere boundingSphere(const NodeMesh& mesh) {
    Sphere s;
    const Box3 b = mesh.bounds();
    if (b.empty()) return s;
    s.center = b.center();
    double r2 = 0.0;
    for (const auto& p : mesh.positions) {
        const glm::dvec3 d = p - s.center;
        r2 = std::max(r2, glm::dot(d, d));
    }
    s.radius = std::sqrt(r2);
    return s;
}

} // namespace citylod
