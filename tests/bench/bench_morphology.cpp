// Morphology by E(t) (seed 000 §4.1): the fast voxel backend against the exact CGAL Nef reference on the
// same inputs (issue 6 asks for >= 100x). Both single-threaded.
//
//   build-generalize/tests/citylod_benchmarks --benchmark_filter=Morphology
//
// Inputs: the 8 x 6 x 4 m notched block of the tests (0.5 m notch, t = 1 m: the closing fills it) and two
// 4 x 4 x 3 m boxes 0.5 m apart (the closing merges them); fast at the default grid step t/8.

#include "../unit/preprocess/GeneralizeShapes.h"

#include "citylod/preprocess/Generalize.h"

#include <benchmark/benchmark.h>

using namespace citylod;

namespace {

NodeMesh input(int which) {
    if (which == 0) return test::notchedBlock(0.5);
    NodeMesh two = test::boxMesh({0, 0, 0}, {4, 4, 3});
    two.append(test::boxMesh({4.5, 0, 0}, {8.5, 4, 3}, 1));
    return two;
}

void run(benchmark::State& state, MorphologyBackend backend) {
    const NodeMesh mesh = input(int(state.range(0)));
    MorphologyOptions o;
    o.t = 1.0;
    o.backend = backend;
    std::size_t triangles = 0;
    for (auto _ : state) {
        auto r = morphology(mesh, MorphologyOp::Close, o);
        if (!r) {
            state.SkipWithError(r.error().message.c_str());
            return;
        }
        triangles = r->triangleCount();
        benchmark::DoNotOptimize(r->positions.data());
    }
    state.counters["triangles_out"] = double(triangles);
    state.SetLabel(state.range(0) == 0 ? "notched block" : "two boxes");
}

void BM_MorphologyCloseFast(benchmark::State& state) { run(state, MorphologyBackend::Fast); }
void BM_MorphologyCloseExact(benchmark::State& state) { run(state, MorphologyBackend::Exact); }

} // namespace

BENCHMARK(BM_MorphologyCloseFast)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MorphologyCloseExact)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);
