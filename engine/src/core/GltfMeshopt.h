#pragma once
// Internal to GltfSceneReader.cpp: EXT_meshopt_compression / KHR_meshopt_compression decoding with
// meshoptimizer's decoders (one .cpp so the reader stays about validation and scene building).

#include "citylod/core/Result.h"

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace citylod::gltf {

// Compressed files hold things tinygltf refuses to load: meshopt "fallback" buffers without data (no uri,
// or a GLB chunk shorter than their byteLength) and Draco primitives' accessors without a bufferView.
// When the JSON of `bytes` (a GLB or glTF JSON) has either, returns the same file with each fallback
// buffer given a one-byte data URI and each such accessor pointed at the Draco stream's bufferView (the
// decoders re-point them before any accessor is read); nullopt when there is nothing to change.
std::optional<std::vector<std::uint8_t>> stubDataTinygltfRefuses(std::span<const std::uint8_t> bytes, bool glb);

// Decodes every bufferView carrying EXT_meshopt_compression or KHR_meshopt_compression into a new buffer
// and points the view at it, so accessors read plain data afterwards. Modes ATTRIBUTES, TRIANGLES and
// INDICES; filters NONE, OCTAHEDRAL, QUATERNION, EXPONENTIAL. Every offset, length, count and stride
// is checked first; a corrupt stream is InvalidInput naming the bufferView, a codec version this
// meshoptimizer cannot decode is Unsupported.
Result<void> decodeMeshoptBufferViews(tinygltf::Model& model, const std::string& name);

} // namespace citylod::gltf
