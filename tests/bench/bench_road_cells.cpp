// Clustering stage costs: road cells (CGAL arrangement + batched point location) and the CDT proximity
// graph, on a synthetic district of the size issue 4 asks for (60,000 buildings), and on the procedural
// district of `citylod generate` (planDistrict: curved streets, varied footprints).
//
//   build-cells/tests/citylod_benchmarks --benchmark_filter='RoadCells|Proximity'
//
// Grid district: 39 x 39 blocks of 100 m (1,521 blocks) bounded by streets (every 5th one a collector,
// every 13th an arterial), three diagonal avenues cutting across, and 40 buildings (8 x 12 m, 3 m and
// 5.6 m apart) per block: 60,840 buildings.

#include "citylod/preprocess/Generate.h"
#include "citylod/preprocess/ProximityGraph.h"
#include "citylod/preprocess/RoadCells.h"
#include "citylod/preprocess/RoadNetwork.h"

#include <benchmark/benchmark.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>

using namespace citylod;

namespace {

struct District {
    std::vector<Road> roads;
    std::vector<BuildingFacts> facts;
};

BuildingFacts rectangle(double x0, double y0, double x1, double y1, int index) {
    BuildingFacts f;
    f.building = index;
    f.footprint = {FootprintPolygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}}};
    f.centroid = {0.5 * (x0 + x1), 0.5 * (y0 + y1)};
    f.footprintArea = (x1 - x0) * (y1 - y0);
    return f;
}

const District& gridDistrict() {
    static const District district = [] {
        District d;
        constexpr int kBlocks = 39;
        constexpr double kPitch = 100.0, kExtent = kBlocks * kPitch;
        for (int i = 0; i <= kBlocks; ++i) {
            const int hierarchy = i % 13 == 0 ? 1 : i % 5 == 0 ? 2 : 3;
            for (int axis = 0; axis < 2; ++axis) {
                Road r;
                r.hierarchy = hierarchy;
                for (int s = 0; s <= kBlocks; ++s) {  // one point per crossing, as OSM ways have
                    const double a = i * kPitch, b = s * kPitch;
                    r.points.push_back(axis == 0 ? glm::dvec2(a, b) : glm::dvec2(b, a));
                }
                d.roads.push_back(std::move(r));
            }
        }
        for (double offset : {0.0, 1300.0, -1300.0}) {
            Road diagonal;
            diagonal.hierarchy = 1;
            diagonal.points = {{std::max(0.0, offset), std::max(0.0, -offset)},
                               {kExtent - std::max(0.0, -offset), kExtent - std::max(0.0, offset)}};
            d.roads.push_back(std::move(diagonal));
        }
        for (int bx = 0; bx < kBlocks; ++bx)
            for (int by = 0; by < kBlocks; ++by)
                for (int c = 0; c < 8; ++c)
                    for (int r = 0; r < 5; ++r) {
                        const double x = bx * kPitch + 6.0 + c * 11.0, y = by * kPitch + 6.0 + r * 17.6;
                        d.facts.push_back(rectangle(x, y, x + 8.0, y + 12.0, int(d.facts.size())));
                    }
        return d;
    }();
    return district;
}

// The procedural district: streets with their OSM-style classes, footprints as planned.
const District& generatedDistrict() {
    static const District district = [] {
        District d;
        gen::GenerateConfig config;
        config.buildings = 60000;
        auto plan = gen::planDistrict(config);
        if (!plan.ok()) return d;
        for (const gen::Street& s : plan->streets) {
            Road r;
            r.points = s.points;
            r.hierarchy = roadClassFromHighway(gen::highwayTag(s.cls)).value_or(RoadClassInfo{}).hierarchy;
            d.roads.push_back(std::move(r));
        }
        for (const gen::PlannedBuilding& b : plan->buildings) {
            BuildingFacts f;
            f.building = int(d.facts.size());
            FootprintPolygon polygon;
            polygon.outer = b.footprint.at(0);
            polygon.holes.assign(b.footprint.begin() + 1, b.footprint.end());
            f.footprint = {std::move(polygon)};
            f.centroid = b.center;
            d.facts.push_back(std::move(f));
        }
        return d;
    }();
    return district;
}

void roadCells(benchmark::State& state, const District& d) {
    std::size_t fineCells = 0;
    for (auto _ : state) {
        auto h = buildRoadCells(d.roads, d.facts);
        if (!h.ok() || h->levels.empty()) {
            state.SkipWithError("road cells failed");
            return;
        }
        fineCells = h->levels[0].cells.size();
        benchmark::DoNotOptimize(h);
    }
    state.counters["roads"] = double(d.roads.size());
    state.counters["buildings"] = double(d.facts.size());
    state.counters["fine_cells"] = double(fineCells);
}

// The proximity graph of every finest cell; per cell (sequential) or all cells in parallel (TBB, the
// way the cluster stage runs them).
void allCells(benchmark::State& state, const District& d, bool parallel) {
    auto h = buildRoadCells(d.roads, d.facts);
    if (!h.ok() || h->levels.empty()) {
        state.SkipWithError("road cells failed");
        return;
    }
    const auto& cells = h->levels[0].cells;
    std::atomic<std::size_t> edges{0};
    for (auto _ : state) {
        edges = 0;
        const RoadSegmentIndex index(d.roads);  // once per level, as the cluster stage does
        auto one = [&](std::size_t c) {
            if (cells[c].buildings.empty()) return;
            edges += buildProximityGraph(d.facts, cells[c].buildings, index).edges.size();
        };
        if (parallel)
            tbb::parallel_for(std::size_t(0), cells.size(), one);
        else
            for (std::size_t c = 0; c < cells.size(); ++c) one(c);
    }
    state.counters["cells"] = double(cells.size());
    state.counters["edges"] = double(edges.load());
    // Seconds of CPU time per cell (printed with an SI prefix, e.g. "184us").
    state.counters["per_cell"] = benchmark::Counter(
        double(cells.size()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_RoadCells_Grid60k(benchmark::State& state) { roadCells(state, gridDistrict()); }
BENCHMARK(BM_RoadCells_Grid60k)->Unit(benchmark::kMillisecond);

void BM_Proximity_OneCell40(benchmark::State& state) {
    const District& d = gridDistrict();
    std::vector<int> cell;  // block (10, 10): its 40 buildings
    const std::size_t first = (10 * 39 + 10) * 40;
    for (std::size_t i = first; i < first + 40; ++i) cell.push_back(int(i));
    const RoadSegmentIndex index(d.roads);
    std::size_t edges = 0;
    for (auto _ : state) edges = buildProximityGraph(d.facts, cell, index).edges.size();
    state.counters["edges"] = double(edges);
}
BENCHMARK(BM_Proximity_OneCell40)->Unit(benchmark::kMicrosecond);

void BM_Proximity_AllCellsGrid60k(benchmark::State& state) { allCells(state, gridDistrict(), false); }
BENCHMARK(BM_Proximity_AllCellsGrid60k)->Unit(benchmark::kMillisecond)->Iterations(1);
void BM_Proximity_AllCellsGrid60kParallel(benchmark::State& state) { allCells(state, gridDistrict(), true); }
BENCHMARK(BM_Proximity_AllCellsGrid60kParallel)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_RoadCells_Generated60k(benchmark::State& state) { roadCells(state, generatedDistrict()); }
BENCHMARK(BM_RoadCells_Generated60k)->Unit(benchmark::kMillisecond)->Iterations(1);
void BM_Proximity_AllCellsGenerated60kParallel(benchmark::State& state) { allCells(state, generatedDistrict(), true); }
BENCHMARK(BM_Proximity_AllCellsGenerated60kParallel)->Unit(benchmark::kMillisecond)->Iterations(1);

} // namespace
