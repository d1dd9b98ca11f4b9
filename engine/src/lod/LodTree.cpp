// makeLodTree / validateLodTree: the selection view of a tile tree.
#include "citylod/engine/LodSelector.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace citylod {

LodTree makeLodTree(const TileTree& tree) {
    LodTree out;
    out.root = tree.root;
    out.nodes.resize(tree.nodes.size());
    out.children.reserve(tree.nodes.size());
    for (std::size_t i = 0; i < tree.nodes.size(); ++i) {
        const TileNode& t = tree.nodes[i];
        LodNode& n = out.nodes[i];
        const Sphere s = worldBoundingSphere(t, tree.worldFromTileset);
        n.center = s.center;
        n.radius = s.radius;
        n.geometricError = t.geometricError;
        n.parent = t.parent;
        n.firstChild = static_cast<std::uint32_t>(out.children.size());
        n.childCount = static_cast<std::uint32_t>(t.children.size());
        out.children.insert(out.children.end(), t.children.begin(), t.children.end());
        n.refine = t.refine;
        n.hasContent = !t.contentUri.empty();
        if (auto box = worldBoundingBox(t)) {
            n.hasBox = true;
            n.box = *box;
        }
        if (t.citylod) {
            n.triangles = t.citylod->triangleCount;
            n.level = static_cast<std::uint16_t>(std::min(t.citylod->level, 65535));
        }
    }
    return out;
}

Result<void> validateLodTree(const LodTree& tree) {
    const auto fail = [](std::size_t node, const std::string& why) {
        return makeError(ErrorCode::InvalidInput, "lod tree: node " + std::to_string(node) + ": " + why);
    };
    const std::size_t n = tree.nodes.size();
    if (n == 0) return makeError(ErrorCode::InvalidInput, "lod tree: no nodes");
    if (tree.root >= n) return makeError(ErrorCode::InvalidInput, "lod tree: root index out of range");
    if (tree.nodes[tree.root].parent != -1) return fail(tree.root, "the root has a parent");
    std::vector<std::uint8_t> seen(n, 0);
    std::vector<std::uint32_t> stack{tree.root};
    std::size_t reached = 0;
    while (!stack.empty()) {
        const std::uint32_t i = stack.back();
        stack.pop_back();
        if (seen[i]) return fail(i, "reached twice (not a tree)");
        seen[i] = 1;
        ++reached;
        const LodNode& node = tree.nodes[i];
        if (!std::isfinite(node.center.x) || !std::isfinite(node.center.y) || !std::isfinite(node.center.z) ||
            !std::isfinite(node.radius) || node.radius < 0.0 || !std::isfinite(node.geometricError) ||
            node.geometricError < 0.0)
            return fail(i, "bounds or error not finite or negative");
        if (static_cast<std::uint64_t>(node.firstChild) + node.childCount > tree.children.size())
            return fail(i, "children range out of bounds");
        for (std::uint32_t k = 0; k < node.childCount; ++k) {
            const std::uint32_t c = tree.children[node.firstChild + k];
            if (c >= n) return fail(i, "child index out of range");
            if (tree.nodes[c].parent != static_cast<std::int32_t>(i)) return fail(c, "parent index does not match");
            stack.push_back(c);
        }
    }
    if (reached != n) return makeError(ErrorCode::InvalidInput, "lod tree: " + std::to_string(n - reached) + " nodes unreachable from the root");
    return {};
}

} // namespace citylod
