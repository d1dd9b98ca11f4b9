// citylod bench <tileset>: the benchmark harness. Headless (EGL), one process, one platform: calibrates
// the machine's raw triangle and fill rates, then flies the same camera path under the full-detail and
// conflation-only baselines and each pixel threshold, compares sampled frames with full detail (MAE,
// differing pixels, SSIM), and writes report.json, frames.csv, report.md with plots and screenshots.
// Measuring: tools/citylod/bench/BenchRunner.h; definitions and report: citylod/engine/bench/BenchReport.h.

#include "Commands.h"
#include "OpenPlatform.h"
#include "TilesetOptions.h"
#include "bench/BenchRunner.h"

#include "citylod/engine/bench/ImageMetrics.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <memory>
#include <set>
#include <sstream>

namespace citylod::cli {

namespace {
namespace fs = std::filesystem;
using namespace citylod::bench;

struct BenchCliOptions {
    std::string tileset;
    std::string path;
    std::string out = "out/bench";
    int width = 1280, height = 720;
    int frames = 200;
    int warmup = 10;
    std::vector<double> thresholds{60.0, 120.0, 400.0};
    std::vector<std::string> baselines{"full", "conflation"};
    int fidelitySamples = 8;
    int tolerance = 16;
    int worst = 4;
    bool noCalibration = false;
    double settleTimeout = 60.0;
    // 2 GiB of resident tiles by default (the viewer's 512 MiB can be smaller than a district's working set
    // with preloaded ancestors, and then the selection never completes); --memory sets it.
    TilesetCliOptions tiles = [] {
        TilesetCliOptions t;
        t.memoryMiB = 2048.0;
        return t;
    }();
};

std::string utcNow() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char b[32];
    std::strftime(b, sizeof b, "%Y-%m-%d %H:%M:%S UTC", &tm);
    return b;
}

std::string joinNumbers(const std::vector<double>& v) {
    std::ostringstream o;
    for (std::size_t i = 0; i < v.size(); ++i) o << (i ? "," : "") << v[i];
    return o.str();
}

std::string commandLine(const BenchCliOptions& o) {
    std::ostringstream c;
    c << "citylod bench " << o.tileset;
    if (!o.path.empty()) c << " --path " << o.path;
    c << " --frames " << o.frames << " --width " << o.width << " --height " << o.height << " --thresholds "
      << joinNumbers(o.thresholds) << " --baselines ";
    for (std::size_t i = 0; i < o.baselines.size(); ++i) c << (i ? "," : "") << o.baselines[i];
    c << " --out " << o.out;
    return c.str();
}

void fillTilesetMeta(const TileTree& tree, BenchMeta& m) {
    std::map<int, std::set<std::string>> ops;
    for (const TileNode& n : tree.nodes) {
        if (!n.citylod) continue;
        const auto l = std::size_t(std::max(n.citylod->level, 0));
        if (m.nodesPerLevel.size() <= l) {
            m.nodesPerLevel.resize(l + 1, 0);
            m.trianglesPerLevel.resize(l + 1, 0);
        }
        ++m.nodesPerLevel[l];
        m.trianglesPerLevel[l] += n.citylod->triangleCount;
        ops[int(l)].insert(n.citylod->op);
    }
    m.operatorsPerLevel.assign(m.nodesPerLevel.size(), "");
    for (const auto& [l, names] : ops)
        for (const std::string& s : names)
            m.operatorsPerLevel[std::size_t(l)] += (m.operatorsPerLevel[std::size_t(l)].empty() ? "" : ",") + s;
}

std::string tauName(double tau) {
    char b[32];
    std::snprintf(b, sizeof b, "tau%g", tau);
    return b;
}

struct WorstCandidate {
    double ssim = 1.0;
    std::string row;
    std::vector<Image> tiles;
};

Result<void> run(const BenchCliOptions& o) {
    auto viewOptions = o.tiles.toViewOptions();
    if (!viewOptions) return viewOptions.error();
    for (double t : o.thresholds)
        if (!(t > 0.0)) return makeError(ErrorCode::InvalidInput, "--thresholds: every threshold must be > 0 pixels");
    bool wantFull = false, wantConflation = false;
    for (const std::string& b : o.baselines) {
        if (b == "full") wantFull = true;
        else if (b == "conflation") wantConflation = true;
        else if (b != "none")
            return makeError(ErrorCode::InvalidInput, "--baselines " + b + ": expected full, conflation or none");
    }
    auto tree = readTilesetArgument(o.tileset);  // bad input is reported before any GL setup
    if (!tree) return tree.error();
    LodTree lod = makeLodTree(*tree);
    if (auto ok = validateLodTree(lod); !ok) return makeError(ok.error().code, o.tileset + ": " + ok.error().message);
    CameraPath path;
    if (!o.path.empty()) {
        auto read = readCameraPath(o.path);
        if (!read) return read.error();
        path = std::move(*read);
    } else {
        auto made = makeDefaultFlyThrough(lod);
        if (!made) return makeError(made.error().code, o.tileset + ": " + made.error().message);
        path = std::move(*made);
    }

    BenchReport report;
    BenchMeta& meta = report.meta;
    meta.tileset = o.tileset;
    meta.path = o.path.empty() ? "(default fly-through, citylod path)" : o.path;
    meta.command = commandLine(o);
    meta.date = utcNow();
    meta.width = o.width;
    meta.height = o.height;
    meta.frames = o.frames;
    meta.warmupFrames = o.warmup;
    meta.pathSeconds = path.duration();
    meta.tolerance = o.tolerance;
    fillTilesetMeta(*tree, meta);

    auto platform = openHeadless(o.width, o.height, 0);
    if (!platform) return platform.error();
    Platform& p = **platform;
    meta.glRenderer = p.glInfo().renderer;
    meta.glVersion = p.glInfo().version;
    auto renderer = Renderer::create();
    if (!renderer) return renderer.error();

    bench::BenchSetup setup;
    setup.platform = &p;
    setup.renderer = &*renderer;
    setup.tree = *tree;
    setup.viewOptions = *viewOptions;
    setup.warmupFrames = o.warmup;
    setup.settleTimeoutSeconds = o.settleTimeout;
    const Box3 bounds = nodeWorldBox(lod.nodes[lod.root]);
    const double aspect = double(o.width) / o.height;
    const Camera base = frameBox(bounds, aspect, 45.0);
    setup.overview = base;
    fitDepthRange(setup.overview, bounds);
    for (int f = 0; f < o.frames; ++f) {
        const double t = path.startTime() + (o.frames > 1 ? path.duration() * f / (o.frames - 1) : 0.0);
        Camera cam = path.sample(t, base);
        fitDepthRange(cam, bounds);
        setup.cameras.push_back(cam);
        setup.cameraTimes.push_back(t - path.startTime());
    }
    const int samples = std::min(o.fidelitySamples, o.frames);
    for (int s = 0; s < samples; ++s)
        setup.fidelityFrames.push_back(samples > 1 ? int(std::lround(double(s) * (o.frames - 1) / (samples - 1))) : 0);

    if (!o.noCalibration) {
        spdlog::info("calibrating: raw triangle throughput and fill rate");
        auto c = bench::calibrate(p, *renderer);
        if (!c) return c.error();
        report.calibration = *c;
        spdlog::info("  {:.1f} M triangles/s, {:.1f} M pixels/s", c->trianglesPerSecond / 1e6, c->pixelsPerSecond / 1e6);
    }

    std::vector<RunConfig> configs;
    if (wantFull) configs.push_back({"full", "every leaf, no culling, no selection (brute force)", RunKind::FullDetail, 120.0});
    if (wantConflation)
        configs.push_back({"conflation", "LoD at tau=120 over leaves and level-1 conflated groups only", RunKind::ConflationOnly, 120.0});
    for (double t : o.thresholds) {
        char d[96];
        std::snprintf(d, sizeof d, "full pipeline, pixel threshold tau=%g", t);
        configs.push_back({tauName(t), d, RunKind::Lod, t});
    }

    const fs::path outDir = o.out;
    std::error_code ec;
    fs::create_directories(outDir / "images", ec);
    if (ec) return makeError(ErrorCode::Io, (outDir / "images").string() + ": cannot create folder: " + ec.message());

    std::vector<Image> reference;  // full-detail fidelity images
    std::vector<WorstCandidate> candidates;
    const int factor = std::max(1, int(std::ceil(double(o.width) / 426.0)));
    for (const RunConfig& config : configs) {
        spdlog::info("run {}: {}", config.name, config.description);
        bench::RunCaptures cap;
        const bool fidelity = wantFull && !setup.fidelityFrames.empty();
        auto result = bench::runConfiguration(setup, config, fidelity, config.kind == RunKind::Lod, cap);
        if (!result) return result.error();
        report.runs.push_back(std::move(*result));
        if (fidelity && config.kind == RunKind::FullDetail) {
            reference = std::move(cap.fidelity);
        } else if (fidelity && reference.size() == cap.fidelity.size()) {
            FidelityResult fr;
            fr.run = config.name;
            for (std::size_t s = 0; s < cap.fidelity.size(); ++s) {
                auto d = compareImages(reference[s], cap.fidelity[s], o.tolerance);
                if (!d) return d.error();
                const int frame = setup.fidelityFrames[s];
                fr.samples.push_back({frame, setup.cameraTimes[std::size_t(frame)], *d});
                char row[160];
                std::snprintf(row, sizeof row, "%s, frame %d (path %.1f s): SSIM %.3f, MAE %.2f", config.name.c_str(), frame,
                              setup.cameraTimes[std::size_t(frame)], d->ssim, d->meanAbsoluteError);
                candidates.push_back({d->ssim, row,
                                      {downscale(reference[s], factor), downscale(cap.fidelity[s], factor),
                                       downscale(differenceHeatmap(reference[s], cap.fidelity[s]), factor)}});
            }
            report.fidelity.push_back(std::move(fr));
        }
        for (auto& [camera, image] : cap.levelShots) {
            const std::string file = "images/levels-" + config.name + "-" + camera + ".png";
            if (auto w = writePng(outDir / file, image); !w) return w;
            report.levelShots.push_back({file, "Colour by level, tau=" + std::to_string(int(std::lround(config.tau))) +
                                                   " px, " + (camera == "overview" ? "whole district" : "first path camera")});
        }
        const RunSummary s = summarizeRun(report, report.runs.size() - 1);
        spdlog::info("  {}: median {:.2f} ms ({:.1f} FPS), p99 {:.2f} ms, {:.0f} triangles/frame", config.name,
                     s.frameMs.median, s.medianFps, s.frameMs.p99, s.meanTriangles);
    }
    // Level shots grouped by camera, then threshold, so the report shows one camera's switching together.
    std::stable_sort(report.levelShots.begin(), report.levelShots.end(), [](const ReportImage& a, const ReportImage& b) {
        return (a.file.find("overview") != std::string::npos) > (b.file.find("overview") != std::string::npos);
    });

    if (!candidates.empty()) {
        std::stable_sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) { return a.ssim < b.ssim; });
        std::vector<std::vector<Image>> rows;
        for (std::size_t i = 0; i < candidates.size() && int(i) < o.worst; ++i) {
            rows.push_back(std::move(candidates[i].tiles));
            report.contactSheetRows.push_back(candidates[i].row);
        }
        const std::string file = "images/worst-frames.png";
        if (auto w = writePng(outDir / file, contactSheet(rows)); !w) return w;
        report.contactSheet = ReportImage{file, "worst frames"};
    }

    if (auto w = writeBenchReport(report, outDir); !w) return w;
    std::printf("%-12s %10s %10s %10s %10s %9s %10s %12s %8s\n", "run", "median ms", "p95 ms", "p99 ms", "median FPS",
                "x full", "x conflat.", "triangles", "SSIM");
    for (std::size_t i = 0; i < report.runs.size(); ++i) {
        const RunSummary s = summarizeRun(report, i);
        std::printf("%-12s %10.2f %10.2f %10.2f %10.1f %9s %10s %12.0f %8s\n", report.runs[i].config.name.c_str(),
                    s.frameMs.median, s.frameMs.p95, s.frameMs.p99, s.medianFps,
                    s.speedupVsFull ? std::to_string(*s.speedupVsFull).substr(0, 6).c_str() : "-",
                    s.speedupVsConflation ? std::to_string(*s.speedupVsConflation).substr(0, 6).c_str() : "-",
                    s.meanTriangles, s.meanSsim ? std::to_string(*s.meanSsim).substr(0, 5).c_str() : "-");
    }
    if (report.calibration.measured)
        std::printf("calibration: %.1f M triangles/s, %.1f M pixels/s\n", report.calibration.trianglesPerSecond / 1e6,
                    report.calibration.pixelsPerSecond / 1e6);
    std::printf("wrote %s (report.md, report.json, frames.csv, plots/, images/)\n", outDir.string().c_str());
    return {};
}
} // namespace

Command registerBench(CLI::App& app) {
    auto o = std::make_shared<BenchCliOptions>();
    CLI::App* sub = app.add_subcommand(
        "bench", "Benchmark a tileset headless: frame times along a camera path under full-detail and conflation-only "
                 "baselines and each pixel threshold, fidelity (SSIM) against full detail, calibration, and a report");
    sub->add_option("tileset", o->tileset, "3D Tiles tileset: tileset.json or its folder")->required();
    sub->add_option("--path", o->path, "Camera path JSON (citylod path / view --record); default: the default fly-through");
    sub->add_option("-o,--out", o->out, "Output folder: report.md, report.json, frames.csv, plots/, images/")->capture_default_str();
    sub->add_option("--width", o->width, "Viewport width in pixels")->check(CLI::Range(16, 16384))->capture_default_str();
    sub->add_option("--height", o->height, "Viewport height in pixels")->check(CLI::Range(16, 16384))->capture_default_str();
    sub->add_option("--frames", o->frames, "Path frames per run (the path is sampled at evenly spaced times)")
        ->check(CLI::Range(2, 1000000))->capture_default_str();
    sub->add_option("--warmup", o->warmup, "Warm-up frames at the first camera before each run's path")
        ->check(CLI::Range(0, 100000))->capture_default_str();
    sub->add_option("--thresholds", o->thresholds, "Pixel thresholds tau to run, comma-separated")
        ->delimiter(',')->capture_default_str();
    sub->add_option("--baselines,--baseline", o->baselines,
                    "Baselines, comma-separated: full (every leaf, brute force; needed for fidelity and speed-ups), "
                    "conflation (no generalized levels), none")
        ->delimiter(',')->capture_default_str();
    sub->add_option("--fidelity-samples", o->fidelitySamples, "Path frames compared with full detail (0: none)")
        ->check(CLI::Range(0, 10000))->capture_default_str();
    sub->add_option("--tolerance", o->tolerance, "Fidelity: RGB difference above which a pixel counts as differing")
        ->check(CLI::Range(0, 255))->capture_default_str();
    sub->add_option("--worst", o->worst, "Rows of the worst-frames contact sheet")->check(CLI::Range(0, 100))->capture_default_str();
    sub->add_flag("--no-calibration", o->noCalibration, "Skip measuring the raw triangle and fill rates");
    sub->add_option("--settle-timeout", o->settleTimeout, "Seconds to wait for a selection to complete")
        ->check(kPositive)->capture_default_str();
    // Streaming options as in render/view; tau and the metric are set per run by --thresholds.
    sub->add_option("--hysteresis", o->tiles.hysteresis, "Hysteresis as a fraction of the threshold")
        ->check(CLI::Range(0.0, 0.9))->capture_default_str();
    sub->add_option("--upload-budget", o->tiles.uploadBudgetMs, "GPU upload time per frame in milliseconds")
        ->check(kNonNegative)->capture_default_str();
    sub->add_option("--memory", o->tiles.memoryMiB, "LoD runs: resident tile memory budget in MiB (baselines keep every tile)")
        ->check(kPositive)->capture_default_str();
    sub->add_option("--workers", o->tiles.workers, "Decoding threads")->check(CLI::Range(1u, 64u))->capture_default_str();
    sub->add_option("--max-loads", o->tiles.maxLoads, "Tile loads in flight at most")
        ->check(CLI::Range(1u, 1024u))->capture_default_str();
    sub->add_option("--occlusion", o->tiles.occlusion, "Occlusion culling in the LoD and conflation runs, on or off "
                                                       "(the full-detail baseline never culls: every leaf is drawn)")
        ->capture_default_str();
    sub->footer("Frame time is wall clock until glFinish. Speed-ups are medians of per-frame ratios against the "
                "baseline for the same camera, measured in the same run. See docs/benchmarks.md.");
    return [o] { return run(*o); };
}

} // namespace citylod::cli
