// Tile drawing helpers: the GPU store behind TileStreamer, the level palette and bounding-volume lines.
#include "TileRenderer.h"

#include "citylod/engine/TilesetView.h"

#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace citylod {

Result<std::size_t> GpuTileStore::upload(std::uint32_t node, Scene&& scene) {
    if (node >= models_.size())
        return makeError(ErrorCode::Internal, "tile store: node " + std::to_string(node) + " out of range");
    models_[node] = renderer_->upload(scene);
    preparedBound_[node] = std::numeric_limits<double>::infinity();
    uploadedNodes.push_back(node);
    return models_[node]->gpuBytes();
}

namespace {
struct PreparedGpuTile final : PreparedTile {
    PreparedModel model;
    double bound = std::numeric_limits<double>::infinity();
};
} // namespace

std::unique_ptr<PreparedTile> GpuTileStore::prepare(std::uint32_t node, const Scene& scene) {
    auto tile = std::make_unique<PreparedGpuTile>();
    if (pixelDensityBound) tile->bound = pixelDensityBound(node) * double(std::max(anisotropy_, 1.0f));
    tile->model = Renderer::prepare(scene, tile->bound);
    return tile;
}

Result<std::size_t> GpuTileStore::uploadPrepared(std::uint32_t node, std::unique_ptr<PreparedTile> prepared) {
    auto* tile = dynamic_cast<PreparedGpuTile*>(prepared.get());
    if (node >= models_.size() || !tile)
        return makeError(ErrorCode::Internal, "tile store: node " + std::to_string(node) + " has no prepared model");
    models_[node] = renderer_->upload(std::move(tile->model));
    preparedBound_[node] = tile->bound;
    uploadedNodes.push_back(node);
    return models_[node]->gpuBytes();
}

glm::vec3 levelColor(int level) {
    static constexpr std::array<glm::vec3, kLevelPaletteSize> palette{{
        {0.90f, 0.06f, 0.06f},  // 0 red
        {0.06f, 0.80f, 0.06f},  // 1 green
        {0.06f, 0.16f, 0.95f},  // 2 blue
        {0.90f, 0.85f, 0.05f},  // 3 yellow
        {0.85f, 0.06f, 0.85f},  // 4 magenta
        {0.05f, 0.85f, 0.85f},  // 5 cyan
        {0.95f, 0.40f, 0.03f},  // 6 orange
        {0.45f, 0.10f, 0.90f},  // 7 violet
    }};
    const int i = ((level % kLevelPaletteSize) + kLevelPaletteSize) % kLevelPaletteSize;
    return palette[static_cast<std::size_t>(i)];
}

void appendBoxLines(const OrientedBox& box, std::vector<glm::dvec3>& out) {
    const auto corner = [&](int i) {
        const double sx = (i & 1) ? 1.0 : -1.0, sy = (i & 2) ? 1.0 : -1.0, sz = (i & 4) ? 1.0 : -1.0;
        return box.center + box.halfAxes[0] * sx + box.halfAxes[1] * sy + box.halfAxes[2] * sz;
    };
    // Corners differing in one bit share an edge.
    for (int i = 0; i < 8; ++i)
        for (int bit = 1; bit < 8; bit <<= 1)
            if (!(i & bit)) {
                out.push_back(corner(i));
                out.push_back(corner(i | bit));
            }
}

void appendSphereLines(const Sphere& sphere, std::vector<glm::dvec3>& out, int segments) {
    const glm::dvec3 axes[3][2] = {{{1, 0, 0}, {0, 1, 0}}, {{1, 0, 0}, {0, 0, 1}}, {{0, 1, 0}, {0, 0, 1}}};
    for (const auto& a : axes)
        for (int k = 0; k < segments; ++k) {
            const double t0 = glm::two_pi<double>() * k / segments, t1 = glm::two_pi<double>() * (k + 1) / segments;
            out.push_back(sphere.center + sphere.radius * (std::cos(t0) * a[0] + std::sin(t0) * a[1]));
            out.push_back(sphere.center + sphere.radius * (std::cos(t1) * a[0] + std::sin(t1) * a[1]));
        }
}

} // namespace citylod
