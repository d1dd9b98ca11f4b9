// The clustering pipeline: analysis, road cells, and per finest cell the proximity graph, texture classes,
// landmarks and Gestalt groups (cells are independent, so they run in parallel), then the cluster tree.

#include "citylod/preprocess/Clustering.h"

#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include <chrono>

namespace citylod {

namespace {

struct RegionResult {
    ProximityGraph graph;
    std::vector<int> classes;
    std::vector<bool> landmarks;
    GestaltResult gestalt;
};

double secondsSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

} // namespace

Result<ClusteringResult> clusterCity(const CityModel& model, const ClusterOptions& o) {
    ClusteringResult r;
    auto t = std::chrono::steady_clock::now();
    r.facts = analyzeModel(model, o.analysis);
    spdlog::info("cluster: analysed {} buildings in {:.2f} s", r.facts.size(), secondsSince(t));

    t = std::chrono::steady_clock::now();
    if (!model.roads.empty()) {
        auto cells = buildRoadCells(model.roads, r.facts, o.cells);
        if (!cells) return cells.error();
        r.cells = std::move(*cells);
    }
    std::vector<std::vector<int>> regions;
    if (!r.cells.levels.empty()) {
        for (const RoadCell& c : r.cells.levels.front().cells)
            if (!c.buildings.empty()) regions.push_back(c.buildings);
        spdlog::info("cluster: {} road-cell levels, {} occupied finest cells in {:.2f} s", r.cells.levels.size(),
                     regions.size(), secondsSince(t));
    } else {
        std::vector<int> all(r.facts.size());
        for (std::size_t i = 0; i < all.size(); ++i) all[i] = int(i);
        regions.push_back(std::move(all));
    }

    t = std::chrono::steady_clock::now();
    // One spatial index of all road segments, shared by every region (building one per region costs
    // far more than the regions' own work).
    const RoadSegmentIndex roadIndex(model.roads);
    std::vector<RegionResult> results(regions.size());
    tbb::parallel_for(std::size_t(0), regions.size(), [&](std::size_t i) {
        const auto& buildings = regions[i];
        RegionResult& rr = results[i];
        rr.graph = buildProximityGraph(r.facts, buildings, roadIndex, o.proximity);
        TextureClassOptions texture = o.texture;
        texture.seed = o.texture.seed + i;  // per region, still deterministic
        rr.classes = classifyRoofTextures(r.facts, rr.graph.buildings, texture);
        rr.landmarks = detectLandmarks(r.facts, rr.graph.buildings, rr.graph, o.landmarks);
        rr.gestalt = gestaltGroups(r.facts, rr.graph, rr.classes, rr.landmarks, o.gestalt);
    });

    r.textureClass.assign(r.facts.size(), -1);
    r.landmark.assign(r.facts.size(), false);
    r.groupOfBuilding.assign(r.facts.size(), -1);
    std::vector<std::vector<int>> groups;
    int classOffset = 0;
    for (const RegionResult& rr : results) {
        int maxClass = -1;
        for (std::size_t k = 0; k < rr.graph.buildings.size(); ++k) {
            const auto b = std::size_t(rr.graph.buildings[k]);
            r.textureClass[b] = classOffset + rr.classes[k];
            maxClass = std::max(maxClass, rr.classes[k]);
            r.landmark[b] = rr.landmarks[k];
        }
        classOffset += maxClass + 1;
        r.proximity.insert(r.proximity.end(), rr.graph.edges.begin(), rr.graph.edges.end());
        r.mst.insert(r.mst.end(), rr.gestalt.mst.begin(), rr.gestalt.mst.end());
        for (const auto& g : rr.gestalt.groups) {
            for (int b : g) r.groupOfBuilding[std::size_t(b)] = int(groups.size());
            groups.push_back(g);
        }
    }
    std::size_t landmarks = 0;
    for (bool l : r.landmark) landmarks += l;
    spdlog::info("cluster: {} proximity edges, {} texture classes, {} landmarks, {} groups in {:.2f} s",
                 r.proximity.size(), classOffset, landmarks, groups.size(), secondsSince(t));

    r.tree = buildClusterTree(r.facts, groups, r.landmark, r.cells, r.proximity, o);
    if (!r.tree.fallback.empty()) spdlog::warn("cluster: {}", r.tree.fallback);
    return r;
}

} // namespace citylod
