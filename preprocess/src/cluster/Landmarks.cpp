// Landmark detection: seed 002 §3.4 (eq. 5: the difference between a building's height and the mean height
// of the buildings around it, default threshold 10 m) and seed 001 §21.3.1.4 (outliers taller than the
// cell's mean + k·σ, k = 2).

#include "citylod/preprocess/Clustering.h"

#include <cmath>
#include <unordered_map>

namespace citylod {

std::vector<bool> detectLandmarks(const std::vector<BuildingFacts>& facts, const std::vector<int>& buildings,
                                  const ProximityGraph& graph, const LandmarkOptions& o) {
    const std::size_t n = buildings.size();
    std::vector<bool> landmark(n, false);
    if (n == 0) return landmark;
    std::unordered_map<int, std::size_t> position;
    for (std::size_t i = 0; i < n; ++i) position[buildings[i]] = i;
    auto height = [&](int b) { return facts.at(std::size_t(b)).height; };

    // Rule 1 (eq. 5): compare with the mean of the proximity neighbours ("the surrounding buildings in the
    // visual region").
    std::vector<double> neighbourSum(n, 0.0);
    std::vector<int> neighbourCount(n, 0);
    for (const ProximityEdge& e : graph.edges) {
        auto ia = position.find(e.a), ib = position.find(e.b);
        if (ia == position.end() || ib == position.end()) continue;
        neighbourSum[ia->second] += height(e.b);
        ++neighbourCount[ia->second];
        neighbourSum[ib->second] += height(e.a);
        ++neighbourCount[ib->second];
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (neighbourCount[i] == 0) continue;
        const double delta = height(buildings[i]) - neighbourSum[i] / neighbourCount[i];
        if ((o.absoluteDifference ? std::abs(delta) : delta) > o.neighbourHeightDifference) landmark[i] = true;
    }

    // Rule 2 (seed 001): outliers of the whole cell.
    if (int(n) >= o.minCellBuildings) {
        double sum = 0.0, sum2 = 0.0;
        for (int b : buildings) {
            sum += height(b);
            sum2 += height(b) * height(b);
        }
        const double mean = sum / double(n);
        const double sigma = std::sqrt(std::max(0.0, sum2 / double(n) - mean * mean));
        for (std::size_t i = 0; i < n; ++i)
            if (sigma > 0.0 && height(buildings[i]) > mean + o.cellSigmaK * sigma) landmark[i] = true;
    }
    return landmark;
}

} // namespace citylod
