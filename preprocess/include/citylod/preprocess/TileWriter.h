#pragma once
// glTF 2.0 binary (GLB) content for one HLOD node, as 3D Tiles 1.1 expects it:
//   POSITION float, relative to the node centre (the glTF node's translation), NORMAL, TEXCOORD_0, uint16/32
//   indices, one JPEG atlas embedded in the binary chunk, _FEATURE_ID_0 (EXT_mesh_features, featureCount,
//   attribute 0, property table 0 of EXT_structural_metadata naming each id's building, volume and class:
//   see assignTileFeatures) and _SEMANTIC (the
//   SemanticClass value). Both custom attributes are FLOAT scalars: glTF forbids 32-bit integer vertex
//   attributes and 8/16-bit ones would need 4-byte strides.
//   glTF is y-up: citylod's z-up (x, y, z) is written as (x, z, -y); readers map back (x, y, z) -> (x, -z, y).

#include "citylod/core/Image.h"
#include "citylod/core/Result.h"
#include "citylod/preprocess/Hlod.h"

#include <cstdint>
#include <string>
#include <vector>

namespace citylod {

struct GlbContent {
    const NodeMesh* mesh = nullptr;
    std::vector<glm::vec2> atlasUvs;          // per vertex, top-left origin
    std::vector<std::uint8_t> atlasJpeg;      // empty: no texture, the material is flat white-grey
    glm::dvec3 center{0.0};                   // local frame (z-up); positions are written relative to it
    std::vector<std::uint32_t> featureIds;    // per vertex, the local feature id (< featureCount)
    std::uint32_t featureCount = 0;
    // What each feature id is (EXT_structural_metadata property table 0 of class "feature", one row per
    // id, referenced by the feature id set): empty for no table, else featureCount rows.
    struct FeatureRow {
        std::string building;  // source id of the building
        std::string volume;    // source id of the volume (room, wall element, ...); the building id for its body
        std::string cls;       // "building" (the body), "room", "wall", "slab", "installation", "other"
    };
    std::vector<FeatureRow> featureRows;
    std::string name;
};

Result<std::vector<std::uint8_t>> encodeGlb(const GlbContent& content);

// Feature ids of a node's mesh (tiles/TileFeatures.cpp). With `perVolume` (leaves), every volumetric
// feature of a building (its body, each room, wall element, slab, furniture: the grouping of
// sectionFeatureOf, carried per vertex by MeshPatch::volume) gets its own id, so the runtime closes,
// orients and caps each volume apart (Section.h closedFeatureVertices) and cuts it as its own solid
// (SectionProfile.h); otherwise one id per building. Ids are dense, ordered by the building's place in
// `buildings` and then by volume (body first, then Building::volumes order): for one building the order
// of sectionSolids(model). Fills content.featureIds, featureCount and featureRows. Errors (Internal): a
// vertex of a building not in `buildings`, or a patch or volume index out of range.
Result<void> assignTileFeatures(const NodeMesh& mesh, const CityModel& model, const std::vector<int>& buildings,
                                bool perVolume, GlbContent& content);

// True when per-volume ids are safe for a generalized mesh: every (building, volume) part (MeshPatch::volume
// of a triangle's corners) is closed, i.e. each edge between exactly equal positions is used an even number
// of times by that part's triangles, and no triangle's corners name different buildings or volumes.
// `citylod build` asks it of level-1 parents (conflate+qem keeps the generator's interiors closed: crack-free
// conflation welds, and per-building QEM moves a vertex's patch with it) and gives those that pass
// per-volume ids; coarser levels and other operators keep one id per building.
bool volumesStayClosed(const NodeMesh& mesh);

} // namespace citylod
