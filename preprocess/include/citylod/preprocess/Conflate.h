#pragma once
// Conflation by small-triangle removal (seed 002 §3.6): the union of a group's meshes loses every triangle
// whose area is below Δs = δ · (mean triangle area), δ = 0.2 by default (eq. 6). Original vertices, UVs and
// textures are kept.
//
// Two modes:
//   Remove    the paper's: small triangles are deleted, which leaves cracks (open boundary edges).
//   Collapse  (default) each small triangle's shortest edge is collapsed (welded by position, so every
//             triangle sharing the vertex follows), smallest first; a collapse that would flip a neighbouring
//             triangle is tried the other way round and skipped when both flip. Closed meshes stay closed.

#include "citylod/preprocess/Hlod.h"

namespace citylod {

enum class ConflateMode : std::uint8_t { Remove, Collapse };

struct ConflateOptions {
    double delta = 0.2;
    ConflateMode mode = ConflateMode::Collapse;
};

struct ConflateResult {
    NodeMesh mesh;
    double threshold = 0.0;          // Δs used (m²)
    std::size_t smallTriangles = 0;  // triangles below Δs in the input
    std::size_t removedTriangles = 0;
    std::size_t skippedCollapses = 0;  // Collapse mode: small triangles kept because every collapse flipped
};

ConflateResult conflate(const NodeMesh& mesh, const ConflateOptions& options = {});

} // namespace citylod
