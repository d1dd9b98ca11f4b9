// Core's glTF reader -> plain primitives for the glTF city reader (see GltfCityInternal.h for why).
#include "io/GltfCityInternal.h"

#include "citylod/core/GltfSceneReader.h"

namespace citylod::io {

Result<GltfCityGeometry> loadGltfCityGeometry(const std::filesystem::path& path) {
    GltfReadOptions options;
    options.loadImages = false;  // the city reader keeps images encoded and decodes them on demand
    auto scene = readGltfScene(path, options);
    if (!scene) return scene.error();
    GltfCityGeometry out;
    for (const auto& w : scene->warnings)
        // Images are not decoded here, so core's "could not be loaded" notes say nothing about the file.
        if (w.find("could not be loaded") == std::string::npos) out.warnings.push_back(w);
    out.primitives.reserve(scene->primitives.size());
    for (auto& p : scene->primitives) {
        GltfCityPrimitive prim;
        prim.node = p.sourceNode;
        prim.mesh = p.sourceMesh;
        prim.material = p.material;
        prim.positions.reserve(p.positions.size());
        for (const auto& v : p.positions) prim.positions.push_back(p.origin + glm::dvec3(v));
        for (const auto& uv : p.uvs) prim.uvs.emplace_back(uv);
        prim.indices = std::move(p.indices);
        out.primitives.push_back(std::move(prim));
    }
    return out;
}

} // namespace citylod::io
