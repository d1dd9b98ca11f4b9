// readTileContent: glTF, GLB, b3dm and cmpt tile content. The b3dm and cmpt layouts follow the 3D Tiles
// 1.0 specification, "Batched 3D Model" (header, feature table, batch table, binary glTF) and "Composite".
#include "citylod/core/TileContent.h"

#include "citylod/core/GltfSceneReader.h"

#include <nlohmann/json.hpp>

#include <cctype>
#include <cmath>
#include <cstring>
#include <string_view>
#include <vector>

namespace citylod {
namespace {

std::uint32_t u32(std::span<const std::uint8_t> b, std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, b.data() + at, 4);
    return v;
}

Error bad(const std::string& name, const std::string& where, const std::string& why) {
    return makeError(ErrorCode::InvalidInput, name + ": " + where + ": " + why);
}

// RTC_CENTER from the feature table: a JSON array of three numbers or {"byteOffset": n} into the binary
// body (three little-endian floats). Absent: zero.
Result<glm::dvec3> rtcCenter(std::string_view json, std::span<const std::uint8_t> binary, const std::string& name) {
    const std::string where = "b3dm feature table JSON";
    while (!json.empty() && (json.back() == ' ' || json.back() == '\0')) json.remove_suffix(1);  // padding
    if (json.empty()) return glm::dvec3(0.0);
    const auto doc = nlohmann::json::parse(json.begin(), json.end(), nullptr, false);
    if (doc.is_discarded() || !doc.is_object()) return bad(name, where, "not a JSON object");
    const auto it = doc.find("RTC_CENTER");
    if (it == doc.end()) return glm::dvec3(0.0);
    glm::dvec3 c(0.0);
    if (it->is_array()) {
        if (it->size() != 3) return bad(name, where + " /RTC_CENTER", "expected 3 numbers");
        for (int k = 0; k < 3; ++k) {
            if (!(*it)[std::size_t(k)].is_number()) return bad(name, where + " /RTC_CENTER", "expected 3 numbers");
            c[k] = (*it)[std::size_t(k)].get<double>();
        }
    } else if (it->is_object() && it->contains("byteOffset") && (*it)["byteOffset"].is_number_unsigned()) {
        const auto offset = (*it)["byteOffset"].get<std::uint64_t>();
        if (offset > binary.size() || binary.size() - offset < 12)
            return bad(name, where + " /RTC_CENTER/byteOffset",
                       std::to_string(offset) + " + 12 bytes exceeds the feature table binary (" +
                           std::to_string(binary.size()) + " bytes)");
        for (int k = 0; k < 3; ++k) {
            float f = 0.0f;
            std::memcpy(&f, binary.data() + offset + 4 * std::size_t(k), 4);
            c[k] = f;
        }
    } else {
        return bad(name, where + " /RTC_CENTER", "expected an array of 3 numbers or {\"byteOffset\": n}");
    }
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z))
        return bad(name, where + " /RTC_CENTER", "not finite");
    return c;
}

Result<Scene> readB3dm(std::span<const std::uint8_t> b, const std::string& name, const std::filesystem::path& baseDir) {
    constexpr std::size_t header = 28;
    if (b.size() < header) return bad(name, "b3dm header", "truncated (" + std::to_string(b.size()) + " bytes, need 28)");
    const std::uint32_t version = u32(b, 4), byteLength = u32(b, 8);
    if (version != 1)
        return makeError(ErrorCode::Unsupported, name + ": b3dm header: version " + std::to_string(version) + " (expected 1)");
    if (byteLength > b.size())
        return bad(name, "b3dm header", "byteLength " + std::to_string(byteLength) + " exceeds the file size " +
                                            std::to_string(b.size()));
    const std::uint64_t ftJson = u32(b, 12), ftBin = u32(b, 16), btJson = u32(b, 20), btBin = u32(b, 24);
    // Pre-1.0 writers put batchLength (and the batch table length) where these lengths are now; a JSON
    // length that large cannot be real (CesiumJS uses the same test).
    if (btJson >= 570425344 || btBin >= 570425344)
        return makeError(ErrorCode::Unsupported,
                         name + ": b3dm header: a pre-1.0 (legacy) b3dm layout; re-export it as 3D Tiles 1.0 or later");
    const std::uint64_t glbStart = header + ftJson + ftBin + btJson + btBin;
    if (glbStart > byteLength)
        return bad(name, "b3dm header", "feature and batch tables (" + std::to_string(glbStart - header) +
                                            " bytes) exceed byteLength " + std::to_string(byteLength));
    const std::string_view ftText(reinterpret_cast<const char*>(b.data() + header), std::size_t(ftJson));
    auto rtc = rtcCenter(ftText, b.subspan(header + std::size_t(ftJson), std::size_t(ftBin)), name);
    if (!rtc) return rtc.error();
    const auto glb = b.subspan(std::size_t(glbStart), std::size_t(byteLength - glbStart));
    if (glb.size() < 4 || std::memcmp(glb.data(), "glTF", 4) != 0)
        return makeError(ErrorCode::Unsupported, name + ": b3dm body at byte " + std::to_string(glbStart) +
                                                     " is not binary glTF (glTF URIs in b3dm are not supported)");
    auto scene = readGltfSceneFromMemory(glb, name + " (embedded GLB)", baseDir);
    if (!scene) return scene.error();
    for (MeshPrimitive& p : scene->primitives) p.origin += *rtc;
    scene->recomputeBounds();
    return scene;
}

// The formats citylod does not draw, by magic.
const char* undrawnFormat(std::string_view magic) {
    if (magic == "i3dm") return "an instanced 3D model (i3dm)";
    if (magic == "pnts") return "a point cloud (pnts)";
    if (magic == "vctr") return "a vector tile (vctr)";
    if (magic == "geom") return "a geometry tile (geom)";
    return nullptr;
}

// Appends `from` to `to`, renumbering material and texture indices.
void appendScene(Scene& to, Scene&& from) {
    const int materials = int(to.materials.size()), textures = int(to.textures.size());
    for (SceneMaterial& m : from.materials) {
        if (m.texture >= 0) m.texture += textures;
        to.materials.push_back(std::move(m));
    }
    for (Texture& t : from.textures) to.textures.push_back(std::move(t));
    for (MeshPrimitive& p : from.primitives) {
        if (p.material >= 0) p.material += materials;
        to.primitives.push_back(std::move(p));
    }
    for (std::string& w : from.warnings) to.warnings.push_back(std::move(w));
}

Result<Scene> readContent(std::span<const std::uint8_t> bytes, const std::string& name,
                          const std::filesystem::path& baseDir, int cmptDepth);

// Composite (cmpt, 3D Tiles 1.0): a 16-byte header (magic, version 1, byteLength, tilesLength) and
// tilesLength inner tiles, each starting with magic, version and its own byteLength. Inner b3dm, GLB and
// (nested) cmpt tiles are read and merged into one scene; inner formats citylod does not draw (i3dm,
// pnts, ...) are skipped with a warning naming them, and a composite with nothing drawable fails
// Unsupported. Nesting deeper than 8 composites is refused (a hostile file cannot recurse without bound).
Result<Scene> readCmpt(std::span<const std::uint8_t> b, const std::string& name, const std::filesystem::path& baseDir,
                       int depth) {
    constexpr std::size_t header = 16;
    if (b.size() < header) return bad(name, "cmpt header", "truncated (" + std::to_string(b.size()) + " bytes, need 16)");
    const std::uint32_t version = u32(b, 4), byteLength = u32(b, 8), tilesLength = u32(b, 12);
    if (version != 1)
        return makeError(ErrorCode::Unsupported, name + ": cmpt header: version " + std::to_string(version) + " (expected 1)");
    if (byteLength > b.size() || byteLength < header)
        return bad(name, "cmpt header", "byteLength " + std::to_string(byteLength) + " does not fit the file size " +
                                            std::to_string(b.size()));
    if (depth >= 8) return bad(name, "cmpt header", "composites nested deeper than 8 levels");
    Scene scene;
    std::vector<std::string> skipped;
    std::size_t at = header;
    for (std::uint32_t i = 0; i < tilesLength; ++i) {
        const std::string inner = "cmpt inner tile " + std::to_string(i) + " (byte " + std::to_string(at) + ")";
        if (byteLength - at < 12)
            return bad(name, inner, "truncated: tilesLength is " + std::to_string(tilesLength) + " but the composite ends at byte " +
                                        std::to_string(byteLength));
        const std::uint32_t length = u32(b, at + 8);
        if (length < 12 || length > byteLength - at)
            return bad(name, inner, "byteLength " + std::to_string(length) + " exceeds the composite (" +
                                        std::to_string(byteLength - at) + " bytes left)");
        const auto tile = b.subspan(at, length);
        const std::string_view magic(reinterpret_cast<const char*>(tile.data()), 4);
        if (const char* what = undrawnFormat(magic)) {
            skipped.push_back(inner + " is " + what);
        } else {
            auto part = readContent(tile, name + ": " + inner, baseDir, depth + 1);
            if (!part && part.error().code == ErrorCode::Unsupported) {
                std::string why = part.error().message;  // "<name>: <inner>: ..." without the file name
                if (why.rfind(name + ": ", 0) == 0) why.erase(0, name.size() + 2);
                skipped.push_back(std::move(why));
            } else {
                if (!part) return part.error();
                appendScene(scene, std::move(*part));
            }
        }
        at += length;
    }
    if (scene.primitives.empty() && !skipped.empty()) {
        std::string all;
        for (const std::string& s : skipped) all += (all.empty() ? "" : "; ") + s;
        return makeError(ErrorCode::Unsupported, name + ": tile content is a composite (cmpt) with nothing citylod draws: " + all +
                                                     "; citylod draws glTF, GLB and b3dm content");
    }
    for (const std::string& s : skipped) scene.warnings.push_back(name + ": " + s + ", not drawn (citylod draws glTF, GLB and b3dm)");
    scene.recomputeBounds();
    return scene;
}

Result<Scene> readContent(std::span<const std::uint8_t> bytes, const std::string& name,
                          const std::filesystem::path& baseDir, int cmptDepth) {
    if (bytes.size() >= 4) {
        const std::string_view magic(reinterpret_cast<const char*>(bytes.data()), 4);
        if (magic == "glTF") return readGltfSceneFromMemory(bytes, name, baseDir);
        if (magic == "b3dm") return readB3dm(bytes, name, baseDir);
        if (magic == "cmpt") return readCmpt(bytes, name, baseDir, cmptDepth);
        if (const char* what = undrawnFormat(magic))
            return makeError(ErrorCode::Unsupported,
                             name + ": tile content is " + what + "; citylod draws glTF, GLB, b3dm and cmpt content");
    }
    std::size_t i = 0;
    if (bytes.size() >= 3 && bytes[0] == 0xEF && bytes[1] == 0xBB && bytes[2] == 0xBF) i = 3;
    while (i < bytes.size() && std::isspace(bytes[i])) ++i;
    if (i < bytes.size() && bytes[i] == '{') return readGltfSceneFromMemory(bytes, name, baseDir);
    return makeError(ErrorCode::InvalidInput, name + ": not a glTF, GLB, b3dm or cmpt tile (unrecognised first bytes)");
}

} // namespace

Result<Scene> readTileContent(std::span<const std::uint8_t> bytes, const std::string& name,
                              const std::filesystem::path& baseDir) {
    return readContent(bytes, name, baseDir, 0);
}

} // namespace citylod
