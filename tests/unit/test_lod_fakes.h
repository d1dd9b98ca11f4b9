#pragma once
// Fake tile trees for selector tests and benchmarks: a city of square blocks on a grid, each block a
// quadtree down to building-sized leaves. Boxes nest (a child's box lies inside its parent's), every
// sphere contains its box, triangle counts fall towards the root (a parent has a quarter of its
// children's sum) and geometric error grows with cell size, as a real HLOD build produces.
#include "citylod/engine/LodSelector.h"

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

namespace citylod::test {

struct FakeCityOptions {
    int blocksPerSide = 3;     // the root has blocksPerSide^2 children
    int quadDepth = 4;         // levels of quadtree below each block (leaves are buildings)
    double blockSide = 256.0;  // metres
    std::uint32_t seed = 7;
};

inline LodTree makeFakeCity(const FakeCityOptions& o) {
    LodTree t;
    std::mt19937 rng(o.seed);
    std::uniform_real_distribution<double> height(6.0, 60.0);
    std::uniform_int_distribution<int> leafTriangles(200, 3000);
    struct Cell { double x0, y0, side; };
    const auto setBounds = [](LodNode& n, double x0, double y0, double side, double top) {
        n.hasBox = true;
        n.box.center = {x0 + side / 2, y0 + side / 2, top / 2};
        n.box.halfAxes = glm::dmat3(side / 2, 0, 0, 0, side / 2, 0, 0, 0, top / 2);
        n.center = n.box.center;
        n.radius = glm::length(glm::dvec3(side / 2, side / 2, top / 2));
        n.geometricError = side / 8.0;
    };
    const double citySide = o.blockSide * o.blocksPerSide;
    t.nodes.emplace_back();
    t.root = 0;
    // Breadth-first so that every node's children are contiguous in t.children.
    std::vector<std::uint32_t> depthOf{0};
    std::vector<Cell> cells{{0.0, 0.0, citySide}};
    for (std::uint32_t i = 0; i < t.nodes.size(); ++i) {
        const Cell c = cells[i];
        const int depth = static_cast<int>(depthOf[i]);
        const int split = depth == 0 ? o.blocksPerSide : 2;
        if (depth > o.quadDepth) continue;  // leaf
        t.nodes[i].firstChild = static_cast<std::uint32_t>(t.children.size());
        t.nodes[i].childCount = static_cast<std::uint32_t>(split * split);
        for (int a = 0; a < split; ++a)
            for (int b = 0; b < split; ++b) {
                const auto k = static_cast<std::uint32_t>(t.nodes.size());
                t.children.push_back(k);
                t.nodes.emplace_back();
                t.nodes[k].parent = static_cast<std::int32_t>(i);
                const double s = c.side / split;
                cells.push_back({c.x0 + a * s, c.y0 + b * s, s});
                depthOf.push_back(static_cast<std::uint32_t>(depth + 1));
            }
    }
    // Bottom-up: leaves get a building height and triangles; parents the max height and a quarter of the
    // children's triangles (coarser), so any cut below a node has at least its triangles.
    std::vector<double> top(t.nodes.size(), 0.0);
    for (std::size_t i = t.nodes.size(); i-- > 0;) {
        LodNode& n = t.nodes[i];
        n.level = static_cast<std::uint16_t>(o.quadDepth + 1 - static_cast<int>(depthOf[i]));
        if (n.childCount == 0) {
            top[i] = height(rng);
            n.triangles = static_cast<std::uint64_t>(leafTriangles(rng));
        } else {
            std::uint64_t sum = 0;
            for (std::uint32_t k = 0; k < n.childCount; ++k) {
                const std::uint32_t c = t.children[n.firstChild + k];
                top[i] = std::max(top[i], top[c]);
                sum += t.nodes[c].triangles;
            }
            n.triangles = std::max<std::uint64_t>(12, sum / 4);
        }
        setBounds(n, cells[i].x0, cells[i].y0, cells[i].side, top[i]);
        if (n.childCount == 0) n.geometricError = 0.0;
    }
    return t;
}

// Every node's path to the root includes it; used by invariant checks.
inline bool isAncestorOrSelf(const LodTree& t, std::uint32_t ancestor, std::uint32_t node) {
    for (std::int32_t i = static_cast<std::int32_t>(node); i >= 0; i = t.nodes[static_cast<std::size_t>(i)].parent)
        if (static_cast<std::uint32_t>(i) == ancestor) return true;
    return false;
}

} // namespace citylod::test
