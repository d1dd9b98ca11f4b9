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
    // Off screen (in front of the near plane, as the caller checked): no pixel of it can be seen.
    if (i0 > i1 || j0 > j1) return true;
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

} // namespace citylod
