// Cost of the level-1 per-volume id check (volumesStayClosed, TileWriter.h) next to the level-1 operator
// it follows in `citylod build` (conflate+qem over a group's leaves), on a generated district where every
// building that can have interiors has them. The ratio of the two is what the check adds to level 1.
//
//   build-sections/tests/citylod_benchmarks --benchmark_filter=Level1
#include "citylod/preprocess/CloseVolumes.h"
#include "citylod/preprocess/Generate.h"
#include "citylod/preprocess/Hlod.h"
#include "citylod/preprocess/Readers.h"
#include "citylod/preprocess/TileWriter.h"

#include "ImageCompare.h"

#include <benchmark/benchmark.h>

#include <filesystem>

namespace {
using namespace citylod;

struct District {
    CityModel model;
    std::vector<NodeMesh> leaves;
    std::vector<const NodeMesh*> children;
    std::vector<int> buildings;
};

const District& district() {
    static const District d = [] {
        District out;
        const std::filesystem::path dir = citylod::test::processScratchDir("bench_level1_volumes");
        std::filesystem::remove_all(dir);
        gen::GenerateConfig g;
        g.buildings = 60;
        g.interiors = 60;
        g.textureSize = 16;
        g.seed = 1;
        if (!gen::generateDistrict(g, dir)) return out;
        auto m = readCityModel(dir / "city.json");
        if (!m) return out;
        closeOpenVolumes(*m);
        out.model = std::move(*m);
        for (std::size_t b = 0; b < out.model.buildings.size(); ++b) out.leaves.push_back(buildingMesh(out.model, b));
        for (std::size_t b = 0; b < out.leaves.size(); ++b) {
            out.children.push_back(&out.leaves[b]);
            out.buildings.push_back(int(b));
        }
        return out;
    }();
    return d;
}

void BM_Level1Operator(benchmark::State& state) {
    const District& d = district();
    const Operator op = defaultOperator(HlodOptions{});
    for (auto _ : state) {
        auto m = op.apply(OperatorInput{1, d.children, &d.model, d.buildings});
        benchmark::DoNotOptimize(m);
    }
}
BENCHMARK(BM_Level1Operator)->Unit(benchmark::kMillisecond);

void BM_Level1VolumesStayClosed(benchmark::State& state) {
    const District& d = district();
    auto m = defaultOperator(HlodOptions{}).apply(OperatorInput{1, d.children, &d.model, d.buildings});
    if (!m) {
        state.SkipWithError("operator failed");
        return;
    }
    bool closed = false;
    for (auto _ : state) benchmark::DoNotOptimize(closed = volumesStayClosed(*m));
    state.counters["triangles"] = double(m->triangleCount());
    state.counters["closed"] = closed ? 1.0 : 0.0;
}
BENCHMARK(BM_Level1VolumesStayClosed)->Unit(benchmark::kMillisecond);

} // namespace
