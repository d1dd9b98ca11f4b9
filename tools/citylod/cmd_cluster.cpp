// citylod cluster: the cognition-based cluster tree of a city model (seed 002 §3.1–3.5, 3.7), as JSON and
// as an SVG map of footprints, groups, texture classes, landmarks, proximity edges, MST and road cells.

#include "Commands.h"

#include "citylod/preprocess/Clustering.h"
#include "citylod/preprocess/Readers.h"
#include "citylod/preprocess/RoadNetwork.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <memory>

namespace citylod::cli {

namespace {
struct ClusterCliOptions {
    std::string city;
    std::string roads;
    std::string out = "out/cluster/tree.json";
    std::string svg;
    std::string lod = "highest";
    double landmarkHeight = 10.0;
    double maxGap = 60.0;
    int maxChildren = 16;
    std::uint64_t seed = 1;
};

Result<void> run(const ClusterCliOptions& o) {
    const auto start = std::chrono::steady_clock::now();
    ReadOptions ro;
    ro.lod = o.lod;
    auto model = readCityModel(o.city, ro);
    if (!model) return model.error();
    for (const auto& w : model->warnings) spdlog::warn("{}", w);
    if (model->buildings.empty()) return makeError(ErrorCode::InvalidInput, o.city + ": contains no buildings to cluster");
    if (!o.roads.empty()) {
        // Roads go into the city's frame: its CRS and local origin.
        RoadReadOptions rr;
        rr.targetEpsg = model->epsg;
        rr.origin = model->origin;
        const bool osm = o.roads.size() > 4 && (o.roads.ends_with(".osm") || o.roads.ends_with(".xml"));
        auto roads = osm ? readRoadsOsm(o.roads, rr) : readRoadsGeoJson(o.roads, rr);
        if (!roads) return roads.error();
        for (const auto& w : roads->warnings) spdlog::warn("{}", w);
        model->roads.insert(model->roads.end(), roads->roads.begin(), roads->roads.end());
    }
    spdlog::info("{}: {} buildings, {} roads", o.city, model->buildings.size(), model->roads.size());

    ClusterOptions co;
    co.landmarks.neighbourHeightDifference = o.landmarkHeight;
    co.proximity.maxGap = o.maxGap;
    co.tree.maxChildren = o.maxChildren;
    co.texture.seed = o.seed;
    auto result = clusterCity(*model, co);
    if (!result) return result.error();
    if (auto w = writeClusterTreeJson(o.out, *model, *result); !w) return w;
    if (!o.svg.empty())
        if (auto w = writeClusterSvg(o.svg, *model, *result); !w) return w;

    std::vector<int> perLevel(std::size_t(std::max(result->tree.levels, 0)), 0);
    for (const auto& n : result->tree.nodes) ++perLevel[std::size_t(n.level)];
    std::printf("%zu buildings -> %zu nodes in %d levels (%.2f s)\n", result->facts.size(), result->tree.nodes.size(),
                result->tree.levels,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    for (std::size_t l = 0; l < perLevel.size(); ++l) std::printf("  level %zu: %d nodes\n", l, perLevel[l]);
    if (!result->tree.fallback.empty()) std::printf("fallback: %s\n", result->tree.fallback.c_str());
    std::printf("wrote %s%s%s\n", o.out.c_str(), o.svg.empty() ? "" : " and ", o.svg.c_str());
    return {};
}
} // namespace

Command registerCluster(CLI::App& app) {
    auto o = std::make_shared<ClusterCliOptions>();
    CLI::App* sub = app.add_subcommand(
        "cluster", "Cluster buildings into the hierarchical tree (road cells, proximity graph, roof-texture classes, "
                   "landmarks, Gestalt groups) and write it as JSON, optionally drawn as SVG");
    sub->add_option("city", o->city, "City model (CityJSON, CityJSONSeq, CityGML, glTF, OBJ, GeoJSON footprints)")
        ->required();
    sub->add_option("--roads", o->roads, "Road network: GeoJSON LineStrings or OSM XML with highway tags");
    sub->add_option("-o,--out", o->out, "Cluster tree JSON to write")->capture_default_str();
    sub->add_option("--svg", o->svg, "Also draw the clustering into this SVG file");
    sub->add_option("--lod", o->lod, "LoD per building: highest, lowest or e.g. 2.2")->capture_default_str();
    sub->add_option("--landmark-height", o->landmarkHeight,
                    "Metres above the neighbours' mean height that make a landmark (seed 002: 10)")
        ->check(kPositive)->capture_default_str();
    sub->add_option("--max-gap", o->maxGap, "Largest gap (m) between footprints that still makes neighbours")
        ->check(kPositive)->capture_default_str();
    sub->add_option("--max-children", o->maxChildren, "Largest fan-out; bigger nodes are split in k-d halves")
        ->check(CLI::Range(2, 1024))->capture_default_str();
    sub->add_option("--seed", o->seed, "Seed of the texture SOM (same seed, same tree)")->capture_default_str();
    return [o] { return run(*o); };
}

} // namespace citylod::cli
