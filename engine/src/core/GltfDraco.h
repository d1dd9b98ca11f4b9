#pragma once
// Internal to GltfSceneReader.cpp: KHR_draco_mesh_compression decoding with Debian's libdraco in builds
// with -DCITYLOD_DRACO=ON (CITYLOD_HAVE_DRACO; off by default, see engine/CMakeLists.txt); otherwise
// Draco files are refused by name.

#include "citylod/core/Result.h"

#include <string>

namespace tinygltf {
class Model;
}

namespace citylod::gltf {

// True when this build decodes Draco.
bool dracoAvailable();

// Decodes every primitive carrying KHR_draco_mesh_compression: the compressed bufferView becomes a
// draco::Mesh, and each attribute named in the extension (and the indices) is written to a new buffer
// and bufferView its accessor then points at (count and componentType set to what was decoded, so the
// range-checked accessor path reads it like any other data). Errors name the mesh and primitive: a
// missing bufferView, a stream Draco cannot decode, an attribute id absent from the stream, a point count
// that differs between attributes, or an accessor type Draco's attribute does not have.
Result<void> decodeDracoPrimitives(tinygltf::Model& model, const std::string& name);

} // namespace citylod::gltf
