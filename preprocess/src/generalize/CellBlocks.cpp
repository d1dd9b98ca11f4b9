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
#include "citylod/preprocess/Triangulate.h"

#include <clipper.hpp>

#include <cmath>
#include <limits>

namespace citylod {
namespace {

constexpr double kScale = 1000.0;  // Clipper works on integer millimetres

ClipperLib::Path toPath(const std::vector<glm::dvec2>& ring) {
    ClipperLib::Path path;
    path.reserve(ring.size());
    for (const auto& p : ring) path.emplace_back(ClipperLib::cInt(std::llround(p.x * kScale)), ClipperLib::cInt(std::llround(p.y * kScale)));
    return path;
}

std::vector<glm::dvec2> fromPath(const ClipperLib::Path& path) {
    std::vector<glm::dvec2> ring;
    ring.reserve(path.size());
    for (const auto& p : path) ring.emplace_back(double(p.X) / kScale, double(p.Y) / kScale);
    return ring;
}

// Appends the closed prism over `polygon` (outer counter-clockwise, holes clockwise) from z0 to z1.
void extrude(const FootprintPolygon& polygon, double z0, double z1, NodeMesh& out) {
    Surface cap;
    cap.rings.emplace_back();
    for (const auto& p : polygon.outer) cap.rings.back().emplace_back(p.x, p.y, z1);
    for (const auto& hole : polygon.holes) {
        cap.rings.emplace_back();
        for (const auto& p : hole) cap.rings.back().emplace_back(p.x, p.y, z1);
    }
    if (!triangulateSurface(cap)) return;  // a sliver Clipper kept: nothing to draw
    const auto add = [&](glm::dvec3 p, SemanticClass c, glm::vec3 n) {
        out.positions.push_back(p);
        out.normals.push_back(n);
        out.semantics.push_back(c);
        return std::uint32_t(out.positions.size() - 1);
    };
    std::vector<glm::dvec3> flat;
    for (const auto& r : cap.rings) flat.insert(flat.end(), r.begin(), r.end());
    const auto top = std::uint32_t(out.positions.size());
    for (const auto& p : flat) add(p, SemanticClass::Roof, {0, 0, 1});
    const auto bottom = std::uint32_t(out.positions.size());
    for (const auto& p : flat) add({p.x, p.y, z0}, SemanticClass::Ground, {0, 0, -1});
    for (const auto& t : cap.triangles) {
        out.indices.insert(out.indices.end(), {top + t[0], top + t[1], top + t[2]});
        out.indices.insert(out.indices.end(), {bottom + t[0], bottom + t[2], bottom + t[1]});
    }
    for (const auto& ring : cap.rings)
        for (std::size_t i = 0; i < ring.size(); ++i) {
            const glm::dvec3 a = ring[i], b = ring[(i + 1) % ring.size()];
            const glm::dvec3 n = glm::dvec3(b.y - a.y, a.x - b.x, 0.0);
            const glm::vec3 normal = glm::length(n) > 0.0 ? glm::vec3(glm::normalize(n)) : glm::vec3(1, 0, 0);
            const auto v0 = add({a.x, a.y, z0}, SemanticClass::Wall, normal), v1 = add({b.x, b.y, z0}, SemanticClass::Wall, normal);
            const auto v2 = add({b.x, b.y, z1}, SemanticClass::Wall, normal), v3 = add({a.x, a.y, z1}, SemanticClass::Wall, normal);
            out.indices.insert(out.indices.end(), {v0, v1, v2, v0, v2, v3});
        }
}

void collect(const ClipperLib::PolyNode& node, std::vector<FootprintPolygon>& out) {
    for (const ClipperLib::PolyNode* child : node.Childs) {
        // Children of the root are outers; their children holes; the holes' children outers again.
        FootprintPolygon polygon;
        polygon.outer = fromPath(child->Contour);
        for (const ClipperLib::PolyNode* hole : child->Childs) {
            polygon.holes.push_back(fromPath(hole->Contour));
            collect(*hole, out);
        }
        out.push_back(std::move(polygon));
    }
}

} // namespace

Result<CellBlockResult> cellBlock(const FootprintPolygon& cell, std::span<const Road> roads,
                                  std::span<const CellBlockBuilding> buildings, const CellBlockOptions& options) {
    ClipperLib::Paths cellPaths{toPath(cell.outer)};
    for (const auto& h : cell.holes) cellPaths.push_back(toPath(h));
    double cellArea = 0.0;
    for (const auto& p : cellPaths) cellArea += ClipperLib::Area(p) / (kScale * kScale);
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
        one.AddPath(toPath(road.points), ClipperLib::jtMiter, ClipperLib::etOpenSquare);
        ClipperLib::Paths buffered;
        one.Execute(buffered, 0.5 * road.width * kScale);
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
        const ClipperLib::Path box = toPath({options.clipMin, {options.clipMax.x, options.clipMin.y}, options.clipMax, {options.clipMin.x, options.clipMax.y}});
        ClipperLib::Clipper c2;
        c2.AddPaths(diff, ClipperLib::ptSubject, true);
        c2.AddPath(box, ClipperLib::ptClip, true);
        ClipperLib::PolyTree clipped;
        c2.Execute(ClipperLib::ctIntersection, clipped, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
        collect(clipped, pieces);
    } else {
        collect(tree, pieces);
    }
    for (const auto& piece : pieces) extrude(piece, ground, ground + result.height, result.block);
    result.block.features.assign(result.block.positions.size(), 0);
    applyClassColours(result.block);
    return result;
}

} // namespace citylod
