#pragma once
// Components of the `semantic` operator (internal to preprocess; SemanticPieces.cpp).

#include "citylod/preprocess/Hlod.h"

#include <cstddef>
#include <vector>

namespace citylod::generalize {

// Triangles of `mesh` grouped into pieces: a manifold edge (two triangles, corners welded by exact position)
// joins its triangles; an edge of more triangles joins only triangles of one feature. Each piece lists its
// triangles in order; pieces are ordered by their first triangle.
std::vector<std::vector<std::size_t>> edgeConnectedPieces(const NodeMesh& mesh);

// The listed triangles of `mesh` with every attribute, vertices renumbered, only the patches they use.
NodeMesh subMesh(const NodeMesh& mesh, const std::vector<std::size_t>& triangles);

// Whether `piece` bounds a union of solids: every welded edge is traversed as often one way as the other,
// or the unbalanced edges cancel along their common lines (T-junctions), and the signed volume is positive.
bool boundsSolids(const NodeMesh& piece);

} // namespace citylod::generalize
