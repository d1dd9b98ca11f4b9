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

} // namespace citylod
