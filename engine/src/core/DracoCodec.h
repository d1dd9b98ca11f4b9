#pragma once
// Draco mesh streams <-> plain arrays, with Debian's libdraco, behind an interface of raw buffers.
//
// Built as its own shared library, citylod_draco (engine/CMakeLists.txt), because Debian's libdraco
// (1.5.5, built with DRACO_TRANSCODER_SUPPORTED) bundles its own copy of tinygltf (another version with
// another tinygltf::Model layout, over a hundred exported symbols). Linked into citylod_core next to
// libtinygltf, the linker merged the two copies' inline functions and ~Model crashed. citylod_draco links
// libdraco.a statically with -Wl,--exclude-libs,ALL, hidden visibility and a version script
// (DracoCodec.map) that exports citylod::dracocodec::* only, so draco and its tinygltf stay local to the
// library. No tinygltf or draco type crosses this header; its only dependency is the C++ standard
// library. The ctest DracoCodecExportsOnlyItsInterface checks the exported symbols with nm.
//
// Neither function throws: failures (including std::bad_alloc inside libdraco) come back as values.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#define CITYLOD_DRACO_API __attribute__((visibility("default")))

namespace citylod::dracocodec {

// glTF 2.0 accessor componentType codes (the ones an attribute may have).
inline constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123,
                     kUnsignedInt = 5125, kFloat = 5126;

// One attribute to take out of a stream: its Draco unique id (the value KHR_draco_mesh_compression's
// "attributes" map gives for a semantic) and the layout the glTF accessor declares.
struct AttributeRequest {
    std::uint32_t uniqueId = 0;
    int componentType = kFloat; // one of the codes above
    int components = 3;         // 1..4 (SCALAR..VEC4)
};

struct DecodedMesh {
    std::uint32_t pointCount = 0;
    // One per request, in request order: pointCount x components values of the requested componentType,
    // tightly packed in native (little-endian) byte order; point i is the i-th vertex.
    std::vector<std::vector<std::uint8_t>> attributes;
    std::vector<std::uint32_t> indices; // triangle list, 3 per face, each < pointCount
};

struct DecodeFailure {
    int request = -1;   // index into the requests of the attribute at fault; -1: the stream as a whole
    std::string reason; // e.g. "attribute 3 is not in the stream"
};

// Decodes the Draco triangle-mesh stream `bytes` and converts each requested attribute (Draco's
// ConvertValue: integer <-> float conversions as the attribute's data type allows). Returns false with
// `failure` set when the stream is not a Draco mesh (a point cloud, a truncated or corrupt stream, an
// unknown version), when a requested unique id is absent, when the attribute has fewer components than
// requested, or when its values cannot be converted to the requested type.
CITYLOD_DRACO_API bool decodeMesh(std::span<const std::uint8_t> bytes,
                                  std::span<const AttributeRequest> requests, DecodedMesh& out,
                                  DecodeFailure& failure);

// A triangle mesh to compress: float positions (3 per vertex, required), normals (3 per vertex) and
// texture coordinates (2 per vertex) either empty or one per vertex, indices 3 per triangle.
struct MeshToEncode {
    std::span<const float> positions;
    std::span<const float> normals;
    std::span<const float> texcoords;
    std::span<const std::uint32_t> indices;
    // Quantization bits per attribute (Draco's SetAttributeQuantization), 1..30; 0 stores floats losslessly.
    int positionBits = 14, normalBits = 10, texcoordBits = 12;
};

struct EncodedMesh {
    std::vector<std::uint8_t> bytes; // the Draco stream, as a KHR_draco_mesh_compression bufferView holds it
    // Draco unique ids of the attributes (for the extension's "attributes" map); -1 when not encoded.
    int positionId = -1, normalId = -1, texcoordId = -1;
};

// Compresses `mesh` with libdraco's default (edgebreaker) mesh encoder. Returns false with `error` set
// for inconsistent sizes, an index out of range, no triangles, or an encoder failure. Decoding gives the
// same triangles up to quantization, with vertices and triangles in another order.
CITYLOD_DRACO_API bool encodeMesh(const MeshToEncode& mesh, EncodedMesh& out, std::string& error);

} // namespace citylod::dracocodec
