#pragma once
// Footprint polygons to and from Clipper (integer millimetres) and their extrusion into closed prisms:
// shared by the cell blocks (CellBlocks.cpp) and the footprint aggregation (FootprintAggregation.cpp).

#include "citylod/preprocess/BuildingFacts.h"
#include "citylod/preprocess/Hlod.h"

#include <clipper.hpp>

#include <vector>

namespace citylod::generalize {

constexpr double kClipperScale = 1000.0;  // Clipper works on integer millimetres

ClipperLib::Path toClipperPath(const std::vector<glm::dvec2>& ring);
std::vector<glm::dvec2> fromClipperPath(const ClipperLib::Path& path);

// Every outer of a Clipper PolyTree with its holes as one polygon (outer counter-clockwise, holes
// clockwise, as Clipper returns them); islands inside holes become polygons of their own.
void collectPolygons(const ClipperLib::PolyNode& node, std::vector<FootprintPolygon>& out);

// Appends the closed prism over `polygon` (outer counter-clockwise, holes clockwise) from z0 to z1: the
// cap triangulated (Roof, normal +z), the same triangles reversed at z0 (Ground), one quad per ring edge
// (Wall, outward normal). Positions, normals and semantics only; a polygon whose cap cannot be
// triangulated (a sliver) appends nothing and returns false.
bool extrudePolygon(const FootprintPolygon& polygon, double z0, double z1, NodeMesh& out);

} // namespace citylod::generalize
