#pragma once
// glTF 2.0 binary (GLB) content for one HLOD node, as 3D Tiles 1.1 expects it:
//   POSITION float, relative to the node centre (the glTF node's translation), NORMAL, TEXCOORD_0, uint16/32
//   indices, one JPEG atlas embedded in the binary chunk, _FEATURE_ID_0 (EXT_mesh_features, featureCount,
//   attribute 0: ids are positions in the tile's extras.citylod.buildingIds list) and _SEMANTIC (the
//   SemanticClass value). Both custom attributes are FLOAT scalars: glTF forbids 32-bit integer vertex
//   attributes and 8/16-bit ones would need 4-byte strides.
//   glTF is y-up: citylod's z-up (x, y, z) is written as (x, z, -y); readers map back (x, y, z) -> (x, -z, y).

#include "citylod/core/Image.h"
#include "citylod/core/Result.h"
#include "citylod/preprocess/Hlod.h"

#include <cstdint>
#include <vector>

namespace citylod {

struct GlbContent {
    const NodeMesh* mesh = nullptr;
    std::vector<glm::vec2> atlasUvs;          // per vertex, top-left origin
    std::vector<std::uint8_t> atlasJpeg;      // empty: no texture, the material is flat white-grey
    glm::dvec3 center{0.0};                   // local frame (z-up); positions are written relative to it
    std::vector<std::uint32_t> featureIds;    // per vertex, the local feature id (< featureCount)
    std::uint32_t featureCount = 0;
    std::string name;
};

Result<std::vector<std::uint8_t>> encodeGlb(const GlbContent& content);

} // namespace citylod
