#pragma once
// Spatial grouping of a mesh's features (internal to preprocess).

#include "citylod/preprocess/Hlod.h"

#include <vector>

namespace citylod::generalize {

// Splits `mesh` into groups of features (feature ids, 0 where missing) whose bounding boxes grown by
// `reach` metres on every side overlap, transitively (a sweep along x plus union-find). Every part keeps
// positions, features and semantics of its triangles (vertices split per triangle). One part when all
// features touch; the parts' order is deterministic (by first feature id in each group).
std::vector<NodeMesh> splitByFeatureGroups(const NodeMesh& mesh, double reach);

} // namespace citylod::generalize
