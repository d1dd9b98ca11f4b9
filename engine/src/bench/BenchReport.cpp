// Benchmark summaries and report writing (contract in citylod/engine/bench/BenchReport.h). The report
// layout follows what seed 002 §4 shows for its fly-through (frame time along the path with and without
// LoD, Fig. 20), plus what the issue asks to make each stage's contribution visible.

#include "citylod/engine/bench/BenchReport.h"

#include "citylod/core/FileIo.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace citylod::bench {

const char* runKindName(RunKind kind) {
    switch (kind) {
    case RunKind::FullDetail: return "full-detail";
    case RunKind::ConflationOnly: return "conflation-only";
    case RunKind::Lod: return "lod";
    }
    return "lod";
}

std::optional<double> medianPairRatio(const std::vector<FrameRecord>& base, const std::vector<FrameRecord>& run) {
    const std::size_t n = std::min(base.size(), run.size());
    std::vector<double> r;
    for (std::size_t i = 0; i < n; ++i)
        if (run[i].wallMs > 0.0) r.push_back(base[i].wallMs / run[i].wallMs);
    if (r.empty()) return std::nullopt;
    return summarize(r).median;
}

std::optional<std::size_t> findRun(const BenchReport& report, RunKind kind, double tau) {
    for (std::size_t i = 0; i < report.runs.size(); ++i) {
        const RunConfig& c = report.runs[i].config;
        if (c.kind == kind && (kind != RunKind::Lod || std::abs(c.tau - tau) < 1e-9)) return i;
    }
    return std::nullopt;
}

RunSummary summarizeRun(const BenchReport& report, std::size_t index) {
    const RunResult& run = report.runs[index];
    RunSummary s;
    std::vector<double> wall, cpu, gpu, fps, triRate;
    double tris = 0, draws = 0;
    for (const FrameRecord& f : run.frames) {
        wall.push_back(f.wallMs);
        cpu.push_back(f.cpuMs);
        if (f.gpuMs) gpu.push_back(*f.gpuMs);
        if (f.wallMs > 0) {
            fps.push_back(1000.0 / f.wallMs);
            triRate.push_back(double(f.triangles) / (f.wallMs / 1000.0));
        }
        tris += double(f.triangles);
        draws += double(f.draws);
        s.peakResidentBytes = std::max(s.peakResidentBytes, f.residentBytes);
    }
    s.frameMs = summarize(wall);
    s.cpuMs = summarize(cpu);
    s.gpuMs = summarize(gpu);
    s.medianFps = s.frameMs.median > 0 ? 1000.0 / s.frameMs.median : 0.0;
    s.meanFps = fps.empty() ? 0.0 : summarize(fps).mean;
    if (!run.frames.empty()) {
        s.meanTriangles = tris / double(run.frames.size());
        s.meanDraws = draws / double(run.frames.size());
    }
    if (auto full = findRun(report, RunKind::FullDetail); full && *full != index)
        s.speedupVsFull = medianPairRatio(report.runs[*full].frames, run.frames);
    if (auto conf = findRun(report, RunKind::ConflationOnly); conf && *conf != index)
        s.speedupVsConflation = medianPairRatio(report.runs[*conf].frames, run.frames);
    for (const FidelityResult& fr : report.fidelity) {
        if (fr.run != run.config.name || fr.samples.empty()) continue;
        double ssim = 0, mae = 0, share = 0, minSsim = 1e9;
        for (const FidelitySample& fs : fr.samples) {
            ssim += fs.difference.ssim;
            mae += fs.difference.meanAbsoluteError;
            share += fs.difference.shareOverTolerance;
            minSsim = std::min(minSsim, fs.difference.ssim);
        }
        const double n = double(fr.samples.size());
        s.meanSsim = ssim / n;
        s.minSsim = minSsim;
        s.meanMae = mae / n;
        s.meanShareOver = share / n;
    }
    const Calibration& cal = report.calibration;
    if (cal.measured && cal.trianglesPerSecond > 0 && !triRate.empty())
        s.triangleRateShare = summarize(triRate).median / cal.trianglesPerSecond;
    if (cal.measured && cal.pixelsPerSecond > 0 && s.frameMs.median > 0)
        s.fillRateShare = double(report.meta.width) * report.meta.height / (s.frameMs.median / 1000.0) / cal.pixelsPerSecond;
    return s;
}

namespace {
using nlohmann::json;

json timingJson(const TimingSummary& t) {
    return {{"count", t.count}, {"mean", t.mean}, {"median", t.median}, {"p95", t.p95}, {"p99", t.p99},
            {"min", t.min}, {"max", t.max}};
}
json settleJson(const SettleMeasure& m) { return {{"ms", m.ms}, {"frames", m.frames}, {"complete", m.complete}}; }
template <class T> json opt(const std::optional<T>& v) { return v ? json(*v) : json(nullptr); }

std::string fmt(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}
std::string fmtOpt(const char* f, const std::optional<double>& v) { return v ? fmt(f, *v) : "n/a"; }
} // namespace

std::string reportJson(const BenchReport& r) {
    json j;
    const BenchMeta& m = r.meta;
    j["meta"] = {{"tileset", m.tileset}, {"path", m.path}, {"command", m.command}, {"gl_renderer", m.glRenderer},
                 {"gl_version", m.glVersion}, {"date", m.date}, {"width", m.width}, {"height", m.height},
                 {"frames", m.frames}, {"warmup_frames", m.warmupFrames}, {"path_seconds", m.pathSeconds},
                 {"tolerance", m.tolerance}, {"nodes_per_level", m.nodesPerLevel},
                 {"triangles_per_level", m.trianglesPerLevel}, {"operators_per_level", m.operatorsPerLevel}};
    j["runs"] = json::array();
    for (std::size_t i = 0; i < r.runs.size(); ++i) {
        const RunResult& run = r.runs[i];
        const RunSummary s = summarizeRun(r, i);
        json jr = {{"name", run.config.name}, {"kind", runKindName(run.config.kind)},
                   {"description", run.config.description}, {"frames", run.frames.size()},
                   {"frame_ms", timingJson(s.frameMs)}, {"cpu_ms", timingJson(s.cpuMs)}, {"gpu_ms", timingJson(s.gpuMs)},
                   {"median_fps", s.medianFps}, {"mean_fps", s.meanFps}, {"mean_triangles", s.meanTriangles},
                   {"mean_draws", s.meanDraws}, {"peak_resident_bytes", s.peakResidentBytes},
                   {"speedup_vs_full", opt(s.speedupVsFull)}, {"speedup_vs_conflation", opt(s.speedupVsConflation)},
                   {"cold_start", settleJson(run.coldStart)}, {"time_to_full_detail_after_jump", settleJson(run.jump)},
                   {"ssim_mean", opt(s.meanSsim)}, {"ssim_min", opt(s.minSsim)}, {"mae_mean", opt(s.meanMae)},
                   {"share_over_tolerance_mean", opt(s.meanShareOver)},
                   {"triangle_rate_share", opt(s.triangleRateShare)}, {"fill_rate_share", opt(s.fillRateShare)}};
        if (run.config.kind == RunKind::Lod) jr["tau"] = run.config.tau;
        j["runs"].push_back(std::move(jr));
    }
    j["fidelity"] = json::array();
    for (const FidelityResult& f : r.fidelity) {
        json samples = json::array();
        for (const FidelitySample& s : f.samples)
            samples.push_back({{"frame", s.frame}, {"path_time", s.pathTime}, {"mae", s.difference.meanAbsoluteError},
                               {"share_over_tolerance", s.difference.shareOverTolerance}, {"ssim", s.difference.ssim}});
        j["fidelity"].push_back({{"run", f.run}, {"samples", samples}});
    }
    const Calibration& c = r.calibration;
    j["calibration"] = {{"measured", c.measured}, {"triangles", c.triangles}, {"triangle_frame_ms", c.triangleFrameMs},
                        {"triangles_per_second", c.trianglesPerSecond}, {"fill_layers", c.fillLayers},
                        {"fill_frame_ms", c.fillFrameMs}, {"pixels_per_second", c.pixelsPerSecond}};
    j["images"] = json::array();
    for (const ReportImage& im : r.levelShots) j["images"].push_back({{"file", im.file}, {"caption", im.caption}});
    if (r.contactSheet) j["contact_sheet"] = {{"file", r.contactSheet->file}, {"rows", r.contactSheetRows}};
    return j.dump(2) + "\n";
}

std::string framesCsv(const BenchReport& r) {
    std::size_t levels = 1;
    for (const RunResult& run : r.runs)
        for (const FrameRecord& f : run.frames) levels = std::max(levels, f.nodesPerLevel.size());
    std::ostringstream o;
    o << "run,frame,path_time_s,frame_ms,cpu_ms,gpu_ms,triangles,draws,nodes";
    for (std::size_t l = 0; l < levels; ++l) o << ",nodes_level" << l;
    o << ",resident_bytes,loads_in_flight,queued\n";
    for (const RunResult& run : r.runs)
        for (const FrameRecord& f : run.frames) {
            o << run.config.name << ',' << f.frame << ',' << fmt("%.4f", f.pathTime) << ',' << fmt("%.4f", f.wallMs) << ','
              << fmt("%.4f", f.cpuMs) << ',' << (f.gpuMs ? fmt("%.4f", *f.gpuMs) : "") << ',' << f.triangles << ','
              << f.draws << ',' << f.drawnNodes;
            for (std::size_t l = 0; l < levels; ++l) o << ',' << (l < f.nodesPerLevel.size() ? f.nodesPerLevel[l] : 0u);
            o << ',' << f.residentBytes << ',' << f.loadsInFlight << ',' << f.queued << '\n';
        }
    return o.str();
}

std::string reportMarkdown(const BenchReport& r, const std::vector<ReportImage>& plots, const std::string& plotNote) {
    const BenchMeta& m = r.meta;
    std::ostringstream o;
    o << "# citylod benchmark report\n\n";
    o << "- tileset: `" << m.tileset << "`";
    std::uint64_t nodes = 0;
    for (auto n : m.nodesPerLevel) nodes += n;
    o << " (" << nodes << " nodes";
    for (std::size_t l = 0; l < m.nodesPerLevel.size(); ++l)
        o << (l ? ", " : ": ") << "level " << l << " " << m.nodesPerLevel[l] << " nodes / "
          << (l < m.trianglesPerLevel.size() ? m.trianglesPerLevel[l] : 0) << " triangles"
          << (l < m.operatorsPerLevel.size() && !m.operatorsPerLevel[l].empty() ? " (" + m.operatorsPerLevel[l] + ")" : "");
    o << ")\n";
    o << "- camera path: `" << m.path << "`, " << fmt("%.1f", m.pathSeconds) << " s of path sampled in " << m.frames
      << " frames (the same cameras for every run), after " << m.warmupFrames << " warm-up frames\n";
    o << "- viewport " << m.width << "x" << m.height << ", GL: " << m.glRenderer << " (" << m.glVersion << ")\n";
    o << "- date " << m.date << "; command: `" << m.command << "`\n\n";

    o << "## Runs\n\n";
    o << "| run | what is drawn | median ms | mean ms | p95 ms | p99 ms | median FPS | x full detail | x conflation only "
         "| triangles/frame | draws/frame | cold start ms | after jump ms | SSIM mean (min) |\n";
    o << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (std::size_t i = 0; i < r.runs.size(); ++i) {
        const RunResult& run = r.runs[i];
        const RunSummary s = summarizeRun(r, i);
        auto settle = [](const SettleMeasure& sm) { return fmt("%.0f", sm.ms) + (sm.complete ? "" : " (incomplete)"); };
        o << "| " << run.config.name << " | " << run.config.description << " | " << fmt("%.2f", s.frameMs.median) << " | "
          << fmt("%.2f", s.frameMs.mean) << " | " << fmt("%.2f", s.frameMs.p95) << " | " << fmt("%.2f", s.frameMs.p99) << " | "
          << fmt("%.1f", s.medianFps) << " | " << fmtOpt("%.2f", s.speedupVsFull) << " | " << fmtOpt("%.2f", s.speedupVsConflation)
          << " | " << fmt("%.0f", s.meanTriangles) << " | " << fmt("%.0f", s.meanDraws) << " | " << settle(run.coldStart)
          << " | " << settle(run.jump) << " | "
          << (s.meanSsim ? fmt("%.3f", *s.meanSsim) + " (" + fmt("%.3f", *s.minSsim) + ")" : std::string("n/a")) << " |\n";
    }
    o << "\n*x full detail* / *x conflation only*: median over frames of (baseline frame time / this run's frame time) for "
         "the same camera, measured in this run. *cold start*: a fresh view at the first camera until every wanted tile "
         "is drawn; *after jump*: from that settled view to the path camera farthest from it, until the selection is "
         "complete again (time to full detail). Both use the viewer's streaming options for the tau runs; the baselines "
         "load with a raised upload budget (their load times are not what they measure).\n\n";

    o << "## Targets (not tests)\n\n";
    if (auto i = findRun(r, RunKind::Lod, 120.0)) {
        const RunSummary s = summarizeRun(r, *i);
        auto line = [&](const std::string& what, const std::string& value, std::optional<bool> met) {
            o << "- " << what << ": " << value << " - " << (met ? (*met ? "**met**" : "**not met**") : "not measured") << "\n";
        };
        line("median >= 30 FPS at tau=120", fmt("%.1f FPS", s.medianFps), s.medianFps >= 30.0);
        line(">= 50x the full-detail frame rate", fmtOpt("%.1fx", s.speedupVsFull),
             s.speedupVsFull ? std::optional<bool>(*s.speedupVsFull >= 50.0) : std::nullopt);
        line("SSIM >= 0.90 against full detail", fmtOpt("%.3f (mean of sampled frames)", s.meanSsim),
             s.meanSsim ? std::optional<bool>(*s.meanSsim >= 0.90) : std::nullopt);
        line("p99 <= 3x median frame time", fmt("p99 %.2f ms", s.frameMs.p99) + fmt(" vs median %.2f ms", s.frameMs.median),
             s.frameMs.p99 <= 3.0 * s.frameMs.median);
        // Issue 7's stricter form: not one path frame over 3x the median (the warm-up frames are not recorded).
        std::vector<double> wall, at;
        for (const FrameRecord& f : r.runs[*i].frames) {
            wall.push_back(f.wallMs);
            at.push_back(f.pathTime);
        }
        const FramePacing pacing = framePacing(wall, at, -std::numeric_limits<double>::infinity());
        line("no frame over 3x the median frame time",
             std::to_string(pacing.framesOver) + " of " + std::to_string(pacing.framesAfterWarmup) + " frames over " +
                 fmt("%.2f ms", pacing.limitMs) + fmt(" (slowest %.2f ms)", pacing.worstMs),
             pacing.framesOver == 0);
        o << "\nThe targets are stated for the 60,000-building district at 1280x720; a smaller district or viewport "
             "is not a measurement of them.\n\n";
    } else {
        o << "No run at tau=120, so the targets were not evaluated.\n\n";
    }

    o << "## Plots\n\n";
    if (!plotNote.empty()) o << plotNote << "\n\n";
    for (const ReportImage& p : plots) o << "### " << p.caption << "\n\n![" << p.caption << "](" << p.file << ")\n\n";

    o << "## Fidelity against full detail\n\n";
    o << "Sampled frames were drawn twice with the same camera, once at full detail and once under each run, each "
         "after its selection was complete. MAE: mean absolute RGB difference (0..255); differing: share of pixels whose "
         "largest RGB difference exceeds "
      << m.tolerance << "; SSIM: mean structural similarity of the luma (11x11 Gaussian window, Wang et al. 2004).\n\n";
    o << "| run | samples | MAE | differing pixels | SSIM mean | SSIM min |\n|---|---:|---:|---:|---:|---:|\n";
    for (std::size_t i = 0; i < r.runs.size(); ++i) {
        const RunSummary s = summarizeRun(r, i);
        if (!s.meanSsim) continue;
        std::size_t n = 0;
        for (const FidelityResult& f : r.fidelity)
            if (f.run == r.runs[i].config.name) n = f.samples.size();
        o << "| " << r.runs[i].config.name << " | " << n << " | " << fmtOpt("%.2f", s.meanMae) << " | "
          << fmtOpt("%.1f%%", s.meanShareOver ? std::optional<double>(*s.meanShareOver * 100.0) : std::nullopt) << " | "
          << fmtOpt("%.3f", s.meanSsim) << " | " << fmtOpt("%.3f", s.minSsim) << " |\n";
    }
    if (r.contactSheet) {
        o << "\n### Worst frames\n\nEach row: full detail | the run's frame | difference (black equal, red to yellow "
             "larger; 4x amplified). Rows, top first:\n\n";
        for (const std::string& row : r.contactSheetRows) o << "1. " << row << "\n";
        o << "\n![worst frames](" << r.contactSheet->file << ")\n\n";
    }

    if (!r.levelShots.empty()) {
        o << "## Pixel-threshold switching\n\nThe same camera at each threshold, coloured by level: level 0 (original "
             "buildings) red, 1 green, 2 blue, 3 yellow, 4 magenta, 5 cyan, 6 orange, 7 violet. A larger tau keeps "
             "coarser nodes longer.\n\n";
        for (const ReportImage& im : r.levelShots) o << "### " << im.caption << "\n\n![" << im.caption << "](" << im.file << ")\n\n";
    }

    o << "## Calibration: this machine's limits\n\n";
    const Calibration& c = r.calibration;
    if (!c.measured) {
        o << "Not measured (--no-calibration).\n\n";
    } else {
        o << "Measured with the same platform and renderer in this run: a dense grid of " << c.triangles
          << " small triangles drawn " << fmt("%.2f", c.triangleFrameMs) << " ms per frame = "
          << fmt("%.1f", c.trianglesPerSecond / 1e6) << " M triangles/s; " << c.fillLayers
          << " full-viewport layers drawn back to front (every fragment passes the depth test) "
          << fmt("%.2f", c.fillFrameMs) << " ms per frame = " << fmt("%.1f", c.pixelsPerSecond / 1e6) << " M pixels/s.\n\n";
        o << "| run | triangles/s reached (median frame) | share of triangle limit | pixels/s (one layer) | share of fill limit |\n"
             "|---|---:|---:|---:|---:|\n";
        for (std::size_t i = 0; i < r.runs.size(); ++i) {
            const RunSummary s = summarizeRun(r, i);
            const double pxs = s.frameMs.median > 0 ? double(m.width) * m.height / (s.frameMs.median / 1000.0) : 0.0;
            o << "| " << r.runs[i].config.name << " | "
              << fmtOpt("%.3f M", s.triangleRateShare ? std::optional<double>(*s.triangleRateShare * c.trianglesPerSecond / 1e6) : std::nullopt)
              << " | " << fmtOpt("%.1f%%", s.triangleRateShare ? std::optional<double>(*s.triangleRateShare * 100) : std::nullopt)
              << " | " << fmt("%.1f M", pxs / 1e6) << " | "
              << fmtOpt("%.1f%%", s.fillRateShare ? std::optional<double>(*s.fillRateShare * 100) : std::nullopt) << " |\n";
        }
        o << "\nA fly-through frame costs roughly triangles / triangle rate + covered pixels x overdraw / fill rate plus "
             "per-draw overhead; the shares say how close each run gets to the raw limits of this GPU (on llvmpipe: the "
             "CPU cores).\n\n";
    }

    o << "## How this was measured\n\n"
         "- Frame time: wall clock from the start of a frame until glFinish returns, so the image is complete. CPU: "
         "TilesetView::frame (uploads, selection, requests, draw calls). GPU: GL_TIME_ELAPSED queries read a few frames "
         "late; on llvmpipe they cover command recording only, because rasterisation runs on worker threads at flush.\n"
         "- Every run opens a fresh view, settles at the first camera, draws the warm-up frames, then the path frames "
         "without waiting for loads (streaming as a viewer would see it). Baselines use an unlimited tile memory budget "
         "so they never evict.\n"
         "- full: every leaf (original building) every frame, no frustum culling, no selection. conflation: the same "
         "selector at tau=120 but nodes above level 1 (the conflated Gestalt groups) are always refined, so no "
         "generalized level is drawn. tauN: the full pipeline with pixel threshold N.\n"
         "- Raw numbers: report.json (summaries), frames.csv (every frame of every run).\n";
    return o.str();
}

Result<void> writeBenchReport(const BenchReport& report, const std::filesystem::path& dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) return makeError(ErrorCode::Io, dir.string() + ": cannot create folder: " + ec.message());
    if (auto w = writeFileAtomic(dir / "report.json", reportJson(report)); !w) return w;
    if (auto w = writeFileAtomic(dir / "frames.csv", framesCsv(report)); !w) return w;
    std::vector<ReportImage> plots;
    std::string note;
    auto p = writePlots(report, dir);
    if (p) {
        plots = std::move(*p);
    } else {
        note = "Plots are missing: " + p.error().message +
               ". Install gnuplot (Debian: apt-get install gnuplot-nox) and run again; the data is in plots/*.dat.";
        spdlog::warn("{}", p.error().message);
    }
    return writeFileAtomic(dir / "report.md", reportMarkdown(report, plots, note));
}

} // namespace citylod::bench
