// Roof-texture classes by a self-organising map trained per local region (seed 002 §3.3.2: "the mean value
// and variance of the texture pixels were used as two classification indices", hue as the training input,
// and "classification in local regions can also significantly improve the accuracy of the SOM").
// Kohonen's online SOM on a small rectangular grid with a Gaussian neighbourhood; then units whose
// prototypes are close are merged into one class (see TextureClassOptions::classMergeDistance).

#include "UnionFind.h"
#include "citylod/preprocess/Clustering.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>

namespace citylod {

std::vector<double> roofFeatureVector(const RoofTextureFeatures& r) {
    const double a = r.hueMean * std::numbers::pi / 180.0;
    return {r.saturationMean * std::cos(a), r.saturationMean * std::sin(a), r.valueMean,
            std::min(r.hueDeviation, 180.0) / 180.0};
}

namespace {

// SplitMix64: a tiny generator whose output is the same on every platform (std distributions are not).
struct SplitMix64 {
    std::uint64_t state;
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    std::size_t below(std::size_t n) { return n ? std::size_t(next() % n) : 0; }
};

double squaredDistance(const std::vector<double>& a, const std::vector<double>& b) {
    double d = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) d += (a[i] - b[i]) * (a[i] - b[i]);
    return d;
}

std::size_t bestMatchingUnit(const std::vector<std::vector<double>>& units, const std::vector<double>& x) {
    std::size_t best = 0;
    double bestD = squaredDistance(units[0], x);
    for (std::size_t u = 1; u < units.size(); ++u) {
        const double d = squaredDistance(units[u], x);
        if (d < bestD) {  // strict: ties go to the lowest index, keeping results deterministic
            bestD = d;
            best = u;
        }
    }
    return best;
}

} // namespace

std::vector<int> classifyRoofTextures(const std::vector<BuildingFacts>& facts, const std::vector<int>& buildings,
                                      const TextureClassOptions& o) {
    const std::size_t n = buildings.size();
    std::vector<int> classes(n, 0);
    if (n <= 1) return classes;
    std::vector<std::vector<double>> samples;
    samples.reserve(n);
    for (int b : buildings) samples.push_back(roofFeatureVector(facts.at(std::size_t(b)).roof));

    const int w = std::max(1, o.mapWidth), h = std::max(1, o.mapHeight);
    const std::size_t unitCount = std::min<std::size_t>(std::size_t(w) * std::size_t(h), n);
    SplitMix64 rng{o.seed};
    // Initial prototypes: distinct samples picked by a seeded partial shuffle.
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    for (std::size_t i = 0; i < n; ++i) std::swap(order[i], order[i + rng.below(n - i)]);
    std::vector<std::vector<double>> units(unitCount);
    for (std::size_t u = 0; u < unitCount; ++u) units[u] = samples[order[u]];
    auto gridPos = [&](std::size_t u) { return glm::dvec2(double(u % std::size_t(w)), double(u / std::size_t(w))); };

    const double radius0 = std::max(0.5 * std::max(w, h), 1.0);
    const int epochs = std::max(1, o.epochs);
    for (int e = 0; e < epochs; ++e) {
        const double progress = double(e) / double(epochs);
        const double lr = o.initialLearningRate * (1.0 - progress) + 0.01;
        const double radius = std::max(radius0 * (1.0 - progress), 0.5);
        for (std::size_t i = 0; i < n; ++i) std::swap(order[i], order[i + rng.below(n - i)]);
        for (std::size_t idx : order) {
            const auto& x = samples[idx];
            const std::size_t bmu = bestMatchingUnit(units, x);
            for (std::size_t u = 0; u < unitCount; ++u) {
                const double g = glm::length(gridPos(u) - gridPos(bmu));
                const double influence = std::exp(-(g * g) / (2.0 * radius * radius));
                for (std::size_t k = 0; k < x.size(); ++k) units[u][k] += lr * influence * (x[k] - units[u][k]);
            }
        }
    }

    // Classes: units used by some sample, merged when their prototypes are closer than the merge distance.
    std::vector<std::size_t> bmuOf(n);
    for (std::size_t i = 0; i < n; ++i) bmuOf[i] = bestMatchingUnit(units, samples[i]);
    // Only units that won a sample take part: empty units interpolating between two clusters must not
    // chain them together.
    std::vector<bool> used(unitCount, false);
    for (std::size_t u : bmuOf) used[u] = true;
    cluster::UnionFind sets(unitCount);
    const double merge2 = o.classMergeDistance * o.classMergeDistance;
    for (std::size_t a = 0; a < unitCount; ++a)
        for (std::size_t b = a + 1; b < unitCount; ++b)
            if (used[a] && used[b] && squaredDistance(units[a], units[b]) < merge2) sets.unite(a, b);
    std::map<std::size_t, int> classOfRoot;
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t root = sets.find(bmuOf[i]);
        auto it = classOfRoot.find(root);
        if (it == classOfRoot.end()) it = classOfRoot.emplace(root, int(classOfRoot.size())).first;
        classes[i] = it->second;
    }
    return classes;
}

} // namespace citylod
