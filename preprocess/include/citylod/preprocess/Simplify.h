#pragma once
// QEM simplification of a node mesh to a triangle budget (meshoptimizer 0.18 meshopt_simplify), then vertex
// cache and fetch ordering for the runtime.
//
// meshopt_simplify runs on the mesh welded by position (attribute seams ignored, so flat-shaded meshes
// simplify like smooth ones); meshopt_SimplifyLockBorder keeps open borders in place. Every output corner
// then takes its attributes (UV, feature, semantic, patch) from the input vertex at that position whose normal
// is closest to the new face's normal, and gets the face normal: normals stay sharp on building edges.

#include "citylod/preprocess/Hlod.h"

namespace citylod {

struct SimplifyOptions {
    std::size_t targetTriangles = 0;  // stop once at or below
    double maxRelativeError = 0.02;   // of the mesh extent
    bool lockBorders = true;
    // Simplify each feature (building) on its own, with the same share of its triangles and the same
    // absolute error limit, keeping at least minTrianglesPerFeature (or all it has): QEM on a whole group
    // deletes small buildings outright, and a vanished building's error is the distance to its neighbour.
    bool perFeature = true;
    std::size_t minTrianglesPerFeature = 12;
};

struct SimplifyResult {
    NodeMesh mesh;
    double relativeError = 0.0;  // meshoptimizer's result_error
    double absoluteError = 0.0;  // metres (relative × extent)
};

SimplifyResult simplifyMesh(const NodeMesh& mesh, const SimplifyOptions& options);

// The triangles of `mesh` whose first corner has the given feature, as their own compact mesh.
// Copies the whole mesh: for all features at once use splitByFeature.
NodeMesh extractFeature(const NodeMesh& mesh, std::uint32_t feature);

// One feature's triangles as a compact mesh with its own small patch table; globalPatch[i] is the index in
// the source mesh's patch table of the part's patch i.
struct FeaturePart {
    std::uint32_t feature = 0;
    NodeMesh mesh;
    std::vector<std::uint32_t> globalPatch;
};

// Every feature's part (ascending feature ids; a triangle belongs to its first corner's feature) in one
// pass over the mesh: linear in its size, where extractFeature per feature is quadratic on a root node.
std::vector<FeaturePart> splitByFeature(const NodeMesh& mesh);

// Reorders triangles and vertices for the post-transform cache and vertex fetch (meshoptimizer); welds
// vertices whose attributes are all equal.
void optimizeForRendering(NodeMesh& mesh);

} // namespace citylod
