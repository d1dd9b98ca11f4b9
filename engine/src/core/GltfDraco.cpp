// Draco-compressed glTF primitives (KHR_draco_mesh_compression), following the extension specification:
// the primitive's accessors describe the decoded data, the extension maps attribute semantics to Draco
// attribute unique ids. The Draco stream itself is decoded by citylod_draco (DracoCodec.h), a separate
// library, so that libdraco's bundled tinygltf never meets ours; this file holds the tinygltf side.
#include "GltfDraco.h"

#include <tiny_gltf.h>

#ifdef CITYLOD_HAVE_DRACO
#include "DracoCodec.h"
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

            // The semantics the extension compresses and the primitive uses (the spec allows extra
            // compressed attributes), each as the layout its accessor declares.
            const tinygltf::Value& attributes = ext.Get("attributes");
            if (!attributes.IsObject()) return fail("attributes missing");
            std::vector<std::string> semantics;
            std::vector<dracocodec::AttributeRequest> requests;
            for (const std::string& semantic : attributes.Keys()) {
                auto acc = prim.attributes.find(semantic);
                if (acc == prim.attributes.end()) continue;
                if (acc->second < 0 || std::size_t(acc->second) >= model.accessors.size())
                    return fail(semantic + ": accessor " + std::to_string(acc->second) + " does not exist");
                const tinygltf::Accessor& accessor = model.accessors[std::size_t(acc->second)];
                const tinygltf::Value& id = attributes.Get(semantic);
                if (!id.IsInt() && !id.IsNumber()) return fail(semantic + ": attribute id is not a number");
                if (id.GetNumberAsInt() < 0) return fail(semantic + ": attribute id is negative");
                const int n = componentsOf(accessor.type);
                if (n == 0) return fail(semantic + ": accessor type does not match the decoded attribute");
                semantics.push_back(semantic);
                requests.push_back({std::uint32_t(id.GetNumberAsInt()), accessor.componentType, n});
            }
            dracocodec::DecodedMesh decoded;
            dracocodec::DecodeFailure failure;
            if (!dracocodec::decodeMesh(std::span(data.data() + view.byteOffset, view.byteLength), requests, decoded, failure))
                return fail(failure.request >= 0 ? semantics[std::size_t(failure.request)] + ": " + failure.reason : failure.reason);

            for (std::size_t i = 0; i < semantics.size(); ++i) {
                tinygltf::Accessor& accessor = model.accessors[std::size_t(prim.attributes[semantics[i]])];
                accessor.count = decoded.pointCount;
                attach(model, accessor, std::move(decoded.attributes[i]));
            }
            if (prim.indices >= 0) {
                if (std::size_t(prim.indices) >= model.accessors.size())
                    return fail("indices: accessor " + std::to_string(prim.indices) + " does not exist");
                tinygltf::Accessor& accessor = model.accessors[std::size_t(prim.indices)];
                std::vector<std::uint8_t> bytes(decoded.indices.size() * 4);
                if (!bytes.empty()) std::memcpy(bytes.data(), decoded.indices.data(), bytes.size());
                accessor.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
                accessor.type = TINYGLTF_TYPE_SCALAR;
                accessor.count = decoded.indices.size();
                attach(model, accessor, std::move(bytes));
            }
        }
    return {};
}
#endif

} // namespace citylod::gltf
