// glTF 2.0 / GLB as a city: buildings per node or per mesh, materials, embedded or external textures.
#include "citylod/preprocess/FormatReaders.h"

#include "io/GltfCityInternal.h"
#include "io/RoadsCommon.h"

#include <nlohmann/json.hpp>

#include <cstring>
#include <map>
#include <set>

namespace citylod {
namespace {

using nlohmann::json;

struct GlbChunks {
    std::string_view json;
    std::string_view bin;  // empty when the file has no BIN chunk
};

// Splits a GLB into its JSON and BIN chunks (core already validated the container; still bounds-checked).
GlbChunks splitGlb(std::string_view bytes) {
    GlbChunks chunks;
    std::size_t at = 12;
    for (int chunk = 0; chunk < 2 && at + 8 <= bytes.size(); ++chunk) {
        std::uint32_t length = 0, type = 0;
        std::memcpy(&length, bytes.data() + at, 4);
        std::memcpy(&type, bytes.data() + at + 4, 4);
        if (length > bytes.size() - at - 8) break;
        const std::string_view data = bytes.substr(at + 8, length);
        if (type == 0x4E4F534Au) chunks.json = data;
        if (type == 0x004E4942u) chunks.bin = data;
        at += 8 + length;
    }
    return chunks;
}

std::string nameOr(const json& array, int index, const std::string& fallback) {
    if (index >= 0 && array.is_array() && std::size_t(index) < array.size() && array[std::size_t(index)].is_object()) {
        const json& o = array[std::size_t(index)];
        if (auto it = o.find("name"); it != o.end() && it->is_string() && !it->get<std::string>().empty())
            return it->get<std::string>();
    }
    return fallback;
}

// One TexturePool entry per glTF image: embedded bytes (GLB BIN bufferView) or a resolved external file.
std::vector<int> addImages(const json& doc, std::string_view bin, const std::filesystem::path& path, CityModel& model) {
    std::vector<int> poolIndex;
    const json images = doc.value("images", json::array());
    const json views = doc.value("bufferViews", json::array());
    const std::string name = path.filename().string();
    for (std::size_t i = 0; i < images.size(); ++i) {
        const json& image = images[i];
        TextureEntry entry;
        entry.name = name + " image " + std::to_string(i);
        std::string warning;
        if (image.contains("bufferView") && image["bufferView"].is_number_unsigned()) {
            const std::size_t v = image["bufferView"].get<std::size_t>();
            const json view = v < views.size() ? views[v] : json();
            const std::size_t offset = view.is_object() ? view.value("byteOffset", std::size_t(0)) : 0;
            const std::size_t length = view.is_object() ? view.value("byteLength", std::size_t(0)) : 0;
            const bool inBin = view.is_object() && view.value("buffer", -1) == 0 && !bin.empty() && offset <= bin.size() &&
                               length <= bin.size() - offset && length > 0;
            if (inBin) {
                entry.encoded = std::make_shared<const std::vector<std::uint8_t>>(
                    reinterpret_cast<const std::uint8_t*>(bin.data()) + offset,
                    reinterpret_cast<const std::uint8_t*>(bin.data()) + offset + length);
                entry.exists = true;
            } else {
                warning = "image " + std::to_string(i) + ": bufferView " + std::to_string(v) +
                          " is not inside the GLB's binary chunk; drawn flat";
            }
        } else if (image.contains("uri") && image["uri"].is_string()) {
            const std::string uri = image["uri"].get<std::string>();
            if (uri.starts_with("data:")) {
                warning = "image " + std::to_string(i) + ": data: URIs are not kept by the city reader; drawn flat";
            } else {
                entry = resolveTexturePath(path, uri, warning);
            }
        } else {
            warning = "image " + std::to_string(i) + " has neither bufferView nor uri; drawn flat";
        }
        if (!warning.empty()) model.warnings.push_back(name + ": " + warning);
        poolIndex.push_back(model.textures.add(std::move(entry)));
    }
    return poolIndex;
}

// glTF materials -> CityModel materials (base colour), and each material's base colour image.
std::vector<int> addMaterials(const json& doc, const std::vector<int>& imagePool, CityModel& model) {
    std::vector<int> textureOfMaterial;
    const json materials = doc.value("materials", json::array());
    const json textures = doc.value("textures", json::array());
    for (std::size_t i = 0; i < materials.size(); ++i) {
        Material m;
        m.name = nameOr(materials, int(i), "material " + std::to_string(i));
        int texture = -1;
        const json pbr = materials[i].is_object() ? materials[i].value("pbrMetallicRoughness", json::object()) : json::object();
        if (auto f = pbr.find("baseColorFactor"); f != pbr.end() && f->is_array() && f->size() == 4) {
            for (int c = 0; c < 3; ++c) m.diffuse[c] = (*f)[std::size_t(c)].is_number() ? (*f)[std::size_t(c)].get<float>() : 1.0f;
            if ((*f)[3].is_number()) m.transparency = 1.0f - (*f)[3].get<float>();
        }
        if (auto t = pbr.find("baseColorTexture"); t != pbr.end() && t->is_object() && t->contains("index")) {
            const int textureIndex = t->value("index", -1);
            if (textureIndex >= 0 && std::size_t(textureIndex) < textures.size() && textures[std::size_t(textureIndex)].is_object()) {
                const int source = textures[std::size_t(textureIndex)].value("source", -1);
                if (source >= 0 && std::size_t(source) < imagePool.size()) texture = imagePool[std::size_t(source)];
            }
        }
        model.materials.push_back(m);
        textureOfMaterial.push_back(texture);
    }
    return textureOfMaterial;
}

} // namespace

Result<CityModel> readGltfCity(const std::filesystem::path& path, const FormatReadOptions& options) {
    auto geometry = io::loadGltfCityGeometry(path);
    if (!geometry) return geometry.error();
    auto bytes = io::readWholeFile(path);
    if (!bytes) return bytes.error();
    const std::string name = path.filename().string();
    const bool glb = bytes->size() >= 12 && std::memcmp(bytes->data(), "glTF", 4) == 0;
    const GlbChunks chunks = glb ? splitGlb(*bytes) : GlbChunks{*bytes, {}};
    json doc = json::parse(chunks.json.begin(), chunks.json.end(), nullptr, false);
    if (doc.is_discarded() || !doc.is_object())
        return makeError(ErrorCode::InvalidInput, name + ": glTF JSON could not be parsed");

    CityModel model;
    model.warnings = std::move(geometry->warnings);
    const std::vector<int> imagePool = addImages(doc, chunks.bin, path, model);
    const std::vector<int> textureOfMaterial = addMaterials(doc, imagePool, model);
    const json nodes = doc.value("nodes", json::array());
    const json meshes = doc.value("meshes", json::array());

    std::map<int, std::size_t> buildingOfKey;
    std::set<std::string> usedIds;
    std::size_t degenerate = 0;
    for (auto& prim : geometry->primitives) {
        const bool byNode = options.gltfUnit == GltfBuildingUnit::Node;
        const int key = byNode ? prim.node : prim.mesh;
        auto [it, fresh] = buildingOfKey.emplace(key, model.buildings.size());
        if (fresh) {
            Building b;
            const std::string fallback = (byNode ? "node " : "mesh ") + std::to_string(key);
            b.id = nameOr(byNode ? nodes : meshes, key, fallback);
            if (!usedIds.insert(b.id).second) b.id += " (" + fallback + ")";  // ids stay unique
            b.type = byNode ? "glTF node" : "glTF mesh";
            model.buildings.push_back(std::move(b));
        }
        Building& building = model.buildings[it->second];
        const int texture = prim.material >= 0 && std::size_t(prim.material) < textureOfMaterial.size() && !prim.uvs.empty()
                                ? textureOfMaterial[std::size_t(prim.material)]
                                : -1;
        for (std::size_t t = 0; t + 2 < prim.indices.size(); t += 3) {
            const std::uint32_t a = prim.indices[t], b = prim.indices[t + 1], c = prim.indices[t + 2];
            const glm::dvec3 &pa = prim.positions[a], &pb = prim.positions[b], &pc = prim.positions[c];
            if (glm::length(glm::cross(pb - pa, pc - pa)) <= 1e-12) {
                ++degenerate;  // zero-area triangles carry nothing a later stage could use
                continue;
            }
            Surface s;
            s.rings = {{pa, pb, pc}};
            s.triangles = {{0, 1, 2}};
            s.material = prim.material;
            if (texture >= 0) {
                s.texture = texture;
                // glTF's (0,0) is the image's top-left, CityModel's the bottom-left.
                s.uvs = {{{prim.uvs[a].x, 1.0 - prim.uvs[a].y},
                          {prim.uvs[b].x, 1.0 - prim.uvs[b].y},
                          {prim.uvs[c].x, 1.0 - prim.uvs[c].y}}};
            }
            building.surfaces.push_back(std::move(s));
        }
    }
    if (degenerate > 0)
        model.warnings.push_back(name + ": " + std::to_string(degenerate) + " zero-area triangles dropped");
    moveToLocalOrigin(model);
    return model;
}

} // namespace citylod
