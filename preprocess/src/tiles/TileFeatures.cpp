// Feature ids of a tile (EXT_mesh_features) and the property table that names them
// (EXT_structural_metadata): one id per volumetric feature in leaves, so cross-section caps close, orient
// and colour each room, wall element and slab apart (seed 004 §3.3-3.5: volumes keep their identity and
// semantics through the pipeline), the same in level-1 parents whose volumes stayed closed
// (volumesStayClosed), one id per building in coarser levels. See TileWriter.h.

#include "citylod/preprocess/TileWriter.h"

#include <algorithm>
#include <map>
#include <tuple>
#include <unordered_map>
#include <utility>

namespace citylod {

namespace {
const char* volumeClassName(VolumeKind k) {
    switch (k) {
    case VolumeKind::Room: return "room";
    case VolumeKind::Wall: return "wall";
    case VolumeKind::Slab: return "slab";
    case VolumeKind::Installation: return "installation";
    default: return "other";
    }
}
} // namespace

Result<void> assignTileFeatures(const NodeMesh& mesh, const CityModel& model, const std::vector<int>& buildings,
                                bool perVolume, GlbContent& content) {
    const std::string where = content.name.empty() ? std::string("tile") : content.name;
    std::unordered_map<std::uint32_t, std::uint32_t> local;  // building index -> place in `buildings`
    for (std::size_t k = 0; k < buildings.size(); ++k) local[std::uint32_t(buildings[k])] = std::uint32_t(k);
    // (place of the building, volume) per vertex; ids are given in key order once all are known.
    using Key = std::pair<std::uint32_t, int>;
    std::vector<Key> keys(mesh.vertexCount());
    std::map<Key, std::uint32_t> ids;
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
        const auto it = local.find(mesh.features[v]);
        if (it == local.end() || mesh.features[v] >= model.buildings.size())
            return makeError(ErrorCode::Internal, where + ": vertex " + std::to_string(v) +
                                                      " belongs to a building outside the node");
        int volume = -1;
        if (perVolume) {
            const std::uint32_t patch = v < mesh.patches.size() ? mesh.patches[v] : std::uint32_t(-1);
            if (patch >= mesh.patchTable.size())
                return makeError(ErrorCode::Internal, where + ": vertex " + std::to_string(v) + " has no patch");
            volume = mesh.patchTable[patch].volume;
            const Building& b = model.buildings[mesh.features[v]];
            if (volume < -1 || (volume >= 0 && std::size_t(volume) >= b.volumes.size()))
                return makeError(ErrorCode::Internal, where + ": vertex " + std::to_string(v) + " names volume " +
                                                          std::to_string(volume) + " of building " + b.id +
                                                          ", which has " + std::to_string(b.volumes.size()));
        }
        keys[v] = {it->second, volume};
        ids.emplace(keys[v], 0u);
    }
    content.featureRows.clear();
    content.featureRows.reserve(ids.size());
    std::uint32_t next = 0;
    for (auto& [key, id] : ids) {
        id = next++;
        const Building& b = model.buildings[std::size_t(buildings[key.first])];
        if (key.second < 0) {
            content.featureRows.push_back({b.id, b.id, "building"});
        } else {
            const Volume& vol = b.volumes[std::size_t(key.second)];
            content.featureRows.push_back({b.id, vol.id.empty() ? b.id + "#" + std::to_string(key.second) : vol.id,
                                           volumeClassName(vol.kind)});
        }
    }
    content.featureCount = next;
    content.featureIds.resize(mesh.vertexCount());
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v) content.featureIds[v] = ids.at(keys[v]);
    return {};
}

bool volumesStayClosed(const NodeMesh& mesh) {
    if (mesh.patches.size() != mesh.vertexCount() || mesh.features.size() != mesh.vertexCount()) return false;
    const auto volumeOf = [&](std::uint32_t v) {
        return mesh.patches[v] < mesh.patchTable.size() ? mesh.patchTable[mesh.patches[v]].volume : -2;
    };
    // Welded position ids (exact equality: generalization moves vertices, it does not jitter them).
    struct PosHash {
        std::size_t operator()(const glm::dvec3& p) const {
            const std::hash<double> h;
            return h(p.x) ^ (h(p.y) * 0x9E3779B97F4A7C15ull) ^ (h(p.z) * 0xC2B2AE3D27D4EB4Full);
        }
    };
    std::unordered_map<glm::dvec3, std::uint32_t, PosHash> welded;
    std::vector<std::uint32_t> pos(mesh.vertexCount());
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v)
        pos[v] = welded.emplace(mesh.positions[v], std::uint32_t(welded.size())).first->second;
    std::map<std::pair<std::uint32_t, int>, std::uint32_t> parts;
    struct Edge {
        std::uint32_t part, lo, hi;
        bool operator<(const Edge& o) const { return std::tie(part, lo, hi) < std::tie(o.part, o.lo, o.hi); }
        bool operator==(const Edge& o) const { return part == o.part && lo == o.lo && hi == o.hi; }
    };
    std::vector<Edge> edges;
    edges.reserve(mesh.indices.size());
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t c[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
        const int volume = volumeOf(c[0]);
        for (int k = 1; k < 3; ++k)
            if (volumeOf(c[k]) != volume || mesh.features[c[k]] != mesh.features[c[0]]) return false;
        const std::uint32_t part =
            parts.emplace(std::pair{mesh.features[c[0]], volume}, std::uint32_t(parts.size())).first->second;
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = pos[c[k]], b = pos[c[(k + 1) % 3]];
            edges.push_back({part, std::min(a, b), std::max(a, b)});
        }
    }
    std::sort(edges.begin(), edges.end());
    for (std::size_t i = 0; i < edges.size();) {
        std::size_t j = i;
        while (j < edges.size() && edges[j] == edges[i]) ++j;
        if ((j - i) % 2 != 0) return false;
        i = j;
    }
    return true;
}

} // namespace citylod
