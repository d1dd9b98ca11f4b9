#pragma once
// Proximity graph of building footprints (seed 002 §3.2): a constrained Delaunay triangulation of the
// footprint edges of the buildings in one region (a road cell); triangles inside footprints are removed,
// triangles crossing a road are removed, and by visibility analysis only triangles whose three vertices
// touch exactly two distinct buildings are kept as "bridges". Two buildings are neighbours when a bridge
// joins them; the edge length is the gap between their footprints (shortest bridge edge between them).

#include "citylod/preprocess/BuildingFacts.h"
#include "citylod/preprocess/CityModel.h"

#include <unordered_map>
#include <utility>
#include <vector>

namespace citylod {

struct ProximityEdge {
    int a = -1, b = -1;       // building indices, a < b
    double gap = 0.0;         // metres between the two footprints along the bridges
    int bridgeTriangles = 0;  // how many CDT triangles link them (a measure of shared frontage)
};

struct ProximityGraph {
    std::vector<int> buildings;        // the building indices this graph covers (valid, sorted, unique)
    std::vector<ProximityEdge> edges;  // sorted by (a, b), no duplicates
};

struct ProximityOptions {
    // Bridges longer than this are ignored (buildings farther apart are never neighbours). Metres.
    double maxGap = 60.0;
    // Footprint vertices closer than this are merged before triangulating. Metres.
    double snapTolerance = 0.01;
};

// Road segments bucketed on a uniform grid, built once and shared by the many buildProximityGraph calls
// of one partition level (one per cell, from any thread: queries are const), so a call costs what its
// cell's neighbourhood holds rather than the whole network. Non-finite points are skipped.
class RoadSegmentIndex {
public:
    explicit RoadSegmentIndex(const std::vector<Road>& roads, double cellSize = 100.0);
    // Every segment whose bounding box meets the box [lo, hi], each once, in index order.
    std::vector<std::pair<glm::dvec2, glm::dvec2>> query(glm::dvec2 lo, glm::dvec2 hi) const;
    std::size_t size() const { return segments_.size(); }

private:
    double cellSize_;
    std::vector<std::pair<glm::dvec2, glm::dvec2>> segments_;
    std::unordered_map<long long, std::vector<int>> cells_;
};

// `buildings` lists indices into `facts` to connect (e.g. one road cell's; facts[i] describes building
// i, as analyzeModel returns them); out-of-range and repeated indices are ignored. `roads` are the
// polylines whose crossing cuts a bridge (pass the roads of the partition level). Buildings without a
// footprint are in `buildings` but get no edges. Footprints that touch or overlap (within
// snapTolerance, or one inside the other) get a gap-0 edge whatever the triangulation says.
ProximityGraph buildProximityGraph(const std::vector<BuildingFacts>& facts, const std::vector<int>& buildings,
                                   const std::vector<Road>& roads, const ProximityOptions& options = {});
// The same with a prebuilt index of the roads (the form to call once per cell).
ProximityGraph buildProximityGraph(const std::vector<BuildingFacts>& facts, const std::vector<int>& buildings,
                                   const RoadSegmentIndex& roads, const ProximityOptions& options = {});

} // namespace citylod
