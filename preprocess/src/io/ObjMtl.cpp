// MTL material libraries for the OBJ reader, and texture path resolution shared by the readers.
#include "io/ObjMtl.h"

#include "citylod/preprocess/FormatReaders.h"
#include "io/RoadsCommon.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

namespace citylod {

TextureEntry resolveTexturePath(const std::filesystem::path& inputFile, const std::string& reference,
                                std::string& warning) {
    namespace fs = std::filesystem;
    TextureEntry entry;
    entry.name = reference;
    std::string ref = reference;
    std::replace(ref.begin(), ref.end(), '\\', '/');  // Windows exporters write backslashes
    const bool url = ref.find("://") != std::string::npos || ref.starts_with("data:") || ref.starts_with("file:") ||
                     ref.starts_with("http:") || ref.starts_with("https:");
    const bool absolute = ref.starts_with("/") || (ref.size() >= 2 && std::isalpha(static_cast<unsigned char>(ref[0])) &&
                                                   ref[1] == ':');
    if (ref.empty() || url || absolute) {
        warning = "texture \"" + reference + "\" refused (" +
                  (ref.empty() ? std::string("empty path") : url ? std::string("URLs are never fetched")
                                                                 : std::string("absolute paths are not followed")) +
                  "); drawn flat";
        return entry;
    }
    const fs::path relative = fs::path(ref).lexically_normal();
    if (!relative.empty() && *relative.begin() == "..") {
        warning = "texture \"" + reference + "\" refused (it escapes the input folder); drawn flat";
        return entry;
    }
    entry.path = fs::absolute(inputFile.parent_path() / relative).lexically_normal();
    std::error_code ec;
    entry.exists = fs::is_regular_file(entry.path, ec);
    if (!entry.exists) warning = "texture \"" + reference + "\" not found (" + entry.path.string() + "); drawn flat";
    return entry;
}

namespace io {

Result<void> readMtl(const std::filesystem::path& mtlPath, const std::string& displayName, CityModel& model,
                     std::map<std::string, ObjMaterial>& materials, std::map<std::string, int>& textureByPath) {
    auto text = readWholeFile(mtlPath);
    if (!text) return text.error();
    std::istringstream lines(*text);
    std::string line;
    std::size_t lineNumber = 0;
    ObjMaterial* current = nullptr;
    auto fail = [&](const std::string& reason) {
        return makeError(ErrorCode::InvalidInput, displayName + ": line " + std::to_string(lineNumber) + ": " + reason);
    };
    while (std::getline(lines, line)) {
        ++lineNumber;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream in(line);
        std::string keyword;
        if (!(in >> keyword) || keyword[0] == '#') continue;
        if (keyword == "newmtl") {
            std::string name;
            std::getline(in >> std::ws, name);
            if (name.empty()) return fail("newmtl without a name");
            Material m;
            m.name = name;
            current = &materials[name];
            current->material = int(model.materials.size());
            model.materials.push_back(m);
            continue;
        }
        if (!current) continue;  // statements before the first newmtl have no material to apply to
        Material& m = model.materials[std::size_t(current->material)];
        if (keyword == "Kd") {
            double r = 0, g = 0, b = 0;
            if (!(in >> r >> g >> b) || !std::isfinite(r) || !std::isfinite(g) || !std::isfinite(b))
                return fail("Kd needs 3 finite numbers");
            m.diffuse = glm::clamp(glm::vec3(float(r), float(g), float(b)), 0.0f, 1.0f);
        } else if (keyword == "d" || keyword == "Tr") {
            double v = 0;
            if (!(in >> v) || !std::isfinite(v)) return fail(keyword + " needs a number");
            const double transparency = keyword == "d" ? 1.0 - v : v;
            m.transparency = float(std::clamp(transparency, 0.0, 1.0));
        } else if (keyword == "map_Kd") {
            // Options ("-s 1 1 1", "-bm 0.5", ...) come first; the file name is the last token.
            std::vector<std::string> tokens;
            for (std::string t; in >> t;) tokens.push_back(t);
            if (tokens.empty()) return fail("map_Kd without a file name");
            const std::string& file = tokens.back();
            auto it = textureByPath.find(file);
            if (it == textureByPath.end()) {
                std::string warning;
                TextureEntry entry = resolveTexturePath(mtlPath, file, warning);
                if (!warning.empty()) model.warnings.push_back(displayName + ": line " + std::to_string(lineNumber) + ": " + warning);
                it = textureByPath.emplace(file, model.textures.add(std::move(entry))).first;
            }
            current->texture = it->second;
        }
    }
    return {};
}

} // namespace io
} // namespace citylod
