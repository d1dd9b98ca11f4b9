#include "TilesetOptions.h"

#include "Commands.h"

#include <algorithm>
#include <filesystem>

namespace citylod::cli {

const char* debugViewName(DebugView view) {
    switch (view) {
    case DebugView::None: return "none";
    case DebugView::Level: return "level";
    case DebugView::Bounds: return "bounds";
    case DebugView::Wireframe: return "wireframe";
    }
    return "none";
}

Result<TilesetViewOptions> TilesetCliOptions::toViewOptions() const {
    TilesetViewOptions v;
    v.lod.pixelThreshold = tau;
    v.lod.sseThreshold = sse;
    v.lod.hysteresis = hysteresis;
    v.lod.maxLoadsInFlight = maxLoads;
    v.lod.maxDrawLevel = static_cast<std::uint16_t>(std::min(maxDrawLevel, 65535u));
    if (metric == "pixels") v.lod.metric = LodMetric::ScreenPixels;
    else if (metric == "sse") v.lod.metric = LodMetric::ScreenSpaceError;
    else return makeError(ErrorCode::InvalidInput, "--metric " + metric + ": expected pixels or sse");
    if (distance == "depth") v.lod.distance = DistanceMode::ViewDepth;
    else if (distance == "sphere") v.lod.distance = DistanceMode::SphereDistance;
    else return makeError(ErrorCode::InvalidInput, "--distance " + distance + ": expected depth or sphere");
    bool found = false;
    for (DebugView d : {DebugView::None, DebugView::Level, DebugView::Bounds, DebugView::Wireframe})
        if (debug == debugViewName(d)) {
            v.debug = d;
            found = true;
        }
    if (!found) return makeError(ErrorCode::InvalidInput, "--debug " + debug + ": expected none, level, bounds or wireframe");
    if (occlusion == "on") v.occlusionCulling = true;
    else if (occlusion == "off") v.occlusionCulling = false;
    else return makeError(ErrorCode::InvalidInput, "--occlusion " + occlusion + ": expected on or off");
    v.stream.uploadBudgetMs = uploadBudgetMs;
    v.stream.byteBudget = static_cast<std::size_t>(memoryMiB * 1024.0 * 1024.0);
    v.stream.workerThreads = workers;
    v.stream.decodeCoreShare = decodeShare;
    v.crossFadeFrames = crossFadeFrames;
    v.frameBudget.budgetMs = frameBudgetMs;
    v.frameBudget.maxScale = frameBudgetMaxScale;
    return v;
}

void addTilesetOptions(CLI::App& app, TilesetCliOptions& o) {
    app.add_option("--tau", o.tau, "Tilesets: pixel threshold (projected diameter in pixels above which a node is "
                                   "refined; larger is coarser)")
        ->check(kPositive)->capture_default_str();
    app.add_option("--metric", o.metric, "Tilesets: LoD metric, pixels (projected diameter) or sse (3D Tiles "
                                         "screen-space error)")
        ->capture_default_str();
    app.add_option("--sse", o.sse, "Tilesets: maximum screen-space error in pixels (--metric sse)")
        ->check(kPositive)->capture_default_str();
    app.add_option("--distance", o.distance, "Tilesets: distance for the metric, depth (view depth) or sphere "
                                             "(eye to bounding sphere)")
        ->capture_default_str();
    app.add_option("--hysteresis", o.hysteresis, "Tilesets: hysteresis as a fraction of the threshold")
        ->check(CLI::Range(0.0, 0.9))->capture_default_str();
    app.add_option("--debug", o.debug, "Tilesets: debug view: none, level (colour by level), bounds (bounding "
                                       "volumes), wireframe")
        ->capture_default_str();
    app.add_option("--upload-budget", o.uploadBudgetMs, "Tilesets: GPU upload time per frame in milliseconds")
        ->check(kNonNegative)->capture_default_str();
    app.add_option("--memory", o.memoryMiB, "Tilesets: resident tile memory budget in MiB (LRU eviction above)")
        ->check(kPositive)->capture_default_str();
    app.add_option("--workers", o.workers, "Tilesets: decoding threads")->check(CLI::Range(1u, 64u))->capture_default_str();
    app.add_option("--decode-share", o.decodeShare,
                   "Tilesets: decode pacing: the share of one core the decoding threads may use together, on "
                   "average (e.g. 0.25). While they have used more, no new tile starts decoding, so a burst of "
                   "loads spreads over more frames instead of taking the cores from drawing at once; tiles "
                   "arrive later. 0: decode as fast as the threads can")
        ->check(CLI::Range(0.0, 64.0))->capture_default_str();
    app.add_option("--max-loads", o.maxLoads, "Tilesets: tile loads in flight at most")
        ->check(CLI::Range(1u, 1024u))->capture_default_str();
    app.add_option("--max-draw-level", o.maxDrawLevel, "Tilesets: draw nothing coarser than this level (0: leaves "
                                                       "only; with a huge --tau every node is drawn at this level)")
        ->check(CLI::Range(0u, 65535u))->capture_default_str();
    app.add_option("--occlusion", o.occlusion, "Tilesets: occlusion culling, on or off. On: what had visible pixels "
                                               "last frame is drawn first, the depth is read back, and every other "
                                               "node whose bounding box lies wholly behind it is left out (never a "
                                               "hole; no culling on multisampled framebuffers)")
        ->capture_default_str();
    app.add_option("--cross-fade", o.crossFadeFrames, "Tilesets: dissolve each LoD switch over this many frames "
                                                      "(screen-door dither between the node that leaves and the ones "
                                                      "that replace it; both are drawn meanwhile). 0: switches pop")
        ->check(CLI::Range(0u, 240u))->capture_default_str();
    app.add_option("--frame-budget", o.frameBudgetMs,
                   "Tilesets: hold frames near this many milliseconds: while the smoothed frame time is over it the "
                   "threshold (--tau or --sse) is raised, up to --frame-budget-max-scale times, and while it is under "
                   "0.8 of it the threshold returns to its setting. It reads the wall time between frames, so it is "
                   "for real-time play (view; render only with --realtime, where writing images counts as frame "
                   "time). With vsync keep it above the refresh period. 0: off")
        ->check(kNonNegative)->capture_default_str();
    app.add_option("--frame-budget-max-scale", o.frameBudgetMaxScale,
                   "Tilesets: with --frame-budget, the largest factor on the threshold")
        ->check(CLI::Range(1.0, 64.0))->capture_default_str();
}

bool isTilesetArgument(const std::string& argument) {
    if (argument.rfind("builtin:", 0) == 0) return false;
    std::error_code ec;
    if (std::filesystem::is_directory(argument, ec)) return true;
    const std::string ext = std::filesystem::path(argument).extension().string();
    return ext == ".json" || ext == ".JSON";
}

} // namespace citylod::cli
