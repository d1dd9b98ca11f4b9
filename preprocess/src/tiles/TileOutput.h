#pragma once
// Internal: the tile tree as plain data, handed to the one translation unit that includes core's Tileset.h.
// (It keeps the tileset-facing code apart from the city-model-facing code.)

#include "citylod/core/Bounds.h"
#include "citylod/core/Result.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace citylod::tiles {

struct TileOut {
    std::int32_t parent = -1;             // index into the vector; parents precede children
    std::vector<std::uint32_t> children;
    Box3 box;                             // model local frame
    double geometricError = 0.0;
    std::string uri;                      // empty: no content
    int level = 0;
    std::string op;
    Sphere sphere;
    std::vector<std::string> buildingIds;
    std::uint64_t triangles = 0;
};

// Writes tileset.json (3D Tiles 1.1, REPLACE, box volumes, the root tile's transform = rootTransform:
// the georeference, local model frame -> ECEF, or identity for a local tileset).
Result<void> writeTilesetFile(const std::filesystem::path& path, const std::vector<TileOut>& tiles,
                              const glm::dmat4& rootTransform, double geometricError);

} // namespace citylod::tiles
