#pragma once
// Internal pieces of the roof-primitive generalization (seed 003) shared by its steps: 2D lines, convex
// polygon clipping with edge tags, the roof height function and the mesh builder.

#include "citylod/preprocess/Generalize.h"

#include <span>
#include <vector>

namespace citylod::generalize {

// The line dot(n, p) = c; eval > 0 on the side n points to (n need not be unit here).
using Line2 = RoofLine;

// Lines closer than 1e-7 (normal) and 1e-6 m (offset): the same eave line computed from two cells.
bool sameLine(const Line2& a, const Line2& b);

// max(0, max over wings of min over the wing's lines of eval(p)): the roof's rise over eaveZ per unit slope.
double roofDistance(const std::vector<std::vector<Line2>>& wings, glm::dvec2 p);

// One cell's samples under a roof shape (wings), for fitting one eave height and slope to several cells.
struct ShapeSamples {
    const std::vector<std::vector<Line2>>* wings = nullptr;
    std::span<const RoofSample> samples;
};

// Least-squares eave height and slope (eaves at least 0.5 m above groundZ, slope <= tan 80°) of the
// shapes over all their samples together, with slopeScore and rmsHeight over them; `type`, `wings` and
// `eaveEdges` of the result are left empty for the caller. No samples: eaveZ = groundZ + 3 m, slope 0.
RoofMatch fitRoofShape(std::span<const ShapeSamples> shapes, double groundZ, const RoofPrimitiveOptions& options);

// The matcher's choice among fitted candidates (simplest first): the highest slope score; within 5 % of it
// the lowest RMS height error, and within 5 cm of that the earliest. Returns an index; candidates non-empty.
std::size_t chooseRoofCandidate(std::span<const RoofMatch> candidates);

// Step 4b, the neighbour rules (RoofNeighbours.cpp): connecting pieces at junctions, one roof per ridge
// chain, common heights per connected roof. `cells` welded, convex, counter-clockwise; `samples[c]` and
// `roofs[c]` (matchRoofPrimitive's) per cell; changes `roofs` in place.
void applyRoofNeighbourRules(std::span<const std::vector<glm::dvec2>> cells, std::span<const std::vector<RoofSample>> samples,
                             std::vector<RoofMatch>& roofs, double groundZ, const RoofPrimitiveOptions& options);

// Signed area (counter-clockwise positive), m².
double signedArea(std::span<const glm::dvec2> polygon);

// The line of edge i of a convex counter-clockwise polygon with its unit normal pointing inwards, so eval
// is the distance from the edge's line, positive inside.
Line2 inwardEdgeLine(std::span<const glm::dvec2> polygon, std::size_t i);

// Keeps the part of a convex polygon where line.eval(p) <= 0. tags[k] labels the edge from vertex k to
// vertex k + 1 and follows the pieces it is cut into; the new edge along the line gets newTag. Vertices
// within 1e-9 m of the line count as on it (no sliver edges). Leaves an empty polygon when nothing remains.
void clipConvex(std::vector<glm::dvec2>& polygon, std::vector<int>& tags, const Line2& line, int newTag);

// Welds cell corners closer than 1e-4 m to one position (the first seen) and drops repeated corners; a cell
// left with fewer than 3 corners or no area becomes empty (kept in place). buildRoofPrimitiveMesh expects
// welded cells.
void weldCells(std::vector<std::vector<glm::dvec2>>& cells);

// Step 5: the closed mesh of the union of the prisms from groundZ up to each cell's roof. `cells` are
// convex, counter-clockwise and share vertices where they touch (a line arrangement: no T-junctions);
// vertices closer than 1e-4 m are welded. Walls, roofs and ground get their classes, every vertex
// `feature`; flat normals, no colours yet.
NodeMesh buildRoofPrimitiveMesh(std::span<const std::vector<glm::dvec2>> cells, std::span<const RoofMatch> roofs,
                                double groundZ, std::uint32_t feature);

// The `roof` HLOD operator with generalisation distance `distance` (NamedOperators.cpp parses the spec).
Operator roofPrimitiveOperator(double distance);

} // namespace citylod::generalize
