// citylod inspect: what a model holds, as a table or as JSON. glTF files and builtin scenes: primitives,
// triangles, materials, textures found and missing, bounds. City models (CityJSON, CityJSONSeq and every
// format readCityModel knows): object counts by type, LoDs, semantic classes, textures, CRS, bounds,
// triangles.

#include "Commands.h"
#include "SceneSource.h"

#include "citylod/preprocess/Readers.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

namespace citylod::cli {

namespace {
struct InspectOptions {
    std::string model;
    bool json = false;
    std::string lod = "highest";
    bool skipInvalid = false;
};

bool isSceneArgument(const std::string& argument) {
    if (argument.rfind("builtin:", 0) == 0) return true;
    std::string ext = std::filesystem::path(argument).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".glb" || ext == ".gltf";
}

Result<void> inspectCity(const InspectOptions& o) {
    ReadOptions options;
    options.lod = o.lod;
    options.skipInvalid = o.skipInvalid;
    auto read = readCityModel(o.model, options);
    if (!read) return read.error();
    const CityModel& m = *read;
    std::map<std::string, std::size_t> objects;  // every object read, by source type
    std::map<std::string, std::size_t> lodsChosen, lodsOffered;
    std::map<std::string, std::size_t> semanticSurfaces, semanticTriangles;
    std::size_t parts = 0;
    for (const auto& b : m.buildings) {
        ++objects[b.type.empty() ? "Building" : b.type];
        parts += b.partIds.size();
        ++lodsChosen[b.lod.empty() ? "(none)" : b.lod];
        for (const auto& l : b.lodsAvailable) ++lodsOffered[l];
        for (const auto& s : b.surfaces) {
            const std::string name(toString(s.semantic));
            ++semanticSurfaces[name];
            semanticTriangles[name] += s.triangles.size();
        }
    }
    std::map<std::string, std::size_t> volumes;
    static const char* kVolumeNames[] = {"BuildingPart", "Storey", "Room", "Wall", "Slab", "Installation", "Other"};
    for (const auto& b : m.buildings)
        for (const auto& v : b.volumes) ++volumes[kVolumeNames[std::size_t(v.kind)]];
    std::vector<std::string> missing;
    for (std::size_t t = 0; t < m.textures.size(); ++t)
        if (!m.textures.entry(int(t)).exists) missing.push_back(m.textures.entry(int(t)).name);
    const Box3 box = m.bounds();
    const std::string format = toString(detectCityFormat(o.model));

    if (o.json) {
        nlohmann::json j;
        j["file"] = o.model;
        j["format"] = format;
        j["buildings"] = m.buildings.size();
        j["buildingParts"] = parts;
        j["objects"] = objects;
        j["volumes"] = volumes;
        j["skippedObjects"] = m.skippedObjects;
        j["lods"] = {{"chosen", lodsChosen}, {"offered", lodsOffered}};
        j["semantics"] = {{"surfaces", semanticSurfaces}, {"triangles", semanticTriangles}};
        j["surfaces"] = m.surfaceCount();
        j["triangles"] = m.triangleCount();
        j["materials"] = m.materials.size();
        j["textures"] = {{"total", m.textures.size()}, {"found", m.textures.size() - missing.size()},
                         {"missing", missing}};
        j["crs"] = {{"text", m.crs}, {"epsg", m.epsg ? nlohmann::json(*m.epsg) : nlohmann::json()}};
        j["origin"] = {m.origin.x, m.origin.y, m.origin.z};
        if (!box.empty())
            j["bounds"] = {{"min", {box.min.x, box.min.y, box.min.z}}, {"max", {box.max.x, box.max.y, box.max.z}}};
        j["warnings"] = m.warnings;
        std::printf("%s\n", j.dump(2).c_str());
        return {};
    }
    auto row = [](const char* key, const std::string& value) { std::printf("%-22s %s\n", key, value.c_str()); };
    auto counts = [](const std::map<std::string, std::size_t>& map) {
        std::string out;
        for (const auto& [k, n] : map) out += (out.empty() ? "" : ", ") + k + " " + std::to_string(n);
        return out.empty() ? std::string("-") : out;
    };
    row("file", o.model);
    row("format", format);
    row("CRS", m.epsg ? "EPSG:" + std::to_string(*m.epsg) + " (" + m.crs + ")" : (m.crs.empty() ? "unknown" : m.crs));
    row("buildings", std::to_string(m.buildings.size()) + " (" + std::to_string(parts) + " parts merged)");
    row("objects by type", counts(objects));
    row("volumes", counts(volumes));
    std::map<std::string, std::size_t> skipped(m.skippedObjects.begin(), m.skippedObjects.end());
    row("skipped objects", counts(skipped));
    row("LoDs chosen", counts(lodsChosen));
    row("LoDs offered", counts(lodsOffered));
    row("semantic surfaces", counts(semanticSurfaces));
    row("surfaces", std::to_string(m.surfaceCount()));
    row("triangles", std::to_string(m.triangleCount()));
    row("materials", std::to_string(m.materials.size()));
    row("textures", std::to_string(m.textures.size() - missing.size()) + " found, " + std::to_string(missing.size()) +
                        " missing");
    for (std::size_t i = 0; i < missing.size() && i < 10; ++i) row("  missing", missing[i]);
    if (missing.size() > 10) row("  missing", "... " + std::to_string(missing.size() - 10) + " more (--json lists all)");
    char text[160];
    std::snprintf(text, sizeof text, "(%.3f, %.3f, %.3f)", m.origin.x, m.origin.y, m.origin.z);
    row("origin (source CRS)", text);
    if (!box.empty()) {
        std::snprintf(text, sizeof text, "(%.3f, %.3f, %.3f) .. (%.3f, %.3f, %.3f)", box.min.x, box.min.y, box.min.z,
                      box.max.x, box.max.y, box.max.z);
        row("bounds (local m)", text);
        const auto size = box.size();
        std::snprintf(text, sizeof text, "%.3f x %.3f x %.3f", size.x, size.y, size.z);
        row("size (m)", text);
    }
    row("warnings", std::to_string(m.warnings.size()) + (m.warnings.empty() ? "" : " (--json lists them)"));
    return {};
}

Result<void> run(const InspectOptions& o) {
    // A tileset (folder or tileset.json): per-level summary, in cmd_build.cpp.
    if (std::filesystem::is_directory(o.model) || o.model.ends_with("tileset.json")) return inspectTileset(o.model, o.json);
    if (!isSceneArgument(o.model)) return inspectCity(o);
    auto scene = loadSceneArgument(o.model);
    if (!scene) return scene.error();
    std::size_t vertices = 0, textured = 0, loadedTextures = 0;
    for (const auto& p : scene->primitives) {
        vertices += p.positions.size();
        if (p.material >= 0 && scene->materials[std::size_t(p.material)].texture >= 0) ++textured;
    }
    std::vector<std::string> missing;
    for (const auto& t : scene->textures) {
        if (t.image.empty()) missing.push_back(t.name);
        else ++loadedTextures;
    }
    const Box3& b = scene->bounds;
    if (o.json) {
        nlohmann::json j;
        j["file"] = o.model;
        j["primitives"] = scene->primitives.size();
        j["triangles"] = scene->triangleCount();
        j["vertices"] = vertices;
        j["materials"] = scene->materials.size();
        j["texturedPrimitives"] = textured;
        j["textures"] = {{"loaded", loadedTextures}, {"missing", missing}};
        if (!b.empty()) j["bounds"] = {{"min", {b.min.x, b.min.y, b.min.z}}, {"max", {b.max.x, b.max.y, b.max.z}}};
        j["warnings"] = scene->warnings;
        std::printf("%s\n", j.dump(2).c_str());
        return {};
    }
    std::printf("%-22s %s\n", "file", o.model.c_str());
    std::printf("%-22s %zu\n", "primitives", scene->primitives.size());
    std::printf("%-22s %zu\n", "triangles", scene->triangleCount());
    std::printf("%-22s %zu\n", "vertices", vertices);
    std::printf("%-22s %zu\n", "materials", scene->materials.size());
    std::printf("%-22s %zu\n", "textured primitives", textured);
    std::printf("%-22s %zu loaded, %zu missing\n", "textures", loadedTextures, missing.size());
    for (const auto& m : missing) std::printf("%-22s %s\n", "  missing", m.c_str());
    if (!b.empty()) {
        std::printf("%-22s (%.3f, %.3f, %.3f) .. (%.3f, %.3f, %.3f)\n", "bounds (m, z up)", b.min.x, b.min.y, b.min.z,
                    b.max.x, b.max.y, b.max.z);
        const auto s = b.size();
        std::printf("%-22s %.3f x %.3f x %.3f\n", "size (m)", s.x, s.y, s.z);
    }
    return {};
}
} // namespace

Command registerInspect(CLI::App& app) {
    auto o = std::make_shared<InspectOptions>();
    CLI::App* sub = app.add_subcommand(
        "inspect", "Summarise what a model holds: triangles, materials, textures, bounds; for city models also "
                   "object types, LoDs, semantics and CRS");
    sub->add_option("model", o->model,
                    std::string(kModelArgumentHelp) +
                        ", or a city model (CityJSON .json, CityJSONSeq .city.jsonl, CityGML .gml, OBJ, GeoJSON), "
                        "or a tileset (a `citylod build` folder or its tileset.json: nodes, triangles, bytes, error per level)")
        ->required();
    sub->add_flag("--json", o->json, "Print JSON instead of a table");
    sub->add_option("--lod", o->lod, "City models: LoD per building: highest, lowest or an exact one such as 2.2")
        ->capture_default_str();
    sub->add_flag("--skip-invalid", o->skipInvalid, "City models: drop invalid objects with a warning instead of failing");
    return [o] { return run(*o); };
}

} // namespace citylod::cli
