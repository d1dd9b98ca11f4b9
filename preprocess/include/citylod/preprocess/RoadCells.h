#pragma once
// Road cells (seed 001 §21.3.1.1): the faces of the planar arrangement of the road polylines. A hierarchy
// of partitions, one per street class threshold: the finest uses every road, coarser ones only the more
// important roads (by Road::hierarchy), so every coarse cell is a union of finer cells.
//
// Units: metres, CityModel local frame. Buildings are located by their footprint centroid.

#include "citylod/core/Result.h"
#include "citylod/preprocess/BuildingFacts.h"
#include "citylod/preprocess/CityModel.h"

#include <vector>

namespace citylod {

struct RoadCell {
    // Boundary of the face: outer ring counter-clockwise, holes (islands of the arrangement) clockwise.
    // The unbounded outer face has an empty outer ring (it is everything outside the road network).
    FootprintPolygon boundary;
    bool unbounded = false;
    int parent = -1;             // index of the cell containing it in the next coarser partition, -1 at the top
    std::vector<int> buildings;  // building indices whose centroid lies in this cell
};

struct RoadCellPartition {
    int maxHierarchy = 0;            // roads with hierarchy <= this bound the cells (the largest present)
    std::vector<RoadCell> cells;     // cells[0] is the unbounded face; bounded cells follow
    std::vector<int> cellOfBuilding;  // per building index (position in facts), the cell it lies in
};

struct RoadCellHierarchy {
    // levels[0] is the finest partition (all roads), levels.back() the coarsest. Empty when there are no
    // roads; then callers fall back to other clustering (and say so).
    std::vector<RoadCellPartition> levels;
};

struct RoadCellOptions {
    // Hierarchy thresholds from finest to coarsest; a threshold with no road of its class is skipped so
    // levels never repeat the same partition. Default: all roads, then hierarchy <= 2, <= 1, <= 0.
    std::vector<int> hierarchyThresholds{1000, 2, 1, 0};
    // Road points closer than this merge (first come) before the arrangement so nearly-touching ends
    // connect; a dead end that stops within it of another road's segment gets a short connector across
    // that segment (an undershot T-junction); faces whose outer boundary fits in a box of this diagonal
    // (slivers where three streets cross nearly at one point) join a neighbouring cell.
    double snapTolerance = 0.5;  // metres
};

// Builds the arrangement per threshold (CGAL Arrangement_2, exact) and locates every building's
// centroid (batched point location) in the finest level; at coarser levels a building is in the parent
// of its finer cell, so it lies in exactly one cell per level and the levels nest. A centroid exactly on
// a road goes to the face left of the halfedge the location reports. Building indices are positions in
// `facts` (facts[i].building == i as analyzeModel returns them). Dead ends, isolated streets, duplicated
// and overlapping roads never split a cell. Fails with InvalidInput only for non-finite coordinates.
Result<RoadCellHierarchy> buildRoadCells(const std::vector<Road>& roads, const std::vector<BuildingFacts>& facts,
                                         const RoadCellOptions& options = {});

} // namespace citylod
