// Draco mesh decoding and encoding (Google's Draco bitstream, https://google.github.io/draco/spec/) with
// Debian's libdraco, for KHR_draco_mesh_compression. This file is the whole of the citylod_draco shared
// library; it must never include tiny_gltf.h (see DracoCodec.h for why the library is separate).
#include "DracoCodec.h"

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <cstring>
#include <exception>
#include <memory>

namespace citylod::dracocodec {
namespace {

template <class T>
bool convertAll(const draco::PointAttribute& att, std::uint32_t points, int n,
                std::vector<std::uint8_t>& out) {
    out.resize(std::size_t(points) * std::size_t(n) * sizeof(T));
    T value[4] = {};
    for (std::uint32_t p = 0; p < points; ++p) {
        if (!att.ConvertValue<T>(att.mapped_index(draco::PointIndex(p)), std::int8_t(n), value)) return false;
        std::memcpy(out.data() + std::size_t(p) * std::size_t(n) * sizeof(T), value,
                    std::size_t(n) * sizeof(T));
    }
    return true;
}

bool convert(const draco::PointAttribute& att, std::uint32_t points, const AttributeRequest& r,
             std::vector<std::uint8_t>& out) {
    switch (r.componentType) {
    case kFloat:
        return convertAll<float>(att, points, r.components, out);
    case kUnsignedByte:
        return convertAll<std::uint8_t>(att, points, r.components, out);
    case kByte:
        return convertAll<std::int8_t>(att, points, r.components, out);
    case kUnsignedShort:
        return convertAll<std::uint16_t>(att, points, r.components, out);
    case kShort:
        return convertAll<std::int16_t>(att, points, r.components, out);
    case kUnsignedInt:
        return convertAll<std::uint32_t>(att, points, r.components, out);
    default:
        return false;
    }
}

bool knownComponentType(int t) {
    return t == kFloat || t == kUnsignedByte || t == kByte || t == kUnsignedShort || t == kShort ||
           t == kUnsignedInt;
}

bool decodeImpl(std::span<const std::uint8_t> bytes, std::span<const AttributeRequest> requests,
                DecodedMesh& out, DecodeFailure& failure) {
    const auto fail = [&](int request, std::string why) {
        failure = {request, std::move(why)};
        return false;
    };
    draco::DecoderBuffer in;
    in.Init(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    // Asked first so that a point cloud is named as such rather than as a failed mesh decode.
    auto type = draco::Decoder::GetEncodedGeometryType(&in);
    if (!type.ok()) return fail(-1, "Draco cannot decode the stream: " + type.status().error_msg_string());
    if (type.value() != draco::TRIANGULAR_MESH)
        return fail(-1, "the stream holds a Draco point cloud, not a triangle mesh");
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&in);
    if (!decoded.ok())
        return fail(-1, "Draco cannot decode the stream: " + decoded.status().error_msg_string());
    const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
    if (!mesh) return fail(-1, "the stream holds no mesh");

    out = DecodedMesh{};
    out.pointCount = mesh->num_points();
    out.attributes.resize(requests.size());
    for (std::size_t i = 0; i < requests.size(); ++i) {
        const AttributeRequest& r = requests[i];
        const int at = int(i);
        const draco::PointAttribute* att = mesh->GetAttributeByUniqueId(r.uniqueId);
        if (!att) return fail(at, "attribute " + std::to_string(r.uniqueId) + " is not in the stream");
        if (r.components < 1 || r.components > 4 || att->num_components() < r.components)
            return fail(at, "the accessor has " + std::to_string(r.components) +
                                " components, the decoded attribute " +
                                std::to_string(int(att->num_components())));
        if (!knownComponentType(r.componentType))
            return fail(at, "unsupported componentType " + std::to_string(r.componentType));
        if (!convert(*att, out.pointCount, r, out.attributes[i]))
            return fail(at, "values cannot be converted to the accessor's componentType");
    }
    out.indices.resize(std::size_t(mesh->num_faces()) * 3);
    for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f) {
        const draco::Mesh::Face& face = mesh->face(f);
        for (int k = 0; k < 3; ++k)
            out.indices[std::size_t(f.value()) * 3 + std::size_t(k)] = face[k].value();
    }
    return true;
}

// Adds a float attribute with one value per point (identity mapping: point i has value i).
int addFloatAttribute(draco::Mesh& mesh, draco::GeometryAttribute::Type type, std::span<const float> values,
                      int n) {
    draco::GeometryAttribute ga;
    ga.Init(type, nullptr, std::uint8_t(n), draco::DT_FLOAT32, false, std::int64_t(sizeof(float)) * n, 0);
    const std::uint32_t points = mesh.num_points();
    const int id = mesh.AddAttribute(ga, true, points);
    if (id < 0) return -1;
    draco::PointAttribute* att = mesh.attribute(id);
    for (std::uint32_t i = 0; i < points; ++i)
        att->SetAttributeValue(draco::AttributeValueIndex(i),
                               values.data() + std::size_t(i) * std::size_t(n));
    return id;
}

bool encodeImpl(const MeshToEncode& m, EncodedMesh& out, std::string& error) {
    const auto fail = [&](std::string why) {
        error = std::move(why);
        return false;
    };
    if (m.positions.empty() || m.positions.size() % 3 != 0)
        return fail("positions: expected 3 floats per vertex");
    const std::size_t vertices = m.positions.size() / 3;
    if (vertices > 0x7fffffffu) return fail("too many vertices");
    if (!m.normals.empty() && m.normals.size() != vertices * 3)
        return fail("normals: expected 3 floats per vertex");
    if (!m.texcoords.empty() && m.texcoords.size() != vertices * 2)
        return fail("texcoords: expected 2 floats per vertex");
    if (m.indices.empty() || m.indices.size() % 3 != 0)
        return fail("indices: expected 3 per triangle, at least one triangle");
    for (std::size_t i = 0; i < m.indices.size(); ++i)
        if (m.indices[i] >= vertices)
            return fail("index " + std::to_string(i) + " is " + std::to_string(m.indices[i]) +
                        ", there are " + std::to_string(vertices) + " vertices");
    for (int bits : {m.positionBits, m.normalBits, m.texcoordBits})
        if (bits < 0 || bits > 30) return fail("quantization bits must be 0..30");

    draco::Mesh mesh;
    mesh.set_num_points(std::uint32_t(vertices));
    const int pos = addFloatAttribute(mesh, draco::GeometryAttribute::POSITION, m.positions, 3);
    const int nrm =
        m.normals.empty() ? -1 : addFloatAttribute(mesh, draco::GeometryAttribute::NORMAL, m.normals, 3);
    const int tex = m.texcoords.empty()
                        ? -1
                        : addFloatAttribute(mesh, draco::GeometryAttribute::TEX_COORD, m.texcoords, 2);
    if (pos < 0 || (!m.normals.empty() && nrm < 0) || (!m.texcoords.empty() && tex < 0))
        return fail("libdraco refused an attribute");
    for (std::size_t t = 0; t < m.indices.size(); t += 3)
        mesh.AddFace({draco::PointIndex(m.indices[t]), draco::PointIndex(m.indices[t + 1]),
                      draco::PointIndex(m.indices[t + 2])});

    draco::Encoder encoder;
    if (m.positionBits > 0)
        encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, m.positionBits);
    if (m.normalBits > 0) encoder.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, m.normalBits);
    if (m.texcoordBits > 0)
        encoder.SetAttributeQuantization(draco::GeometryAttribute::TEX_COORD, m.texcoordBits);
    draco::EncoderBuffer buffer;
    if (const draco::Status s = encoder.EncodeMeshToBuffer(mesh, &buffer); !s.ok())
        return fail("libdraco cannot encode the mesh: " + s.error_msg_string());
    out = EncodedMesh{};
    const auto* data = reinterpret_cast<const std::uint8_t*>(buffer.data());
    out.bytes.assign(data, data + buffer.size());
    out.positionId = int(mesh.attribute(pos)->unique_id());
    out.normalId = nrm < 0 ? -1 : int(mesh.attribute(nrm)->unique_id());
    out.texcoordId = tex < 0 ? -1 : int(mesh.attribute(tex)->unique_id());
    return true;
}

} // namespace

bool decodeMesh(std::span<const std::uint8_t> bytes, std::span<const AttributeRequest> requests,
                DecodedMesh& out, DecodeFailure& failure) {
    try {
        return decodeImpl(bytes, requests, out, failure);
    } catch (const std::exception& e) { // std::bad_alloc for a stream that claims huge counts
        failure = {-1, std::string("Draco decoding failed: ") + e.what()};
        return false;
    }
}

bool encodeMesh(const MeshToEncode& mesh, EncodedMesh& out, std::string& error) {
    try {
        return encodeImpl(mesh, out, error);
    } catch (const std::exception& e) {
        error = std::string("Draco encoding failed: ") + e.what();
        return false;
    }
}

} // namespace citylod::dracocodec
