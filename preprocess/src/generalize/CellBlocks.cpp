// Cell generalization (Glander & Döllner, seed 001 §21.3.1): a road cell becomes one prismatic block.
//   §21.3.1.2  height = Σ h_i a_i / Σ a_i over the cell's buildings (a = footprint area); when the built
//              share Σ a_i / cell area is too small the block would misrepresent the cell, so the
//              buildings are preserved instead (the paper's second option)
//   §21.3.1.3  streets buffered by half their width and subtracted from the cell (2D Booleans, Clipper)
//   §21.3.1.4  outliers h > h̄ + k·σ (k = 2) and landmarks are left out of the block and kept apart.
// Choices the paper leaves open: σ is area-weighted like h̄; the block height is the mean over the buildings
// that stay in the block (an outlier would otherwise lift the block it was taken out of); the block stands
// on the area-weighted mean ground height.

#include "citylod/preprocess/Generalize.h"

#include "generalize/Prism.h"

#include <cmath>
#include <limits>

namespace citylod {

using generalize::collectPolygons;
using generalize::extrudePolygon;
using generalize::kClipperScale;
using generalize::toClipperPath;

Result<CellBlockResult> cellBlock(const FootprintPolygon& cell, std::span<const Road> roads,
                                  std::span<const CellBlockBuilding> buildings, const CellBlockOptions& options) {
    ClipperLib::Paths cellPaths{toClipperPath(cell.outer)};
    for (const auto& h : cell.holes) cellPaths.push_back(toClipperPath(h));
    double cellArea = 0.0;
    for (const auto& p : cellPaths) cellArea += ClipperLib::Area(p) / (kClipperScale * kClipperScale);
    if (!(cellArea > 0.0)) return makeError(ErrorCode::InvalidInput, "cell block: the cell has no area (is its outer ring counter-clockwise?)");

    CellBlockResult result;
    // §21.3.1.2/4: statistics over the non-landmark buildings, outliers against them.
    double sumA = 0.0, sumAH = 0.0, built = 0.0;
    for (const auto& b : buildings) {
        built += b.footprintArea;
        if (b.landmark) continue;
        sumA += b.footprintArea;
        sumAH += b.footprintArea * b.height;
    }
    result.builtShare = built / cellArea;
    result.meanAll = sumA > 0.0 ? sumAH / sumA : 0.0;
    double var = 0.0;
    for (const auto& b : buildings)
        if (!b.landmark) var += b.footprintArea * (b.height - result.meanAll) * (b.height - result.meanAll);
    result.sigma = sumA > 0.0 ? std::sqrt(var / sumA) : 0.0;
    if (result.builtShare < options.minBuiltShare || sumA <= 0.0) {
        for (const auto& b : buildings) result.apart.push_back(b.building);
        return result;
    }
    double blockA = 0.0, blockAH = 0.0, blockAG = 0.0;
    for (const auto& b : buildings) {
        const bool outlier = b.height > result.meanAll + options.outlierK * result.sigma;
        if (b.landmark || outlier) {
            result.apart.push_back(b.building);
            continue;
        }
        blockA += b.footprintArea;
        blockAH += b.footprintArea * b.height;
        blockAG += b.footprintArea * b.groundZ;
    }
    if (blockA <= 0.0) return result;
    result.height = blockAH / blockA;
    const double ground = blockAG / blockA;

    // §21.3.1.3: streets as buffered polygons, subtracted from the cell.
    // Only roads whose buffered box meets the cell's box can change it: subtracting every road of the
    // district from every cell made the operator quadratic (about 10 s per cell on the 60,000-building
    // district's 22,188 roads, all in Clipper's scanbeam).
    glm::dvec2 cellMin(std::numeric_limits<double>::max()), cellMax(std::numeric_limits<double>::lowest());
    for (const auto& q : cell.outer) {
        cellMin = glm::min(cellMin, q);
        cellMax = glm::max(cellMax, q);
    }
    ClipperLib::Paths streets;
    for (const Road& road : roads) {
        if (road.points.size() < 2 || !(road.width > 0.0)) continue;
        glm::dvec2 roadMin(std::numeric_limits<double>::max()), roadMax(std::numeric_limits<double>::lowest());
        for (const auto& q : road.points) {
            roadMin = glm::min(roadMin, q);
            roadMax = glm::max(roadMax, q);
        }
        const double reach = road.width;  // the buffer is half the width; a square cap adds as much again
        if (roadMin.x - reach > cellMax.x || roadMax.x + reach < cellMin.x || roadMin.y - reach > cellMax.y ||
            roadMax.y + reach < cellMin.y)
            continue;
        ClipperLib::ClipperOffset one;
        one.AddPath(toClipperPath(road.points), ClipperLib::jtMiter, ClipperLib::etOpenSquare);
        ClipperLib::Paths buffered;
        one.Execute(buffered, 0.5 * road.width * kClipperScale);
        streets.insert(streets.end(), buffered.begin(), buffered.end());
    }
    ClipperLib::Clipper clipper;
    clipper.AddPaths(cellPaths, ClipperLib::ptSubject, true);
    clipper.AddPaths(streets, ClipperLib::ptClip, true);
    ClipperLib::PolyTree tree;
    clipper.Execute(ClipperLib::ctDifference, tree, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    std::vector<FootprintPolygon> pieces;
    if (options.clip) {
        // Only part of the cell's buildings (a node split spatially): the block covers their box only.
        ClipperLib::Paths diff;
        ClipperLib::PolyTreeToPaths(tree, diff);
        const ClipperLib::Path box = toClipperPath({options.clipMin, {options.clipMax.x, options.clipMin.y}, options.clipMax, {options.clipMin.x, options.clipMax.y}});
        ClipperLib::Clipper c2;
        c2.AddPaths(diff, ClipperLib::ptSubject, true);
        c2.AddPath(box, ClipperLib::ptClip, true);
        ClipperLib::PolyTree clipped;
        c2.Execute(ClipperLib::ctIntersection, clipped, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
        collectPolygons(clipped, pieces);
    } else {
        collectPolygons(tree, pieces);
    }
    for (const auto& piece : pieces) extrudePolygon(piece, ground, ground + result.height, result.block);
    result.block.features.assign(result.block.positions.size(), 0);
    applyClassColours(result.block);
    return result;
}

} // namespace citylod
