#pragma once
// The benchmark's results (`citylod bench`) and how they are written: report.json (everything, machine
// readable), frames.csv (one row per measured frame of every run), report.md (tables, plots, screenshots,
// the targets and how each number was measured) and PNG plots drawn by gnuplot. GL-free: the measuring
// happens in tools/citylod/bench, this file only summarizes and writes.
//
// Definitions used everywhere below:
//  - frame time: wall-clock milliseconds of one frame until glFinish returns (the image is complete), the
//    time a viewer waits; CPU time is TilesetView::frame alone; GPU time comes from GL_TIME_ELAPSED queries
//    read a few frames late (on llvmpipe it covers command recording only, see docs/architecture.md).
//  - ratio of run A to baseline B ("speed-up"): the median over frames i of B.frame[i] / A.frame[i]. Both
//    runs saw the same camera in frame i (the path is sampled at fixed times), so each ratio compares one
//    view; the median of per-frame ratios is robust to a noisy machine.

#include "citylod/core/Result.h"
#include "citylod/engine/Stats.h"
#include "citylod/engine/bench/ImageMetrics.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace citylod::bench {

struct FrameRecord {
    int frame = 0;
    double pathTime = 0.0;        // seconds along the camera path
    double wallMs = 0.0;          // frame time (see above)
    double cpuMs = 0.0;           // TilesetView::frame: uploads, selection, requests, draw calls
    std::optional<double> gpuMs;  // timer query of an earlier frame, when one had finished
    std::uint64_t triangles = 0, draws = 0;
    std::uint32_t drawnNodes = 0;
    std::vector<std::uint32_t> nodesPerLevel;  // index = level
    std::uint64_t residentBytes = 0;
    std::uint32_t loadsInFlight = 0, queued = 0;
};

enum class RunKind : std::uint8_t {
    FullDetail,      // every leaf drawn, no culling, no selection: the brute-force baseline
    ConflationOnly,  // the LoD pipeline with levels above 1 refined away: leaves and conflated groups only
    Lod,             // the full pipeline at one pixel threshold
};
const char* runKindName(RunKind kind);

struct RunConfig {
    std::string name;         // unique, used as CSV key and in file names: "full", "conflation", "tau120"
    std::string description;  // one line for the report
    RunKind kind = RunKind::Lod;
    double tau = 120.0;
};

// Frames and time until the selection was complete (nothing wanted, nothing loading).
struct SettleMeasure {
    double ms = 0.0;
    int frames = 0;
    bool complete = false;  // false: the time limit passed first
};

struct RunResult {
    RunConfig config;
    std::vector<FrameRecord> frames;
    SettleMeasure coldStart;  // fresh view at the path's first camera
    SettleMeasure jump;       // after a settled first camera, a jump to the path camera farthest from it
};

struct FidelitySample {
    int frame = 0;
    double pathTime = 0.0;
    ImageDifference difference;  // against the full-detail image of the same camera (both settled)
};

struct FidelityResult {
    std::string run;  // RunConfig::name
    std::vector<FidelitySample> samples;
};

struct Calibration {
    bool measured = false;
    std::uint64_t triangles = 0;    // triangles per frame of the throughput scene
    double triangleFrameMs = 0.0;   // its median frame time
    double trianglesPerSecond = 0.0;
    int fillLayers = 0;             // full-viewport quads per frame of the fill scene (back to front)
    double fillFrameMs = 0.0;
    double pixelsPerSecond = 0.0;   // fillLayers x width x height / frame time
};

struct ReportImage {
    std::string file;     // relative to the output folder
    std::string caption;
};

struct BenchMeta {
    std::string tileset, path, command, glRenderer, glVersion, date;
    int width = 0, height = 0, frames = 0, warmupFrames = 0;
    double pathSeconds = 0.0;
    int tolerance = 16;                      // fidelity: per-pixel RGB difference counted as "differs"
    std::vector<std::uint64_t> nodesPerLevel;   // in the tileset
    std::vector<std::uint64_t> trianglesPerLevel;
    std::vector<std::string> operatorsPerLevel; // distinct operators of each level, comma-separated
};

struct BenchReport {
    BenchMeta meta;
    std::vector<RunResult> runs;
    std::vector<FidelityResult> fidelity;
    Calibration calibration;
    std::vector<ReportImage> levelShots;   // colour-by-level screenshots per threshold
    std::optional<ReportImage> contactSheet;
    std::vector<std::string> contactSheetRows;  // one line per row of the contact sheet, top first
};

// Derived numbers of one run.
struct RunSummary {
    TimingSummary frameMs, cpuMs, gpuMs;  // gpuMs.count 0 when no query finished
    double medianFps = 0.0, meanFps = 0.0;
    double meanTriangles = 0.0, meanDraws = 0.0;
    std::uint64_t peakResidentBytes = 0;
    std::optional<double> speedupVsFull, speedupVsConflation;  // see "ratio" above
    std::optional<double> meanSsim, minSsim, meanMae, meanShareOver;
    // Share of the calibrated limits reached by the median frame: (median over frames of triangles / frame
    // time) / trianglesPerSecond, and (width x height / median frame time) / pixelsPerSecond.
    std::optional<double> triangleRateShare, fillRateShare;
};

// Median over i < min(sizes) of base[i].wallMs / run[i].wallMs; nullopt when either is empty.
std::optional<double> medianPairRatio(const std::vector<FrameRecord>& base, const std::vector<FrameRecord>& run);
RunSummary summarizeRun(const BenchReport& report, std::size_t run);
// Index of the first run of a kind (the first Lod run whose tau equals `tau` for Lod), if any.
std::optional<std::size_t> findRun(const BenchReport& report, RunKind kind, double tau = 0.0);

std::string reportJson(const BenchReport& report);
std::string framesCsv(const BenchReport& report);
// report.md; `plots` are the plot files that were made (relative names), in the order writePlots returns.
std::string reportMarkdown(const BenchReport& report, const std::vector<ReportImage>& plots, const std::string& plotNote);

// Writes <dir>/plots/*.dat and *.gp and runs gnuplot (pngcairo) on them. Returns the PNGs made (relative
// to dir). When gnuplot is missing or fails, returns an error naming the reason; the data files stay.
Result<std::vector<ReportImage>> writePlots(const BenchReport& report, const std::filesystem::path& dir);

// Everything above into `dir` (created): report.json, frames.csv, plots, report.md. A plot failure is
// reported in report.md and as a warning, not as an error (the numbers are still worth having).
Result<void> writeBenchReport(const BenchReport& report, const std::filesystem::path& dir);

} // namespace citylod::bench
