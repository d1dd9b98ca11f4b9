#pragma once
// Occludee tree of a tile's content: world-frame axis-aligned boxes in a quadtree that together contain
// every triangle, for testing a tile against an OcclusionBuffer far more tightly than its one bounding
// volume (a far tile's volume is mostly air above low buildings, through which what stands behind shows),
// and, when built with occludeeTreeSortingIndices, for drawing only the parts of a tile that can be seen.
//
// The content's xy bounds are cut into n x n columns, n a power of two up to maxGrid, columns no narrower
// than minCell metres along the longer side; each triangle goes to the column of its centroid, and a
// column's box holds its triangles, so the union of the leaf boxes contains the content exactly (a tile of
// a city block gets about one box per building or small group). Inner nodes hold the union of their
// children, so a hidden inner box hides its whole subtree and a test of a hidden tile stays short.
//
// Draw runs: occludeeTreeSortingIndices reorders each primitive's triangles by leaf, leaves in depth-first
// order, so the triangles of any node (leaf or inner) are one contiguous run of each primitive's index
// buffer. Drawing the runs of the visible leaves, merged where they touch, draws exactly the triangles
// in those leaves. Triangles none of whose corners is a valid vertex belong to no leaf and sort last.
//
// Facing classes (FacingClasses.h): the sort is by facing class first and leaf second, so each class of a
// primitive is one contiguous block (in class order), and within it every node's triangles are one run.
// A node therefore has one run per primitive and class; the renderer leaves out the blocks of classes
// that face away from the eye (cutBackFacingClasses) and draws the rest of the leaf runs.
// Nothing here touches GL; tests build trees from hand-made meshes.

#include "citylod/core/Scene.h"
#include "citylod/engine/FacingClasses.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace citylod {

class OcclusionBuffer;

// Indices [first, first + count) of one primitive's index buffer (counts of indices, not triangles).
struct IndexRun {
    std::uint32_t first = 0, count = 0;
};

struct OccludeeTree {
    std::vector<Box3> boxes;                // node 0 is the root (all content); children after parents
    std::vector<std::uint32_t> firstChild;  // children of node i: [firstChild[i], firstChild[i] + childCount[i])
    std::vector<std::uint8_t> childCount;   // 0 for a leaf column
    // With sorted indices only (else empty): the leaves in depth-first order (children in order), and
    // runs[(node * primitives + p) * classes + c], node's triangles of facing class c in primitive p
    // (count 0 where it has none there); facing[p * classes + c], the bounds of class c in primitive p
    // over the whole tile.
    std::vector<std::uint32_t> leafOrder;
    std::vector<IndexRun> runs;
    std::vector<FacingBounds> facing;
    std::uint32_t primitives = 0;
    std::uint32_t classes = 1;

    bool empty() const { return boxes.empty(); }
    bool hasRuns() const { return !runs.empty(); }
    std::vector<Box3> leaves() const;
    // The runs of one node: primitives x classes, class fastest.
    std::span<const IndexRun> nodeRuns(std::uint32_t node) const {
        return {runs.data() + std::size_t(node) * primitives * classes, std::size_t(primitives) * classes};
    }
    const IndexRun& classRun(std::uint32_t node, std::uint32_t p, std::uint32_t c) const {
        return runs[(std::size_t(node) * primitives + p) * classes + c];
    }
    // The non-empty runs of a node in primitive p, in buffer order (one per class it has triangles of).
    std::vector<IndexRun> primitiveRuns(std::uint32_t node, std::uint32_t p) const;
    // Triangles of a node over all primitives (0 without runs).
    std::uint64_t nodeTriangles(std::uint32_t node) const;
};

// The tree of a scene's triangles (no runs; the scene is not changed).
OccludeeTree occludeeTree(const Scene& scene, int maxGrid = 32, double minCell = 8.0);

// One primitive for occludeeTreeSortingIndices: its origin and vertex positions (relative to it), and its
// index buffer (triangle list), which is reordered in place.
struct OccludeeMesh {
    glm::dvec3 origin{0.0};
    std::span<const glm::vec3> positions;
    std::vector<std::uint32_t>* indices = nullptr;
};
// The tree over `meshes` (bounds: their world bounds, as Scene::bounds), with draw runs: every index
// buffer is reordered by triangle (each triangle's three indices kept together and in order, so winding
// is unchanged) and runs[] index the reordered buffers. The grid is also no finer than minLeafTriangles
// per column on average: every box costs a test per frame, and a box of a few triangles saves less
// drawing than its test costs (a one-building tile of 16 triangles gets its root box only).
OccludeeTree occludeeTreeSortingIndices(std::span<const OccludeeMesh> meshes, const Box3& bounds, int maxGrid = 32,
                                        double minCell = 8.0, std::size_t minLeafTriangles = 8);

// False when every leaf box is hidden, found top-down (a hidden box ends its subtree); true for an
// empty tree (nothing known).
bool treeMayBeVisible(const OcclusionBuffer& buffer, const OccludeeTree& tree);

// The leaves that may be visible, in depth-first order, appended to `out` (every leaf for an empty
// buffer; nothing for an empty tree). The same top-down test as treeMayBeVisible, run to the end.
void visibleLeaves(const OcclusionBuffer& buffer, const OccludeeTree& tree, std::vector<std::uint32_t>& out);

// Appends the runs of `leaves` (depth-first order, as leafOrder or visibleLeaves give them) in primitive p
// to `out`, class by class, merging runs that touch, so a visible subtree becomes one run per class and
// all leaves of all classes one run. `out` stays in ascending buffer order.
void appendLeafRuns(const OccludeeTree& tree, std::span<const std::uint32_t> leaves, std::uint32_t p,
                    std::vector<IndexRun>& out);

// `runs` of primitive p (ascending and disjoint, as appendLeafRuns gives them, or one run of the whole
// buffer) less the blocks of the facing classes that face away from `eye` (facesAwayFrom): written to
// `out` (cleared first), merged where they touch. Returns the indices left out (0 when nothing faces
// away; `out` then equals `runs`). Only for primitives drawn with back-face culling: what it leaves out
// would be culled, so the image is unchanged. Triangles without a leaf (no valid corner) lie in no class
// and are left out whenever a class is.
std::size_t cutBackFacingClasses(const OccludeeTree& tree, std::uint32_t p, const glm::dvec3& eye,
                                 std::span<const IndexRun> runs, std::vector<IndexRun>& out);

} // namespace citylod
