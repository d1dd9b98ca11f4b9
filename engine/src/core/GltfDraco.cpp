// Draco-compressed glTF primitives (KHR_draco_mesh_compression), decoded with libdraco following the
// extension specification: the primitive's accessors describe the decoded data, the extension maps
// attribute semantics to Draco attribute unique ids.
#include "GltfDraco.h"

#include <tiny_gltf.h>

#ifdef CITYLOD_HAVE_DRACO
#include <draco/compression/decode.h>
#endif

#include <cstring>

namespace citylod::gltf {

#ifndef CITYLOD_HAVE_DRACO
bool dracoAvailable() { return false; }
Result<void> decodeDracoPrimitives(tinygltf::Model&, const std::string&) { return {}; }
#else
bool dracoAvailable() { return true; }

namespace {

int componentsOf(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    default: return 0;
    }
}

template <class T> void convertAll(const draco::PointAttribute& att, const draco::Mesh& mesh, int n, std::vector<std::uint8_t>& out, bool& ok) {
    out.resize(std::size_t(mesh.num_points()) * std::size_t(n) * sizeof(T));
    T value[4];
    for (draco::PointIndex p(0); p < mesh.num_points(); ++p) {
        if (!att.ConvertValue<T>(att.mapped_index(p), std::int8_t(n), value)) {
            ok = false;
            return;
        }
        std::memcpy(out.data() + std::size_t(p.value()) * std::size_t(n) * sizeof(T), value, std::size_t(n) * sizeof(T));
    }
}

// A new buffer + bufferView holding `bytes`; the accessor is pointed at it.
void attach(tinygltf::Model& model, tinygltf::Accessor& accessor, std::vector<std::uint8_t> bytes) {
    tinygltf::Buffer buffer;
    buffer.data = std::move(bytes);
    tinygltf::BufferView view;
    view.buffer = int(model.buffers.size());
    view.byteOffset = 0;
    view.byteLength = buffer.data.size();
    model.buffers.push_back(std::move(buffer));
    model.bufferViews.push_back(view);
    accessor.bufferView = int(model.bufferViews.size() - 1);
    accessor.byteOffset = 0;
    accessor.sparse.isSparse = false;  // the decoded values are the whole data
}

} // namespace

Result<void> decodeDracoPrimitives(tinygltf::Model& model, const std::string& name) {
    for (std::size_t m = 0; m < model.meshes.size(); ++m)
        for (std::size_t k = 0; k < model.meshes[m].primitives.size(); ++k) {
            tinygltf::Primitive& prim = model.meshes[m].primitives[k];
            auto it = prim.extensions.find("KHR_draco_mesh_compression");
            if (it == prim.extensions.end() || !it->second.IsObject()) continue;
            const std::string where = name + ": mesh " + std::to_string(m) + " primitive " + std::to_string(k) +
                                      " KHR_draco_mesh_compression";
            const auto fail = [&](const std::string& why) { return makeError(ErrorCode::InvalidInput, where + ": " + why); };
            const tinygltf::Value& ext = it->second;
            const tinygltf::Value& bv = ext.Get("bufferView");
            if (!bv.IsInt() && !bv.IsNumber()) return fail("bufferView missing");
            const int viewIndex = bv.GetNumberAsInt();
            if (viewIndex < 0 || std::size_t(viewIndex) >= model.bufferViews.size()) return fail("bufferView does not exist");
            const tinygltf::BufferView& view = model.bufferViews[std::size_t(viewIndex)];
            if (view.buffer < 0 || std::size_t(view.buffer) >= model.buffers.size()) return fail("buffer does not exist");
            const auto& data = model.buffers[std::size_t(view.buffer)].data;
            if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
                return fail("bufferView " + std::to_string(viewIndex) + " exceeds its buffer");
            draco::DecoderBuffer in;
            in.Init(reinterpret_cast<const char*>(data.data() + view.byteOffset), view.byteLength);
            draco::Decoder decoder;
            auto decoded = decoder.DecodeMeshFromBuffer(&in);
            if (!decoded.ok()) return fail("Draco cannot decode the stream: " + decoded.status().error_msg_string());
            const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
            if (!mesh) return fail("the stream holds no mesh");

            const tinygltf::Value& attributes = ext.Get("attributes");
            if (!attributes.IsObject()) return fail("attributes missing");
            for (const std::string& semantic : attributes.Keys()) {
                auto acc = prim.attributes.find(semantic);
                if (acc == prim.attributes.end()) continue;  // the spec allows extra compressed attributes
                if (acc->second < 0 || std::size_t(acc->second) >= model.accessors.size())
                    return fail(semantic + ": accessor " + std::to_string(acc->second) + " does not exist");
                tinygltf::Accessor& accessor = model.accessors[std::size_t(acc->second)];
                const tinygltf::Value& id = attributes.Get(semantic);
                if (!id.IsInt() && !id.IsNumber()) return fail(semantic + ": attribute id is not a number");
                const draco::PointAttribute* att = mesh->GetAttributeByUniqueId(std::uint32_t(id.GetNumberAsInt()));
                if (!att) return fail(semantic + ": attribute " + std::to_string(id.GetNumberAsInt()) + " is not in the stream");
                const int n = componentsOf(accessor.type);
                if (n == 0 || n > 4 || att->num_components() < n)
                    return fail(semantic + ": accessor type does not match the decoded attribute");
                std::vector<std::uint8_t> bytes;
                bool ok = true;
                switch (accessor.componentType) {
                case TINYGLTF_COMPONENT_TYPE_FLOAT: convertAll<float>(*att, *mesh, n, bytes, ok); break;
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: convertAll<std::uint8_t>(*att, *mesh, n, bytes, ok); break;
                case TINYGLTF_COMPONENT_TYPE_BYTE: convertAll<std::int8_t>(*att, *mesh, n, bytes, ok); break;
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: convertAll<std::uint16_t>(*att, *mesh, n, bytes, ok); break;
                case TINYGLTF_COMPONENT_TYPE_SHORT: convertAll<std::int16_t>(*att, *mesh, n, bytes, ok); break;
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: convertAll<std::uint32_t>(*att, *mesh, n, bytes, ok); break;
                default: return fail(semantic + ": unsupported componentType " + std::to_string(accessor.componentType));
                }
                if (!ok) return fail(semantic + ": values cannot be converted to the accessor's componentType");
                accessor.count = std::size_t(mesh->num_points());
                attach(model, accessor, std::move(bytes));
            }
            if (prim.indices >= 0) {
                if (std::size_t(prim.indices) >= model.accessors.size())
                    return fail("indices: accessor " + std::to_string(prim.indices) + " does not exist");
                tinygltf::Accessor& accessor = model.accessors[std::size_t(prim.indices)];
                std::vector<std::uint8_t> bytes(std::size_t(mesh->num_faces()) * 3 * 4);
                for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f) {
                    const auto& face = mesh->face(f);
                    const std::uint32_t idx[3] = {face[0].value(), face[1].value(), face[2].value()};
                    std::memcpy(bytes.data() + std::size_t(f.value()) * 12, idx, 12);
                }
                accessor.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
                accessor.type = TINYGLTF_TYPE_SCALAR;
                accessor.count = std::size_t(mesh->num_faces()) * 3;
                attach(model, accessor, std::move(bytes));
            }
        }
    return {};
}
#endif

} // namespace citylod::gltf
