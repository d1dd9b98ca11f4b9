#pragma once
// A node's triangles bounded by the pixels it can cover when it is drawn, reached by leaving out its
// smallest buildings once per-feature QEM is at its floor.
//
// Why: per-feature QEM (Simplify.h) keeps every building at >= minTrianglesPerFeature (12: a box), so
// the root of the 60,000-building district kept 567,420 triangles (64 MB) for a node drawn at most
// ~132 px across; uploading it stalled the viewer for a second and drawing it cost more than the
// street-level views. A node is drawn only while its sphere covers <= tau·(1 + hysteresis) pixels, so it
// can show at most pi/4·(that)² pixels; more triangles than that fraction of pixels cannot be seen.
// Buildings left out are the smallest (by box diagonal): at the node's display distance they are below a
// pixel or two, so the image changes least; landmarks and large blocks stay. They remain listed in the
// node's building ids (the node stands for them; generalization removed them, as voxel opening or cell
// blocks do) and the geometric error (Hausdorff to the leaves) measures what their absence costs.

#include "citylod/preprocess/Hlod.h"

#include <cstddef>

namespace citylod {

// Triangles a node may keep: trianglesPerPixel · pi/4 · (tau · (1 + hysteresis))², at least 1.
// tau: the runtime's pixel threshold (projected diameter, px); hysteresis: its relative band (0.1).
std::size_t nodeTriangleCap(double tau, double hysteresis = 0.1, double trianglesPerPixel = 0.5);

struct FeatureDropResult {
    std::size_t droppedFeatures = 0;
    std::size_t droppedTriangles = 0;
};

// Removes whole features (a triangle belongs to its first corner's feature), smallest box diagonal first
// (ties: the higher id goes first), until mesh.triangleCount() <= maxTriangles; the largest feature always stays,
// so the result may exceed the cap when one feature alone does. Unused vertices are dropped (compact).
// maxTriangles 0 means no cap. Linear in the mesh plus a sort over its features.
FeatureDropResult dropSmallestFeatures(NodeMesh& mesh, std::size_t maxTriangles);

} // namespace citylod
