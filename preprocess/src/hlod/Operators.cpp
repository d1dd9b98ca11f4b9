// The default parent operator "conflate+qem": the union of the children's meshes, conflated by
// small-triangle removal (seed 002 §3.6, Conflate.h), then QEM-simplified to the level's budget
// (Simplify.h), bounded by the pixels the node can cover (FeatureBudget.h) and ordered for rendering. Generalization operators of later issues register by level in
// HlodOptions::operators with the same signature.

#include "citylod/preprocess/Conflate.h"
#include "citylod/preprocess/FeatureBudget.h"
#include "citylod/preprocess/Simplify.h"

#include <cmath>

namespace citylod {

Operator defaultOperator(const HlodOptions& options) {
    Operator op;
    op.name = "conflate+qem";
    op.apply = [options](const OperatorInput& in) -> Result<NodeMesh> {
        NodeMesh merged;
        std::size_t childTriangles = 0;
        for (const NodeMesh* c : in.children) {
            if (!c) return makeError(ErrorCode::Internal, "conflate+qem: level " + std::to_string(in.level) + ": a child mesh is missing");
            merged.append(*c);
            childTriangles += c->triangleCount();
        }
        ConflateOptions co;
        co.delta = options.conflationDelta;
        co.mode = options.crackFreeConflation ? ConflateMode::Collapse : ConflateMode::Remove;
        ConflateResult conflated = conflate(merged, co);
        const auto budget = std::size_t(std::floor(options.budgetRatio * double(childTriangles)));
        NodeMesh mesh = std::move(conflated.mesh);
        if (mesh.triangleCount() > budget) {
            SimplifyOptions so;
            so.targetTriangles = budget;
            so.maxRelativeError = options.maxSimplifyError;
            so.lockBorders = options.lockBorders;
            mesh = simplifyMesh(mesh, so).mesh;
        }
        // Per-feature QEM stops at a box per building; the pixel bound goes further by leaving out the
        // smallest buildings (a no-op on all but the coarsest nodes of large districts).
        dropSmallestFeatures(mesh, options.maxNodeTriangles);
        optimizeForRendering(mesh);
        return mesh;
    };
    return op;
}

} // namespace citylod
