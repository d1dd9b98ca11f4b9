#pragma once
// Occlusion culling against a depth buffer read back from the GPU: a max-depth pyramid on the CPU, and a
// conservative test of world-space bounding boxes against it. Nothing here touches GL, so the test is
// unit-tested on hand-made depth images; TilesetView reads the depth back and decides what to draw.
//
// Why: at street level the whole district lies in a thin band at the horizon, where every tile hides
// many tiles behind it. On the 60,000-building district (τ = 120, 1280×720) two thirds of the triangles of
// the settled draw set belong to nodes with no visible pixel, and llvmpipe pays for every vertex of them.
//
// Contract:
//  - build(): depth is row-major, bottom row first (glReadPixels order), width*height window-space depths
//    in [0, 1] (1 = far plane, where nothing was drawn). clipFromWorld maps world metres (double) to clip
//    space with the same camera and viewport the depth was drawn with (GL conventions: depth = (z/w+1)/2).
//  - mayBeVisible(): false only when every pixel the box can cover already holds something nearer than the
//    box's nearest point. So a box that is reported hidden really is hidden behind what the depth image
//    shows (no false "hidden"); a visible answer may be wrong (the test works on blocks of pixels and on
//    the box's screen rectangle, not its outline). Boxes crossing the near plane, and any test before
//    build(), are visible.
//  - Cost: build is O(width*height); a test reads at most 64 pyramid cells (one level chosen per box).

#include "citylod/core/Scene.h"
#include "citylod/core/Tileset.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace citylod {

class OcclusionBuffer {
public:
    void build(std::span<const float> depth, int width, int height, const glm::dmat4& clipFromWorld);
    void clear() { levels_.clear(); }
    bool ready() const { return !levels_.empty(); }

    bool mayBeVisible(const OrientedBox& worldBox) const;
    // Bounding sphere: tested as its axis-aligned cube.
    bool mayBeVisible(const glm::dvec3& center, double radius) const;

    int width() const { return width_; }
    int height() const { return height_; }

private:
    struct Level {
        int width = 0, height = 0;
        std::vector<float> maxDepth;  // per cell: the farthest depth of the pixels it covers
    };
    bool rectHidden(double x0, double y0, double x1, double y1, double nearestDepth) const;

    std::vector<Level> levels_;  // levels_[0]: 1 cell = 1 pixel; each next level halves both sizes
    int width_ = 0, height_ = 0;
    glm::dmat4 clipFromWorld_{1.0};
};

// Occludee tree of a tile's content: world-frame axis-aligned boxes in a quadtree that together contain
// every triangle, for testing a tile against an OcclusionBuffer far more tightly than its one bounding
// volume (a far tile's volume is mostly air above low buildings, through which what stands behind shows).
// The content's xy bounds are cut into n x n columns, n a power of two up to maxGrid, columns no narrower
// than minCell metres along the longer side; each triangle goes to the column of its centroid, and a
// column's box holds its triangles, so the union of the leaf boxes contains the content exactly (a
// tile of a city block gets about one box per building or small group). Inner nodes hold the union of
// their children, so a hidden inner box hides its whole subtree and a test of a hidden tile stays short.
struct OccludeeTree {
    std::vector<Box3> boxes;                // node 0 is the root (all content); children after parents
    std::vector<std::uint32_t> firstChild;  // children of node i: [firstChild[i], firstChild[i] + childCount[i])
    std::vector<std::uint8_t> childCount;   // 0 for a leaf column
    bool empty() const { return boxes.empty(); }
    std::vector<Box3> leaves() const;
};
OccludeeTree occludeeTree(const Scene& scene, int maxGrid = 32, double minCell = 8.0);
// False when every leaf box is hidden, found top-down (a hidden box ends its subtree); true for an
// empty tree (nothing known).
bool treeMayBeVisible(const OcclusionBuffer& buffer, const OccludeeTree& tree);

} // namespace citylod
