// citylod render: draw a model or a streamed tileset headless (EGL) from one camera and write a PNG;
// optional repeated frames give frame timings. Tilesets wait until the selection is complete (no loads in
// flight, every wanted node resident) before the frames that count; --path renders an image sequence
// through the same TilesetView the viewer uses.

#include "Commands.h"
#include "OpenPlatform.h"
#include "SceneSource.h"

#include "TilesetOptions.h"
#include "citylod/engine/CameraPath.h"
#include "citylod/engine/Platform.h"
#include "citylod/engine/Renderer.h"
#include "citylod/engine/Section.h"
#include "citylod/engine/SectionGizmo.h"
#include "citylod/engine/Stats.h"
#include "citylod/engine/TilesetView.h"
#include "citylod/engine/bench/ImageMetrics.h"

#include <epoxy/gl.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <thread>

namespace citylod::cli {

namespace {
struct RenderOptions {
    std::string model;
    std::string out = "out/render.png";
    int width = 1280;
    int height = 720;
    std::string camera;
    double fov = 45.0;
    int frames = 1;
    int msaa = 0;
    bool noTextures = false;
    bool wireframe = false;
    double fog = 0.0;
    // Tilesets only.
    TilesetCliOptions tiles;
    std::string path;
    bool settleEach = false;
    int repeat = 1;  // with --settle-each: timed frames per camera, their median kept
    bool noImages = false;
    std::string frameLog;
    double realtime = -1.0;  // < 0: off; 0: the whole path; > 0: its first `realtime` seconds
    double warmup = 10.0;    // seconds of path whose frames the pacing line excuses
    double settleTimeout = 120.0;
    // Sections.
    std::vector<std::string> sections;
    std::string sectionBox;
    std::string sectionOrigin = "world";
    bool noCaps = false;
    bool noHatch = false;
    bool sectionHandles = false;
    int sectionHighlight = 0;  // 1-based plane or box face; 0: none
};

// --section plane:nx,ny,nz,d (repeatable) and --section-box minx,miny,minz,maxx,maxy,maxz, given relative
// to `origin` (world metres, from --section-origin) -> the state in world terms.
Result<SectionState> sectionFromOptions(const RenderOptions& o, const glm::dvec3& origin = glm::dvec3(0.0)) {
    SectionState st;
    st.caps = !o.noCaps;
    st.hatching = !o.noHatch;
    std::vector<Box3> boxes;  // handles draw a box when it is the whole section
    for (const std::string& text : o.sections) {
        if (text.rfind("box:", 0) == 0) {
            auto box = parseSectionBox(text);
            if (!box) return makeError(box.error().code, "--section: " + box.error().message);
            box->min += origin;
            box->max += origin;
            boxes.push_back(*box);
            for (const Plane& p : sectionBoxPlanes(*box))
                if (auto ok = addSectionPlane(st, p); !ok) return makeError(ok.error().code, "--section: " + ok.error().message);
            continue;
        }
        auto plane = parseSectionPlane(text);
        if (!plane) return makeError(plane.error().code, "--section: " + plane.error().message);
        if (auto ok = addSectionPlane(st, planeFromOrigin(*plane, origin)); !ok)
            return makeError(ok.error().code, "--section: " + ok.error().message);
    }
    if (!o.sectionBox.empty()) {
        auto box = parseSectionBox(o.sectionBox);
        if (!box) return makeError(box.error().code, "--section-box: " + box.error().message);
        box->min += origin;
        box->max += origin;
        boxes.push_back(*box);
        for (const Plane& p : sectionBoxPlanes(*box))
            if (auto ok = addSectionPlane(st, p); !ok) return makeError(ok.error().code, "--section-box: " + ok.error().message);
    }
    st.handles = o.sectionHandles;
    if (boxes.size() == 1 && st.planes.size() == 6) st.box = boxes.front();
    if (o.sectionHighlight != 0) {
        const int count = st.box ? 6 : int(st.planes.size());
        if (!o.sectionHandles) return makeError(ErrorCode::InvalidInput, "--section-highlight needs --section-handles");
        if (o.sectionHighlight < 1 || o.sectionHighlight > count)
            return makeError(ErrorCode::InvalidInput, "--section-highlight " + std::to_string(o.sectionHighlight) +
                                                          ": expected 1 to " + std::to_string(count) +
                                                          (st.box ? " (a box face)" : " (a section plane)"));
        st.activeHandle = o.sectionHighlight - 1;
    }
    return st;
}

// Checks --section and --section-origin before any GL work (bad input fails fast); "center" needs the
// model's bounds, so only its spelling is checked here.
Result<void> checkSectionOptions(const RenderOptions& o) {
    if (o.sectionOrigin != "center" && o.sectionOrigin != "centre")
        if (auto origin = parseSectionOrigin(o.sectionOrigin, Box3{}); !origin)
            return makeError(origin.error().code, "--section-origin: " + origin.error().message);
    auto st = sectionFromOptions(o);
    if (!st) return st.error();
    return {};
}

// The section planes in world terms once the model's bounds are known, and a description of where they
// lie, so a plane that misses the model (a common slip: the world origin of a tileset is its builder's
// choice) is reported instead of silently cutting nothing.
Result<SectionState> resolveSection(const RenderOptions& o, const Box3& bounds) {
    auto origin = parseSectionOrigin(o.sectionOrigin, bounds);
    if (!origin) return makeError(origin.error().code, "--section-origin: " + origin.error().message);
    auto st = sectionFromOptions(o, *origin);
    if (!st || !st->active()) return st;
    std::printf("section frame: world metres, x east, y north, z up (the frame of --camera); origin %s = (%.3f, %.3f, "
                "%.3f); model bounds x [%.3f, %.3f], y [%.3f, %.3f], z [%.3f, %.3f]\n",
                o.sectionOrigin.c_str(), origin->x, origin->y, origin->z, bounds.min.x, bounds.max.x, bounds.min.y,
                bounds.max.y, bounds.min.z, bounds.max.z);
    for (std::size_t i = 0; i < st->planes.size(); ++i) {
        const Plane& p = st->planes[i];
        const PlaneSide side = classify(p, bounds);
        std::printf("  plane %zu: %.4f x + %.4f y + %.4f z + %.3f = 0 (world), %s\n", i + 1, p.normal.x, p.normal.y,
                    p.normal.z, p.d,
                    side == PlaneSide::Crossing ? "crosses the model's bounds"
                    : side == PlaneSide::Kept   ? "keeps all of the model"
                                                : "cuts all of the model away");
        if (side != PlaneSide::Crossing)
            spdlog::warn("section plane {} does not cross the model's bounds (it {}); planes are in world metres "
                         "relative to --section-origin ({}): try --section-origin center",
                         i + 1, side == PlaneSide::Kept ? "keeps everything" : "cuts everything away", o.sectionOrigin);
    }
    return st;
}

void printSection(const SectionState& section, const FrameStats& stats) {
    if (!section.active()) return;
    std::printf("section: %zu planes, %zu caps drawn, %zu open features cut without a cap\n", section.planes.size(),
                stats.sectionCaps, stats.sectionOpenFeatures);
}

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Frames until the selection is complete (nothing wanted, nothing in flight) or the time limit passes.
int settle(TilesetView& view, Platform& p, const Camera& camera, const RenderSettings& settings, double timeoutSeconds) {
    const auto start = Clock::now();
    int frames = 0;
    do {
        view.frame(p.drawFramebuffer(), p.framebufferSize(), camera, settings);
        p.present();
        ++frames;
        if (view.settled()) return frames;
        if (view.stats().loadsInFlight > 0 || view.stats().queued > 0 || view.stats().refreshing > 0)
            std::this_thread::sleep_for(std::chrono::milliseconds(1));  // workers are decoding
    } while (msSince(start) < timeoutSeconds * 1000.0);
    spdlog::warn("selection not complete after {:.0f} s ({} loads in flight); drawing what is resident",
                 timeoutSeconds, view.stats().loadsInFlight);
    return frames;
}

void printTilesetFrame(const TilesetFrameStats& s) {
    std::printf("drawn %u nodes (", s.drawnNodes);
    bool first = true;
    for (int l = 0; l < kStatLevels; ++l) {
        if (!s.nodesPerLevel[std::size_t(l)]) continue;
        std::printf("%slevel %d: %u", first ? "" : ", ", l, s.nodesPerLevel[std::size_t(l)]);
        first = false;
    }
    std::printf("), %zu triangles, %zu draws (%zu index runs), resident %.2f MiB in %u tiles, %u loads in flight, %llu failed\n",
                s.render.triangles + s.render.backFacingTriangles, s.render.draws, s.render.runs,
                double(s.residentBytes) / (1024.0 * 1024.0), s.residentTiles,
                s.loadsInFlight, static_cast<unsigned long long>(s.failedTiles));
    if (s.render.backFacingTriangles > 0)
        std::printf("facing away: %zu of those triangles left out before drawing (whole facing classes behind the eye), %zu handed to GL\n",
                    s.render.backFacingTriangles, s.render.triangles);
    if (s.occludedNodes > 0 || s.occlusionMs > 0.0)
        std::printf("occlusion culling: %u of the %u nodes hidden (%llu triangles not drawn); depth read-back %.2f ms, box tests %.2f ms\n",
                    s.occludedNodes, s.drawnNodes, static_cast<unsigned long long>(s.occludedTriangles), s.occlusionMs,
                    s.occlusionTestMs);
    if (s.thresholdScale > 1.0)
        std::printf("frame budget: the threshold is %.2fx its setting this frame\n", s.thresholdScale);
}

// How much --frame-budget coarsened the path: on how many frames it raised the threshold, and how far.
void printFrameBudget(const std::vector<double>& scales, const TilesetViewOptions& options) {
    std::size_t raised = 0, halfAgain = 0;
    double highest = 1.0;
    for (double s : scales) {
        raised += s > 1.0;
        halfAgain += s >= 1.5;
        highest = std::max(highest, s);
    }
    const bool pixels = options.lod.metric == LodMetric::ScreenPixels;
    const double threshold = pixels ? options.lod.pixelThreshold : options.lod.sseThreshold;
    const double share = scales.empty() ? 0.0 : 100.0 / double(scales.size());
    std::printf("frame budget %g ms: the threshold was raised on %zu of the %zu frames (%.2f %%), on %zu (%.2f %%) by 1.5x "
                "or more, at most %.2fx (%s %g instead of %g)\n",
                options.frameBudget.budgetMs, raised, scales.size(), share * double(raised), halfAgain,
                share * double(halfAgain), highest, pixels ? "tau" : "SSE", threshold * highest, threshold);
}

// What decoding took from the cores along the path: the worker threads' CPU time, per frame and in all,
// against the wall time played (on two cores it is time the frames did not get; --decode-share paces it).
void printDecoding(const std::vector<double>& workerMsPerFrame, double wallSeconds, double coreShare) {
    double total = 0.0, most = 0.0;
    std::size_t busy = 0;
    for (double ms : workerMsPerFrame) {
        total += ms;
        most = std::max(most, ms);
        busy += ms > 0.0;
    }
    std::printf("decoding: the worker threads used %.1f s of CPU over %.1f s (%.1f %% of one core), during %zu of the "
                "%zu frames, at most %.1f ms in one frame",
                total / 1000.0, wallSeconds, wallSeconds > 0.0 ? 0.1 * total / wallSeconds : 0.0, busy,
                workerMsPerFrame.size(), most);
    if (coreShare > 0.0) std::printf("; paced at %g of a core (--decode-share)", coreShare);
    std::printf("\n");
}

// Issue 7's pacing target, as the frame log would show it: frames after the warm-up over 3x the median.
void printFramePacing(const FramePacing& p, double warmupSeconds) {
    if (p.framesAfterWarmup == 0) {
        std::printf("frame pacing: no frame after the first %.1f s of path (--warmup)\n", warmupSeconds);
        return;
    }
    std::printf("frame pacing: %zu of the %zu frames after the first %.1f s (%.2f %%) took over 3x the median (%.2f ms)",
                p.framesOver, p.framesAfterWarmup, warmupSeconds, 100.0 * double(p.framesOver) / double(p.framesAfterWarmup),
                p.limitMs);
    if (p.framesOver > 0) std::printf(", between %.1f and %.1f s of path", p.firstOverSeconds, p.lastOverSeconds);
    std::printf("; the slowest %.2f ms (%.2fx the median) at %.1f s\n", p.worstMs, p.medianMs > 0 ? p.worstMs / p.medianMs : 0.0,
                p.worstAtSeconds);
}

Result<void> runTileset(const RenderOptions& o) {
    if (o.realtime >= 0.0 && o.path.empty())
        return makeError(ErrorCode::InvalidInput, "--realtime needs --path (it plays a camera path)");
    if (o.realtime >= 0.0 && o.settleEach)
        return makeError(ErrorCode::InvalidInput, "--realtime and --settle-each exclude each other: real time "
                                                  "does not wait for tiles");
    if (o.tiles.frameBudgetMs > 0.0 && o.realtime < 0.0)
        return makeError(ErrorCode::InvalidInput, "--frame-budget needs --realtime: it reads the wall time between "
                                                  "frames, which the other modes spend settling and writing images");
    if (o.repeat > 1 && !o.settleEach)
        return makeError(ErrorCode::InvalidInput, "--repeat needs --settle-each (it times a held camera after its "
                                                  "selection completed)");
    auto viewOptions = o.tiles.toViewOptions();
    if (!viewOptions) return viewOptions.error();
    if (auto ok = checkSectionOptions(o); !ok) return ok;
    auto tree = readTilesetArgument(o.model);  // bad input is reported before any GL setup
    if (!tree) return tree.error();
    std::optional<CameraPath> cameraPath;
    if (!o.path.empty()) {
        auto read = readCameraPath(o.path);
        if (!read) return read.error();
        cameraPath = std::move(*read);
    }
    auto platform = openHeadless(o.width, o.height, o.msaa);
    if (!platform) return platform.error();
    auto& p = **platform;
    auto renderer = Renderer::create();
    if (!renderer) return renderer.error();
    auto view = TilesetView::open(std::move(*tree), *renderer, *viewOptions);
    if (!view) return view.error();
    TilesetView& v = **view;
    const Box3 bounds = v.bounds();
    auto section = resolveSection(o, bounds);
    if (!section) return section.error();

    RenderSettings settings;
    settings.textures = !o.noTextures;
    settings.wireframe = o.wireframe;
    settings.fogDensity = float(o.fog);
    settings.section = *section;
    const double aspect = double(o.width) / o.height;
    Camera base = frameBox(bounds, aspect, o.fov);

    if (cameraPath) {
        const std::filesystem::path outDir = o.out;
        std::error_code ec;
        if (!o.noImages) std::filesystem::create_directories(outDir, ec);
        if (ec) return makeError(ErrorCode::Io, outDir.string() + ": cannot create folder: " + ec.message());
        std::vector<double> wall, pathAt;  // per frame: time (ms) and where on the path (s)
        std::vector<double> thresholdScale;  // per frame: the frame budget's factor (1 without --frame-budget)
        std::vector<double> workerMs;        // per frame: CPU time the decoding threads used during it
        wall.reserve(std::size_t(o.frames));
        // One CSV row per frame, flushed as it happens, so a long or stalled run can be watched live.
        std::FILE* log = nullptr;
        if (!o.frameLog.empty()) {
            log = std::fopen(o.frameLog.c_str(), "w");
            if (!log) return makeError(ErrorCode::Io, o.frameLog + ": cannot write the frame log");
            std::fprintf(log, "frame,path_s,wall_ms,frame_cpu_ms,select_ms,upload_ms,triangles,draws,nodes,"
                              "resident_mib,loads_in_flight,queued,max_level,occluded_nodes,occluded_triangles,"
                              "readback_ms,occlusion_test_ms,facing_away_triangles,index_runs,worker_cpu_ms,fading_in,fading_out,"
                              "changed_share,threshold_scale\n");
        }
        struct CloseLog { std::FILE* f; ~CloseLog() { if (f) std::fclose(f); } } closeLog{log};
        // --realtime: each frame shows the camera where the path has it after the wall-clock time elapsed
        // since the first frame, as a viewer flying the path does, so streaming gets the time it would get.
        const bool realtime = o.realtime >= 0.0;
        std::optional<Image> previousImage;
        const double playSeconds = realtime && o.realtime > 0.0 ? std::min(o.realtime, cameraPath->duration())
                                                                : cameraPath->duration();
        const auto playStart = Clock::now();
        const int frameCount = realtime ? std::numeric_limits<int>::max() : o.frames;
        int framesDrawn = 0;
        for (int f = 0; f < frameCount; ++f) {
            const double elapsed = msSince(playStart) / 1000.0;
            if (realtime && elapsed > playSeconds) break;
            const double t = cameraPath->startTime() +
                             (realtime       ? elapsed
                              : o.frames > 1 ? cameraPath->duration() * f / (o.frames - 1)
                                             : 0.0);
            ++framesDrawn;
            Camera cam = cameraPath->sample(t, base);
            fitDepthRange(cam, bounds);
            if (o.settleEach) {
                settle(v, p, cam, settings, o.settleTimeout);
                glFinish();  // the settling frames' raster is queued: the timed frame must not wait for it
            }
            // --repeat: the held camera is timed that many times and the median kept, so one slow frame
            // on a noisy machine does not decide the camera's number.
            std::vector<double> held;
            const double workerCpuBefore = v.streamer().workerCpuSeconds();
            for (int r = 0; r < std::max(1, o.settleEach ? o.repeat : 1); ++r) {
                const auto t0 = Clock::now();
                v.frame(p.drawFramebuffer(), p.framebufferSize(), cam, settings);
                p.present();
                glFinish();
                held.push_back(msSince(t0));
            }
            std::nth_element(held.begin(), held.begin() + std::ptrdiff_t(held.size() / 2), held.end());
            wall.push_back(held[held.size() / 2]);
            pathAt.push_back(t - cameraPath->startTime());
            thresholdScale.push_back(v.stats().thresholdScale);
            // Decoding on the worker threads during this frame: on a machine with as many cores as
            // llvmpipe has threads, it is CPU time the frame did not get (docs/benchmarks.md, session 10).
            const double workerCpuMs = 1000.0 * (v.streamer().workerCpuSeconds() - workerCpuBefore);
            workerMs.push_back(workerCpuMs);
            // With images: the share of pixels that changed by more than 32 levels since the last frame,
            // which is where LoD switches pop (and what --cross-fade spreads over frames); -1 without.
            double changed = -1.0;
            std::optional<Image> image;
            if (!o.noImages) {
                auto read = p.readPixels();
                if (!read) return read.error();
                if (previousImage)
                    if (auto d = bench::pixelDifference(*previousImage, *read, 32)) changed = d->shareOverTolerance;
                image = std::move(*read);
            }
            if (log) {
                const TilesetFrameStats& s = v.stats();
                int maxLevel = 0;
                for (int l = 0; l < kStatLevels; ++l)
                    if (s.nodesPerLevel[std::size_t(l)]) maxLevel = l;
                std::fprintf(log, "%d,%.3f,%.3f,%.3f,%.3f,%.3f,%zu,%zu,%u,%.1f,%u,%u,%d,%u,%llu,%.3f,%.3f,%zu,%zu,%.3f,%u,%u,%.5f,%.4f\n", f,
                             t - cameraPath->startTime(), wall.back(), s.frameCpuMs, s.selectMs, s.uploadMs,
                             s.render.triangles + s.render.backFacingTriangles, s.render.draws, s.drawnNodes,
                             double(s.residentBytes) / (1024.0 * 1024.0),
                             s.loadsInFlight, s.queued, maxLevel, s.occludedNodes,
                             static_cast<unsigned long long>(s.occludedTriangles), s.occlusionMs, s.occlusionTestMs,
                             s.render.backFacingTriangles, s.render.runs, workerCpuMs, s.fadingIn, s.fadingOut, changed,
                             s.thresholdScale);
                std::fflush(log);
            }
            if (!image) continue;
            char name[32];
            std::snprintf(name, sizeof name, "frame_%05d.png", f);
            if (auto w = writePng(outDir / name, *image); !w) return w;
            previousImage = std::move(image);
        }
        const TimingSummary ws = summarize(wall);
        printTilesetFrame(v.stats());
        printSection(settings.section, v.stats().render);
        std::printf("path %s: %d frames over %.1f s of path%s, frame time: mean %.2f ms, median %.2f ms, p95 %.2f ms,"
                    " max %.2f ms (%.1f FPS median)\n",
                    o.path.c_str(), framesDrawn, realtime ? playSeconds : cameraPath->duration(),
                    realtime ? " played in real time" : "", ws.mean, ws.median, ws.p95, ws.max,
                    ws.median > 0 ? 1000.0 / ws.median : 0.0);
        printFramePacing(framePacing(wall, pathAt, o.warmup), o.warmup);
        if (v.options().frameBudget.budgetMs > 0.0) printFrameBudget(thresholdScale, v.options());
        printDecoding(workerMs, msSince(playStart) / 1000.0, v.options().stream.decodeCoreShare);
        if (!o.noImages) std::printf("wrote %d frames to %s\n", framesDrawn, outDir.string().c_str());
        return {};
    }

    Camera camera = base;
    if (!o.camera.empty()) {
        auto c = parseCamera(o.camera, base);
        if (!c) return c.error();
        camera = *c;
    }
    fitDepthRange(camera, bounds);
    const auto settleStart = Clock::now();
    const int settleFrames = settle(v, p, camera, settings, o.settleTimeout);
    const double settleMs = msSince(settleStart);
    std::vector<double> wall, gpu;
    for (int f = 0; f < o.frames; ++f) {
        const auto t0 = Clock::now();
        const TilesetFrameStats& s = v.frame(p.drawFramebuffer(), p.framebufferSize(), camera, settings);
        p.present();
        glFinish();
        wall.push_back(msSince(t0));
        if (s.render.gpuMs) gpu.push_back(*s.render.gpuMs);
    }
    auto image = p.readPixels();
    if (!image) return image.error();
    if (auto w = writePng(o.out, *image); !w) return w;
    const TimingSummary ws = summarize(wall);
    std::printf("%s: %zu tiles, selection complete after %d frames (%.0f ms)\n", o.model.c_str(), v.tree().nodes.size(),
                settleFrames, settleMs);
    printTilesetFrame(v.stats());
    printSection(settings.section, v.stats().render);
    std::printf("frame time over %zu frames: mean %.2f ms, median %.2f ms, p95 %.2f ms, min %.2f ms, max %.2f ms"
                " (%.1f FPS median)\n",
                ws.count, ws.mean, ws.median, ws.p95, ws.min, ws.max, ws.median > 0 ? 1000.0 / ws.median : 0.0);
    std::printf("wrote %s\n", o.out.c_str());
    return {};
}

Result<void> run(const RenderOptions& o) {
    if (isTilesetArgument(o.model)) return runTileset(o);
    if (!o.path.empty()) return makeError(ErrorCode::InvalidInput, "--path needs a tileset (tileset.json or its folder)");
    if (auto ok = checkSectionOptions(o); !ok) return ok;
    auto scene = loadSceneArgument(o.model);
    if (!scene) return scene.error();
    if (scene->primitives.empty()) return makeError(ErrorCode::InvalidInput, o.model + ": contains no triangles to draw");
    auto section = resolveSection(o, scene->bounds);
    if (!section) return section.error();

    auto platform = openHeadless(o.width, o.height, o.msaa);
    if (!platform) return platform.error();
    auto& p = **platform;

    const double aspect = double(o.width) / o.height;
    Camera camera = frameBox(scene->bounds, aspect, o.fov);
    if (!o.camera.empty()) {
        auto c = parseCamera(o.camera, camera);
        if (!c) return c.error();
        camera = *c;
        fitDepthRange(camera, scene->bounds);
    }

    auto renderer = Renderer::create();
    if (!renderer) return renderer.error();
    const auto uploadStart = std::chrono::steady_clock::now();
    // Prepared (CPU) and copied (GL) apart, as tile streaming does it: the two halves are reported.
    PreparedModel prepared = Renderer::prepare(*scene);
    const double prepareMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - uploadStart).count();
    GpuModel model = renderer->upload(std::move(prepared));
    glFinish();
    const double uploadMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - uploadStart).count() - prepareMs;

    RenderSettings settings;
    settings.textures = !o.noTextures;
    settings.wireframe = o.wireframe;
    settings.fogDensity = float(o.fog);
    settings.section = *section;
    std::vector<double> wall, gpu;
    FrameStats last;
    const GpuModel* const drawn[] = {&model};
    for (int f = 0; f < o.frames; ++f) {
        const auto t0 = std::chrono::steady_clock::now();
        renderer->beginFrame(p.drawFramebuffer(), p.framebufferSize(), camera, settings);
        renderer->draw(model);
        if (auto ok = renderer->drawSectionCaps(drawn); !ok) return ok;
        if (settings.section.handles)
            for (const HandleLines& h : sectionHandleLines(settings.section, scene->bounds))
                renderer->drawLines(h.segments, h.color, true);
        last = renderer->endFrame();
        p.present();
        glFinish();  // frame time = until the image is complete, as a viewer would see it
        wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        if (last.gpuMs) gpu.push_back(*last.gpuMs);
    }
    if (auto t = renderer->finishAndCollectGpuTime()) gpu.push_back(*t);

    auto image = p.readPixels();
    if (!image) return image.error();
    if (auto w = writePng(o.out, *image); !w) return w;

    const TimingSummary ws = summarize(wall);
    const TimingSummary gs = summarize(gpu);
    std::printf("%s: %zu triangles, %zu draws, %dx%d, prepare %.1f ms (CPU), upload %.1f ms (GL)\n", o.model.c_str(),
                last.triangles + last.backFacingTriangles, last.draws, o.width, o.height, prepareMs, uploadMs);
    if (last.backFacingTriangles > 0)
        std::printf("facing away: %zu of those triangles left out before drawing, %zu handed to GL\n", last.backFacingTriangles,
                    last.triangles);
    std::printf("frame time over %zu frames: mean %.2f ms, median %.2f ms, p95 %.2f ms, min %.2f ms, max %.2f ms"
                " (%.1f FPS median)\n",
                ws.count, ws.mean, ws.median, ws.p95, ws.min, ws.max, ws.median > 0 ? 1000.0 / ws.median : 0.0);
    printSection(settings.section, last);
    if (gs.count) std::printf("GPU time (timer queries, %zu frames): mean %.2f ms, median %.2f ms\n", gs.count, gs.mean, gs.median);
    std::printf("wrote %s\n", o.out.c_str());
    return {};
}
} // namespace

Command registerRender(CLI::App& app) {
    auto o = std::make_shared<RenderOptions>();
    CLI::App* sub = app.add_subcommand("render", "Draw a model headless (EGL, no display needed) and write a PNG");
    sub->add_option("model", o->model, std::string(kModelArgumentHelp) + ", or a 3D Tiles tileset (tileset.json or its folder)")
        ->required();
    sub->add_option("-o,--out", o->out, "PNG file to write (folders are created); with --path, the folder for the frames")
        ->capture_default_str();
    sub->add_option("--width", o->width, "Image width in pixels")->check(CLI::Range(16, 16384))->capture_default_str();
    sub->add_option("--height", o->height, "Image height in pixels")->check(CLI::Range(16, 16384))->capture_default_str();
    sub->add_option("--camera", o->camera,
                    "Camera as eye,target[,up] in world metres (z up): ex,ey,ez,tx,ty,tz[,ux,uy,uz]; "
                    "default frames the whole model from the south-west");
    sub->add_option("--fov", o->fov, "Vertical field of view in degrees")->check(CLI::Range(1.0, 170.0))->capture_default_str();
    sub->add_option("--frames", o->frames, "Frames to draw (the last one is written); more give stabler timings")
        ->check(CLI::Range(1, 100000))->capture_default_str();
    sub->add_option("--msaa", o->msaa, "Multisample anti-aliasing samples (0 = off)")->check(CLI::Range(0, 16))->capture_default_str();
    sub->add_option("--fog", o->fog, "Fog density per metre (0 = off)")->check(kNonNegative)->capture_default_str();
    sub->add_flag("--no-textures", o->noTextures, "Draw every material in its flat colour");
    sub->add_flag("--wireframe", o->wireframe, "Draw triangle edges only");
    addTilesetOptions(*sub, o->tiles);
    sub->add_option("--path", o->path, "Tilesets: camera path JSON (citylod path); renders --frames images spread "
                                       "evenly over it into the --out folder");
    sub->add_flag("--settle-each", o->settleEach, "With --path: wait for each frame's selection to complete");
    sub->add_option("--repeat", o->repeat,
                    "With --settle-each: time each camera this many frames and report their median as its "
                    "frame time (steadier on a noisy machine; the frame log's other columns are the last frame's)")
        ->check(CLI::Range(1, 1000));
    sub->add_flag("--no-images", o->noImages, "With --path: measure frame times only, write no images");
    sub->add_option("--realtime", o->realtime,
                    "With --path: play the path in real time for this many seconds (0: all of it): each frame shows "
                    "where the camera is after the wall-clock time elapsed, as in the viewer, so tiles stream as they "
                    "would for a user; --frames is ignored")
        ->check(kNonNegative);
    sub->add_option("--warmup", o->warmup,
                    "With --path: seconds at the start of the path whose frames the frame-pacing line leaves out "
                    "(the first views stream then); it counts the later frames over 3x the median frame time")
        ->check(kNonNegative)->capture_default_str();
    sub->add_option("--frame-log", o->frameLog,
                    "With --path: write one CSV row per frame (wall and CPU ms, selection, uploads, triangles, draws, "
                    "nodes, resident MiB, loads in flight, occlusion, triangles left out as facing away, index runs, CPU ms "
                    "of the decoding threads during the frame, nodes fading in and out, share of pixels changed by more "
                    "than 32 levels since the previous frame or -1 with --no-images, the --frame-budget factor on the "
                    "threshold), flushed per frame");
    sub->add_option("--settle-timeout", o->settleTimeout, "Tilesets: seconds to wait for the selection to complete")
        ->check(kPositive)->capture_default_str();
    sub->add_option("--section", o->sections,
                    "Section plane plane:nx,ny,nz,d (keeps n.x + d >= 0, cuts the rest away) or "
                    "box:minx,miny,minz,maxx,maxy,maxz; repeatable, six planes at most. Coordinates: world metres "
                    "(x east, y north, z up: the frame of --camera; a geocentric tileset is placed in east-north-up "
                    "metres at its origin) relative to --section-origin. Closed volumes get caps coloured by class "
                    "(building body red, room yellow, furniture blue) with a hatch in plane space. The run prints "
                    "the model's bounds and where each plane lies");
    sub->add_option("--section-box", o->sectionBox,
                    "Section box minx,miny,minz,maxx,maxy,maxz (relative to --section-origin): keeps what is inside "
                    "(six planes)");
    sub->add_option("--section-origin", o->sectionOrigin,
                    "Origin of --section and --section-box coordinates: world (the world origin; a citylod build puts "
                    "it at the model's south-west base corner), center (the centre of the model's bounds at their "
                    "bottom: plane:1,0,0,0 cuts through the middle, plane:0,0,-1,4 keeps the lowest 4 m) or x,y,z")
        ->capture_default_str();
    sub->add_flag("--no-caps", o->noCaps, "With sections: clip only, draw no caps");
    sub->add_flag("--no-hatch", o->noHatch, "With sections: caps in flat class colours, no hatch lines");
    sub->add_flag("--section-handles", o->sectionHandles,
                  "With sections: draw the viewer's handles over the image (cyan): each plane's outline within the "
                  "model's bounds with a normal arrow into the kept side, or the section box's edges and face marks");
    sub->add_option("--section-highlight", o->sectionHighlight,
                    "With --section-handles: draw handle N (1-based plane, or box face +x -x +y -y +z -z) in the "
                    "viewer's active colour (amber)");
    return [o] { return run(*o); };
}

} // namespace citylod::cli
