#include "citylod/engine/Stats.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace citylod {

TimingSummary summarize(std::span<const double> samples) {
    TimingSummary s;
    s.count = samples.size();
    if (samples.empty()) return s;
    std::vector<double> v(samples.begin(), samples.end());
    std::sort(v.begin(), v.end());
    // Nearest rank: the smallest value with at least p% of the samples at or below it.
    auto rank = [&](double p) { return v[std::size_t(std::max(1.0, std::ceil(p * double(v.size())))) - 1]; };
    s.mean = std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
    s.median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
    s.p95 = rank(0.95);
    s.p99 = rank(0.99);
    s.min = v.front();
    s.max = v.back();
    return s;
}

FramePacing framePacing(std::span<const double> frameMs, std::span<const double> pathSeconds, double warmupSeconds,
                        double factor) {
    FramePacing p;
    const std::size_t n = std::min(frameMs.size(), pathSeconds.size());
    if (n == 0) return p;
    p.medianMs = summarize(frameMs.first(n)).median;
    p.limitMs = factor * p.medianMs;
    for (std::size_t i = 0; i < n; ++i) {
        if (pathSeconds[i] < warmupSeconds) continue;
        ++p.framesAfterWarmup;
        if (frameMs[i] > p.worstMs || p.framesAfterWarmup == 1) {
            p.worstMs = frameMs[i];
            p.worstAtSeconds = pathSeconds[i];
        }
        if (frameMs[i] > p.limitMs) {
            if (p.framesOver == 0) p.firstOverSeconds = pathSeconds[i];
            p.lastOverSeconds = pathSeconds[i];
            ++p.framesOver;
        }
    }
    return p;
}

} // namespace citylod
