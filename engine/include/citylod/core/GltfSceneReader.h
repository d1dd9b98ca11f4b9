#pragma once
// Reads glTF 2.0 (.gltf with external or embedded buffers, .glb) into a Scene.
//
// Contract: every accessor, buffer view and index is range-checked before use, so a hostile or truncated
// file yields an Error whose message names the file, the glTF object (e.g. "accessor 12") and the reason;
// it never reads out of bounds. Images that cannot be loaded or decoded are not errors: the texture stays
// empty, the material draws in its flat colour, and Scene::warnings names the image.
// Node transforms are applied (in double) and glTF's y-up frame is turned into citylod's z-up frame
// (x, y, z) -> (x, -z, y), the same convention 3D Tiles uses.
// Meshopt-compressed buffer views (EXT_meshopt_compression, KHR_meshopt_compression) are decoded with
// meshoptimizer before any accessor is read (engine/src/core/GltfMeshopt.h says what is checked).
// Draco (KHR_draco_mesh_compression) is decoded with libdraco through the citylod_draco library
// (GltfDraco.h, DracoCodec.h); built with -DCITYLOD_USE_DRACO=OFF it is refused (Error Unsupported,
// "requires extension ..."). Point and line primitives are skipped with a warning.

#include "citylod/core/Result.h"
#include "citylod/core/Scene.h"

#include <cstdint>
#include <filesystem>
#include <span>

namespace citylod {

struct GltfReadOptions {
    bool loadImages = true;
};

Result<Scene> readGltfScene(const std::filesystem::path& path, const GltfReadOptions& options = {});

// Same, from bytes already in memory (a GLB or a glTF JSON). `name` is used in messages and `baseDir`
// resolves external URIs (empty: external URIs are refused).
Result<Scene> readGltfSceneFromMemory(std::span<const std::uint8_t> bytes, const std::string& name,
                                      const std::filesystem::path& baseDir, const GltfReadOptions& options = {});

} // namespace citylod
