// Feature ids of a tile (EXT_mesh_features) and the property table that names them
// (EXT_structural_metadata): one id per volumetric feature in leaves, so cross-section caps close, orient
// and colour each room, wall element and slab apart (seed 004 §3.3-3.5: volumes keep their identity and
// semantics through the pipeline), one id per building in generalized levels. See TileWriter.h.

#include "citylod/preprocess/TileWriter.h"

#include <map>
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

} // namespace citylod
