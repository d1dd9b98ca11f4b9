#pragma once
// Internal pieces of the roof-primitive generalization (seed 003) shared by its steps: 2D lines, convex
// polygon clipping with edge tags, the roof height function and the mesh builder.

#include "citylod/preprocess/Generalize.h"

#include <span>
#include <vector>

namespace citylod::generalize {

// The line dot(n, p) = c; eval > 0 on the side n points to (n need not be unit).
struct Line2 {
    glm::dvec2 n{1.0, 0.0};
    double c = 0.0;
    double eval(glm::dvec2 p) const { return n.x * p.x + n.y * p.y - c; }
};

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
