// GLB (glTF 2.0 binary container, Khronos glTF 2.0 spec §4.4) for one HLOD node, with EXT_mesh_features
// feature ids (3D Tiles 1.1 / Cesium). Written by hand: the container is a 12-byte header, a JSON chunk and
// a BIN chunk, each 4-byte aligned. See TileWriter.h for the layout.

#include "citylod/preprocess/TileWriter.h"

#include <nlohmann/json.hpp>

#include <cstring>
#include <limits>

namespace citylod {

namespace {
class BinBuilder {
public:
    // Appends a 4-byte aligned buffer view and returns its index.
    // `align`: 4 for vertex data; property table views are 8-byte aligned (EXT_structural_metadata).
    template <class T> int add(const std::vector<T>& data, nlohmann::json& views, int target, std::size_t align = 4) {
        while (bytes_.size() % align) bytes_.push_back(0);
        const std::size_t offset = bytes_.size();
        const auto* p = reinterpret_cast<const std::uint8_t*>(data.data());
        bytes_.insert(bytes_.end(), p, p + data.size() * sizeof(T));
        nlohmann::json v = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", data.size() * sizeof(T)}};
        if (target) v["target"] = target;
        views.push_back(v);
        return int(views.size()) - 1;
    }
    std::vector<std::uint8_t>& bytes() { return bytes_; }

private:
    std::vector<std::uint8_t> bytes_;
};

void putU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
}

// EXT_structural_metadata: a schema with one class "feature" (three STRING properties) and property
// table 0 holding one row per feature id; each string column is a UTF-8 values view plus a UINT32
// offsets view of count + 1 entries.
nlohmann::json featureMetadata(const std::vector<GlbContent::FeatureRow>& rows, BinBuilder& bin, nlohmann::json& views) {
    const auto column = [&](auto field) {
        std::vector<std::uint8_t> values;
        std::vector<std::uint32_t> offsets{0};
        for (const auto& r : rows) {
            const std::string& text = r.*field;
            values.insert(values.end(), text.begin(), text.end());
            offsets.push_back(std::uint32_t(values.size()));
        }
        if (values.empty()) values.push_back(0);  // a bufferView holds at least one byte; the offsets say 0
        const int v = bin.add(values, views, 0, 8);
        const int o = bin.add(offsets, views, 0, 8);
        return nlohmann::json{{"values", v}, {"stringOffsets", o}};
    };
    nlohmann::json properties = {
        {"building", {{"type", "STRING"}, {"description", "source id of the building"}}},
        {"volume", {{"type", "STRING"}, {"description", "source id of the volumetric feature (the building id for its body)"}}},
        {"class", {{"type", "STRING"}, {"description", "building (body), room, wall, slab, installation or other"}}}};
    nlohmann::json schema = {{"id", "citylod"},
                             {"classes", {{"feature", {{"name", "volumetric feature"}, {"properties", properties}}}}}};
    nlohmann::json table = {{"class", "feature"},
                            {"count", rows.size()},
                            {"properties",
                             {{"building", column(&GlbContent::FeatureRow::building)},
                              {"volume", column(&GlbContent::FeatureRow::volume)},
                              {"class", column(&GlbContent::FeatureRow::cls)}}}};
    return {{"schema", schema}, {"propertyTables", nlohmann::json::array({table})}};
}
} // namespace

Result<std::vector<std::uint8_t>> encodeGlb(const GlbContent& c) {
    if (!c.mesh || c.mesh->empty()) return makeError(ErrorCode::Internal, c.name + ": encodeGlb: empty mesh");
    const NodeMesh& m = *c.mesh;
    const std::size_t n = m.vertexCount();
    if (c.atlasUvs.size() != n) return makeError(ErrorCode::Internal, c.name + ": encodeGlb: atlas UVs do not match vertices");
    constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

    std::vector<float> pos(3 * n), nrm(3 * n), uv(2 * n), fid(n), sem(n);
    float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
    float hi[3] = {-lo[0], -lo[1], -lo[2]};
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec3 d = m.positions[i] - c.center;
        // z-up (x, y, z) -> glTF y-up (x, z, -y)
        const float p[3] = {float(d.x), float(d.z), float(-d.y)};
        const glm::vec3& q = m.normals[i];
        const float nn[3] = {q.x, q.z, -q.y};
        for (int k = 0; k < 3; ++k) {
            pos[3 * i + std::size_t(k)] = p[k];
            nrm[3 * i + std::size_t(k)] = nn[k];
            lo[k] = std::min(lo[k], p[k]);
            hi[k] = std::max(hi[k], p[k]);
        }
        uv[2 * i] = c.atlasUvs[i].x;
        uv[2 * i + 1] = c.atlasUvs[i].y;
        if (i >= c.featureIds.size() || c.featureIds[i] >= c.featureCount)
            return makeError(ErrorCode::Internal, c.name + ": encodeGlb: vertex " + std::to_string(i) +
                                                      " has no feature id below featureCount " + std::to_string(c.featureCount));
        fid[i] = float(c.featureIds[i]);
        sem[i] = float(std::uint32_t(m.semantics[i]));
    }

    nlohmann::json views = nlohmann::json::array(), accessors = nlohmann::json::array();
    BinBuilder bin;
    auto accessor = [&](int view, int componentType, std::size_t count, const char* type) {
        accessors.push_back({{"bufferView", view}, {"componentType", componentType}, {"count", count}, {"type", type}});
        return int(accessors.size()) - 1;
    };
    const int aPos = accessor(bin.add(pos, views, kArrayBuffer), 5126, n, "VEC3");
    accessors[std::size_t(aPos)]["min"] = {lo[0], lo[1], lo[2]};
    accessors[std::size_t(aPos)]["max"] = {hi[0], hi[1], hi[2]};
    const int aNrm = accessor(bin.add(nrm, views, kArrayBuffer), 5126, n, "VEC3");
    const int aUv = accessor(bin.add(uv, views, kArrayBuffer), 5126, n, "VEC2");
    const int aFid = accessor(bin.add(fid, views, kArrayBuffer), 5126, n, "SCALAR");
    const int aSem = accessor(bin.add(sem, views, kArrayBuffer), 5126, n, "SCALAR");
    if (!c.featureRows.empty() && c.featureRows.size() != c.featureCount)
        return makeError(ErrorCode::Internal, c.name + ": encodeGlb: " + std::to_string(c.featureRows.size()) +
                                                  " feature rows for featureCount " + std::to_string(c.featureCount));
    int aIdx = 0;
    if (n <= 65535) {
        std::vector<std::uint16_t> idx(m.indices.begin(), m.indices.end());
        aIdx = accessor(bin.add(idx, views, kElementArrayBuffer), 5123, idx.size(), "SCALAR");
    } else {
        aIdx = accessor(bin.add(m.indices, views, kElementArrayBuffer), 5125, m.indices.size(), "SCALAR");
    }

    nlohmann::json gltf;
    gltf["asset"] = {{"version", "2.0"}, {"generator", "citylod build"}};
    gltf["extensionsUsed"] = {"EXT_mesh_features"};
    nlohmann::json featureIdSet = {{"featureCount", c.featureCount}, {"attribute", 0}};
    if (!c.featureRows.empty()) {
        gltf["extensionsUsed"].push_back("EXT_structural_metadata");
        gltf["extensions"]["EXT_structural_metadata"] = featureMetadata(c.featureRows, bin, views);
        featureIdSet["propertyTable"] = 0;
    }
    nlohmann::json material = {{"name", "atlas"},
                               {"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}}};
    if (!c.atlasJpeg.empty()) {
        const int view = bin.add(c.atlasJpeg, views, 0);
        gltf["images"] = {{{"bufferView", view}, {"mimeType", "image/jpeg"}}};
        // Atlas rectangles are padded, not repeated: clamp to edge; trilinear.
        gltf["samplers"] = {{{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 33071}, {"wrapT", 33071}}};
        gltf["textures"] = {{{"sampler", 0}, {"source", 0}}};
        material["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    }
    gltf["materials"] = {material};
    nlohmann::json prim = {
        {"attributes", {{"POSITION", aPos}, {"NORMAL", aNrm}, {"TEXCOORD_0", aUv}, {"_FEATURE_ID_0", aFid}, {"_SEMANTIC", aSem}}},
        {"indices", aIdx},
        {"material", 0},
        {"mode", 4},
        {"extensions", {{"EXT_mesh_features", {{"featureIds", nlohmann::json::array({featureIdSet})}}}}}};
    gltf["meshes"] = {{{"name", c.name}, {"primitives", {prim}}}};
    // The node centre, turned y-up like the positions.
    gltf["nodes"] = {{{"name", c.name}, {"mesh", 0}, {"translation", {c.center.x, c.center.z, -c.center.y}}}};
    gltf["scenes"] = {{{"nodes", {0}}}};
    gltf["scene"] = 0;
    gltf["accessors"] = std::move(accessors);
    auto& binBytes = bin.bytes();
    while (binBytes.size() % 4) binBytes.push_back(0);
    gltf["buffers"] = {{{"byteLength", binBytes.size()}}};
    gltf["bufferViews"] = std::move(views);

    std::string json = gltf.dump();
    while (json.size() % 4) json.push_back(' ');
    std::vector<std::uint8_t> out;
    out.reserve(12 + 8 + json.size() + 8 + binBytes.size());
    putU32(out, 0x46546C67u);  // "glTF"
    putU32(out, 2);
    putU32(out, std::uint32_t(12 + 8 + json.size() + 8 + binBytes.size()));
    putU32(out, std::uint32_t(json.size()));
    putU32(out, 0x4E4F534Au);  // "JSON"
    out.insert(out.end(), json.begin(), json.end());
    putU32(out, std::uint32_t(binBytes.size()));
    putU32(out, 0x004E4942u);  // "BIN\0"
    out.insert(out.end(), binBytes.begin(), binBytes.end());
    return out;
}

} // namespace citylod
