// One benchmark configuration over the camera path (contract in BenchRunner.h). The frame loop is
// TilesetView::frame, the same call `citylod view` and `citylod render` make; the bench only adds timing
// (wall clock until glFinish) and read-backs between frames.

#include "BenchRunner.h"

#include <epoxy/gl.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <thread>

namespace citylod::cli::bench {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

FrameRecord record(int frame, double pathTime, double wallMs, const TilesetFrameStats& s) {
    FrameRecord f;
    f.frame = frame;
    f.pathTime = pathTime;
    f.wallMs = wallMs;
    f.cpuMs = s.frameCpuMs;
    f.gpuMs = s.render.gpuMs;
    f.triangles = s.render.triangles + s.render.backFacingTriangles;  // the selection's, as the CLI prints them
    f.draws = s.render.draws;
    f.drawnNodes = s.drawnNodes;
    std::size_t levels = 0;
    for (std::size_t l = 0; l < s.nodesPerLevel.size(); ++l)
        if (s.nodesPerLevel[l]) levels = l + 1;
    f.nodesPerLevel.assign(s.nodesPerLevel.begin(), s.nodesPerLevel.begin() + std::ptrdiff_t(levels));
    f.residentBytes = s.residentBytes;
    f.loadsInFlight = s.loadsInFlight;
    f.queued = s.queued;
    return f;
}

// The path camera whose eye is farthest from the first one: the jump target for time-to-full-detail.
std::size_t farthestCamera(const std::vector<Camera>& cameras) {
    std::size_t best = 0;
    double bestD = -1.0;
    for (std::size_t i = 0; i < cameras.size(); ++i) {
        const double d = glm::length(cameras[i].eye - cameras[0].eye);
        if (d > bestD) bestD = d, best = i;
    }
    return best;
}
} // namespace

TilesetViewOptions runViewOptions(const BenchSetup& setup, const RunConfig& config) {
    TilesetViewOptions o = setup.viewOptions;
    o.debug = DebugView::None;
    o.lod.metric = LodMetric::ScreenPixels;
    o.lod.pixelThreshold = config.tau;
    if (config.kind != citylod::bench::RunKind::Lod) {
        o.stream.byteBudget = std::numeric_limits<std::size_t>::max();
        o.lod.preloadAncestors = false;
    }
    if (config.kind == citylod::bench::RunKind::FullDetail) {
        o.lod.cull = false;
        o.occlusionCulling = false;  // full detail means every leaf drawn
        o.lod.maxDrawLevel = 0;
    } else if (config.kind == citylod::bench::RunKind::ConflationOnly) {
        o.lod.maxDrawLevel = 1;
    }
    return o;
}

SettleMeasure settleView(TilesetView& view, Platform& p, const Camera& camera, const RenderSettings& settings,
                         double timeoutSeconds, bool fast) {
    // Fast: a settle that is not measured (baselines, fidelity shots) uploads for up to 200 ms per frame and
    // keeps more loads queued, so full detail does not take one frame per tile; the options come back after.
    const TilesetViewOptions before = view.options();
    if (fast) {
        TilesetViewOptions quick = before;
        quick.stream.uploadBudgetMs = std::max(before.stream.uploadBudgetMs, 200.0);
        quick.lod.maxLoadsInFlight = std::max<std::uint32_t>(before.lod.maxLoadsInFlight, 64);
        view.setOptions(quick);
    }
    SettleMeasure m;
    const auto start = Clock::now();
    do {
        view.frame(p.drawFramebuffer(), p.framebufferSize(), camera, settings);
        p.present();
        glFinish();
        ++m.frames;
        if (view.settled()) {
            m.complete = true;
            break;
        }
        if (view.stats().loadsInFlight > 0 || view.stats().queued > 0)
            std::this_thread::sleep_for(std::chrono::milliseconds(1));  // workers are decoding
    } while (msSince(start) < timeoutSeconds * 1000.0);
    m.ms = msSince(start);
    if (fast) view.setOptions(before);
    if (!m.complete)
        spdlog::warn("selection not complete after {:.0f} s ({} loads in flight); going on with what is resident",
                     timeoutSeconds, view.stats().loadsInFlight);
    return m;
}

Result<RunResult> runConfiguration(const BenchSetup& setup, const RunConfig& config, bool captureFidelity,
                                   bool captureLevels, RunCaptures& captures) {
    if (setup.cameras.empty()) return makeError(ErrorCode::InvalidInput, "bench: no path frames to draw");
    Platform& p = *setup.platform;
    TilesetViewOptions options = runViewOptions(setup, config);
    auto opened = TilesetView::open(setup.tree, *setup.renderer, options);
    if (!opened) return opened.error();
    TilesetView& view = **opened;
    RunResult result;
    result.config = config;

    // Cold start and jump are measured with the viewer's streaming options for LoD runs; the baselines only
    // need their tiles resident before the path (their load times are not what they measure).
    const bool baseline = config.kind != citylod::bench::RunKind::Lod;
    result.coldStart = settleView(view, p, setup.cameras.front(), setup.settings, setup.settleTimeoutSeconds, baseline);
    const std::size_t far = farthestCamera(setup.cameras);
    result.jump = settleView(view, p, setup.cameras[far], setup.settings, setup.settleTimeoutSeconds, baseline);
    settleView(view, p, setup.cameras.front(), setup.settings, setup.settleTimeoutSeconds, true);
    for (int i = 0; i < setup.warmupFrames; ++i) {
        view.frame(p.drawFramebuffer(), p.framebufferSize(), setup.cameras.front(), setup.settings);
        p.present();
        glFinish();
    }

    result.frames.reserve(setup.cameras.size());
    const std::size_t progressEvery = std::max<std::size_t>(1, setup.cameras.size() / 4);
    for (std::size_t i = 0; i < setup.cameras.size(); ++i) {
        const auto t0 = Clock::now();
        const TilesetFrameStats& s = view.frame(p.drawFramebuffer(), p.framebufferSize(), setup.cameras[i], setup.settings);
        p.present();
        glFinish();  // frame time = until the image is complete
        result.frames.push_back(record(int(i), setup.cameraTimes[i], msSince(t0), s));
        if ((i + 1) % progressEvery == 0)
            spdlog::info("  {}: frame {}/{} ({:.1f} ms, {} triangles)", config.name, i + 1, setup.cameras.size(),
                         result.frames.back().wallMs, result.frames.back().triangles);
    }

    if (captureFidelity) {
        for (int f : setup.fidelityFrames) {
            settleView(view, p, setup.cameras[std::size_t(f)], setup.settings, setup.settleTimeoutSeconds, true);
            auto image = p.readPixels();
            if (!image) return image.error();
            captures.fidelity.push_back(std::move(*image));
        }
    }
    if (captureLevels) {
        TilesetViewOptions levels = options;
        levels.debug = DebugView::Level;
        view.setOptions(levels);
        const std::pair<const char*, const Camera*> shots[] = {{"overview", &setup.overview},
                                                                {"street", &setup.cameras.front()}};
        for (const auto& [name, camera] : shots) {
            settleView(view, p, *camera, setup.settings, setup.settleTimeoutSeconds, true);
            auto image = p.readPixels();
            if (!image) return image.error();
            captures.levelShots.emplace_back(name, std::move(*image));
        }
    }
    return result;
}

} // namespace citylod::cli::bench
