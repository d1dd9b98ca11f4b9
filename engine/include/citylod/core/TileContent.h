#pragma once
// One 3D Tiles content file -> Scene in the tile's frame (z-up metres, before the tile's transforms).
//
// Recognised by its first bytes, not its name:
//   - "glTF" (GLB) or '{' (glTF JSON): readGltfSceneFromMemory (glTF y-up -> z-up there);
//   - "b3dm" (Batched 3D Model, 3D Tiles 1.0, version 1): the 28-byte header, the feature table JSON and
//     binary lengths and the batch table lengths are checked against the file size; the embedded GLB is
//     read like any GLB, then RTC_CENTER (feature table, as a JSON array or a binary FLOAT VEC3 reference)
//     is added to every primitive origin, as the b3dm spec places it after the y-up -> z-up rotation.
//     Headers of the pre-1.0 layouts (batchLength in the header) are Unsupported with a message;
//   - "cmpt" (Composite, version 1): the inner tiles' lengths are checked against the composite; inner
//     b3dm, GLB and nested cmpt (at most 8 deep) are read and merged into one scene, inner formats not
//     drawn are skipped with a Scene::warnings entry naming the inner tile and its format; a composite
//     with nothing drawable is Unsupported naming them all;
//   - "i3dm", "pnts", "vctr", "geom": Unsupported, naming the format (instanced models, point clouds and
//     vector tiles are not drawn by citylod);
//   - anything else: InvalidInput "not a glTF, GLB, b3dm or cmpt tile".
// Errors name `name` and the place (e.g. "b3dm header", "feature table JSON").

#include "citylod/core/Result.h"
#include "citylod/core/Scene.h"

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace citylod {

Result<Scene> readTileContent(std::span<const std::uint8_t> bytes, const std::string& name,
                              const std::filesystem::path& baseDir);

} // namespace citylod
