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
//    the box's screen rectangle, not its outline). A box wholly outside the viewport is hidden (it covers
//    no pixel). Boxes crossing the near plane, and any test before build(), are visible.
//  - Cost: build is O(width*height); a test reads at most 64 pyramid cells (one level chosen per box).

#include "citylod/core/Scene.h"
#include "citylod/engine/OccludeeTree.h"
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

} // namespace citylod
