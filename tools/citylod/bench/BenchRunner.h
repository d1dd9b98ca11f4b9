#pragma once
// The measuring half of `citylod bench` (GL): runs one configuration of the tileset over the camera path
// through the same TilesetView + Renderer the viewer and `citylod render` use, captures fidelity images,
// colour-by-level shots, and calibrates the platform's raw triangle and fill rates. What is measured and
// how it is summarized is defined in citylod/engine/bench/BenchReport.h.

#include "citylod/core/Image.h"
#include "citylod/engine/CameraPath.h"
#include "citylod/engine/Platform.h"
#include "citylod/engine/Renderer.h"
#include "citylod/engine/TilesetView.h"
#include "citylod/engine/bench/BenchReport.h"

#include <functional>
#include <optional>
#include <vector>

namespace citylod::cli::bench {

using citylod::bench::Calibration;
using citylod::bench::FrameRecord;
using citylod::bench::RunConfig;
using citylod::bench::RunResult;
using citylod::bench::SettleMeasure;

struct BenchSetup {
    Platform* platform = nullptr;
    Renderer* renderer = nullptr;
    TileTree tree;                    // copied into each run's fresh view
    TilesetViewOptions viewOptions;   // the user's streaming / LoD options (tau is set per run)
    RenderSettings settings;
    std::vector<Camera> cameras;      // one per path frame, depth range fitted
    std::vector<double> cameraTimes;  // path time of each
    Camera overview;                  // frames the whole tileset (level shots)
    int warmupFrames = 10;
    double settleTimeoutSeconds = 300.0;
    std::vector<int> fidelityFrames;  // indices into cameras
};

// The view options a run uses: full detail draws every leaf without culling or selection; conflation
// only refines every node above level 1; both keep every tile (no byte budget) and preload no ancestors.
TilesetViewOptions runViewOptions(const BenchSetup& setup, const RunConfig& config);

// Draws frames at `camera` until the view's selection is complete or the time passes. `fast` raises the
// upload budget and loads in flight for the duration (for settles that are not themselves measured).
SettleMeasure settleView(TilesetView& view, Platform& platform, const Camera& camera, const RenderSettings& settings,
                         double timeoutSeconds, bool fast);

struct RunCaptures {
    std::vector<Image> fidelity;  // one per setup.fidelityFrames, settled, full resolution
    std::vector<std::pair<std::string, Image>> levelShots;  // (camera name, image) colour by level
};

// Fresh view, cold start and jump measures, warm-up, then every path camera frame by frame. Afterwards,
// settled fidelity images (when captureFidelity) and colour-by-level shots (when captureLevels).
Result<RunResult> runConfiguration(const BenchSetup& setup, const RunConfig& config, bool captureFidelity,
                                   bool captureLevels, RunCaptures& captures);

// Raw limits of this platform with the same Renderer: a dense grid of small triangles (throughput) and
// `fillLayers` full-viewport quads back to front (fill rate). Median frame time over `frames` frames.
Result<Calibration> calibrate(Platform& platform, Renderer& renderer, int fillLayers = 16, int frames = 12);

} // namespace citylod::cli::bench
