#pragma once
// Tile drawing helpers for TilesetView (internal): the per-node GPU store and bounding-volume lines.
#include "citylod/core/Tileset.h"
#include "citylod/engine/Renderer.h"
#include "citylod/engine/TileStreamer.h"

#include <functional>
#include <limits>
#include <optional>
#include <vector>

namespace citylod {

// The TileUploader of a real renderer: one GpuModel per node. GL thread only.
class GpuTileStore final : public TileUploader {
public:
    GpuTileStore(Renderer& renderer, std::size_t nodeCount)
        : renderer_(&renderer), anisotropy_(renderer.maxAnisotropy()), models_(nodeCount),
          preparedBound_(nodeCount, std::numeric_limits<double>::infinity()) {}
    Result<std::size_t> upload(std::uint32_t node, Scene&& scene) override;
    // Worker side: Renderer::prepare (interleaved vertices, mip chains), so upload() only copies.
    std::unique_ptr<PreparedTile> prepare(std::uint32_t node, const Scene& scene) override;
    Result<std::size_t> uploadPrepared(std::uint32_t node, std::unique_ptr<PreparedTile> prepared) override;
    void release(std::uint32_t node) override { models_[node].reset(); }
    const GpuModel* model(std::uint32_t node) const { return models_[node] ? &*models_[node] : nullptr; }
    // Worker side, may be empty: the most screen pixels per metre node will be drawn at (infinity: no
    // bound), for prepare()'s texture trimming. Called from several workers at once.
    std::function<double(std::uint32_t node)> pixelDensityBound;
    // Nodes uploaded since the owner last cleared this (render thread).
    std::vector<std::uint32_t> uploadedNodes;
    // The bound the node's resident model was prepared for (infinity: nothing left out).
    double preparedBound(std::uint32_t node) const { return preparedBound_[node]; }

private:
    Renderer* renderer_;
    float anisotropy_ = 1.0f;  // read once on the GL thread; workers widen their bound by it
    std::vector<std::optional<GpuModel>> models_;
    std::vector<double> preparedBound_;
};

// Appends the 12 edges of a box (24 points, segment pairs).
void appendBoxLines(const OrientedBox& box, std::vector<glm::dvec3>& out);
// Appends three great circles (xy, xz, yz) of `segments` segments each.
void appendSphereLines(const Sphere& sphere, std::vector<glm::dvec3>& out, int segments = 32);

} // namespace citylod
