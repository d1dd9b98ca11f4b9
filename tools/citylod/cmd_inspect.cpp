// citylod inspect: what a model holds (primitives, triangles, materials, textures found and missing,
// bounds), as a table or as JSON.

#include "Commands.h"
#include "SceneSource.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>

namespace citylod::cli {

namespace {
struct InspectOptions {
    std::string model;
    bool json = false;
};

Result<void> run(const InspectOptions& o) {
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
    CLI::App* sub = app.add_subcommand("inspect", "Summarise what a model holds: triangles, materials, textures, bounds");
    sub->add_option("model", o->model, kModelArgumentHelp)->required();
    sub->add_flag("--json", o->json, "Print JSON instead of a table");
    return [o] { return run(*o); };
}

} // namespace citylod::cli
