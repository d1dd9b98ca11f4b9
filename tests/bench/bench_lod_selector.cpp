// LodSelector per-frame cost on a 110,566-node city tree (9x9 blocks of 512 m, each a 6-level quadtree
// down to 16 m buildings). Goal (issue 7): under 1 ms per frame.
//   build-lod/tests/citylod_benchmarks --benchmark_filter=LodSelector
#include "../unit/test_lod_fakes.h"

#include <benchmark/benchmark.h>

#include <glm/glm.hpp>

using namespace citylod;

namespace {

const LodTree& cityTree() {
    static const LodTree tree = test::makeFakeCity({9, 5, 512.0, 11});
    return tree;
}

ViewState view(int which) {
    ViewState v;
    v.viewportWidth = 1280;
    v.viewportHeight = 720;
    v.fovyRadians = glm::radians(60.0);
    if (which == 0) {  // street level in the middle of the district, looking along a street
        v.eye = {2304.0, 1000.0, 1.8};
        v.forward = {0.2, 1.0, 0.0};
    } else {  // bird's eye over a corner, looking across the whole district
        v.eye = {-300.0, -300.0, 600.0};
        v.forward = {1.0, 1.0, -0.6};
    }
    return v;
}

void run(benchmark::State& state, int which, bool allResident, LodMetric metric, double tau = 120.0) {
    const LodTree& t = cityTree();
    std::vector<TileState> res(t.nodes.size(), TileState::Resident);
    if (!allResident)
        for (std::size_t i = 0; i < res.size(); ++i) res[i] = (i * 2654435761u) % 10 < 7 ? TileState::Resident : TileState::Unloaded;
    res[t.root] = TileState::Resident;
    LodOptions o;
    o.metric = metric;
    o.pixelThreshold = tau;
    LodSelector sel(t, o);
    LodSelection out;
    ViewState v = view(which);
    int frame = 0;
    for (auto _ : state) {
        v.eye.x += (frame++ % 2 == 0) ? 0.5 : -0.5;  // a camera that moves a little every frame
        sel.select(v, res, 2, out);
        benchmark::DoNotOptimize(out.draw.data());
    }
    state.counters["nodes"] = static_cast<double>(t.nodes.size());
    state.counters["visited"] = out.visited;
    state.counters["drawn"] = static_cast<double>(out.draw.size());
    state.counters["triangles"] = static_cast<double>(out.triangles);
    state.counters["loadCandidates"] = out.loadCandidates;
}

} // namespace

static void BM_LodSelector_Street(benchmark::State& s) { run(s, 0, true, LodMetric::ScreenPixels); }
static void BM_LodSelector_BirdsEye(benchmark::State& s) { run(s, 1, true, LodMetric::ScreenPixels); }
static void BM_LodSelector_StreetRandomResidency(benchmark::State& s) { run(s, 0, false, LodMetric::ScreenPixels); }
static void BM_LodSelector_BirdsEyeSse(benchmark::State& s) { run(s, 1, true, LodMetric::ScreenSpaceError); }
// Worst case: τ = 1 px refines everything in view, so the whole district's leaves are visited and drawn.
static void BM_LodSelector_BirdsEyeEverything(benchmark::State& s) { run(s, 1, true, LodMetric::ScreenPixels, 1.0); }
BENCHMARK(BM_LodSelector_Street)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LodSelector_BirdsEye)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LodSelector_StreetRandomResidency)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LodSelector_BirdsEyeSse)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LodSelector_BirdsEyeEverything)->Unit(benchmark::kMicrosecond);
