// Occludee trees: column boxes of a tile's triangles in a quadtree, and the draw runs that let a tile be
// drawn in parts. The contract is in OccludeeTree.h; the test against a depth pyramid in OcclusionBuffer.h.
#include "citylod/engine/OccludeeTree.h"

#include "citylod/engine/OcclusionBuffer.h"

#include <algorithm>
#include <limits>

namespace citylod {

namespace {
constexpr std::uint32_t kNoColumn = std::numeric_limits<std::uint32_t>::max();

struct MeshView {
    glm::dvec3 origin;
    std::span<const glm::vec3> positions;
    std::span<const std::uint32_t> indices;
};

// The tree; columnOf[m][t] receives the tree leaf of triangle t of mesh m (kNoColumn: no valid corner).
OccludeeTree buildTree(std::span<const MeshView> meshes, const Box3& all, int maxGrid, double minCell,
                       std::size_t minLeafTriangles, std::vector<std::vector<std::uint32_t>>* leafOf) {
    OccludeeTree tree;
    std::size_t triangles = 0;
    for (const MeshView& m : meshes) triangles += m.indices.size() / 3;
    if (all.empty() || triangles == 0) return tree;
    const glm::dvec3 size = all.size();
    int n = 1;
    while (n < maxGrid && std::max(size.x, size.y) / (2 * n) >= minCell &&
           std::size_t(2 * n) * std::size_t(2 * n) * minLeafTriangles <= triangles)
        n *= 2;
    const double cx = std::max(size.x / n, 1e-6), cy = std::max(size.y / n, 1e-6);
    // levels[k]: (n >> k)^2 column boxes; level 0 from the triangles, each next one by union.
    std::vector<std::vector<Box3>> levels(1, std::vector<Box3>(std::size_t(n) * std::size_t(n)));
    if (leafOf) leafOf->assign(meshes.size(), {});
    for (std::size_t mi = 0; mi < meshes.size(); ++mi) {
        const MeshView& p = meshes[mi];
        if (leafOf) (*leafOf)[mi].assign(p.indices.size() / 3, kNoColumn);
        for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
            Box3 tb;
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t i = p.indices[t + std::size_t(k)];
                if (i < p.positions.size()) tb.extend(p.origin + glm::dvec3(p.positions[i]));
            }
            if (tb.empty()) continue;
            const glm::dvec3 c = tb.center();
            const int ix = std::clamp(int((c.x - all.min.x) / cx), 0, n - 1), iy = std::clamp(int((c.y - all.min.y) / cy), 0, n - 1);
            const std::size_t column = std::size_t(iy) * std::size_t(n) + std::size_t(ix);
            levels[0][column].extend(tb);
            if (leafOf) (*leafOf)[mi][t / 3] = std::uint32_t(column);  // a column for now; a tree node below
        }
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
    std::vector<std::uint32_t> nodeOfColumn(levels[0].size(), kNoColumn);
    for (std::size_t i = 0; i < cells.size(); ++i) {
        const Cell c = cells[i];
        const int m = n >> c.level;
        tree.boxes.push_back(levels[std::size_t(c.level)][std::size_t(c.y) * std::size_t(m) + std::size_t(c.x)]);
        tree.firstChild.push_back(std::uint32_t(cells.size()));
        std::uint8_t children = 0;
        if (c.level > 0) {
            for (int k = 0; k < 4; ++k) {
                const Cell child{c.level - 1, 2 * c.x + (k & 1), 2 * c.y + (k >> 1)};
                if (levels[std::size_t(child.level)][std::size_t(child.y) * std::size_t(2 * m) + std::size_t(child.x)].empty()) continue;
                cells.push_back(child);
                ++children;
            }
        } else {
            nodeOfColumn[std::size_t(c.y) * std::size_t(n) + std::size_t(c.x)] = std::uint32_t(i);
        }
        tree.childCount.push_back(children);
    }
    if (leafOf)
        for (std::vector<std::uint32_t>& v : *leafOf)
            for (std::uint32_t& column : v)
                if (column != kNoColumn) column = nodeOfColumn[column];
    return tree;
}

OrientedBox paddedBox(const Box3& b) {
    OrientedBox o;
    o.center = b.center();
    // Positions are floats relative to a double origin: a centimetre covers their rounding.
    const glm::dvec3 half = 0.5 * b.size() + glm::dvec3(0.01);
    o.halfAxes = glm::dmat3(glm::dvec3(half.x, 0, 0), glm::dvec3(0, half.y, 0), glm::dvec3(0, 0, half.z));
    return o;
}
} // namespace

std::vector<Box3> OccludeeTree::leaves() const {
    std::vector<Box3> out;
    for (std::size_t i = 0; i < boxes.size(); ++i)
        if (childCount[i] == 0) out.push_back(boxes[i]);
    return out;
}

std::uint64_t OccludeeTree::nodeTriangles(std::uint32_t node) const {
    if (!hasRuns()) return 0;
    std::uint64_t indices = 0;
    for (const IndexRun& r : nodeRuns(node)) indices += r.count;
    return indices / 3;
}

OccludeeTree occludeeTree(const Scene& scene, int maxGrid, double minCell) {
    std::vector<MeshView> views;
    for (const MeshPrimitive& p : scene.primitives) views.push_back({p.origin, p.positions, p.indices});
    return buildTree(views, scene.bounds, maxGrid, minCell, 0, nullptr);
}

OccludeeTree occludeeTreeSortingIndices(std::span<const OccludeeMesh> meshes, const Box3& bounds, int maxGrid, double minCell,
                                        std::size_t minLeafTriangles) {
    std::vector<MeshView> views;
    for (const OccludeeMesh& m : meshes) views.push_back({m.origin, m.positions, *m.indices});
    std::vector<std::vector<std::uint32_t>> leafOf;
    OccludeeTree tree = buildTree(views, bounds, maxGrid, minCell, minLeafTriangles, &leafOf);
    if (tree.empty()) return tree;
    const std::size_t nodes = tree.boxes.size();
    // Depth-first leaf order (children in order): every subtree's leaves are consecutive.
    std::vector<std::uint32_t> rankOf(nodes, kNoColumn), stack{0};
    while (!stack.empty()) {
        const std::uint32_t i = stack.back();
        stack.pop_back();
        if (tree.childCount[i] == 0) {
            rankOf[i] = std::uint32_t(tree.leafOrder.size());
            tree.leafOrder.push_back(i);
        }
        for (std::uint32_t k = tree.childCount[i]; k-- > 0;) stack.push_back(tree.firstChild[i] + k);
    }
    const std::size_t leafCount = tree.leafOrder.size();
    const std::size_t K = kFacingClasses;
    tree.primitives = std::uint32_t(meshes.size());
    tree.classes = std::uint32_t(K);
    tree.runs.assign(nodes * meshes.size() * K, IndexRun{});
    tree.facing.assign(meshes.size() * K, FacingBounds{});
    const auto runAt = [&](std::size_t node, std::size_t mi, std::size_t c) -> IndexRun& {
        return tree.runs[(node * meshes.size() + mi) * K + c];
    };
    for (std::size_t mi = 0; mi < meshes.size(); ++mi) {
        const OccludeeMesh& mesh = meshes[mi];
        std::vector<std::uint32_t>& indices = *mesh.indices;
        const std::vector<std::uint32_t>& leaf = leafOf[mi];
        // Bucket of each triangle: class-major, leaf rank minor; triangles without a leaf go last.
        const std::size_t lastBucket = K * leafCount;
        std::vector<std::uint32_t> bucket(leaf.size());
        std::vector<FacingBoundsBuilder> builders(K);
        std::vector<bool> unprovable(K, false);
        const auto corner = [&](std::size_t t, int k) { return mesh.origin + glm::dvec3(mesh.positions[indices[3 * t + std::size_t(k)]]); };
        for (std::size_t t = 0; t < leaf.size(); ++t) {
            if (leaf[t] == kNoColumn) {
                bucket[t] = std::uint32_t(lastBucket);
                continue;
            }
            // A leaf means some corner is valid. A triangle with an invalid corner has no known facing:
            // it joins class 0, which is then never proven to face away (unprovable below).
            const bool valid = indices[3 * t] < mesh.positions.size() && indices[3 * t + 1] < mesh.positions.size() &&
                               indices[3 * t + 2] < mesh.positions.size();
            std::uint32_t c = 0;
            if (valid) {
                const glm::dvec3 a = corner(t, 0), b = corner(t, 1), d = corner(t, 2);
                c = facingClassOf(glm::cross(b - a, d - a));
                builders[c].addAxis(a, b, d);
            } else {
                unprovable[0] = true;
            }
            bucket[t] = std::uint32_t(c * leafCount + rankOf[leaf[t]]);
        }
        for (std::size_t t = 0; t < leaf.size(); ++t) {
            if (bucket[t] == lastBucket) continue;
            const std::size_t c = bucket[t] / leafCount;
            const bool valid = indices[3 * t] < mesh.positions.size() && indices[3 * t + 1] < mesh.positions.size() &&
                               indices[3 * t + 2] < mesh.positions.size();
            if (valid) builders[c].addSpread(corner(t, 0), corner(t, 1), corner(t, 2));
        }
        for (std::size_t c = 0; c < K; ++c) {
            tree.facing[mi * K + c] = builders[c].bounds();
            if (unprovable[c]) tree.facing[mi * K + c].sinSpread = 2.0;
        }
        // Counting sort of the triangles by bucket.
        std::vector<std::uint32_t> start(lastBucket + 2, 0);
        for (std::uint32_t b : bucket) ++start[b + 1];
        for (std::size_t r = 1; r < start.size(); ++r) start[r] += start[r - 1];
        std::vector<std::uint32_t> sorted(indices.size());
        std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
        for (std::size_t t = 0; t < leaf.size(); ++t) {
            const std::size_t to = 3 * std::size_t(next[bucket[t]]++);
            std::copy_n(indices.begin() + std::ptrdiff_t(3 * t), 3, sorted.begin() + std::ptrdiff_t(to));
        }
        std::copy(indices.begin() + std::ptrdiff_t(3 * leaf.size()), indices.end(), sorted.begin() + std::ptrdiff_t(3 * leaf.size()));
        indices = std::move(sorted);
        for (std::size_t c = 0; c < K; ++c)
            for (std::size_t r = 0; r < leafCount; ++r) {
                const std::size_t b = c * leafCount + r;
                runAt(tree.leafOrder[r], mi, c) = {3 * start[b], 3 * (start[b + 1] - start[b])};
            }
    }
    // Inner nodes, children before parents (they come after them breadth first): the span of the children.
    for (std::size_t i = nodes; i-- > 0;) {
        if (tree.childCount[i] == 0) continue;
        for (std::size_t mi = 0; mi < meshes.size(); ++mi)
            for (std::size_t c = 0; c < K; ++c) {
                std::uint32_t first = std::numeric_limits<std::uint32_t>::max(), end = 0;
                for (std::uint32_t k = 0; k < tree.childCount[i]; ++k) {
                    const IndexRun& r = runAt(tree.firstChild[i] + k, mi, c);
                    if (r.count == 0) continue;
                    first = std::min(first, r.first);
                    end = std::max(end, r.first + r.count);
                }
                if (end > 0) runAt(i, mi, c) = {first, end - first};
            }
    }
    return tree;
}

std::vector<IndexRun> OccludeeTree::primitiveRuns(std::uint32_t node, std::uint32_t p) const {
    std::vector<IndexRun> out;
    if (!hasRuns() || p >= primitives) return out;
    for (std::uint32_t c = 0; c < classes; ++c)
        if (classRun(node, p, c).count > 0) out.push_back(classRun(node, p, c));
    return out;
}

bool treeMayBeVisible(const OcclusionBuffer& buffer, const OccludeeTree& tree) {
    if (tree.empty()) return true;
    std::uint32_t stack[256];  // depth-first; at most 3 pending siblings per level of a 32 x 32 tree
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const std::uint32_t i = stack[--top];
        if (!buffer.mayBeVisible(paddedBox(tree.boxes[i]))) continue;
        if (tree.childCount[i] == 0) return true;
        if (top + tree.childCount[i] > 256) return true;  // cannot happen (depth <= 6); never guess "hidden"
        for (std::uint32_t k = 0; k < tree.childCount[i]; ++k) stack[top++] = tree.firstChild[i] + k;
    }
    return false;
}

void visibleLeaves(const OcclusionBuffer& buffer, const OccludeeTree& tree, std::vector<std::uint32_t>& out) {
    if (tree.empty()) return;
    const std::size_t before = out.size();
    std::uint32_t stack[256];  // as in treeMayBeVisible
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const std::uint32_t i = stack[--top];
        if (!buffer.mayBeVisible(paddedBox(tree.boxes[i]))) continue;
        if (tree.childCount[i] == 0) {
            out.push_back(i);
            continue;
        }
        if (top + tree.childCount[i] > 256) {  // cannot happen (depth <= 6); never guess "hidden"
            out.resize(before);
            for (std::uint32_t leaf : tree.leafOrder) out.push_back(leaf);
            return;
        }
        // Reversed, so the first child is tested first and leaves come out in depth-first order.
        for (std::uint32_t k = tree.childCount[i]; k-- > 0;) stack[top++] = tree.firstChild[i] + k;
    }
}

void appendLeafRuns(const OccludeeTree& tree, std::span<const std::uint32_t> leaves, std::uint32_t p,
                    std::vector<IndexRun>& out) {
    if (p >= tree.primitives) return;
    for (std::uint32_t c = 0; c < tree.classes; ++c)
        for (std::uint32_t leaf : leaves) {
            const IndexRun& r = tree.classRun(leaf, p, c);
            if (r.count == 0) continue;
            if (!out.empty() && out.back().first + out.back().count == r.first) out.back().count += r.count;
            else out.push_back(r);
        }
}

std::size_t cutBackFacingClasses(const OccludeeTree& tree, std::uint32_t p, const glm::dvec3& eye,
                                 std::span<const IndexRun> runs, std::vector<IndexRun>& out) {
    out.clear();
    const auto copyAll = [&] {
        out.assign(runs.begin(), runs.end());
        return std::size_t(0);
    };
    if (!tree.hasRuns() || p >= tree.primitives || tree.facing.size() < std::size_t(tree.primitives) * tree.classes) return copyAll();
    // The kept blocks of the whole primitive (the root's class runs), merged where they touch.
    IndexRun kept[kFacingClasses];
    std::size_t keptCount = 0;
    bool anyAway = false;
    for (std::uint32_t c = 0; c < tree.classes && c < kFacingClasses; ++c) {
        const IndexRun& block = tree.classRun(0, p, c);
        if (block.count == 0) continue;
        if (facesAwayFrom(tree.facing[std::size_t(p) * tree.classes + c], eye)) {
            anyAway = true;
            continue;
        }
        if (keptCount > 0 && kept[keptCount - 1].first + kept[keptCount - 1].count == block.first) kept[keptCount - 1].count += block.count;
        else kept[keptCount++] = block;
    }
    if (!anyAway) return copyAll();
    // Intersect two ascending lists of disjoint intervals.
    std::size_t removed = 0, k = 0;
    for (const IndexRun& r : runs) {
        std::uint64_t inRun = 0;
        const std::uint64_t rEnd = std::uint64_t(r.first) + r.count;
        while (k < keptCount && std::uint64_t(kept[k].first) + kept[k].count <= r.first) ++k;
        for (std::size_t j = k; j < keptCount && kept[j].first < rEnd; ++j) {
            const std::uint32_t a = std::max(r.first, kept[j].first);
            const std::uint32_t b = std::uint32_t(std::min<std::uint64_t>(rEnd, std::uint64_t(kept[j].first) + kept[j].count));
            if (b <= a) continue;
            if (!out.empty() && out.back().first + out.back().count == a) out.back().count += b - a;
            else out.push_back({a, b - a});
            inRun += b - a;
        }
        removed += r.count - inRun;
    }
    return removed;
}

} // namespace citylod
