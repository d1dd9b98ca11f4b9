// Neighbour rules of the roof-primitive generalization (Kada, "Generalisation of 3D building models by cell
// decomposition and primitive instancing", seed 003 §6.2-6.3): "some primitive shapes, in particular the
// connecting elements, are only valid for cells with the right number and arrangement of neighbour cells
// ... the gabled corner primitive only results in a nice looking model if exactly two neighbour
// primitives connect at two consecutive sides with their gabled profile".
//
// Terms. A wing cell is a quadrilateral cell matched gabled, or hipped and longer than wide (by 5 %; a
// hipped square may run either way); its ridge crosses its ridge sides (the gable ends of a gabled cell,
// the short sides of a hipped one). The ridge of a wing cell b enters a quadrilateral cell c through their
// shared side when that is a ridge side of b and b's two eave lines next to it are c's lines of the sides
// next to it (the same strip of the decomposition). Similar: eaves within g/2, pitches within 10°.
//
//   1. connecting pieces: a cell into which similar wings enter from two consecutive sides (L corner) or
//      from three or four (T, cross) is offered every connecting primitive of that arrangement: each
//      entering wing continues into the cell between the lines of its eaves, and ends at the opposite side
//      either open (a gable, or straight through when a wing enters there too) or with a hip (that side's
//      line as a third eave); the roof is the highest of the continued wings (height = eave + slope ·
//      max over wings of the distance to the wing's nearest eave line). This gives the cross-gabled L, the
//      hipped L (hip at the outer corner, valley at the inner one), the T whose side ridge meets the main
//      ridge in two valleys, and the cross. The samples decide between them and the cell's own primitive
//      (matchRoofPrimitive's comparison, the cell's own primitive first so it wins near ties).
//   2. one roof per ridge: wing cells linked through ridge sides in one strip with similar roofs form a
//      chain; the chain gets one gabled roof over all its cells (the strip's two eave lines), each free
//      end gabled or hipped (that end side's line) as the samples of the whole chain decide; an end where
//      the chain's ridge enters a connecting piece stays open. The ridge continues across the cells
//      instead of every cell hipping or stepping on its own.
//   3. common heights: a connecting piece and the chains entering it are one roof: one eave height and
//      slope by least squares over all their samples, so the profiles agree along the shared sides (no
//      step walls) and the ridges meet at the shared sides' midpoints.
// Simplified, stated: the paper matches all parameter combinations and checks the rules for whole
// candidate sets (§6.3, with cells joined in an exhaustive search); here the per-cell matches are taken as
// given, connecting pieces are offered only where the neighbours' matches already say "wing", and one
// slope is used per connected roof (wings of different pitch meeting in one piece are left to their own
// primitives). Non-quadrilateral cells keep their own primitive.

#include "generalize/RoofPrimitives.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

namespace citylod::generalize {
namespace {

constexpr double kSimilarPitchDegrees = 10.0;
constexpr double kSquareRatio = 1.05;  // a hipped cell longer than wide by less than this has no axis

struct Side {
    int cell = -1;
    int side = -1;
};

// Lines of the same arrangement line seen from two cells (corners welded to 1e-4 m).
bool alignedLine(const Line2& a, const Line2& b) { return glm::length(a.n - b.n) < 1e-4 && std::abs(a.c - b.c) < 1e-3; }

class Neighbourhood {
public:
    Neighbourhood(std::span<const std::vector<glm::dvec2>> cells, const std::vector<RoofMatch>& roofs, double distance)
        : cells_(cells), roofs_(roofs), distance_(distance), across_(cells.size()) {
        // Welded cells: a shared side has bit-identical corners.
        using Point = std::pair<double, double>;
        std::map<std::pair<Point, Point>, Side> first;
        for (std::size_t c = 0; c < cells.size(); ++c) {
            across_[c].assign(cells[c].size(), Side{});
            for (std::size_t k = 0; k < cells[c].size(); ++k) {
                const glm::dvec2 p = cells[c][k], q = cells[c][(k + 1) % cells[c].size()];
                Point a{p.x, p.y}, b{q.x, q.y};
                if (b < a) std::swap(a, b);
                const auto [it, inserted] = first.emplace(std::make_pair(a, b), Side{int(c), int(k)});
                if (inserted) continue;
                across_[c][k] = it->second;
                across_[std::size_t(it->second.cell)][std::size_t(it->second.side)] = Side{int(c), int(k)};
            }
        }
    }

    bool quad(std::size_t c) const { return cells_[c].size() == 4; }
    Line2 line(std::size_t c, int k) const { return inwardEdgeLine(cells_[c], std::size_t((k % 4 + 4) % 4)); }
    Side across(std::size_t c, int k) const { return across_[c][std::size_t((k % 4 + 4) % 4)]; }

    // The sides a wing cell's ridge crosses (none: not a wing cell).
    std::vector<int> ridgeSides(std::size_t c) const {
        const RoofMatch& r = roofs_[c];
        if (!quad(c) || r.flat()) return {};
        if (r.type == RoofPrimitive::Gabled && r.eaveEdges.size() == 2) {
            const int e = std::min(r.eaveEdges[0], r.eaveEdges[1]);
            return {e + 1, (e + 3) % 4};
        }
        if (r.type == RoofPrimitive::Hipped) {
            const auto& p = cells_[c];
            const double l0 = glm::length(p[1] - p[0]) + glm::length(p[3] - p[2]);
            const double l1 = glm::length(p[2] - p[1]) + glm::length(p[0] - p[3]);
            if (l0 > kSquareRatio * l1) return {1, 3};  // ridge along sides 0 and 2
            if (l1 > kSquareRatio * l0) return {0, 2};
            return {0, 1, 2, 3};
        }
        return {};
    }
    bool ridgeCrosses(std::size_t c, int k) const {
        const auto sides = ridgeSides(c);
        return std::find(sides.begin(), sides.end(), (k % 4 + 4) % 4) != sides.end();
    }

    bool similar(std::size_t a, std::size_t b) const {
        const RoofMatch &ra = roofs_[a], &rb = roofs_[b];
        const double pitch = std::abs(std::atan(ra.slope) - std::atan(rb.slope)) * 180.0 / std::numbers::pi;
        return std::abs(ra.eaveZ - rb.eaveZ) < distance_ / 2.0 && pitch < kSimilarPitchDegrees;
    }

    // Whether the ridge of the wing cell across side k of quadrilateral cell c enters c there.
    bool enters(std::size_t c, int k) const {
        const Side s = across(c, k);
        if (!quad(c) || s.cell < 0 || !quad(std::size_t(s.cell))) return false;
        const auto b = std::size_t(s.cell);
        if (!ridgeCrosses(b, s.side)) return false;
        // c's side k from P to Q, b's side j from Q to P: c's edge k+1 and b's edge j-1 both leave from /
        // arrive at Q along the strip, with the inside on the same side.
        return alignedLine(line(c, k + 1), line(b, s.side - 1)) && alignedLine(line(c, k - 1), line(b, s.side + 1));
    }

    // The cell edges that lie on one of the wings' lines.
    std::vector<int> edgesOn(std::size_t c, const std::vector<std::vector<Line2>>& wings) const {
        std::vector<int> edges;
        for (int k = 0; k < int(cells_[c].size()); ++k) {
            const Line2 l = inwardEdgeLine(cells_[c], std::size_t(k));
            bool on = false;
            for (const auto& w : wings)
                for (const Line2& m : w) on = on || alignedLine(l, m);
            if (on) edges.push_back(k);
        }
        return edges;
    }

private:
    std::span<const std::vector<glm::dvec2>> cells_;
    const std::vector<RoofMatch>& roofs_;
    double distance_;
    std::vector<std::vector<Side>> across_;
};

struct UnionFind {
    std::vector<std::size_t> parent;
    explicit UnionFind(std::size_t n) : parent(n) {
        for (std::size_t i = 0; i < n; ++i) parent[i] = i;
    }
    std::size_t find(std::size_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    }
    void join(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
};

void assignFit(RoofMatch& roof, const RoofMatch& fit) {
    roof.eaveZ = fit.eaveZ;
    roof.slope = fit.slope;
    roof.slopeScore = fit.slopeScore;
    roof.rmsHeight = fit.rmsHeight;
}

} // namespace

void applyRoofNeighbourRules(std::span<const std::vector<glm::dvec2>> cells, std::span<const std::vector<RoofSample>> samples,
                             std::vector<RoofMatch>& roofs, double groundZ, const RoofPrimitiveOptions& options) {
    const std::size_t count = std::min({cells.size(), samples.size(), roofs.size()});
    if (count < 2) return;
    const std::vector<RoofMatch> initial(roofs.begin(), roofs.begin() + std::ptrdiff_t(count));
    const Neighbourhood hood(cells.first(count), initial, options.distance);

    // 1. Connecting pieces.
    std::vector<std::vector<int>> junctionSides(count);  // sides through which wings enter a connecting piece
    for (std::size_t c = 0; c < count; ++c) {
        if (!hood.quad(c) || samples[c].empty()) continue;
        std::vector<int> entering;
        for (int k = 0; k < 4; ++k)
            if (hood.enters(c, k)) entering.push_back(k);
        // The largest set of mutually similar entering wings (similar to one of them).
        std::vector<int> sides;
        for (int ref : entering) {
            std::vector<int> set;
            const auto a = std::size_t(hood.across(c, ref).cell);
            for (int k : entering)
                if (hood.similar(a, std::size_t(hood.across(c, k).cell))) set.push_back(k);
            if (set.size() > sides.size()) sides = std::move(set);
        }
        const auto has = [&](int k) { return std::find(sides.begin(), sides.end(), (k % 4 + 4) % 4) != sides.end(); };
        bool consecutive = false;
        for (int k : sides) consecutive = consecutive || has(k + 1);
        if (!(sides.size() >= 3 || consecutive)) continue;

        // Wings: a through pair once (no end), every other entering wing with an open or a hipped end.
        std::vector<std::vector<Line2>> fixed;
        std::vector<int> ending;
        for (int k : sides) {
            if (has(k + 2)) {
                if (k < 2) fixed.push_back({hood.line(c, k - 1), hood.line(c, k + 1)});
            } else {
                ending.push_back(k);
            }
        }
        std::vector<RoofMatch> candidates{initial[c]};
        for (unsigned mask = 0; mask < (1u << ending.size()); ++mask) {
            std::vector<std::vector<Line2>> wings = fixed;
            for (std::size_t i = 0; i < ending.size(); ++i) {
                const int k = ending[i];
                wings.push_back({hood.line(c, k - 1), hood.line(c, k + 1)});
                if (mask & (1u << i)) wings.back().push_back(hood.line(c, k + 2));
            }
            const ShapeSamples shape{&wings, samples[c]};
            RoofMatch m = fitRoofShape(std::span(&shape, 1), groundZ, options);
            m.type = RoofPrimitive::Connecting;
            m.eaveEdges = hood.edgesOn(c, wings);
            m.wings = std::move(wings);
            candidates.push_back(std::move(m));
        }
        const std::size_t chosen = chooseRoofCandidate(candidates);
        if (chosen == 0) continue;
        roofs[c] = std::move(candidates[chosen]);
        junctionSides[c] = sides;
    }
    const auto junction = [&](std::size_t c) { return !junctionSides[c].empty(); };
    // Whether side k of cell c leads into a connecting piece through one of its wings.
    const auto intoJunction = [&](std::size_t c, int k) {
        const Side s = hood.across(c, k);
        if (s.cell < 0 || !junction(std::size_t(s.cell))) return false;
        const auto& js = junctionSides[std::size_t(s.cell)];
        return std::find(js.begin(), js.end(), s.side) != js.end();
    };

    // 2. One roof per ridge: chains of linked wing cells.
    UnionFind chains(count);
    std::vector<std::vector<int>> linked(count);
    for (std::size_t a = 0; a < count; ++a) {
        if (junction(a)) continue;
        for (int k : hood.ridgeSides(a)) {
            const Side s = hood.across(a, k);
            if (s.cell < 0 || junction(std::size_t(s.cell))) continue;
            const auto b = std::size_t(s.cell);
            if (!hood.enters(b, s.side) || !hood.similar(a, b)) continue;
            if (!hood.ridgeCrosses(b, s.side)) continue;
            linked[a].push_back(k);
            chains.join(a, b);
        }
    }
    std::map<std::size_t, std::vector<std::size_t>> members;
    for (std::size_t c = 0; c < count; ++c)
        if (!junction(c) && !hood.ridgeSides(c).empty()) members[chains.find(c)].push_back(c);
    std::vector<bool> rebuilt(count, false);
    for (const auto& [root, list] : members) {
        // Each cell's axis: the parity of its sides (in its own numbering) that link within the chain or
        // enter connecting pieces; one axis per cell, else the chain branches and keeps its own roofs.
        std::map<std::size_t, int> parity;
        bool consistent = true, meetsJunction = false;
        for (std::size_t c : list)
            for (int k : hood.ridgeSides(c)) {
                const bool link = std::find(linked[c].begin(), linked[c].end(), k) != linked[c].end();
                const bool joins = intoJunction(c, k);
                if (!link && !joins) continue;
                meetsJunction = meetsJunction || joins;
                const auto [it, inserted] = parity.emplace(c, k % 2);
                consistent = consistent && it->second == k % 2;
            }
        if (!consistent || parity.size() != list.size() || (list.size() == 1 && !meetsJunction)) continue;
        // Ends: the axis sides not linked within the chain; open where they enter a connecting piece.
        struct End {
            std::size_t cell;
            int side;
        };
        std::vector<End> free;
        int ends = 0;
        for (std::size_t c : list)
            for (int k : {parity[c], parity[c] + 2}) {
                if (std::find(linked[c].begin(), linked[c].end(), k) != linked[c].end()) continue;
                ++ends;
                if (!intoJunction(c, k)) free.push_back(End{c, k});
            }
        if (ends != 2) continue;  // not a simple chain
        const std::size_t first = list.front();
        const std::vector<Line2> strip{hood.line(first, parity[first] - 1), hood.line(first, parity[first] + 1)};
        std::vector<RoofMatch> candidates;
        std::vector<std::vector<std::vector<Line2>>> shapes;
        for (unsigned mask = 0; mask < (1u << free.size()); ++mask) {  // all gabled first: the simplest
            std::vector<Line2> wing = strip;
            for (std::size_t i = 0; i < free.size(); ++i)
                if (mask & (1u << i)) wing.push_back(hood.line(free[i].cell, free[i].side));
            shapes.push_back({wing});
        }
        for (const auto& wings : shapes) {
            std::vector<ShapeSamples> parts;
            for (std::size_t c : list) parts.push_back(ShapeSamples{&wings, samples[c]});
            candidates.push_back(fitRoofShape(parts, groundZ, options));
        }
        const std::size_t chosen = chooseRoofCandidate(candidates);
        for (std::size_t c : list) {
            RoofMatch& r = roofs[c];
            r.wings = shapes[chosen];
            r.eaveEdges = hood.edgesOn(c, r.wings);
            bool hip = false;
            for (std::size_t i = 0; i < free.size(); ++i) hip = hip || ((chosen & (1u << i)) && free[i].cell == c);
            r.type = hip ? RoofPrimitive::Hipped : RoofPrimitive::Gabled;
            assignFit(r, candidates[chosen]);
            rebuilt[c] = true;
        }
    }

    // 3. Common heights: a connecting piece with the chains entering it.
    UnionFind roofsTogether(count);
    for (std::size_t c = 0; c < count; ++c) {
        if (!junction(c)) continue;
        for (int k : junctionSides[c]) {
            const Side s = hood.across(c, k);
            if (s.cell >= 0 && (rebuilt[std::size_t(s.cell)] || junction(std::size_t(s.cell)))) {
                roofsTogether.join(c, std::size_t(s.cell));
                if (rebuilt[std::size_t(s.cell)])
                    for (std::size_t m : members[chains.find(std::size_t(s.cell))]) roofsTogether.join(m, c);
            }
        }
    }
    std::map<std::size_t, std::vector<std::size_t>> groups;
    for (std::size_t c = 0; c < count; ++c)
        if (junction(c) || rebuilt[c]) groups[roofsTogether.find(c)].push_back(c);
    for (const auto& [root, list] : groups) {
        if (std::none_of(list.begin(), list.end(), junction)) continue;  // a lone chain is fitted already
        std::vector<ShapeSamples> parts;
        for (std::size_t c : list) parts.push_back(ShapeSamples{&roofs[c].wings, samples[c]});
        const RoofMatch fit = fitRoofShape(parts, groundZ, options);
        if (!(fit.slope > 0.0)) continue;  // keep the pieces' own fits rather than flatten them
        for (std::size_t c : list) assignFit(roofs[c], fit);
    }
}

} // namespace citylod::generalize
