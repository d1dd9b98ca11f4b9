#pragma once
// Attribute transfer from a source mesh onto a generalized mesh (internal to preprocess).

#include "citylod/preprocess/Hlod.h"

namespace citylod::generalize {

// For every triangle of `target`, copies semantics and feature id of the nearest source triangle (to the
// target triangle's centroid) onto its three vertices, then gives `target` flat per-class colours
// (applyClassColours). Vertices shared by triangles of different sources take the last one; extractors
// split vertices per planar face, so in practice a face gets one class. An empty source leaves Wall / 0.
void transferAttributes(const NodeMesh& source, NodeMesh& target);

} // namespace citylod::generalize
