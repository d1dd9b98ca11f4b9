// The hierarchical cluster tree (seed 002 §3.7, with road cells of seed 001 as the upper levels): level 0
// buildings, level 1 Gestalt groups, then road cells from the finest to the coarsest street class, then the
// root. A node with a single child is not created (the child moves up), so a landmark, alone in its
// group, stays a lone building up to the cell level; fan-outs above maxChildren are split into k-d halves.

#include "UnionFind.h"
#include "citylod/preprocess/Clustering.h"

#include <algorithm>
#include <map>
#include <sstream>

namespace citylod {

namespace {

class TreeBuilder {
public:
    TreeBuilder(const std::vector<BuildingFacts>& facts, const ClusterTreeOptions& o) : facts_(facts), options_(o) {}

    int addLeaf(int building, bool landmark) {
        ClusterNode n;
        n.level = 0;
        n.buildings = {building};
        n.reason = landmark ? "landmark building" : "building";
        n.landmark = landmark;
        n.centroid = facts_.at(std::size_t(building)).centroid;
        nodes.push_back(std::move(n));
        return int(nodes.size()) - 1;
    }

    // Makes a node over `children` at `level`, or returns the only child when there is one. Fan-outs above
    // the bound are split into k-d halves first.
    int addParent(std::vector<int> children, int level, const std::string& reason) {
        if (children.empty()) return -1;
        if (children.size() == 1) return children.front();
        const std::size_t maxChildren = std::size_t(std::max(options_.maxChildren, 2));
        if (children.size() > maxChildren) {
            auto halves = splitHalves(children);
            children = {addParent(std::move(halves.first), level, reason + " (k-d half)"),
                        addParent(std::move(halves.second), level, reason + " (k-d half)")};
            // Halves may themselves be leaves or lower-level nodes; a balanced binary split keeps depth log2.
        }
        ClusterNode n;
        n.level = level;
        n.reason = reason;
        double weight = 0.0;
        for (int c : children) {
            nodes[std::size_t(c)].parent = int(nodes.size());
            const auto& cn = nodes[std::size_t(c)];
            n.buildings.insert(n.buildings.end(), cn.buildings.begin(), cn.buildings.end());
            const double w = std::max(nodeArea(c), 1e-6);
            n.centroid += cn.centroid * w;
            weight += w;
        }
        n.centroid /= weight;
        std::sort(n.buildings.begin(), n.buildings.end());
        n.children = std::move(children);
        nodes.push_back(std::move(n));
        return int(nodes.size()) - 1;
    }

    std::vector<ClusterNode> nodes;

private:
    double nodeArea(int node) const {
        double a = 0.0;
        for (int b : nodes[std::size_t(node)].buildings) a += facts_.at(std::size_t(b)).footprintArea;
        return a;
    }

    std::pair<std::vector<int>, std::vector<int>> splitHalves(std::vector<int> children) const {
        glm::dvec2 lo(1e300), hi(-1e300);
        for (int c : children) {
            lo = glm::min(lo, nodes[std::size_t(c)].centroid);
            hi = glm::max(hi, nodes[std::size_t(c)].centroid);
        }
        const int axis = (hi.x - lo.x) >= (hi.y - lo.y) ? 0 : 1;
        std::sort(children.begin(), children.end(), [&](int a, int b) {
            const double ca = nodes[std::size_t(a)].centroid[axis], cb = nodes[std::size_t(b)].centroid[axis];
            return ca != cb ? ca < cb : a < b;
        });
        const auto mid = children.begin() + std::ptrdiff_t(children.size() / 2);
        return {std::vector<int>(children.begin(), mid), std::vector<int>(mid, children.end())};
    }

    const std::vector<BuildingFacts>& facts_;
    ClusterTreeOptions options_;
};

// Top nodes grouped by single-link over the proximity edges of their buildings at gap <= threshold.
std::vector<std::vector<int>> singleLinkGroups(const std::vector<int>& topNodes, const std::vector<ClusterNode>& nodes,
                                               const std::vector<ProximityEdge>& proximity, double threshold,
                                               std::size_t buildingCount) {
    std::vector<int> topOfBuilding(buildingCount, -1);
    for (std::size_t i = 0; i < topNodes.size(); ++i)
        for (int b : nodes[std::size_t(topNodes[i])].buildings) topOfBuilding[std::size_t(b)] = int(i);
    cluster::UnionFind sets(topNodes.size());
    for (const ProximityEdge& e : proximity) {
        if (e.gap > threshold || e.a < 0 || e.b < 0) continue;
        const int ta = topOfBuilding[std::size_t(e.a)], tb = topOfBuilding[std::size_t(e.b)];
        if (ta >= 0 && tb >= 0) sets.unite(std::size_t(ta), std::size_t(tb));
    }
    std::map<std::size_t, std::vector<int>> byRoot;
    for (std::size_t i = 0; i < topNodes.size(); ++i) byRoot[sets.find(i)].push_back(topNodes[i]);
    std::vector<std::vector<int>> out;
    for (auto& [r, members] : byRoot) out.push_back(std::move(members));
    return out;
}

} // namespace

ClusterTree buildClusterTree(const std::vector<BuildingFacts>& facts, const std::vector<std::vector<int>>& groups,
                             const std::vector<bool>& landmark, const RoadCellHierarchy& cells,
                             const std::vector<ProximityEdge>& proximity, const ClusterOptions& options) {
    ClusterTree tree;
    TreeBuilder builder(facts, options.tree);
    const std::size_t buildingCount = facts.size();
    tree.leafOfBuilding.assign(buildingCount, -1);
    for (std::size_t b = 0; b < buildingCount; ++b)
        tree.leafOfBuilding[b] = builder.addLeaf(int(b), b < landmark.size() && landmark[b]);

    // Level 1: Gestalt groups. A building in no group gets its own (it then stays a leaf).
    std::vector<int> levelNodes;
    std::vector<bool> grouped(buildingCount, false);
    for (const auto& g : groups) {
        std::vector<int> leaves;
        for (int b : g) {
            if (b < 0 || std::size_t(b) >= buildingCount || grouped[std::size_t(b)]) continue;
            grouped[std::size_t(b)] = true;
            leaves.push_back(tree.leafOfBuilding[std::size_t(b)]);
        }
        if (!leaves.empty()) levelNodes.push_back(builder.addParent(std::move(leaves), 1, "gestalt group"));
    }
    for (std::size_t b = 0; b < buildingCount; ++b)
        if (!grouped[b]) levelNodes.push_back(tree.leafOfBuilding[b]);

    int level = 2;
    if (!cells.levels.empty()) {
        // Each current node belongs to the cell of its first building at each partition level; groups were
        // formed inside finest cells, and coarse cells are unions of fine ones, so this is consistent.
        for (const RoadCellPartition& partition : cells.levels) {
            std::map<int, std::vector<int>> byCell;
            for (int node : levelNodes) {
                const int b = builder.nodes[std::size_t(node)].buildings.front();
                const int cell = std::size_t(b) < partition.cellOfBuilding.size() ? partition.cellOfBuilding[std::size_t(b)] : -1;
                byCell[cell].push_back(node);
            }
            std::vector<int> next;
            for (auto& [cell, members] : byCell) {
                std::ostringstream reason;
                reason << "road cell " << cell << " (roads of hierarchy <= " << partition.maxHierarchy << ")";
                next.push_back(builder.addParent(std::move(members), level, reason.str()));
            }
            levelNodes = std::move(next);
            ++level;
        }
    } else if (!proximity.empty()) {
        std::ostringstream fb;
        fb << "no road network: single-link proximity clustering at gaps";
        for (double gap : options.singleLinkGaps) {
            fb << ' ' << gap;
            std::vector<int> next;
            for (auto& members : singleLinkGroups(levelNodes, builder.nodes, proximity, gap, buildingCount))
                next.push_back(builder.addParent(std::move(members), level, "single-link cluster (gap <= " +
                                                                                std::to_string(int(gap)) + " m)"));
            levelNodes = std::move(next);
            ++level;
        }
        fb << " m (Chang et al.)";
        tree.fallback = fb.str();
    } else {
        tree.fallback = "no road network and no proximity neighbours: spatial k-d split";
    }
    tree.root = builder.addParent(levelNodes, level, "root");
    tree.nodes = std::move(builder.nodes);
    tree.levels = tree.root >= 0 ? tree.nodes[std::size_t(tree.root)].level + 1 : 0;
    return tree;
}

} // namespace citylod
