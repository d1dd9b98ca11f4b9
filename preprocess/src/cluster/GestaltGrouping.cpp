// Gestalt grouping in a local region (seed 002 §3.5): proximity (MST over the segmented proximity graph),
// common direction (linear detection along the MST), and similarity (discrete polygons joined to a
// neighbouring group of similar height and area). The paper's description of linear detection is terse;
// we read it as: walk the MST from an end; an edge that turns sharply away from the chain it continues
// is cut (a new chain starts), and a proximity edge not in the MST that continues a chain in line is added.

#include "UnionFind.h"
#include "citylod/preprocess/Clustering.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <unordered_map>

namespace citylod {

namespace {

using cluster::UnionFind;

double turnDegrees(const glm::dvec2& u, const glm::dvec2& v) {
    const double lu = glm::length(u), lv = glm::length(v);
    if (lu <= 1e-9 || lv <= 1e-9) return 0.0;
    return std::acos(std::clamp(glm::dot(u, v) / (lu * lv), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

bool edgeLess(const ProximityEdge& x, const ProximityEdge& y) {
    if (x.gap != y.gap) return x.gap < y.gap;
    return std::pair(x.a, x.b) < std::pair(y.a, y.b);
}

// Connected components of `edges` over `nodes` (local indices 0..n-1), each sorted, ordered by first member.
std::vector<std::vector<int>> components(std::size_t n, const std::vector<std::pair<int, int>>& edges) {
    UnionFind sets(n);
    for (auto [a, b] : edges) sets.unite(std::size_t(a), std::size_t(b));
    std::map<std::size_t, std::vector<int>> byRoot;
    for (std::size_t i = 0; i < n; ++i) byRoot[sets.find(i)].push_back(int(i));
    std::vector<std::vector<int>> out;
    for (auto& [root, members] : byRoot) out.push_back(std::move(members));
    std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.front() < y.front(); });
    return out;
}

} // namespace

GestaltResult gestaltGroups(const std::vector<BuildingFacts>& facts, const ProximityGraph& graph,
                            const std::vector<int>& textureClass, const std::vector<bool>& landmark,
                            const GestaltOptions& o) {
    GestaltResult r;
    const std::size_t n = graph.buildings.size();
    if (n == 0) return r;
    std::unordered_map<int, int> local;
    for (std::size_t i = 0; i < n; ++i) local[graph.buildings[i]] = int(i);
    auto centroid = [&](int li) { return facts.at(std::size_t(graph.buildings[std::size_t(li)])).centroid; };
    auto isLandmark = [&](int li) { return std::size_t(li) < landmark.size() && landmark[std::size_t(li)]; };
    auto cls = [&](int li) { return std::size_t(li) < textureClass.size() ? textureClass[std::size_t(li)] : 0; };

    // 1. Segment the proximity graph: no edge between texture classes, none touching a landmark (§3.3, §3.4).
    struct LocalEdge {
        int a, b;
        ProximityEdge edge;
    };
    std::vector<LocalEdge> segmented;
    for (const ProximityEdge& e : graph.edges) {
        auto ia = local.find(e.a), ib = local.find(e.b);
        if (ia == local.end() || ib == local.end()) continue;
        if (cls(ia->second) != cls(ib->second) || isLandmark(ia->second) || isLandmark(ib->second)) continue;
        segmented.push_back({ia->second, ib->second, e});
        r.segmented.push_back(e);
    }
    std::sort(segmented.begin(), segmented.end(), [](const LocalEdge& x, const LocalEdge& y) { return edgeLess(x.edge, y.edge); });

    // 2. MST (Kruskal by gap), then the proximity principle: edges longer than maxMstGap do not group.
    UnionFind mstSets(n);
    std::vector<std::vector<std::pair<int, double>>> tree(n);  // adjacency of kept MST edges
    for (const LocalEdge& e : segmented) {
        if (!mstSets.unite(std::size_t(e.a), std::size_t(e.b))) continue;
        r.mst.push_back(e.edge);
        if (e.edge.gap > o.maxMstGap) continue;
        tree[std::size_t(e.a)].push_back({e.b, e.edge.gap});
        tree[std::size_t(e.b)].push_back({e.a, e.edge.gap});
    }

    // 3. Linear detection: depth-first from an end of each tree; a sharp turn cuts, collinear proximity
    //    edges outside the tree are linked.
    std::set<std::pair<int, int>> keep;
    std::vector<bool> seen(n, false);
    std::vector<std::vector<int>> proximityAdj(n);
    for (const LocalEdge& e : segmented)
        if (e.edge.gap <= o.maxMstGap) {
            proximityAdj[std::size_t(e.a)].push_back(e.b);
            proximityAdj[std::size_t(e.b)].push_back(e.a);
        }
    auto key = [](int a, int b) { return std::pair(std::min(a, b), std::max(a, b)); };
    std::vector<std::size_t> treeStamp(n, SIZE_MAX);
    for (std::size_t startCandidate = 0; startCandidate < n; ++startCandidate) {
        if (seen[startCandidate]) continue;
        // Find this tree's lowest-index end (degree <= 1) as the start, so the walk follows rows from an end.
        std::vector<int> members{int(startCandidate)};
        treeStamp[startCandidate] = startCandidate;
        for (std::size_t k = 0; k < members.size(); ++k)
            for (auto [nb, gap] : tree[std::size_t(members[k])])
                if (treeStamp[std::size_t(nb)] != startCandidate) {
                    treeStamp[std::size_t(nb)] = startCandidate;
                    members.push_back(nb);
                }
        int start = members.front();
        for (int m : members)
            if (tree[std::size_t(m)].size() <= 1 && (tree[std::size_t(start)].size() > 1 || m < start)) start = m;
        // Stack of (vertex, vertex it was reached from).
        std::vector<std::pair<int, int>> stack{{start, -1}};
        seen[std::size_t(start)] = true;
        while (!stack.empty()) {
            auto [b, a] = stack.back();
            stack.pop_back();
            const glm::dvec2 incoming = a >= 0 ? centroid(b) - centroid(a) : glm::dvec2(0.0);
            for (auto [c, gap] : tree[std::size_t(b)]) {
                if (c == a || seen[std::size_t(c)]) continue;
                seen[std::size_t(c)] = true;
                const bool sharpTurn = a >= 0 && turnDegrees(incoming, centroid(c) - centroid(b)) > o.turnCutDegrees;
                if (!sharpTurn) keep.insert(key(b, c));
                stack.push_back({c, sharpTurn ? -1 : b});
            }
            if (a < 0) continue;
            for (int c : proximityAdj[std::size_t(b)])
                if (c != a && turnDegrees(incoming, centroid(c) - centroid(b)) <= o.collinearDegrees) keep.insert(key(b, c));
        }
    }
    std::vector<std::pair<int, int>> finalEdges(keep.begin(), keep.end());
    auto groups = components(n, finalEdges);

    // 4. Discrete polygons: a lone building joins the neighbouring group it resembles most.
    std::vector<int> groupOf(n, -1);
    for (std::size_t g = 0; g < groups.size(); ++g)
        for (int m : groups[g]) groupOf[std::size_t(m)] = int(g);
    auto meanOf = [&](const std::vector<int>& members, auto field) {
        double s = 0.0;
        for (int m : members) s += field(facts.at(std::size_t(graph.buildings[std::size_t(m)])));
        return s / double(members.size());
    };
    auto ratio = [](double x, double y) { return std::max(x, y) / std::max(std::min(x, y), 1e-9); };
    for (std::size_t i = 0; i < n; ++i) {
        const int g = groupOf[i];
        if (groups[std::size_t(g)].size() != 1 || isLandmark(int(i))) continue;
        const BuildingFacts& fi = facts.at(std::size_t(graph.buildings[i]));
        int bestGroup = -1, bestNeighbour = -1;
        double bestGap = o.maxMstGap;
        for (const LocalEdge& e : segmented) {
            if (e.a != int(i) && e.b != int(i)) continue;
            const int other = e.a == int(i) ? e.b : e.a;
            const int og = groupOf[std::size_t(other)];
            if (og == g || e.edge.gap > bestGap) continue;
            const auto& members = groups[std::size_t(og)];
            if (ratio(fi.height, meanOf(members, [](const BuildingFacts& f) { return f.height; })) > o.discreteHeightRatio) continue;
            if (ratio(fi.footprintArea, meanOf(members, [](const BuildingFacts& f) { return f.footprintArea; })) > o.discreteAreaRatio) continue;
            bestGap = e.edge.gap;
            bestGroup = og;
            bestNeighbour = other;
        }
        if (bestGroup < 0) continue;
        finalEdges.push_back(key(int(i), bestNeighbour));
        groups[std::size_t(bestGroup)].push_back(int(i));
        groups[std::size_t(g)].clear();
        groupOf[i] = bestGroup;
        r.discreteJoined.push_back(graph.buildings[i]);
    }

    // 5. Bound the group size: split an oversized group at its longest edge until every part fits.
    std::map<std::pair<int, int>, double> gapOf;
    for (const LocalEdge& e : segmented) gapOf[key(e.a, e.b)] = e.edge.gap;
    std::sort(finalEdges.begin(), finalEdges.end());
    finalEdges.erase(std::unique(finalEdges.begin(), finalEdges.end()), finalEdges.end());
    for (bool changed = true; changed;) {
        changed = false;
        auto comps = components(n, finalEdges);
        for (const auto& comp : comps) {
            if (int(comp.size()) <= std::max(o.maxGroupSize, 1)) continue;
            std::set<int> members(comp.begin(), comp.end());
            auto longest = finalEdges.end();
            for (auto it = finalEdges.begin(); it != finalEdges.end(); ++it)
                if (members.count(it->first) && (longest == finalEdges.end() || gapOf[*it] > gapOf[*longest]))
                    longest = it;
            if (longest == finalEdges.end()) continue;
            finalEdges.erase(longest);
            changed = true;
            break;
        }
    }

    for (auto [a, b] : finalEdges) {
        ProximityEdge e;
        e.a = std::min(graph.buildings[std::size_t(a)], graph.buildings[std::size_t(b)]);
        e.b = std::max(graph.buildings[std::size_t(a)], graph.buildings[std::size_t(b)]);
        e.gap = gapOf.count(key(a, b)) ? gapOf[key(a, b)] : 0.0;
        r.final.push_back(e);
    }
    for (const auto& comp : components(n, finalEdges)) {
        std::vector<int> g;
        for (int m : comp) g.push_back(graph.buildings[std::size_t(m)]);
        std::sort(g.begin(), g.end());
        r.groups.push_back(std::move(g));
    }
    std::sort(r.groups.begin(), r.groups.end());
    return r;
}

} // namespace citylod
