// Worker-side decoding of tile content: file -> glTF -> Scene in the world frame.
#include "citylod/core/FileIo.h"
#include "citylod/core/TileContent.h"
#include "citylod/engine/TileStreamer.h"

#include <spdlog/spdlog.h>

#include <atomic>
#include <memory>

namespace citylod {

void transformScene(Scene& scene, const glm::dmat4& transform) {
    const glm::dmat3 linear(transform);
    const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(linear));
    const bool flips = glm::determinant(linear) < 0.0;
    for (MeshPrimitive& p : scene.primitives) {
        p.origin = glm::dvec3(transform * glm::dvec4(p.origin, 1.0));
        for (glm::vec3& v : p.positions) v = glm::vec3(linear * glm::dvec3(v));
        for (glm::vec3& n : p.normals) {
            const glm::dvec3 t = normalMatrix * glm::dvec3(n);
            const double len = glm::length(t);
            n = len > 0.0 ? glm::vec3(t / len) : n;
        }
        if (flips)
            for (std::size_t i = 0; i + 2 < p.indices.size(); i += 3) std::swap(p.indices[i + 1], p.indices[i + 2]);
    }
    scene.recomputeBounds();
}

TileDecoder makeFileTileDecoder(const TileTree& tree) {
    auto warned = std::make_shared<std::atomic<int>>(0);  // decoders run on several worker threads
    return [&tree, warned](std::uint32_t node) -> Result<Scene> {
        if (node >= tree.nodes.size())
            return makeError(ErrorCode::Internal, "tile " + std::to_string(node) + ": no such node");
        const std::filesystem::path path = tree.contentPath(node);
        auto bytes = readFileBytes(path);
        if (!bytes) return bytes.error();
        // glTF, GLB, b3dm or cmpt by the first bytes; other formats fail this tile only, with their name.
        auto scene = readTileContent(*bytes, path.string() + " (tile " + std::to_string(node) + ")", path.parent_path());
        if (!scene) return scene.error();
        // Parts not drawn (a cmpt's inner i3dm, an undecodable texture): said when the tile loads, never
        // per frame, and only the first 20 of a run, so a large foreign tileset cannot flood the log.
        for (const std::string& w : scene->warnings) {
            const int n = (*warned)++;
            if (n < 20) spdlog::warn("tile {}: {}", node, w);
            if (n == 20) spdlog::warn("further tile content warnings are not shown");
        }
        transformScene(*scene, tree.nodes[node].worldTransform);
        return scene;
    };
}

} // namespace citylod
