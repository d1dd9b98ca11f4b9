// Wavefront OBJ + MTL: objects or groups become buildings, polygons become surfaces.
#include "citylod/preprocess/FormatReaders.h"

#include "citylod/preprocess/Triangulate.h"
#include "io/ObjMtl.h"
#include "io/RoadsCommon.h"

#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <string_view>

namespace citylod {
namespace {

std::vector<std::string_view> splitTokens(std::string_view line) {
    std::vector<std::string_view> tokens;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        std::size_t end = i;
        while (end < line.size() && line[end] != ' ' && line[end] != '\t') ++end;
        if (end > i) tokens.push_back(line.substr(i, end - i));
        i = end;
    }
    return tokens;
}

bool parseDouble(std::string_view token, double& value) {
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    return ec == std::errc() && ptr == token.data() + token.size() && std::isfinite(value);
}

// OBJ index (1-based, negative counts back from the end) to a 0-based index; -1 when out of range.
long resolveIndex(std::string_view token, std::size_t count) {
    long value = 0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || ptr != token.data() + token.size() || value == 0) return -1;
    const long index = value > 0 ? value - 1 : long(count) + value;
    return index >= 0 && std::size_t(index) < count ? index : -1;
}

} // namespace

Result<CityModel> readObj(const std::filesystem::path& path, const FormatReadOptions& options) {
    auto text = io::readWholeFile(path);
    if (!text) return text.error();
    const std::string name = path.filename().string();
    const std::string_view all = *text;

    ObjBuildingUnit unit = options.objUnit;
    if (unit == ObjBuildingUnit::Auto) {
        // Objects when the file names any, else groups: decided before reading so ids are stable.
        const bool hasObjects = all.starts_with("o ") || all.find("\no ") != std::string_view::npos;
        const bool hasGroups = all.starts_with("g ") || all.find("\ng ") != std::string_view::npos;
        unit = hasObjects ? ObjBuildingUnit::Object : hasGroups ? ObjBuildingUnit::Group : ObjBuildingUnit::Object;
    }

    CityModel model;
    std::vector<glm::dvec3> positions;
    std::vector<glm::dvec2> texcoords;
    std::map<std::string, io::ObjMaterial> materials;
    std::map<std::string, int> textureByPath;
    std::map<std::string, std::size_t> buildingByName;
    std::set<std::string> unknownMaterials;
    io::ObjMaterial current;
    // Faces before the first `o` / `g` (or in a file without them) belong to a building named after the file.
    std::string currentBuilding = path.stem().string();

    std::size_t lineNumber = 0;
    std::size_t start = 0;
    auto fail = [&](const std::string& reason) {
        return makeError(ErrorCode::InvalidInput, name + ": line " + std::to_string(lineNumber) + ": " + reason);
    };
    while (start < all.size()) {
        std::size_t end = all.find('\n', start);
        if (end == std::string_view::npos) end = all.size();
        std::string_view line = all.substr(start, end - start);
        start = end + 1;
        ++lineNumber;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
        const auto tokens = splitTokens(line);
        if (tokens.empty()) continue;
        const std::string_view keyword = tokens[0];
        if (keyword == "v") {
            double x = 0, y = 0, z = 0;
            if (tokens.size() < 4 || !parseDouble(tokens[1], x) || !parseDouble(tokens[2], y) || !parseDouble(tokens[3], z))
                return fail("v needs 3 finite numbers");
            positions.push_back(options.objYUp ? glm::dvec3(x, -z, y) : glm::dvec3(x, y, z));
        } else if (keyword == "vt") {
            double u = 0, v = 0;
            if (tokens.size() < 2 || !parseDouble(tokens[1], u) || (tokens.size() >= 3 && !parseDouble(tokens[2], v)))
                return fail("vt needs 1 or 2 finite numbers");
            texcoords.emplace_back(u, v);
        } else if ((keyword == "o" && unit == ObjBuildingUnit::Object) || (keyword == "g" && unit == ObjBuildingUnit::Group)) {
            currentBuilding = tokens.size() >= 2 ? std::string(tokens[1]) : path.stem().string();
        } else if (keyword == "usemtl") {
            const std::string material = tokens.size() >= 2 ? std::string(line.substr(line.find(tokens[1]))) : "";
            auto it = materials.find(material);
            if (it == materials.end()) {
                if (unknownMaterials.insert(material).second)
                    model.warnings.push_back(name + ": line " + std::to_string(lineNumber) + ": material \"" + material +
                                             "\" is in no loaded MTL library; default colour used");
                current = io::ObjMaterial{};
            } else {
                current = it->second;
            }
        } else if (keyword == "mtllib") {
            for (std::size_t t = 1; t < tokens.size(); ++t) {
                std::string warning;
                const TextureEntry lib = resolveTexturePath(path, std::string(tokens[t]), warning);
                if (!lib.exists) {
                    model.warnings.push_back(name + ": line " + std::to_string(lineNumber) + ": material library \"" +
                                             std::string(tokens[t]) + "\" " +
                                             (lib.path.empty() ? "refused" : "not found") + "; default colours used");
                    continue;
                }
                auto read = io::readMtl(lib.path, lib.path.filename().string(), model, materials, textureByPath);
                if (!read) return read.error();
            }
        } else if (keyword == "f") {
            if (tokens.size() < 4) return fail("a face needs at least 3 vertices, got " + std::to_string(tokens.size() - 1));
            Surface surface;
            surface.material = current.material;
            std::vector<glm::dvec3> ring;
            std::vector<glm::dvec2> uvs;
            bool allUvs = current.texture >= 0;
            for (std::size_t t = 1; t < tokens.size(); ++t) {
                const std::string_view corner = tokens[t];
                const auto slash = corner.find('/');
                const long v = resolveIndex(corner.substr(0, slash), positions.size());
                if (v < 0)
                    return fail("vertex index \"" + std::string(corner.substr(0, slash)) + "\" out of range (" +
                                std::to_string(positions.size()) + " vertices so far)");
                ring.push_back(positions[std::size_t(v)]);
                const std::string_view rest = slash == std::string_view::npos ? std::string_view() : corner.substr(slash + 1);
                const std::string_view vtToken = rest.substr(0, rest.find('/'));
                if (!vtToken.empty()) {
                    const long vt = resolveIndex(vtToken, texcoords.size());
                    if (vt < 0)
                        return fail("texture coordinate index \"" + std::string(vtToken) + "\" out of range (" +
                                    std::to_string(texcoords.size()) + " so far)");
                    uvs.push_back(texcoords[std::size_t(vt)]);
                } else {
                    allUvs = false;
                }
            }
            // Repeated consecutive corners (and a closing corner) carry no area; drop them with their UVs.
            std::vector<glm::dvec3> cleanRing;
            std::vector<glm::dvec2> cleanUvs;
            for (std::size_t i = 0; i < ring.size(); ++i) {
                if (!cleanRing.empty() && (ring[i] == cleanRing.back() || (i + 1 == ring.size() && ring[i] == cleanRing.front())))
                    continue;
                cleanRing.push_back(ring[i]);
                if (allUvs) cleanUvs.push_back(uvs[i]);
            }
            if (cleanRing.size() < 3) {
                if (!options.skipInvalid) return fail("face has fewer than 3 distinct vertices");
                model.warnings.push_back(name + ": line " + std::to_string(lineNumber) +
                                         ": face has fewer than 3 distinct vertices; skipped");
                continue;
            }
            surface.rings.push_back(std::move(cleanRing));
            if (allUvs) {
                surface.texture = current.texture;
                surface.uvs.push_back(std::move(cleanUvs));
            }
            auto [it, fresh] = buildingByName.emplace(currentBuilding, model.buildings.size());
            if (fresh) {
                Building b;
                b.id = currentBuilding;
                b.type = unit == ObjBuildingUnit::Group ? "OBJ group" : "OBJ object";
                model.buildings.push_back(std::move(b));
            }
            model.buildings[it->second].surfaces.push_back(std::move(surface));
        }
        // s, l, p, vn, vp, cstype...: not needed for buildings (normals are recomputed from geometry).
    }
    moveToLocalOrigin(model);
    triangulateModel(model);
    return model;
}

} // namespace citylod
