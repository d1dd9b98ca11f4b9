#pragma once
// Summary statistics of per-frame timings (milliseconds). Percentiles use the nearest-rank method.

#include <cstddef>
#include <span>

namespace citylod {

struct TimingSummary {
    std::size_t count = 0;
    double mean = 0, median = 0, p95 = 0, p99 = 0, min = 0, max = 0;
};

TimingSummary summarize(std::span<const double> samplesMs);

// Frame pacing of a played camera path: the frames after a warm-up that took longer than `factor` times
// the median (issue 7's target: none over 3x after warm-up). The median is over every frame, warm-up
// included, as the path's frame rate is; the warm-up only excuses the first frames, drawn while the first
// views still stream. Frame i took frameMs[i] and was drawn at pathSeconds[i] (seconds from the path's
// start); entries past the shorter span are ignored. factor > 0.
struct FramePacing {
    double medianMs = 0.0;
    double limitMs = 0.0;            // factor * medianMs
    std::size_t framesAfterWarmup = 0;
    std::size_t framesOver = 0;      // of those, frames over limitMs
    double worstMs = 0.0;            // the slowest frame after the warm-up (0 when there is none)...
    double worstAtSeconds = 0.0;     // ...and where on the path it was drawn
    double firstOverSeconds = 0.0, lastOverSeconds = 0.0;  // where the frames over lie (when framesOver > 0)
};

FramePacing framePacing(std::span<const double> frameMs, std::span<const double> pathSeconds, double warmupSeconds,
                        double factor = 3.0);

} // namespace citylod
