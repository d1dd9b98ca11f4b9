// Fast morphology (seed 000 §4.1 on a voxel grid): dilation, erosion, opening and closing of a solid by the
// cube E(t), computed on a dense binary grid aligned with the building's main horizontal axes.
//
// Steps: main axis (wall-normal azimuth peak) → grid of step t/8 (so E(t) is exactly 8 cells wide) in the
// rotated frame → winding-number rasterization (union of the input's closed components) → separable
// running-window max / min filters of radius t/(2·step) → manifold repair (fills cells meeting only along
// an edge or at a corner) → extraction with coplanar voxel faces merged (VoxelSurface.cpp) → attributes
// from the nearest input triangle, flat per-class colours.
//
// Simplifications, stated: the grid resolves the input to ±step (walls off the grid planes move to the
// nearest one; sloped roofs become steps of one cell); facets that are not parallel to a main axis come
// out as staircases, which the post-processing QEM of the operator (Operators.cpp) smooths.

#include "citylod/preprocess/Generalize.h"

#include "generalize/Attributes.h"
#include "generalize/FeatureGroups.h"
#include "generalize/VoxelGrid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace citylod {

const char* morphologyOpName(MorphologyOp op) {
    switch (op) {
    case MorphologyOp::Dilate: return "dilate";
    case MorphologyOp::Erode: return "erode";
    case MorphologyOp::Open: return "open";
    case MorphologyOp::Close: return "close";
    }
    return "?";
}

Result<MorphologyOp> parseMorphologyOp(const std::string& name) {
    for (MorphologyOp op : {MorphologyOp::Dilate, MorphologyOp::Erode, MorphologyOp::Open, MorphologyOp::Close})
        if (name == morphologyOpName(op)) return op;
    return makeError(ErrorCode::InvalidInput, "unknown morphology operation '" + name + "' (dilate, erode, open, close)");
}

namespace {

// One grid over one group of features (see fastMorphology).
Result<NodeMesh> morphologyOnOneGrid(const NodeMesh& mesh, MorphologyOp op, const MorphologyOptions& options) {
    voxel::GridFrame frame;
    frame.angle = options.alignToMainAxes ? mainAxisAngle(mesh) : 0.0;
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(std::numeric_limits<double>::lowest());
    for (const auto& p : mesh.positions) {
        const glm::dvec3 f = frame.toFrame(p);
        lo = glm::min(lo, f);
        hi = glm::max(hi, f);
    }
    // The step divides t/2 exactly, so the filter radius r cells is exactly E(t)'s half-size; a grid over
    // maxCells coarsens the step (r shrinks, down to 1; beyond that E is 2·step wide, wider than t).
    const double wanted = options.gridStep > 0.0 ? options.gridStep : options.t / 8.0;
    const auto fits = [&](double s, int radius) {
        const glm::dvec3 n = (hi - lo) / s + double(2 * (radius + 1));
        return n.x * n.y * n.z <= double(options.maxCells);
    };
    int r = std::max(1, int(std::lround(options.t / (2.0 * wanted))));
    double step = options.t / (2.0 * r);
    while (r > 1 && !fits(step, r)) step = options.t / (2.0 * --r);
    for (int attempt = 0; !fits(step, r); ++attempt) {
        if (attempt > 100) return makeError(ErrorCode::InvalidInput, "morphology: mesh too large for the cell budget");
        step *= 1.25;
    }
    frame.step = step;
    voxel::Grid grid = voxel::makeGrid(frame, lo, hi, r + 1);
    voxel::rasterize(mesh, grid);
    switch (op) {
    case MorphologyOp::Dilate: voxel::dilate(grid, r); break;
    case MorphologyOp::Erode: voxel::erode(grid, r); break;
    case MorphologyOp::Open:
        voxel::erode(grid, r);
        voxel::dilate(grid, r);
        break;
    case MorphologyOp::Close:
        voxel::dilate(grid, r);
        voxel::erode(grid, r);
        break;
    }
    voxel::makeManifold(grid);
    NodeMesh out = voxel::extractSurface(grid);
    generalize::transferAttributes(mesh, out);
    out.compact();
    return out;
}

} // namespace

Result<NodeMesh> fastMorphology(const NodeMesh& mesh, MorphologyOp op, const MorphologyOptions& options) {
    if (!(options.t > 0.0) || !std::isfinite(options.t))
        return makeError(ErrorCode::InvalidInput, "morphology: structuring element size t must be positive and finite");
    if (options.gridStep < 0.0 || !std::isfinite(options.gridStep))
        return makeError(ErrorCode::InvalidInput, "morphology: grid step must be >= 0 (0: t/8)");
    if (mesh.empty()) return NodeMesh{};
    for (const auto& p : mesh.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return makeError(ErrorCode::InvalidInput, "morphology: the mesh has a non-finite vertex");
    // Sparse over space: features (buildings) whose boxes, grown by t/2, do not touch cannot interact
    // under any of the four operations (E(t) reaches t/2 from each), so each group gets its own grid. A
    // node spread over kilometres then costs its buildings' volume, not its box's.
    std::vector<NodeMesh> parts = generalize::splitByFeatureGroups(mesh, options.t / 2.0);
    if (parts.size() <= 1) return morphologyOnOneGrid(mesh, op, options);
    NodeMesh out;
    for (const NodeMesh& part : parts) {
        auto r = morphologyOnOneGrid(part, op, options);
        if (!r) return r.error();
        out.append(*r);
    }
    applyClassColours(out);  // one patch per class for the whole node, not one set per group
    return out;
}

Result<NodeMesh> morphology(const NodeMesh& mesh, MorphologyOp op, const MorphologyOptions& options) {
    if (options.backend == MorphologyBackend::Exact) {
        if (!(options.t > 0.0) || !std::isfinite(options.t))
            return makeError(ErrorCode::InvalidInput, "morphology: structuring element size t must be positive and finite");
        return exactMorphology(mesh, op, options.t);
    }
    return fastMorphology(mesh, op, options);
}

} // namespace citylod
