#pragma once
// Internal to GltfSceneReader.cpp: KHR_draco_mesh_compression decoding with Debian's libdraco through
// the citylod_draco library (DracoCodec.h), in builds with -DCITYLOD_USE_DRACO=ON (the default; defines
// CITYLOD_HAVE_DRACO); with it OFF, Draco files are refused by name.

#include "citylod/core/Result.h"

#include <string>

namespace tinygltf {
class Model;
}

namespace citylod::gltf {

// True when this build decodes Draco.
bool dracoAvailable();

// Decodes every primitive carrying KHR_draco_mesh_compression: the compressed bufferView is decoded by
// dracocodec::decodeMesh, and each attribute named in the extension (and the indices, as uint32) is
// written to a new buffer and bufferView its accessor then points at (count set to the decoded point
// count, componentType kept, so the range-checked accessor path reads it like any other data). Errors
// are InvalidInput naming the file, mesh and primitive (and the semantic where one is at fault): a
// missing bufferView, a stream Draco cannot decode or that holds a point cloud, an attribute id absent
// from the stream, or an accessor type or componentType Draco's attribute cannot be converted to.
Result<void> decodeDracoPrimitives(tinygltf::Model& model, const std::string& name);

} // namespace citylod::gltf
