// Occlusion culling on a read-back depth buffer: a max-depth ("hierarchical z") pyramid and a box test.
// The idea is Greene, Kass and Miller's hierarchical z-buffer (SIGGRAPH 1993) done on the CPU, as in
// software occlusion culling of games; the two-pass use (draw what was visible last frame, read depth,
// test the rest) is described in TilesetView.h. The contract is in OcclusionBuffer.h.
#include "citylod/engine/OcclusionBuffer.h"

#include <algorithm>
#include <cmath>

namespace citylod {

namespace {
// Below this margin a box counts as "at the same depth" as what is drawn, so it stays visible. Read-back
// depth is 24-bit (6e-8 per step) and the GPU computes it in float from camera-relative positions; 1e-6
// covers both with room (at 2 km from a 0.5 m near plane it is about 8 m of depth).
constexpr double kDepthMargin = 1e-6;
constexpr long kMaxCells = 64;  // pyramid cells read per box at most
} // namespace

void OcclusionBuffer::build(std::span<const float> depth, int width, int height, const glm::dmat4& clipFromWorld) {
    levels_.clear();
    width_ = width;
    height_ = height;
    clipFromWorld_ = clipFromWorld;
    if (width <= 0 || height <= 0 || depth.size() < std::size_t(width) * std::size_t(height)) return;
    Level base;
    base.width = width;
    base.height = height;
    base.maxDepth.assign(depth.begin(), depth.begin() + std::ptrdiff_t(std::size_t(width) * std::size_t(height)));
    levels_.push_back(std::move(base));
    while (levels_.back().width > 1 || levels_.back().height > 1) {
        const Level& fine = levels_.back();
        Level coarse;
        coarse.width = (fine.width + 1) / 2;
        coarse.height = (fine.height + 1) / 2;
        coarse.maxDepth.resize(std::size_t(coarse.width) * std::size_t(coarse.height));
        for (int y = 0; y < coarse.height; ++y) {
            const int y0 = 2 * y, y1 = std::min(2 * y + 1, fine.height - 1);
            for (int x = 0; x < coarse.width; ++x) {
                const int x0 = 2 * x, x1 = std::min(2 * x + 1, fine.width - 1);
                const auto at = [&](int xx, int yy) { return fine.maxDepth[std::size_t(yy) * std::size_t(fine.width) + std::size_t(xx)]; };
                coarse.maxDepth[std::size_t(y) * std::size_t(coarse.width) + std::size_t(x)] =
                    std::max(std::max(at(x0, y0), at(x1, y0)), std::max(at(x0, y1), at(x1, y1)));
            }
        }
        levels_.push_back(std::move(coarse));
    }
}

bool OcclusionBuffer::rectHidden(double x0, double y0, double x1, double y1, double nearestDepth) const {
    // Every pixel whose centre (i + 0.5) the box's projection can reach, with half a pixel to spare for
    // rounding on each side: i from floor(x0 - 0.5) to ceil(x1 - 0.5).
    const int i0 = std::max(0, int(std::floor(x0 - 0.5))), i1 = std::min(width_ - 1, int(std::ceil(x1 - 0.5)));
    const int j0 = std::max(0, int(std::floor(y0 - 0.5))), j1 = std::min(height_ - 1, int(std::ceil(y1 - 0.5)));
    if (i0 > i1 || j0 > j1) return false;  // off screen: the frustum test's business, not ours
    std::size_t level = 0;
    // The finest level at which the rectangle spans at most kMaxCells cells. Not "at most 4 x 4": far
    // boxes near the horizon are wide and a few pixels tall, and square cells tall enough for their width
    // would reach into the sky above them.
    const auto cells = [&](std::size_t l) {
        return (long((i1 >> l) - (i0 >> l)) + 1) * (long((j1 >> l) - (j0 >> l)) + 1);
    };
    while (level + 1 < levels_.size() && cells(level) > kMaxCells) ++level;
    const Level& l = levels_[level];
    const float limit = float(nearestDepth - kDepthMargin);
    for (int y = j0 >> level; y <= (j1 >> level); ++y)
        for (int x = i0 >> level; x <= (i1 >> level); ++x)
            if (!(l.maxDepth[std::size_t(y) * std::size_t(l.width) + std::size_t(x)] < limit)) return false;
    return true;
}

bool OcclusionBuffer::mayBeVisible(const OrientedBox& box) const {
    if (levels_.empty()) return true;
    // Clip coordinates are linear in the point: transform the centre and the three half axes once and
    // form the corners by sums (a box test runs for every tile box every frame).
    const glm::dvec4 c = clipFromWorld_ * glm::dvec4(box.center, 1.0);
    const glm::dvec4 a = clipFromWorld_ * glm::dvec4(box.halfAxes[0], 0.0);
    const glm::dvec4 b = clipFromWorld_ * glm::dvec4(box.halfAxes[1], 0.0);
    const glm::dvec4 d = clipFromWorld_ * glm::dvec4(box.halfAxes[2], 0.0);
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300, nearest = 1e300;
    for (int k = 0; k < 8; ++k) {
        const glm::dvec4 clip = c + ((k & 1) ? a : -a) + ((k & 2) ? b : -b) + ((k & 4) ? d : -d);
        // A corner before the near plane: the box reaches the eye's side and its depth has no lower bound.
        if (!(clip.w > 0.0) || clip.z < -clip.w) return true;
        const double inv = 1.0 / clip.w;
        const double sx = (clip.x * inv * 0.5 + 0.5) * width_, sy = (clip.y * inv * 0.5 + 0.5) * height_;
        x0 = std::min(x0, sx), x1 = std::max(x1, sx), y0 = std::min(y0, sy), y1 = std::max(y1, sy);
        nearest = std::min(nearest, clip.z * inv * 0.5 + 0.5);
    }
    if (!std::isfinite(x0 + x1 + y0 + y1 + nearest) || nearest > 1.0) return true;
    // Clamp before converting to int: a box far to the side projects to huge coordinates.
    const double w = width_, h = height_;
    x0 = std::clamp(x0, -2.0, w + 2.0), x1 = std::clamp(x1, -2.0, w + 2.0);
    y0 = std::clamp(y0, -2.0, h + 2.0), y1 = std::clamp(y1, -2.0, h + 2.0);
    return !rectHidden(x0, y0, x1, y1, nearest);
}

bool OcclusionBuffer::mayBeVisible(const glm::dvec3& center, double radius) const {
    OrientedBox cube;
    cube.center = center;
    cube.halfAxes = glm::dmat3(radius);
    return mayBeVisible(cube);
}

std::vector<Box3> OccludeeTree::leaves() const {
    std::vector<Box3> out;
    for (std::size_t i = 0; i < boxes.size(); ++i)
        if (childCount[i] == 0) out.push_back(boxes[i]);
    return out;
}

OccludeeTree occludeeTree(const Scene& scene, int maxGrid, double minCell) {
    OccludeeTree tree;
    const Box3& all = scene.bounds;
    if (all.empty() || scene.triangleCount() == 0) return tree;
    const glm::dvec3 size = all.size();
    int n = 1;
    while (n < maxGrid && std::max(size.x, size.y) / (2 * n) >= minCell) n *= 2;
    const double cx = std::max(size.x / n, 1e-6), cy = std::max(size.y / n, 1e-6);
    // levels[k]: (n >> k)^2 column boxes; level 0 from the triangles, each next one by union.
    std::vector<std::vector<Box3>> levels(1, std::vector<Box3>(std::size_t(n) * std::size_t(n)));
    for (const MeshPrimitive& p : scene.primitives)
        for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
            Box3 tb;
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t i = p.indices[t + std::size_t(k)];
                if (i < p.positions.size()) tb.extend(p.origin + glm::dvec3(p.positions[i]));
            }
            if (tb.empty()) continue;
            const glm::dvec3 c = tb.center();
            const int ix = std::clamp(int((c.x - all.min.x) / cx), 0, n - 1), iy = std::clamp(int((c.y - all.min.y) / cy), 0, n - 1);
            levels[0][std::size_t(iy) * std::size_t(n) + std::size_t(ix)].extend(tb);
        }
    for (int m = n / 2; m >= 1; m /= 2) {
        const std::vector<Box3>& fine = levels.back();
        std::vector<Box3> coarse(std::size_t(m) * std::size_t(m));
        for (int y = 0; y < m; ++y)
            for (int x = 0; x < m; ++x)
                for (int k = 0; k < 4; ++k)
                    coarse[std::size_t(y) * std::size_t(m) + std::size_t(x)].extend(
                        fine[std::size_t(2 * y + (k >> 1)) * std::size_t(2 * m) + std::size_t(2 * x + (k & 1))]);
        levels.push_back(std::move(coarse));
    }
    // Breadth first from the top, so the children of each node are contiguous.
    struct Cell { int level, x, y; };
    std::vector<Cell> cells{{int(levels.size()) - 1, 0, 0}};
    for (std::size_t i = 0; i < cells.size(); ++i) {
        const Cell c = cells[i];
        const int m = n >> c.level;
        tree.boxes.push_back(levels[std::size_t(c.level)][std::size_t(c.y) * std::size_t(m) + std::size_t(c.x)]);
        tree.firstChild.push_back(std::uint32_t(cells.size()));
        std::uint8_t children = 0;
        if (c.level > 0)
            for (int k = 0; k < 4; ++k) {
                const Cell child{c.level - 1, 2 * c.x + (k & 1), 2 * c.y + (k >> 1)};
                if (levels[std::size_t(child.level)][std::size_t(child.y) * std::size_t(2 * m) + std::size_t(child.x)].empty()) continue;
                cells.push_back(child);
                ++children;
            }
        tree.childCount.push_back(children);
    }
    return tree;
}

bool treeMayBeVisible(const OcclusionBuffer& buffer, const OccludeeTree& tree) {
    if (tree.empty()) return true;
    std::uint32_t stack[256];  // depth-first; at most 3 pending siblings per level of a 32 x 32 tree
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const std::uint32_t i = stack[--top];
        const Box3& b = tree.boxes[i];
        OrientedBox o;
        o.center = b.center();
        // Positions are floats relative to a double origin: a centimetre covers their rounding.
        const glm::dvec3 half = 0.5 * b.size() + glm::dvec3(0.01);
        o.halfAxes = glm::dmat3(glm::dvec3(half.x, 0, 0), glm::dvec3(0, half.y, 0), glm::dvec3(0, 0, half.z));
        if (!buffer.mayBeVisible(o)) continue;
        if (tree.childCount[i] == 0) return true;
        if (top + tree.childCount[i] > 256) return true;  // cannot happen (depth <= 6); never guess "hidden"
        for (std::uint32_t k = 0; k < tree.childCount[i]; ++k) stack[top++] = tree.firstChild[i] + k;
    }
    return false;
}

} // namespace citylod
