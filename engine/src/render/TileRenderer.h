#pragma once
// Tile drawing helpers for TilesetView (internal): the per-node GPU store and bounding-volume lines.
#include "citylod/core/Tileset.h"
#include "citylod/engine/Renderer.h"
#include "citylod/engine/TileStreamer.h"

#include <optional>
#include <vector>

namespace citylod {

// The TileUploader of a real renderer: one GpuModel per node. GL thread only.
class GpuTileStore final : public TileUploader {
public:
    GpuTileStore(Renderer& renderer, std::size_t nodeCount) : renderer_(&renderer), models_(nodeCount) {}
    Result<std::size_t> upload(std::uint32_t node, Scene&& scene) override;
    // Worker side: Renderer::prepare (interleaved vertices, mip chains), so upload() only copies.
    std::unique_ptr<PreparedTile> prepare(std::uint32_t node, const Scene& scene) override;
    Result<std::size_t> uploadPrepared(std::uint32_t node, std::unique_ptr<PreparedTile> prepared) override;
    void release(std::uint32_t node) override { models_[node].reset(); }
    const GpuModel* model(std::uint32_t node) const { return models_[node] ? &*models_[node] : nullptr; }

private:
    Renderer* renderer_;
    std::vector<std::optional<GpuModel>> models_;
};

// Appends the 12 edges of a box (24 points, segment pairs).
void appendBoxLines(const OrientedBox& box, std::vector<glm::dvec3>& out);
// Appends three great circles (xy, xz, yz) of `segments` segments each.
void appendSphereLines(const Sphere& sphere, std::vector<glm::dvec3>& out, int segments = 32);

} // namespace citylod
