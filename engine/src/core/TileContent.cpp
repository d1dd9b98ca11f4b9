// readTileContent: glTF, GLB and b3dm tile content. The b3dm layout follows the 3D Tiles 1.0
// specification, "Batched 3D Model" (header, feature table, batch table, binary glTF).
#include "citylod/core/TileContent.h"

#include "citylod/core/GltfSceneReader.h"

#include <nlohmann/json.hpp>

#include <cctype>
#include <cmath>
#include <cstring>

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

} // namespace

Result<Scene> readTileContent(std::span<const std::uint8_t> bytes, const std::string& name,
                              const std::filesystem::path& baseDir) {
    if (bytes.size() >= 4) {
        const std::string magic(reinterpret_cast<const char*>(bytes.data()), 4);
        if (magic == "glTF") return readGltfSceneFromMemory(bytes, name, baseDir);
        if (magic == "b3dm") return readB3dm(bytes, name, baseDir);
        struct Known {
            const char* magic;
            const char* what;
        };
        for (const Known& k : {Known{"i3dm", "an instanced 3D model (i3dm)"}, Known{"pnts", "a point cloud (pnts)"},
                               Known{"cmpt", "a composite (cmpt)"}, Known{"vctr", "a vector tile (vctr)"},
                               Known{"geom", "a geometry tile (geom)"}})
            if (magic == k.magic)
                return makeError(ErrorCode::Unsupported,
                                 name + ": tile content is " + k.what + "; citylod draws glTF, GLB and b3dm content");
    }
    std::size_t i = 0;
    if (bytes.size() >= 3 && bytes[0] == 0xEF && bytes[1] == 0xBB && bytes[2] == 0xBF) i = 3;
    while (i < bytes.size() && std::isspace(bytes[i])) ++i;
    if (i < bytes.size() && bytes[i] == '{') return readGltfSceneFromMemory(bytes, name, baseDir);
    return makeError(ErrorCode::InvalidInput, name + ": not a glTF, GLB or b3dm tile (unrecognised first bytes)");
}

} // namespace citylod
