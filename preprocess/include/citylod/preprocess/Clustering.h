#pragma once
// Cognition-based clustering of buildings into a hierarchical cluster tree (seed 002 §3.3–3.5 and 3.7,
// with the road-cell hierarchy of seed 001 §21.3.1.1 and its outlier rule of §21.3.1.4).
//
// Pipeline (clusterCity): analysis → road cells → per finest cell: proximity graph → roof-texture classes
// (SOM) → landmarks → Gestalt grouping (MST, linear detection, discrete polygons) → level-1 groups →
// cells from the finest to the coarsest street class → root. Every step is a plain function on plain data
// so it can be tested alone.

#include "citylod/core/Result.h"
#include "citylod/preprocess/BuildingFacts.h"
#include "citylod/preprocess/CityModel.h"
#include "citylod/preprocess/ProximityGraph.h"
#include "citylod/preprocess/RoadCells.h"

#include <cstdint>
#include <string>
#include <vector>

namespace citylod {

// ---------------------------------------------------------------------------------------------------
// Texture classes (§3.3.2): a self-organising map over roof features, trained per local region.

struct TextureClassOptions {
    int mapWidth = 3, mapHeight = 2;  // SOM units (a small map: a road cell rarely has more styles)
    int epochs = 40;
    double initialLearningRate = 0.5;
    std::uint64_t seed = 1;           // training order and initial prototypes: same seed, same classes
    // SOM units whose prototypes lie closer than this in feature space are one class. Without this merge a
    // map always splits a uniform region into up to mapWidth*mapHeight classes; with it, a region with one
    // roof texture is one class and clearly different textures are different classes.
    double classMergeDistance = 0.25;
};

// The feature vector of a building's roof: hue as a point on the colour wheel scaled by saturation (greys
// sit at the centre whatever their hue), value, and the hue spread. Each component is in about [-1, 1].
std::vector<double> roofFeatureVector(const RoofTextureFeatures& roof);

// Class per listed building (indices into `facts`); classes are numbered 0.. within the call.
std::vector<int> classifyRoofTextures(const std::vector<BuildingFacts>& facts, const std::vector<int>& buildings,
                                      const TextureClassOptions& options = {});

// ---------------------------------------------------------------------------------------------------
// Landmarks (§3.4; seed 001 §21.3.1.4).

struct LandmarkOptions {
    double neighbourHeightDifference = 10.0;  // metres above the mean height of its proximity neighbours
    // Also a landmark when taller than mean + k·σ of its cell (cells with at least minCellBuildings).
    double cellSigmaK = 2.0;
    int minCellBuildings = 5;
    // The paper's rule is |h − mean|; by default only taller buildings count, because a low building
    // between towers is not what landmark preservation is for. Set true for the paper's absolute rule.
    bool absoluteDifference = false;
};

// true for each listed building that is a landmark (parallel to `buildings`).
std::vector<bool> detectLandmarks(const std::vector<BuildingFacts>& facts, const std::vector<int>& buildings,
                                  const ProximityGraph& graph, const LandmarkOptions& options = {});

// ---------------------------------------------------------------------------------------------------
// Gestalt grouping (§3.5): MST, linear detection, discrete-polygon clustering.

struct GestaltOptions {
    double collinearDegrees = 20.0;   // consecutive edges within this turn are "in line" (linear detection)
    double turnCutDegrees = 60.0;     // an MST edge turning more than this from the chain it continues is cut
    double maxMstGap = 25.0;          // MST edges longer than this (metres) are cut (proximity principle)
    // A discrete (single) building joins a neighbouring group when its height and area are within these
    // ratios of the group's mean and the linking edge is no longer than maxMstGap.
    double discreteHeightRatio = 2.0;
    double discreteAreaRatio = 4.0;
    int maxGroupSize = 24;            // larger groups are split at their longest MST edge
};

struct GestaltResult {
    std::vector<ProximityEdge> segmented;  // proximity edges left after texture and landmark cuts
    std::vector<ProximityEdge> mst;        // spanning forest of `segmented`
    std::vector<ProximityEdge> final;      // edges that define the groups (after linear detection etc.)
    std::vector<std::vector<int>> groups;  // building indices per group; every listed building in exactly one
    std::vector<int> discreteJoined;       // buildings attached by discrete-polygon clustering
};

// `textureClass` and `landmark` are parallel to graph.buildings.
GestaltResult gestaltGroups(const std::vector<BuildingFacts>& facts, const ProximityGraph& graph,
                            const std::vector<int>& textureClass, const std::vector<bool>& landmark,
                            const GestaltOptions& options = {});

// ---------------------------------------------------------------------------------------------------
// The cluster tree (§3.7): level 0 buildings, 1 Gestalt groups, 2.. road cells from finest to coarsest,
// then the root.

struct ClusterNode {
    int level = 0;                // 0 building, 1 group, 2.. cell levels, top = root
    int parent = -1;
    std::vector<int> children;    // node indices
    std::vector<int> buildings;   // every building below (for a leaf: itself)
    std::string reason;           // why this node exists: "building", "gestalt group", "road cell", ...
    glm::dvec2 centroid{0.0};     // footprint-area-weighted centroid of its buildings
    bool landmark = false;        // a landmark's own leaf and singleton group
};

struct ClusterTree {
    std::vector<ClusterNode> nodes;
    int root = -1;
    std::vector<int> leafOfBuilding;  // node index of each building's leaf
    int levels = 0;                   // root level + 1
    std::string fallback;             // empty, or which fallback built the upper levels and why
};

struct ClusterTreeOptions {
    int maxChildren = 16;  // larger fan-outs are split spatially (k-d halves) into intermediate nodes
};

// Diagnostics kept for pictures and tests.
struct ClusteringResult {
    std::vector<BuildingFacts> facts;
    RoadCellHierarchy cells;
    std::vector<int> textureClass;       // per building; -1 when not classified
    std::vector<bool> landmark;          // per building
    std::vector<ProximityEdge> proximity;  // all cells' proximity edges
    std::vector<ProximityEdge> mst;        // all cells' MST edges
    std::vector<int> groupOfBuilding;    // level-1 group index per building
    ClusterTree tree;
};

struct ClusterOptions {
    AnalysisOptions analysis;
    RoadCellOptions cells;
    ProximityOptions proximity;
    TextureClassOptions texture;
    LandmarkOptions landmarks;
    GestaltOptions gestalt;
    ClusterTreeOptions tree;
    // Without roads: single-link clustering of the proximity graph at these gaps (metres), coarse last.
    std::vector<double> singleLinkGaps{15.0, 40.0, 100.0};
};

Result<ClusteringResult> clusterCity(const CityModel& model, const ClusterOptions& options = {});

// Builds the tree from level-1 groups and the cell hierarchy (empty hierarchy: single-link fallback on
// `proximity`, and a spatial k-d split when that leaves too many top nodes).
ClusterTree buildClusterTree(const std::vector<BuildingFacts>& facts, const std::vector<std::vector<int>>& groups,
                             const std::vector<bool>& landmark, const RoadCellHierarchy& cells,
                             const std::vector<ProximityEdge>& proximity, const ClusterOptions& options);

// Writes the tree as JSON (nodes, levels, children, building ids, reasons), atomically.
Result<void> writeClusterTreeJson(const std::filesystem::path& path, const CityModel& model, const ClusteringResult& r);

// Draws footprints coloured by group and texture class, landmarks, proximity edges, the MST and road
// cells into an SVG, atomically.
Result<void> writeClusterSvg(const std::filesystem::path& path, const CityModel& model, const ClusteringResult& r);

} // namespace citylod
