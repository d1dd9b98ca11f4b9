// CityJSON parsing speed: simdjson (DOM, what readCityJson uses) against nlohmann-json on the same text,
// for the largest real sample (Delft, 1.4 MB) and a synthetic district built in memory (20,000 LoD2 houses,
// one Building + one BuildingPart each, semantics on every face). Counters: buildings per second and the
// heap the parsed document holds (mallinfo2 before/after, while the document is alive).
//
//   build-cityjson/tests/citylod_benchmarks --benchmark_filter=CityJson
#include "citylod/core/FileIo.h"
#include "citylod/preprocess/Readers.h"

#include "ImageCompare.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <simdjson.h>

#include <malloc.h>

#include <string>

namespace {

// 20,000 houses on a grid, each a gabled LoD2 solid (10 vertices, 7 faces), in the style of 3DBAG files:
// Building with a BuildingPart child carrying the geometry, integer vertices with a millimetre transform.
const std::string& syntheticDistrict() {
    static const std::string text = [] {
        constexpr int kHouses = 20000;
        std::string objects, vertices;
        objects.reserve(std::size_t(kHouses) * 700);
        vertices.reserve(std::size_t(kHouses) * 300);
        for (int h = 0; h < kHouses; ++h) {
            const int x = (h % 200) * 20000, y = (h / 200) * 20000, base = h * 10;
            const int corners[10][3] = {{0, 0, 0},         {10000, 0, 0},     {10000, 8000, 0},  {0, 8000, 0},
                                        {0, 0, 6000},      {10000, 0, 6000},  {10000, 8000, 6000}, {0, 8000, 6000},
                                        {0, 4000, 9000},   {10000, 4000, 9000}};
            for (const auto& c : corners) {
                if (!vertices.empty()) vertices += ',';
                vertices += '[' + std::to_string(x + c[0]) + ',' + std::to_string(y + c[1]) + ',' +
                            std::to_string(c[2]) + ']';
            }
            auto v = [&](int i) { return std::to_string(base + i); };
            const std::string id = "house-" + std::to_string(h);
            if (h) objects += ',';
            objects += '"' + id + "\":{\"type\":\"Building\",\"attributes\":{\"measuredHeight\":9.0},\"children\":[\"" +
                       id + "-0\"]},\"" + id + "-0\":{\"type\":\"BuildingPart\",\"parents\":[\"" + id +
                       "\"],\"geometry\":[{\"type\":\"Solid\",\"lod\":\"2.2\",\"boundaries\":[[[[" + v(0) + ',' +
                       v(3) + ',' + v(2) + ',' + v(1) + "]],[[" + v(0) + ',' + v(1) + ',' + v(5) + ',' + v(4) +
                       "]],[[" + v(2) + ',' + v(3) + ',' + v(7) + ',' + v(6) + "]],[[" + v(1) + ',' + v(2) + ',' +
                       v(6) + ',' + v(9) + ',' + v(5) + "]],[[" + v(3) + ',' + v(0) + ',' + v(4) + ',' + v(8) + ',' +
                       v(7) + "]],[[" + v(4) + ',' + v(5) + ',' + v(9) + ',' + v(8) + "]],[[" + v(6) + ',' + v(7) +
                       ',' + v(8) + ',' + v(9) + "]]]],\"semantics\":{\"surfaces\":[{\"type\":\"GroundSurface\"},"
                       "{\"type\":\"WallSurface\"},{\"type\":\"RoofSurface\"}],\"values\":[[0,1,1,1,1,2,2]]}}]}";
        }
        return "{\"type\":\"CityJSON\",\"version\":\"2.0\",\"transform\":{\"scale\":[0.001,0.001,0.001],"
               "\"translate\":[85000,446000,0]},\"metadata\":{\"referenceSystem\":"
               "\"https://www.opengis.net/def/crs/EPSG/0/7415\"},\"CityObjects\":{" +
               objects + "},\"vertices\":[" + vertices + "]}";
    }();
    return text;
}

std::string delftText() {
    const std::string dir = citylod::test::sharedDataDir();
    if (dir.empty()) return {};
    auto bytes = citylod::readFileBytes(dir + "/cityjson/cjio-testdata/delft.json");
    return bytes ? std::string(bytes->begin(), bytes->end()) : std::string();
}

// Arg 2: any CityJSON file named by CITYLOD_BENCH_CITYJSON (e.g. a generated 60,000-building district),
// with its building count in CITYLOD_BENCH_BUILDINGS (default 60000); skipped when unset.
std::string fileText() {
    const char* path = std::getenv("CITYLOD_BENCH_CITYJSON");
    if (!path || !*path) return {};
    auto bytes = citylod::readFileBytes(path);
    return bytes ? std::string(bytes->begin(), bytes->end()) : std::string();
}

const std::string& input(int which) {
    static const std::string delft = delftText();
    static const std::string file = fileText();  // empty unless CITYLOD_BENCH_CITYJSON is set
    if (which == 2) return file;
    return which == 0 ? delft : syntheticDistrict();
}

double buildingsIn(int which) {
    if (which == 0) return 160.0;  // Building objects in Delft
    if (which == 1) return 20000.0;
    const char* n = std::getenv("CITYLOD_BENCH_BUILDINGS");
    return n && *n ? std::atof(n) : 60000.0;
}

double heapBytes() { return double(mallinfo2().uordblks); }

void setCounters(benchmark::State& state, int which, double heldBytes) {
    state.counters["buildings_per_s"] =
        benchmark::Counter(buildingsIn(which), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["MB_per_s"] =
        benchmark::Counter(double(input(which).size()) / 1e6, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["doc_heap_MB"] = heldBytes / 1e6;
    state.counters["input_MB"] = double(input(which).size()) / 1e6;
}

void BM_CityJson_ParseSimdjson(benchmark::State& state) {
    const int which = int(state.range(0));
    if (input(which).empty()) return state.SkipWithError("input missing (shared data, or CITYLOD_BENCH_CITYJSON unset)");
    const simdjson::padded_string padded(input(which));
    double held = 0.0;
    for (auto _ : state) {
        const double before = heapBytes();
        simdjson::dom::parser parser;  // fresh per iteration: its buffers are the document's memory
        simdjson::dom::element doc;
        if (parser.parse(padded).get(doc) != simdjson::SUCCESS) return state.SkipWithError("parse failed");
        benchmark::DoNotOptimize(doc);
        held = heapBytes() - before;
    }
    setCounters(state, which, held);
}

void BM_CityJson_ParseNlohmann(benchmark::State& state) {
    const int which = int(state.range(0));
    if (input(which).empty()) return state.SkipWithError("input missing (shared data, or CITYLOD_BENCH_CITYJSON unset)");
    double held = 0.0;
    for (auto _ : state) {
        const double before = heapBytes();
        nlohmann::json doc = nlohmann::json::parse(input(which));
        benchmark::DoNotOptimize(doc);
        held = heapBytes() - before;
    }
    setCounters(state, which, held);
}

// The whole reader: parse, validate, merge parts, triangulate.
void BM_CityJson_ReadCityModel(benchmark::State& state) {
    const int which = int(state.range(0));
    if (input(which).empty()) return state.SkipWithError("input missing (shared data, or CITYLOD_BENCH_CITYJSON unset)");
    double held = 0.0;
    for (auto _ : state) {
        const double before = heapBytes();
        auto model = citylod::readCityJsonText(input(which), "bench.json", {});
        if (!model) return state.SkipWithError(model.error().message.c_str());
        benchmark::DoNotOptimize(model->buildings.data());
        held = heapBytes() - before;
    }
    setCounters(state, which, held);
}

} // namespace

// Arg 0: Delft (real, 1.4 MB, 160 buildings among 570 objects); arg 1: synthetic 20,000 houses.
BENCHMARK(BM_CityJson_ParseSimdjson)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CityJson_ParseNlohmann)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CityJson_ReadCityModel)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
