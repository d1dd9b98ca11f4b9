// Meshopt-compressed glTF buffer views (EXT_meshopt_compression, KHR_meshopt_compression): the
// extension specification's decoding steps, with meshoptimizer's decoders and filters.
#include "GltfMeshopt.h"

#include <meshoptimizer.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <cstring>

namespace citylod::gltf {
namespace {

const char* const kExtensions[] = {"EXT_meshopt_compression", "KHR_meshopt_compression"};

std::uint32_t u32(std::span<const std::uint8_t> b, std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, b.data() + at, 4);
    return v;
}

} // namespace

std::optional<std::vector<std::uint8_t>> stubDataTinygltfRefuses(std::span<const std::uint8_t> bytes, bool glb) {
    std::string_view text;
    std::span<const std::uint8_t> rest;  // GLB: everything after the JSON chunk
    if (glb) {
        if (bytes.size() < 20) return std::nullopt;
        const std::uint32_t jsonLength = u32(bytes, 12);
        if (u32(bytes, 16) != 0x4E4F534Au || jsonLength > bytes.size() - 20) return std::nullopt;
        text = std::string_view(reinterpret_cast<const char*>(bytes.data()) + 20, jsonLength);
        rest = bytes.subspan(20 + jsonLength);
    } else {
        text = std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    }
    auto doc = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
    if (doc.is_discarded() || !doc.is_object()) return std::nullopt;
    bool changed = false;
    // Draco primitives' accessors have no bufferView (the data is in the compressed stream); tinygltf
    // refuses an indices accessor without one. Point them at the compressed view until GltfDraco.cpp
    // decodes the stream and re-points them (without libdraco such files are refused earlier).
    if (doc.contains("meshes") && doc["meshes"].is_array() && doc.contains("accessors") && doc["accessors"].is_array())
        for (auto& mesh : doc["meshes"]) {
            if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
            for (auto& prim : mesh["primitives"]) {
                if (!prim.is_object() || !prim.contains("extensions") || !prim["extensions"].is_object()) continue;
                const auto& ext = prim["extensions"];
                if (!ext.contains("KHR_draco_mesh_compression") || !ext["KHR_draco_mesh_compression"].is_object()) continue;
                const auto& view = ext["KHR_draco_mesh_compression"]["bufferView"];
                if (!view.is_number_unsigned()) continue;
                std::vector<std::uint64_t> used;
                if (prim.contains("indices") && prim["indices"].is_number_unsigned()) used.push_back(prim["indices"].get<std::uint64_t>());
                if (prim.contains("attributes") && prim["attributes"].is_object())
                    for (const auto& a : prim["attributes"])
                        if (a.is_number_unsigned()) used.push_back(a.get<std::uint64_t>());
                for (std::uint64_t a : used)
                    if (a < doc["accessors"].size() && doc["accessors"][a].is_object() && !doc["accessors"][a].contains("bufferView")) {
                        doc["accessors"][a]["bufferView"] = view;
                        changed = true;
                    }
            }
        }
    if (doc.contains("buffers") && doc["buffers"].is_array())
    for (auto& buffer : doc["buffers"]) {
        if (!buffer.is_object() || !buffer.contains("extensions") || !buffer["extensions"].is_object()) continue;
        for (const char* ext : kExtensions) {
            const auto& e = buffer["extensions"];
            if (!e.contains(ext) || !e[ext].is_object() || !e[ext].value("fallback", false)) continue;
            // Keep byteLength's meaning for messages in extras; the data is never read (decoded views
            // point at new buffers, and a view still pointing here fails the range check).
            buffer["uri"] = "data:application/octet-stream;base64,AA==";
            buffer["byteLength"] = 1;
            changed = true;
        }
    }
    if (!changed) return std::nullopt;
    std::string json = doc.dump();
    if (!glb) return std::vector<std::uint8_t>(json.begin(), json.end());
    while (json.size() % 4) json.push_back(' ');
    // GLB: the 12-byte header (magic and version kept, length updated), the new JSON chunk, the rest.
    std::vector<std::uint8_t> out(20 + json.size() + rest.size());
    const std::uint32_t header[3] = {std::uint32_t(out.size()), std::uint32_t(json.size()), 0x4E4F534Au};
    std::memcpy(out.data(), bytes.data(), 8);
    std::memcpy(out.data() + 8, header, 12);
    std::memcpy(out.data() + 20, json.data(), json.size());
    if (!rest.empty()) std::memcpy(out.data() + 20 + json.size(), rest.data(), rest.size());
    return out;
}

Result<void> decodeMeshoptBufferViews(tinygltf::Model& model, const std::string& name) {
    for (std::size_t v = 0; v < model.bufferViews.size(); ++v) {
        tinygltf::BufferView& view = model.bufferViews[v];
        const tinygltf::Value* ext = nullptr;
        std::string extName;
        for (const char* e : kExtensions)
            if (auto it = view.extensions.find(e); it != view.extensions.end() && it->second.IsObject()) {
                ext = &it->second;
                extName = e;
            }
        if (!ext) continue;
        const std::string where = name + ": bufferView " + std::to_string(v) + " " + extName;
        const auto fail = [&](const std::string& why) { return makeError(ErrorCode::InvalidInput, where + ": " + why); };
        const auto number = [&](const char* key, double fallback) {
            const tinygltf::Value& x = ext->Get(key);
            return x.IsNumber() || x.IsInt() ? x.GetNumberAsDouble() : fallback;
        };
        const auto text = [&](const char* key, const char* fallback) {
            const tinygltf::Value& x = ext->Get(key);
            return x.IsString() ? x.Get<std::string>() : std::string(fallback);
        };
        const double buffer = number("buffer", -1), offset = number("byteOffset", 0), length = number("byteLength", -1);
        const double stride = number("byteStride", -1), count = number("count", -1);
        const std::string mode = text("mode", ""), filter = text("filter", "NONE");
        if (buffer < 0 || buffer >= double(model.buffers.size())) return fail("buffer does not exist");
        const auto& src = model.buffers[std::size_t(buffer)].data;
        if (offset < 0 || length < 0 || offset + length > double(src.size()))
            return fail("bytes " + std::to_string(std::uint64_t(offset)) + ".." + std::to_string(std::uint64_t(offset + length)) +
                        " exceed buffer " + std::to_string(std::uint64_t(buffer)) + " (" + std::to_string(src.size()) + " bytes)");
        if (stride < 1 || stride > 256 || count < 0 || count > double(1u << 28))
            return fail("byteStride or count out of range");
        const std::size_t n = std::size_t(count), size = std::size_t(stride);
        if (double(view.byteLength) < double(n) * double(size))
            return fail("byteLength " + std::to_string(view.byteLength) + " is less than count x byteStride");
        std::vector<std::uint8_t> out(std::max<std::size_t>(view.byteLength, n * size), 0);
        const unsigned char* in = src.data() + std::size_t(offset);
        const std::size_t inSize = std::size_t(length);
        int rc = 0;
        if (mode == "ATTRIBUTES") {
            if (size % 4 != 0) return fail("ATTRIBUTES needs a byteStride divisible by 4");
            if (inSize > 0 && (in[0] & 0xF0) != 0xA0) return fail("not a meshopt vertex stream (header byte)");
            if (inSize > 0 && (in[0] & 0x0F) > 0)
                return makeError(ErrorCode::Unsupported, where + ": vertex codec version " + std::to_string(in[0] & 0x0F) +
                                                             " is newer than this meshoptimizer (" +
                                                             std::to_string(MESHOPTIMIZER_VERSION) + ") decodes");
            rc = meshopt_decodeVertexBuffer(out.data(), n, size, in, inSize);
        } else if (mode == "TRIANGLES" || mode == "INDICES") {
            if (size != 2 && size != 4) return fail(mode + " needs a byteStride of 2 or 4");
            if (mode == "TRIANGLES" && n % 3 != 0) return fail("TRIANGLES needs a count divisible by 3");
            rc = mode == "TRIANGLES" ? meshopt_decodeIndexBuffer(out.data(), n, size, in, inSize)
                                     : meshopt_decodeIndexSequence(out.data(), n, size, in, inSize);
        } else {
            return fail("mode \"" + mode + "\" is not ATTRIBUTES, TRIANGLES or INDICES");
        }
        if (rc != 0) return fail("the compressed stream is corrupt (meshoptimizer error " + std::to_string(rc) + ")");
        if (filter == "OCTAHEDRAL") {
            if (size != 4 && size != 8) return fail("OCTAHEDRAL needs a byteStride of 4 or 8");
            meshopt_decodeFilterOct(out.data(), n, size);
        } else if (filter == "QUATERNION") {
            if (size != 8) return fail("QUATERNION needs a byteStride of 8");
            meshopt_decodeFilterQuat(out.data(), n, size);
        } else if (filter == "EXPONENTIAL") {
            if (size % 4 != 0) return fail("EXPONENTIAL needs a byteStride divisible by 4");
            meshopt_decodeFilterExp(out.data(), n, size);
        } else if (filter != "NONE") {
            return makeError(ErrorCode::Unsupported, where + ": filter \"" + filter + "\" is not supported");
        }
        tinygltf::Buffer decoded;
        decoded.data = std::move(out);
        model.buffers.push_back(std::move(decoded));
        view.buffer = int(model.buffers.size() - 1);
        view.byteOffset = 0;
    }
    return {};
}

} // namespace citylod::gltf
