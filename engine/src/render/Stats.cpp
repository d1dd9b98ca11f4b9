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

} // namespace citylod
