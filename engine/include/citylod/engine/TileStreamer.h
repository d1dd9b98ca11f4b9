#pragma once
// TileStreamer: brings tile content into memory for the selector (the cesium-native TilesetContentManager
// idea, split like IPrepareRendererResources).
//
//  - Worker threads (std::jthread pool) run a TileDecoder: read the file and decode the glTF and its images
//    into a CPU Scene. Decoders never touch GL.
//  - The render thread runs a TileUploader in beginFrame(): decoded tiles are uploaded one by one until the
//    per-frame time budget (uploadBudgetMs, default 2 ms) is spent; at least one upload per frame so
//    streaming always progresses.
//  - request() takes the selector's load list each frame and *replaces* the queue with it: a node queued
//    earlier and not asked for again is dropped before a worker starts decoding it (cancellation). Queued
//    nodes are reported as Unloaded in residency() so the selector keeps asking for the ones it still wants;
//    nodes being decoded or waiting for upload are Loading and count in loadsInFlight().
//  - LRU eviction under byteBudget: after request(), resident tiles not drawn this frame are released,
//    least recently drawn first, until the resident bytes fit the budget. A drawn tile is never evicted, so
//    residentBytes() <= byteBudget unless the tiles drawn this frame alone exceed it (then only they stay).
//  - refresh() re-decodes resident nodes in place, when what prepare() makes depends on settings that
//    changed (TilesetView: texture levels trimmed for a smaller threshold). A refreshing node stays
//    Resident and drawn with its old content until the new one is uploaded over it; refreshes run after
//    the queued loads, share the upload budget, never count as loads in flight, and one whose node was
//    evicted meanwhile is dropped. A refresh that fails keeps the old content (logged).
//  - A decoder or uploader error marks the node Failed, is logged once (spdlog warning naming the file and
//    the reason) and kept in failures(); the selector never requests a Failed node, so its parent stays
//    drawn and frames go on.
// All member functions are for the render thread; decoders run concurrently with it and with each other.

#include "citylod/core/Result.h"
#include "citylod/core/Scene.h"
#include "citylod/engine/LodSelector.h"

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

namespace citylod {

// Worker side: node index -> decoded content. Must be safe to call from several threads at once.
using TileDecoder = std::function<Result<Scene>(std::uint32_t node)>;

// What an uploader made of a decoded scene on the worker thread (its own subclass).
struct PreparedTile {
    virtual ~PreparedTile() = default;
};

// Render-thread side: makes decoded content drawable and releases it again.
class TileUploader {
public:
    virtual ~TileUploader() = default;
    // Worker thread, after a successful decode (no GL; called from several workers at once): the CPU part
    // of the upload, e.g. interleaving vertices and building mip chains, so the render thread's per-frame
    // budget is spent copying only. nullptr (the default) hands the scene itself to upload().
    virtual std::unique_ptr<PreparedTile> prepare(std::uint32_t /*node*/, const Scene& /*scene*/) { return nullptr; }
    // Render thread: uploads what prepare() returned (only called with a non-null one).
    virtual Result<std::size_t> uploadPrepared(std::uint32_t node, std::unique_ptr<PreparedTile> prepared) {
        (void)prepared;
        return makeError(ErrorCode::Internal, "tile " + std::to_string(node) + ": uploader prepared nothing");
    }
    // Returns the bytes the node now occupies (GPU memory), or an Error (the node becomes Failed).
    virtual Result<std::size_t> upload(std::uint32_t node, Scene&& scene) = 0;
    // Frees what upload() created for the node.
    virtual void release(std::uint32_t node) = 0;
};

// The decoder for a tile tree on disk: reads tree.contentPath(node) and decodes .glb / .gltf content
// (external glTF resources resolve against the content's folder) into the world frame: glTF y-up ->
// z-up (done by readGltfScene), then the tile's worldTransform (composed in double; positions stay
// relative to a double origin). Content is read by readTileContent (glTF, GLB, b3dm with RTC_CENTER);
// other content types fail with Unsupported. The tree must outlive it.
TileDecoder makeFileTileDecoder(const TileTree& tree);

// Applies an affine transform to a scene in double: origins are transformed exactly, positions and
// normals by the linear part (normals by its inverse transpose, renormalised); bounds are recomputed.
// A transform with negative determinant also flips triangle winding so front faces stay front faces.
void transformScene(Scene& scene, const glm::dmat4& transform);

struct StreamerOptions {
    unsigned workerThreads = 2;
    double uploadBudgetMs = 2.0;                   // render-thread upload time per frame
    std::size_t byteBudget = std::size_t(512) << 20;  // resident bytes (GPU) before LRU eviction
    // Decode pacing: the share of one core the workers may use together, on average (0: no limit). A
    // worker that finishes a tile owes the CPU time it took; while the debt is positive (it is paid off at
    // this share of wall time, and never saved up while idle) no worker starts the next tile. So a burst of
    // loads spreads over more frames instead of taking the cores from the render thread at once: on a
    // 2-core llvmpipe machine a frame grows by about a third of the decoding done during it, and more in
    // the worst frames (docs/benchmarks.md, "Decode pacing"). The price is streaming throughput: at 0.25
    // a 7 ms tile is followed by 28 ms in which no other tile starts.
    double decodeCoreShare = 0.0;
};

struct StreamStats {
    std::size_t residentBytes = 0;
    std::uint32_t residentTiles = 0;
    std::uint32_t queued = 0;        // waiting for a worker (reported Unloaded to the selector)
    std::uint32_t loadsInFlight = 0; // decoding or decoded and waiting for upload
    std::uint32_t uploadedThisFrame = 0;
    double uploadMsThisFrame = 0.0;
    std::uint32_t refreshing = 0;    // refreshes queued, decoding or waiting for upload
    std::uint64_t uploadedTotal = 0, evictedTotal = 0, cancelledTotal = 0, failedTotal = 0;
    std::uint64_t refreshedTotal = 0;
};

class TileStreamer {
public:
    // nodeCount: nodes of the tree (indices the selector uses).
    TileStreamer(std::size_t nodeCount, TileDecoder decoder, TileUploader& uploader, const StreamerOptions& options = {});
    ~TileStreamer();  // stops the workers (a decode in progress finishes) and releases nothing: the
                      // uploader's owner frees GPU resources itself
    TileStreamer(const TileStreamer&) = delete;
    TileStreamer& operator=(const TileStreamer&) = delete;

    // Start of a frame: collects finished decodes and uploads them within the time budget.
    void beginFrame();
    // After selection: replaces the queue with `loads` (best first), marks `drawn` as used this frame and
    // evicts to the byte budget, never touching a drawn node.
    void request(std::span<const LoadRequest> loads, std::span<const std::uint32_t> drawn);

    // Queues a re-decode of each Resident node not already refreshing (others are ignored); see the top.
    void refresh(std::span<const std::uint32_t> nodes);

    std::span<const TileState> residency() const { return residency_; }
    std::uint32_t loadsInFlight() const { return stats_.loadsInFlight; }
    // Nothing queued, decoding or waiting for upload, refreshes included.
    bool idle() const { return stats_.queued == 0 && stats_.loadsInFlight == 0 && stats_.refreshing == 0; }
    const StreamStats& stats() const { return stats_; }
    std::size_t nodeBytes(std::uint32_t node) const { return bytes_[node]; }
    // One message per failed node, in the order they failed.
    const std::vector<std::string>& failures() const { return failures_; }

    // CPU time the worker threads have used since they started, in seconds (their thread CPU clocks, read
    // now: a decode in progress counts as far as it got). 0 where the platform has no thread CPU clocks.
    // The difference over a frame is what decoding took from the cores that frame (frame logs).
    double workerCpuSeconds() const;

    void setOptions(const StreamerOptions& options);  // budgets and pacing; the worker count is fixed
    const StreamerOptions& options() const { return options_; }

private:
    struct Decoded {
        std::uint32_t node;
        Result<Scene> scene;
        std::unique_ptr<PreparedTile> prepared;  // when set, the scene was released on the worker
        bool refresh = false;                    // a refresh() of a resident node
    };
    void uploadDecoded(Decoded& d);
    void countInFlightLocked();
    void workerLoop(std::stop_token stop);
    // Decode pacing (StreamerOptions::decodeCoreShare), with mutex_ held: waits while the workers owe CPU
    // time; false when the streamer stops meanwhile.
    bool waitForDecodeAllowanceLocked(std::unique_lock<std::mutex>& lock, std::stop_token stop);
    void payOffDecodeDebtLocked();
    void evict();
    void markStartedLocked();

    TileDecoder decoder_;
    TileUploader* uploader_;
    StreamerOptions options_;

    // Render-thread state.
    std::vector<TileState> residency_;
    std::vector<std::size_t> bytes_;
    std::vector<std::uint64_t> lastUsed_;  // frame a node was last drawn
    std::vector<std::uint64_t> drawnFrame_;
    std::vector<std::uint32_t> residentList_;
    std::vector<std::uint32_t> evictScratch_;
    std::vector<std::uint32_t> oldQueue_;
    std::vector<std::string> failures_;
    std::uint64_t frame_ = 0;
    StreamStats stats_;

    // Shared with the workers (guarded by mutex_).
    std::mutex mutex_;
    std::condition_variable_any wake_;
    std::deque<std::uint32_t> queue_;          // best first
    std::vector<std::uint8_t> inFlight_;       // 1 while a worker owns the node or its result waits
    std::vector<std::uint8_t> queuedFlag_;     // 1 while the node is in queue_ (duplicates are ignored)
    std::vector<Decoded> done_;
    std::vector<std::uint32_t> started_;        // taken by a worker since the render thread last looked
    std::vector<Decoded> doneScratch_;
    std::deque<Decoded> pendingUpload_;        // render thread only: decoded, not yet uploaded
    std::uint32_t decoding_ = 0;
    std::deque<std::uint32_t> refreshQueue_;   // after queue_; entries whose refreshFlag_ is 0 were cancelled
    std::vector<std::uint8_t> refreshFlag_;    // 1 queued for refresh, 2 a worker refreshes it
    std::uint32_t refreshQueued_ = 0, refreshDecoding_ = 0;
    double decodeCoreShare_ = 0.0;             // options_.decodeCoreShare, as the workers read it
    double decodeDebtSeconds_ = 0.0;           // CPU time decoded beyond the share, as of decodeDebtAt_
    std::chrono::steady_clock::time_point decodeDebtAt_{};

    std::vector<std::jthread> workers_;  // last member: started after everything above exists
};

} // namespace citylod
