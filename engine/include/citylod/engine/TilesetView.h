#pragma once
// TilesetView: one streamed, LoD-selected tileset drawn per frame. It ties the pieces together much as
// cesium-native's Tileset::updateView does:
//   1. LodSelector::select       - GPU-free: draw set + prioritised load requests from the residency
//   2. TileStreamer::request     - the queue is replaced (stale requests cancelled), LRU eviction that
//                                  spares the draw set
//   3. Renderer                  - one GpuModel per drawn node, camera-relative, plus debug views
//      With occlusion culling (TilesetViewOptions::occlusionCulling, on by default) the draw set goes out
//      in two passes, front to back within each (two-pass occlusion culling, as GPU-driven renderers do):
//        a. what had visible pixels last frame is drawn: per tile, the leaves of its occludee tree
//           (OccludeeTree.h: column boxes whose triangles are one index run each) seen last frame;
//        b. the depth buffer is read back into an OcclusionBuffer (max-depth pyramid, CPU);
//        c. every node of the draw set is tested against it (its bounding volume, then its occludee tree
//           top-down) and the leaves that may be visible and were not drawn in (a) are drawn now, merged
//           into runs (glMultiDrawElements); every leaf's "visible" mark for the next frame is set from
//           the same test.
//      A leaf is only left out when this frame's own depth hides it (or it lies outside the viewport), so
//      culling never opens a hole, and last frame's answer only decides the order. Multisampled
//      framebuffers are not read: no culling.
//      The read-back is a sync point, so when a frame's test hides under a tenth of the draw set's
//      triangles the next 15 frames are drawn in one pass without it, then the view is probed again.
//      With TilesetViewOptions::crossFadeFrames > 0 (off by default), a switch between a node and its
//      relatives is dissolved over that many frames (CrossFade.h): the nodes that left are drawn after
//      the draw set with the complementary screen door, and kept resident (passed to the streamer as
//      drawn) until their fade ends.
//   4. TileStreamer::beginFrame  - finished decodes are uploaded within the time budget (render thread),
//      after the frame's draws went to the rasterizer, so on llvmpipe the copies overlap its raster
//      threads; they are drawn from the next frame on. settled() still describes the selection drawn.
// Texture levels by screen need (TextureLevels.h): a replace-refined inner node is never drawn larger
// than the threshold allows (maxPixelsPerMetre in LodSelector.h), so workers prepare it without the
// atlas levels it cannot show. When the bound grows (a larger threshold, a taller viewport, a narrower
// field of view, another metric), resident tiles trimmed for less are refreshed in place
// (TileStreamer::refresh): drawn as they were until the fuller copy arrives. CITYLOD_TEXTURE_TRIM=0 (or
// TilesetViewOptions::trimTextures = false) keeps every level, to compare the two.
// The same object serves the viewer (citylod view) and headless rendering (citylod render), so both show
// the same cut for the same camera and residency. All calls are for the GL thread; the view must be
// destroyed there too (it frees GPU resources), and before the Renderer it was opened with.
//
// Frames: tile content is glTF (y-up) inside a z-up tileset; readGltfScene turns y-up into z-up and the
// decoder then applies the tile's worldTransform (root transform and node transforms, composed in double
// by the tileset reader). Nothing else rotates content.

#include "citylod/core/Result.h"
#include "citylod/core/Tileset.h"
#include "citylod/engine/CameraPath.h"
#include "citylod/engine/CrossFade.h"
#include "citylod/engine/FrameBudget.h"
#include "citylod/engine/LodSelector.h"
#include "citylod/engine/OcclusionBuffer.h"
#include "citylod/engine/Renderer.h"
#include "citylod/engine/TileStreamer.h"

#include <array>
#include <chrono>
#include <filesystem>
#include <memory>

namespace citylod {

enum class DebugView : std::uint8_t {
    None,
    Level,      // albedo mixed with a fixed colour per level (levelColor), shading kept
    Bounds,     // bounding boxes (or spheres) of the drawn nodes as lines, coloured by level
    Wireframe,  // triangle edges
};

// Fixed palette: level 0 red, 1 green, 2 blue, 3 yellow, 4 magenta, 5 cyan, 6 orange, 7 violet, then
// repeating. Linear RGB; saturated so a level stays recognisable under lighting.
glm::vec3 levelColor(int level);
constexpr int kLevelPaletteSize = 8;

struct TilesetViewOptions {
    LodOptions lod;
    StreamerOptions stream;
    DebugView debug = DebugView::None;
    float levelTintStrength = 0.7f;  // share of the albedo the level colour replaces (DebugView::Level)
    bool occlusionCulling = true;    // two-pass depth occlusion culling (see the top of this file)
    bool trimTextures = true;        // texture levels by screen need (see the top of this file)
    // Dithered cross-fade of LoD switches over this many frames (CrossFade.h); 0: switches pop (default).
    std::uint32_t crossFadeFrames = 0;
    // Frame budget (FrameBudget.h; budgetMs 0, the default, is off): the selector's threshold is lod's
    // times the governor's factor, fed the wall time between the starts of successive frame() calls.
    // Texture trimming keeps reading lod's own threshold, so a raised one never re-prepares resident
    // tiles; nodes drawn larger than lod allows then sample their finest kept level.
    FrameBudgetOptions frameBudget;
};

constexpr int kStatLevels = 16;  // nodesPerLevel entries; deeper levels count in the last one

struct TilesetFrameStats {
    FrameStats render;          // draw-call CPU time, GPU time (timer query, a few frames late), triangles, draws
    double frameCpuMs = 0.0;    // the whole frame(): uploads, selection, requests and draw calls
    double selectMs = 0.0;
    double uploadMs = 0.0;
    std::uint32_t drawnNodes = 0;
    std::array<std::uint32_t, kStatLevels> nodesPerLevel{};
    std::size_t residentBytes = 0;
    std::uint32_t residentTiles = 0;
    std::uint32_t loadsInFlight = 0;  // decoding or waiting for upload
    std::uint32_t queued = 0;
    std::uint32_t refreshing = 0;     // resident tiles re-prepared for a larger texture bound
    std::uint32_t loadCandidates = 0; // nodes the selector still wanted loaded this frame
    std::uint64_t failedTiles = 0;
    bool settled = false;             // see TilesetView::settled
    std::uint32_t occludedNodes = 0;      // of the draw set: hidden behind this frame's depth, not drawn
    std::uint64_t occludedTriangles = 0;  // of the draw set, not drawn: hidden nodes and hidden leaves of drawn ones
    double occlusionMs = 0.0;             // depth read-back (waiting for the GPU to finish pass a) and pyramid
    double occlusionTestMs = 0.0;         // box tests of the draw set
    std::uint32_t fadingIn = 0;           // drawn nodes still fading in (crossFadeFrames > 0)
    std::uint32_t fadingOut = 0;          // nodes that left the draw set, drawn fading out
    double thresholdScale = 1.0;          // the frame budget's factor on the threshold this frame (1: as set)
};

class TilesetView {
public:
    // tilesetOrDir: a tileset.json, or a folder holding one. The renderer must outlive the view.
    static Result<std::unique_ptr<TilesetView>> open(const std::filesystem::path& tilesetOrDir, Renderer& renderer,
                                                     const TilesetViewOptions& options = {});
    // Same, for a tree already read (readTilesetArgument), e.g. to report a bad file before any GL setup.
    static Result<std::unique_ptr<TilesetView>> open(TileTree tree, Renderer& renderer, const TilesetViewOptions& options = {});
    ~TilesetView();
    TilesetView(const TilesetView&) = delete;
    TilesetView& operator=(const TilesetView&) = delete;

    // Draws one frame (beginFrame .. endFrame of the renderer) and returns its statistics.
    const TilesetFrameStats& frame(unsigned framebuffer, Extent extent, const Camera& camera, const RenderSettings& settings);

    // True when the last frame's selection was complete: the selector asked for no loads and nothing is
    // queued, decoding or waiting for upload. Another frame with the same camera draws the same nodes.
    bool settled() const { return stats_.settled; }

    void setOptions(const TilesetViewOptions& options);
    const TilesetViewOptions& options() const { return options_; }
    const TileTree& tree() const { return tree_; }
    const LodTree& lodTree() const { return lod_; }
    const LodSelection& selection() const { return selection_; }
    const TileStreamer& streamer() const { return *streamer_; }
    const TilesetFrameStats& stats() const { return stats_; }
    // World-frame axis-aligned bounds of the root's bounding volume.
    Box3 bounds() const;

private:
    TilesetView() = default;
    struct Store;
    void drawSelection(TilesetFrameStats& st);  // drawOrder_, with occlusion culling
    void drawNode(std::uint32_t node);
    DrawOptions drawOptions(std::uint32_t node) const;  // debug tint and cross-fade coverage
    bool nodeMayBeVisible(std::uint32_t node) const;  // against occlusion_
    // Occlusion culling leaf by leaf of a tile's occludee tree (OccludeeTree.h):
    bool leafSeenLastFrame(std::uint32_t node, std::uint32_t leaf) const;
    std::uint64_t drawLeaves(std::uint32_t node, std::span<const std::uint32_t> leaves);  // triangles drawn
    // The leaves seen last frame (seen = true) or the others; the whole tile where it has no draw runs.
    std::uint64_t drawSeenLastFrame(std::uint32_t node, bool seen);
    // Texture levels by screen need: publishes the bound the workers trim for and refreshes resident
    // tiles trimmed for a smaller one (all of them when it grew, else those uploaded this frame).
    void updateTextureBound(const ViewState& view);
    void refreshUndertrimmed(std::span<const std::uint32_t> nodes);

    TilesetViewOptions options_;
    Renderer* renderer_ = nullptr;
    TileTree tree_;
    LodTree lod_;
    std::unique_ptr<LodSelector> selector_;
    std::unique_ptr<Store> store_;           // GpuModel per node (the TileUploader)
    std::unique_ptr<TileStreamer> streamer_; // after store_: destroyed first, so workers stop before models go
    LodSelection selection_;
    TilesetFrameStats stats_;
    std::vector<glm::dvec3> lineScratch_;
    std::vector<std::pair<double, std::uint32_t>> drawOrder_;  // (nearest sphere distance, node), reused
    std::vector<const GpuModel*> drawnModels_;  // section caps input, reused
    OcclusionBuffer occlusion_;
    std::vector<float> depthScratch_;
    std::vector<std::uint32_t> visibleFrame_;  // per node: the last frame in which it had visible pixels
    std::vector<std::uint32_t> allLeavesFrame_;  // per node: the last frame all its leaves were marked visible
    std::vector<std::vector<std::uint32_t>> leafFrame_;  // per node, per tree node: a leaf's last visible frame
    std::vector<std::uint32_t> leafScratch_, newLeaves_;
    std::vector<std::uint32_t> refreshScratch_, staleScratch_;
    std::vector<std::vector<IndexRun>> runScratch_;  // per primitive, for Renderer::drawRuns
    std::uint32_t frameNumber_ = 0;
    CrossFade crossFade_;
    FrameBudgetGovernor frameBudget_;
    LodOptions selectorOptions_;  // what frame() hands the selector, reused
    std::chrono::steady_clock::time_point lastFrameStart_{};  // default: no frame yet
    std::vector<std::uint32_t> keepResident_;  // draw set and fading-out nodes, for the streamer
    // One-pass frames after a probe that hid < 10 %: 15, doubled after each further such probe up to 120
    // (an open view far above the roofs, where every probe only costs its read-back), back to 15 once a
    // probe hides enough.
    static constexpr int kOcclusionRestFrames = 15, kOcclusionMaxRestFrames = 120;
    int occlusionRestFrames_ = 0;
    int occlusionRestLength_ = kOcclusionRestFrames;
    bool capErrorLogged_ = false;
    bool trimDisabledByEnv_ = false;  // CITYLOD_TEXTURE_TRIM=0 (read once, in open)
};

// Reads the tileset (a tileset.json or a folder with one).
Result<TileTree> readTilesetArgument(const std::filesystem::path& tilesetOrDir);
// Levels for colouring and statistics: citylod extras when the tree has them, else height above the
// leaves (leaves 0, a parent one more than its tallest child), so foreign tilesets colour sensibly.
void assignLevels(const TileTree& tree, LodTree& lod);
// World-frame axis-aligned box of one node's bounding volume (box corners, else the sphere's box).
Box3 nodeWorldBox(const LodNode& node);

// The default fly-through over a tileset (citylod path): a street-level pass along the district's long
// axis, low but always `clearance` metres above every leaf bounding box within `lookahead` of the eye,
// then a rising bird's-eye orbit around the centre. Keyframes every `keyframeSpacing` seconds.
struct FlyThroughOptions {
    double streetSpeed = 12.0;      // metres per second
    double clearance = 6.0;         // metres above the highest nearby leaf box
    double orbitSeconds = 24.0;
    double keyframeSpacing = 2.0;
    double fovyDegrees = 60.0;
};
Result<CameraPath> makeDefaultFlyThrough(const LodTree& lod, const FlyThroughOptions& options = {});
// Highest top (z) of the leaf boxes whose footprint comes within `radius` of (x, y); the ground (lowest
// leaf box bottom) when none does.
double heightAbove(const LodTree& lod, const glm::dvec2& xy, double radius);

} // namespace citylod
