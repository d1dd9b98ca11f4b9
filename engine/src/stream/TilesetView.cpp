// TilesetView: the per-frame order is documented in citylod/engine/TilesetView.h.
#include "citylod/engine/TilesetView.h"

#include "../render/TileRenderer.h"
#include "citylod/engine/SectionGizmo.h"
#include "citylod/engine/ViewState.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <string_view>

namespace citylod {

// What the workers' texture trimming reads (GpuTileStore::pixelDensityBound), as of the last frame.
struct TextureBound {
    bool enabled = false;
    LodMetric metric = LodMetric::ScreenPixels;
    double pixelThreshold = 0.0, sseThreshold = 0.0, hysteresis = 0.0;
    double focalPixels = 0.0;  // 0 before the first frame: no bound
    bool operator==(const TextureBound&) const = default;
    LodOptions lod() const {
        LodOptions o;
        o.metric = metric;
        o.pixelThreshold = pixelThreshold;
        o.sseThreshold = sseThreshold;
        o.hysteresis = hysteresis;
        return o;
    }
};

struct TilesetView::Store {
    GpuTileStore gpu;
    std::mutex boundMutex;
    TextureBound bound;
};

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
} // namespace

Result<TileTree> readTilesetArgument(const std::filesystem::path& tilesetOrDir) {
    std::error_code ec;
    const std::filesystem::path file =
        std::filesystem::is_directory(tilesetOrDir, ec) ? tilesetOrDir / "tileset.json" : tilesetOrDir;
    if (!std::filesystem::exists(file, ec))
        return makeError(ErrorCode::NotFound, file.string() + ": no such tileset file");
    auto tree = readTileset(file);
    if (tree) placeInLocalFrame(*tree);  // geocentric tilesets: east-north-up metres, z up
    return tree;
}

void assignLevels(const TileTree& tree, LodTree& lod) {
    const bool hasExtras = std::any_of(tree.nodes.begin(), tree.nodes.end(), [](const TileNode& n) { return n.citylod.has_value(); });
    if (hasExtras) return;  // makeLodTree took them
    // Parents precede children (TileTree contract), so a reverse sweep sees every child before its parent.
    std::vector<int> height(lod.nodes.size(), 0);
    for (std::size_t i = lod.nodes.size(); i-- > 0;) {
        const LodNode& n = lod.nodes[i];
        for (std::uint32_t k = 0; k < n.childCount; ++k)
            height[i] = std::max(height[i], height[lod.children[n.firstChild + k]] + 1);
        lod.nodes[i].level = static_cast<std::uint16_t>(std::min(height[i], 65535));
    }
}

Box3 nodeWorldBox(const LodNode& n) {
    Box3 b;
    if (n.hasBox) {
        for (int i = 0; i < 8; ++i) {
            const double sx = (i & 1) ? 1.0 : -1.0, sy = (i & 2) ? 1.0 : -1.0, sz = (i & 4) ? 1.0 : -1.0;
            b.extend(n.box.center + n.box.halfAxes[0] * sx + n.box.halfAxes[1] * sy + n.box.halfAxes[2] * sz);
        }
    } else {
        b.extend(n.center - glm::dvec3(n.radius));
        b.extend(n.center + glm::dvec3(n.radius));
    }
    return b;
}

Result<std::unique_ptr<TilesetView>> TilesetView::open(const std::filesystem::path& tilesetOrDir, Renderer& renderer,
                                                       const TilesetViewOptions& options) {
    auto tree = readTilesetArgument(tilesetOrDir);
    if (!tree) return tree.error();
    return open(std::move(*tree), renderer, options);
}

Result<std::unique_ptr<TilesetView>> TilesetView::open(TileTree tree, Renderer& renderer, const TilesetViewOptions& options) {
    std::unique_ptr<TilesetView> v(new TilesetView());
    v->options_ = options;
    v->renderer_ = &renderer;
    v->tree_ = std::move(tree);
    v->lod_ = makeLodTree(v->tree_);
    if (auto ok = validateLodTree(v->lod_); !ok)
        return makeError(ok.error().code, v->tree_.baseDir.string() + ": " + ok.error().message);
    assignLevels(v->tree_, v->lod_);
    v->selector_ = std::make_unique<LodSelector>(v->lod_, options.lod);
    v->store_ = std::unique_ptr<Store>(new Store{GpuTileStore(renderer, v->tree_.nodes.size()), {}, {}});
    // CITYLOD_TEXTURE_TRIM=0: side-by-side timing without trimming, from one build.
    const char* trimEnv = std::getenv("CITYLOD_TEXTURE_TRIM");
    v->trimDisabledByEnv_ = trimEnv && std::string_view(trimEnv) == "0";
    if (v->trimDisabledByEnv_) v->options_.trimTextures = false;
    v->store_->gpu.pixelDensityBound = [store = v->store_.get(), lod = &v->lod_](std::uint32_t n) {
        TextureBound b;
        {
            std::lock_guard lock(store->boundMutex);
            b = store->bound;
        }
        if (!b.enabled || n >= lod->nodes.size()) return std::numeric_limits<double>::infinity();
        return maxPixelsPerMetre(lod->nodes[n], b.lod(), b.focalPixels);
    };
    v->streamer_ = std::make_unique<TileStreamer>(v->tree_.nodes.size(), makeFileTileDecoder(v->tree_), v->store_->gpu,
                                                  options.stream);
    v->selection_.draw.reserve(v->tree_.nodes.size());
    v->crossFade_.setFrames(options.crossFadeFrames);
    v->frameBudget_.setOptions(options.frameBudget);
    return v;
}

TilesetView::~TilesetView() = default;

void TilesetView::setOptions(const TilesetViewOptions& options) {
    options_ = options;
    if (trimDisabledByEnv_) options_.trimTextures = false;
    selector_->setOptions(options.lod);
    streamer_->setOptions(options.stream);
    crossFade_.setFrames(options.crossFadeFrames);
    frameBudget_.setOptions(options.frameBudget);
}

Box3 TilesetView::bounds() const { return nodeWorldBox(lod_.nodes[lod_.root]); }

void TilesetView::drawNode(std::uint32_t n) {
    const GpuModel* model = store_->gpu.model(n);
    if (!model) return;  // cannot happen: drawn nodes are resident (kept for safety)
    renderer_->draw(*model, drawOptions(n));
}

DrawOptions TilesetView::drawOptions(std::uint32_t n) const {
    DrawOptions d;
    if (options_.debug == DebugView::Level) d.tint = glm::vec4(levelColor(lod_.nodes[n].level), options_.levelTintStrength);
    d.coverage = crossFade_.coverage(n);
    return d;
}

bool TilesetView::nodeMayBeVisible(std::uint32_t n) const {
    const LodNode& node = lod_.nodes[n];
    const bool volumeVisible = node.hasBox ? occlusion_.mayBeVisible(node.box) : occlusion_.mayBeVisible(node.center, node.radius);
    if (!volumeVisible) return false;
    // The node's volume is mostly air above low buildings, through which what stands behind shows; the
    // boxes of its own triangles are tight.
    const GpuModel* model = store_->gpu.model(n);
    return !model || treeMayBeVisible(occlusion_, model->occludees());
}

bool TilesetView::leafSeenLastFrame(std::uint32_t n, std::uint32_t leaf) const {
    if (allLeavesFrame_[n] + 1 == frameNumber_) return true;
    const std::vector<std::uint32_t>& f = leafFrame_[n];
    return leaf < f.size() && f[leaf] + 1 == frameNumber_;
}

std::uint64_t TilesetView::drawLeaves(std::uint32_t n, std::span<const std::uint32_t> leaves) {
    const GpuModel* model = store_->gpu.model(n);
    if (!model || leaves.empty()) return 0;
    const OccludeeTree& tree = model->occludees();
    runScratch_.resize(tree.primitives);
    std::uint64_t indices = 0;
    for (std::uint32_t p = 0; p < tree.primitives; ++p) {
        runScratch_[p].clear();
        appendLeafRuns(tree, leaves, p, runScratch_[p]);
        for (const IndexRun& r : runScratch_[p]) indices += r.count;
    }
    renderer_->drawRuns(*model, runScratch_, drawOptions(n));
    return indices / 3;
}

std::uint64_t TilesetView::drawSeenLastFrame(std::uint32_t n, bool seen) {
    const GpuModel* model = store_->gpu.model(n);
    if (!model) return 0;
    const OccludeeTree& tree = model->occludees();
    const bool whole = !tree.hasRuns() || allLeavesFrame_[n] + 1 == frameNumber_;
    if (whole) {
        if (!seen) return 0;
        drawNode(n);
        return model->triangleCount();
    }
    leafScratch_.clear();
    for (std::uint32_t leaf : tree.leafOrder)
        if (leafSeenLastFrame(n, leaf) == seen) leafScratch_.push_back(leaf);
    return drawLeaves(n, leafScratch_);
}

void TilesetView::drawSelection(TilesetFrameStats& st) {
    ++frameNumber_;
    for (const auto& [nearest, n] : drawOrder_)  // the selection per level (occlusion counted apart)
        if (store_->gpu.model(n))
            ++st.nodesPerLevel[static_cast<std::size_t>(std::min<int>(lod_.nodes[n].level, kStatLevels - 1))];
    if (!options_.occlusionCulling) {
        for (const auto& [nearest, n] : drawOrder_) drawNode(n);
        return;
    }
    if (visibleFrame_.size() != lod_.nodes.size()) {
        visibleFrame_.assign(lod_.nodes.size(), 0);
        allLeavesFrame_.assign(lod_.nodes.size(), 0);
        leafFrame_.assign(lod_.nodes.size(), {});
    }
    const auto markAllVisible = [&](std::uint32_t n) { visibleFrame_[n] = allLeavesFrame_[n] = frameNumber_; };
    if (occlusionRestFrames_ > 0) {
        // A view where culling did not pay: one pass, no read-back, everything marked visible so the next
        // probe frame draws it all in pass a and only measures.
        --occlusionRestFrames_;
        for (const auto& [nearest, n] : drawOrder_) {
            drawNode(n);
            markAllVisible(n);
        }
        return;
    }
    // Pass a: what was seen last frame, leaf by leaf where the tile has draw runs (on the first frame,
    // frameNumber_ - 1 == 0 marks everything).
    for (const auto& [nearest, n] : drawOrder_)
        if (visibleFrame_[n] + 1 == frameNumber_) drawSeenLastFrame(n, true);
    const auto start = Clock::now();
    if (!renderer_->readDepth(depthScratch_)) {
        // No depth to test against: draw the rest and mark everything visible.
        for (const auto& [nearest, n] : drawOrder_) {
            if (visibleFrame_[n] + 1 == frameNumber_) drawSeenLastFrame(n, false);
            else drawNode(n);
            markAllVisible(n);
        }
        st.occlusionMs = msSince(start);
        return;
    }
    const Extent extent = renderer_->frameExtent();
    occlusion_.build(depthScratch_, extent.width, extent.height, renderer_->clipFromWorld());
    st.occlusionMs = msSince(start);
    // Pass b: every leaf of every node is tested against this frame's depth; what may be visible and was
    // not drawn in pass a is drawn now. The marks for next frame come from the same test (a pass-a leaf
    // that kept pixels is seen through its own depth; one covered by nearer geometry is not).
    std::uint64_t allTriangles = 0, hiddenTriangles = 0;  // hidden: culled now or left out next frame
    for (const auto& [nearest, n] : drawOrder_) {
        const bool drawnInPassA = visibleFrame_[n] + 1 == frameNumber_;
        const GpuModel* model = store_->gpu.model(n);
        const std::uint64_t triangles = model ? model->triangleCount() : 0;
        allTriangles += triangles;
        if (!model || !model->occludees().hasRuns()) {  // whole tiles only
            const auto testStart = Clock::now();
            const bool visible = nodeMayBeVisible(n);
            st.occlusionTestMs += msSince(testStart);
            if (visible) markAllVisible(n);
            else hiddenTriangles += triangles;
            if (drawnInPassA) continue;
            if (visible) drawNode(n);
            else {
                ++st.occludedNodes;
                st.occludedTriangles += triangles;
            }
            continue;
        }
        const OccludeeTree& tree = model->occludees();
        const auto testStart = Clock::now();
        const LodNode& node = lod_.nodes[n];
        leafScratch_.clear();
        if (node.hasBox ? occlusion_.mayBeVisible(node.box) : occlusion_.mayBeVisible(node.center, node.radius))
            visibleLeaves(occlusion_, tree, leafScratch_);
        st.occlusionTestMs += msSince(testStart);
        // Triangles drawn in pass a, and the visible leaves pass a did not draw.
        std::uint64_t drawnA = 0, visible = 0;
        if (drawnInPassA)
            for (std::uint32_t leaf : tree.leafOrder)
                if (leafSeenLastFrame(n, leaf)) drawnA += tree.nodeTriangles(leaf);
        newLeaves_.clear();
        for (std::uint32_t leaf : leafScratch_) {
            visible += tree.nodeTriangles(leaf);
            if (!(drawnInPassA && leafSeenLastFrame(n, leaf))) newLeaves_.push_back(leaf);
        }
        std::vector<std::uint32_t>& marks = leafFrame_[n];
        if (marks.size() != tree.boxes.size()) marks.assign(tree.boxes.size(), 0);
        for (std::uint32_t leaf : leafScratch_) marks[leaf] = frameNumber_;
        if (!leafScratch_.empty()) visibleFrame_[n] = frameNumber_;
        hiddenTriangles += triangles > visible ? triangles - visible : 0;
        const std::uint64_t drawnB = drawLeaves(n, newLeaves_);
        if (drawnA + drawnB == 0) ++st.occludedNodes;
        st.occludedTriangles += triangles > drawnA + drawnB ? triangles - drawnA - drawnB : 0;
    }
    // The read-back is a sync point (the raster threads finish pass a while the render thread waits), so
    // a view that hides under a tenth of its triangles rests for a while and is then probed again; the
    // rests grow while the probes keep finding nothing (docs/benchmarks.md, session 8: in the bird's-eye
    // climb each probe was a 12-18 ms read-back on an 80 ms frame).
    if (hiddenTriangles * 10 < allTriangles) {
        occlusionRestFrames_ = occlusionRestLength_;
        occlusionRestLength_ = std::min(2 * occlusionRestLength_, kOcclusionMaxRestFrames);
    } else {
        occlusionRestLength_ = kOcclusionRestFrames;
    }
}

const TilesetFrameStats& TilesetView::frame(unsigned framebuffer, Extent extent, const Camera& camera,
                                            const RenderSettings& settings) {
    const auto start = Clock::now();
    TilesetFrameStats& st = stats_;
    st = TilesetFrameStats{};

    // The frame budget sees the time since the previous frame began: this view's work, the caller's
    // present and whatever else the frame loop does.
    if (frameBudget_.enabled() && lastFrameStart_ != Clock::time_point{})
        frameBudget_.update(std::chrono::duration<double, std::milli>(start - lastFrameStart_).count());
    lastFrameStart_ = start;
    st.thresholdScale = frameBudget_.scale();

    const auto selectStart = Clock::now();
    const ViewState view = viewFromCamera(camera, std::max(extent.width, 1), std::max(extent.height, 1));
    {
        // The selector's options: the view's, with this frame's section planes and threshold factor. Copied
        // through a member, so the plane vectors keep their capacity and a frame allocates nothing here.
        LodOptions& lod = selectorOptions_;
        lod = options_.lod;
        lod.sectionPlanes.assign(settings.section.planes.begin(), settings.section.planes.end());
        lod.pixelThreshold *= st.thresholdScale;
        lod.sseThreshold *= st.thresholdScale;
        selector_->setOptions(lod);
    }
    updateTextureBound(view);
    selector_->select(view, streamer_->residency(), streamer_->loadsInFlight(), selection_);
    st.selectMs = msSince(selectStart);
    crossFade_.update(lod_, selection_.draw, [this](std::uint32_t n) { return store_->gpu.model(n) != nullptr; });
    if (crossFade_.fadingOut().empty()) {
        streamer_->request(selection_.loads, selection_.draw);
    } else {  // what fades out is drawn too, so it must not be evicted
        keepResident_.assign(selection_.draw.begin(), selection_.draw.end());
        for (const FadingNode& f : crossFade_.fadingOut()) keepResident_.push_back(f.node);
        streamer_->request(selection_.loads, keepResident_);
    }

    RenderSettings rs = settings;
    if (options_.debug == DebugView::Wireframe) rs.wireframe = true;
    renderer_->beginFrame(framebuffer, extent, camera, rs);
    // Front to back by the nearest point of each node's sphere: the depth test then rejects occluded
    // fragments of farther tiles before they are shaded (llvmpipe tests depth early too, and is fill-bound).
    drawOrder_.clear();
    for (std::uint32_t n : selection_.draw) {
        const LodNode& ln = lod_.nodes[n];
        drawOrder_.push_back({glm::distance(ln.center, camera.eye) - ln.radius, n});
    }
    std::sort(drawOrder_.begin(), drawOrder_.end());
    drawSelection(st);
    st.fadingIn = crossFade_.fadingIn();
    st.fadingOut = static_cast<std::uint32_t>(crossFade_.fadingOut().size());
    for (const FadingNode& f : crossFade_.fadingOut()) {
        const GpuModel* model = store_->gpu.model(f.node);
        if (!model) continue;
        DrawOptions d = drawOptions(f.node);
        d.coverage = f.coverage;
        d.complement = true;
        renderer_->draw(*model, d);
    }
    if (settings.section.active() && settings.section.caps) {
        drawnModels_.clear();
        for (std::uint32_t n : selection_.draw)
            if (const GpuModel* model = store_->gpu.model(n)) drawnModels_.push_back(model);
        if (auto ok = renderer_->drawSectionCaps(drawnModels_); !ok && !capErrorLogged_) {
            spdlog::warn("section caps disabled: {}", ok.error().message);
            capErrorLogged_ = true;
        }
    }
    if (options_.debug == DebugView::Bounds) {
        // One batch per palette colour, so a frame costs at most kLevelPaletteSize line draws.
        for (int c = 0; c < kLevelPaletteSize; ++c) {
            lineScratch_.clear();
            for (std::uint32_t n : selection_.draw) {
                const LodNode& node = lod_.nodes[n];
                if (node.level % kLevelPaletteSize != c) continue;
                if (node.hasBox) appendBoxLines(node.box, lineScratch_);
                else appendSphereLines(Sphere{node.center, node.radius}, lineScratch_);
            }
            renderer_->drawLines(lineScratch_, levelColor(c));
        }
    }
    if (settings.section.handles)  // section handles over everything (SectionGizmo.h)
        for (const HandleLines& h : sectionHandleLines(settings.section, bounds()))
            renderer_->drawLines(h.segments, h.color, true);
    st.render = renderer_->endFrame();
    // Complete only if nothing was queued, decoding or waiting for upload when this frame was selected.
    const bool idleWhenSelected = streamer_->idle();
    // Uploads last: the frame's draws are handed to the rasterizer by now (endFrame flushes on software
    // rasterizers), so llvmpipe's raster threads finish the frame while this thread copies tiles (and
    // llvmpipe zeroes their new textures); the next frame's selection sees them resident.
    streamer_->beginFrame();
    // A tile prepared before the bound last grew may have arrived trimmed for the old one.
    refreshUndertrimmed(store_->gpu.uploadedNodes);
    store_->gpu.uploadedNodes.clear();

    const StreamStats& ss = streamer_->stats();
    st.uploadMs = ss.uploadMsThisFrame;
    st.drawnNodes = static_cast<std::uint32_t>(selection_.draw.size());
    st.residentBytes = ss.residentBytes;
    st.residentTiles = ss.residentTiles;
    st.loadsInFlight = ss.loadsInFlight;
    st.queued = ss.queued;
    st.refreshing = ss.refreshing;
    st.loadCandidates = selection_.loadCandidates;
    st.failedTiles = ss.failedTotal;
    st.settled = selection_.loadCandidates == 0 && idleWhenSelected;
    st.frameCpuMs = msSince(start);
    return st;
}

void TilesetView::updateTextureBound(const ViewState& view) {
    const LodOptions& lod = options_.lod;  // not the selector's: a frame budget's factor must not re-prepare
    TextureBound b;
    b.enabled = options_.trimTextures;
    b.metric = lod.metric;
    b.pixelThreshold = lod.pixelThreshold;
    b.sseThreshold = lod.sseThreshold;
    b.hysteresis = lod.hysteresis;
    b.focalPixels = 0.5 * double(view.viewportHeight) / std::tan(0.5 * view.fovyRadians);
    {
        std::lock_guard lock(store_->boundMutex);
        if (store_->bound == b) return;
        store_->bound = b;
    }
    // Rare (a threshold slider, a resize): every resident tile is checked against the new bound.
    refreshScratch_.clear();
    const std::span<const TileState> residency = streamer_->residency();
    for (std::uint32_t n = 0; n < residency.size(); ++n)
        if (residency[n] == TileState::Resident) refreshScratch_.push_back(n);
    refreshUndertrimmed(refreshScratch_);
}

void TilesetView::refreshUndertrimmed(std::span<const std::uint32_t> nodes) {
    if (nodes.empty()) return;
    TextureBound b;
    {
        std::lock_guard lock(store_->boundMutex);
        b = store_->bound;
    }
    const LodOptions lod = b.lod();
    std::vector<std::uint32_t>& stale = staleScratch_;
    stale.clear();
    for (std::uint32_t n : nodes) {
        if (n >= lod_.nodes.size()) continue;
        const double prepared = store_->gpu.preparedBound(n);
        if (std::isinf(prepared)) continue;  // nothing was left out
        const double now = b.enabled ? maxPixelsPerMetre(lod_.nodes[n], lod, b.focalPixels) : std::numeric_limits<double>::infinity();
        if (now > prepared * (1.0 + 1e-9)) stale.push_back(n);
    }
    streamer_->refresh(stale);
}

} // namespace citylod
