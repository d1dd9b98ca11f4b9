// CityJSONSeq streaming: buildings per second and peak RSS while reading a .city.jsonl feature by feature
// with a callback that keeps nothing. Memory must not grow with the file: compare the peak RSS of the
// first N buildings with the peak of the whole file (the benchmark reports both).
//   CITYLOD_BENCH_CITYJSONSEQ=/tmp/g60k/city.city.jsonl build/tests/citylod_benchmarks --benchmark_filter=CityJsonSeq

#include "citylod/preprocess/Readers.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <sys/resource.h>

namespace {

double peakRssMb() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_maxrss) / 1024.0;
}

// Arg: how many buildings to read before stopping (0 = the whole file).
void BM_CityJsonSeq_Stream(benchmark::State& state) {
    const char* path = std::getenv("CITYLOD_BENCH_CITYJSONSEQ");
    if (!path || !*path) return state.SkipWithError("set CITYLOD_BENCH_CITYJSONSEQ to a .city.jsonl file");
    const auto limit = std::size_t(state.range(0));
    std::size_t buildings = 0, triangles = 0;
    for (auto _ : state) {
        buildings = 0;
        triangles = 0;
        auto r = citylod::readCityJsonSeq(path, {}, [&](citylod::Building&& b, const citylod::CityModel&) -> citylod::Result<void> {
            for (const auto& s : b.surfaces) triangles += s.triangles.size();
            if (limit && ++buildings >= limit) return citylod::makeError(citylod::ErrorCode::Internal, "limit reached");
            if (!limit) ++buildings;
            return {};
        });
        if (!r && !limit) return state.SkipWithError(r.error().message.c_str());
    }
    state.counters["buildings"] = double(buildings);
    state.counters["triangles"] = double(triangles);
    state.counters["buildings_per_s"] = benchmark::Counter(double(buildings), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["peak_rss_MB"] = peakRssMb();
}

} // namespace

// Small prefix first, so its peak RSS is measured before the whole file raises it.
BENCHMARK(BM_CityJsonSeq_Stream)->Arg(2000)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(1);
