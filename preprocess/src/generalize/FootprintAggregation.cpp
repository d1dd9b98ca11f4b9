// Footprint aggregation (Generalize.h): neighbouring buildings of similar height merged into one prism over
// the closing of their footprints. He et al. (ref. [21] of seed 002, Liu, Li, Li) generalize 3D building
// groups through their footprints; seed 002 §3.5 groups by Gestalt proximity and similarity; the prism
// height follows seed 001 §21.3.1.2 (area-weighted mean).
// Choices the papers leave open, and why:
//   - the height rule bounds the span of a whole group, not of each pair, so chaining cannot drift;
//   - the bottom is the group's lowest ground, so no part of the prism floats above a sloping street;
//   - the closing uses mitred joins (limit 2), so rectangular footprints come back as rectangles;
//   - a simplified ring that would lose half its area keeps its vertices (a thin wing is a feature).

#include "citylod/preprocess/Generalize.h"

#include "cluster/UnionFind.h"
#include "generalize/Prism.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>

namespace citylod {
namespace {

using generalize::kClipperScale;

struct Box2 {
    glm::dvec2 lo{std::numeric_limits<double>::max()}, hi{std::numeric_limits<double>::lowest()};
    void add(glm::dvec2 p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    bool valid() const { return lo.x <= hi.x && lo.y <= hi.y; }
};

double cross(glm::dvec2 a, glm::dvec2 b) { return a.x * b.y - a.y * b.x; }

double pointSegmentDistance(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
    const glm::dvec2 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

bool segmentsCross(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, glm::dvec2 d) {
    const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a), d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0;
}

double segmentDistance(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, glm::dvec2 d) {
    if (segmentsCross(a, b, c, d)) return 0.0;
    return std::min({pointSegmentDistance(a, c, d), pointSegmentDistance(b, c, d), pointSegmentDistance(c, a, b),
                     pointSegmentDistance(d, a, b)});
}

bool insideRing(const std::vector<glm::dvec2>& ring, glm::dvec2 p) {
    bool in = false;
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
        const glm::dvec2 a = ring[i], b = ring[j];
        if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
    }
    return in;
}

bool insideFootprint(const std::vector<FootprintPolygon>& footprint, glm::dvec2 p) {
    for (const auto& part : footprint) {
        if (!insideRing(part.outer, p)) continue;
        bool inHole = false;
        for (const auto& hole : part.holes) inHole = inHole || insideRing(hole, p);
        if (!inHole) return true;
    }
    return false;
}

template <class F>
void forEachEdge(const std::vector<FootprintPolygon>& footprint, F&& f) {
    const auto ring = [&](const std::vector<glm::dvec2>& r) {
        for (std::size_t i = 0; i < r.size(); ++i) f(r[i], r[(i + 1) % r.size()]);
    };
    for (const auto& part : footprint) {
        ring(part.outer);
        for (const auto& hole : part.holes) ring(hole);
    }
}

// Shortest distance between two footprints: 0 when their edges cross or one holds a vertex of the other.
double footprintDistance(const std::vector<FootprintPolygon>& a, const std::vector<FootprintPolygon>& b) {
    double best = std::numeric_limits<double>::max();
    forEachEdge(a, [&](glm::dvec2 p, glm::dvec2 q) {
        forEachEdge(b, [&](glm::dvec2 r, glm::dvec2 s) { best = std::min(best, segmentDistance(p, q, r, s)); });
    });
    if (best > 0.0 && (insideFootprint(b, a.front().outer.front()) || insideFootprint(a, b.front().outer.front()))) return 0.0;
    return best;
}

double footprintArea(const std::vector<FootprintPolygon>& footprint) {
    double area = 0.0;
    const auto ringArea = [](const std::vector<glm::dvec2>& r) {
        double s = 0.0;
        for (std::size_t i = 0; i < r.size(); ++i) s += cross(r[i], r[(i + 1) % r.size()]);
        return 0.5 * s;
    };
    for (const auto& part : footprint) {
        area += std::abs(ringArea(part.outer));
        for (const auto& hole : part.holes) area -= std::abs(ringArea(hole));
    }
    return std::max(area, 0.0);
}

bool usable(const AggregateBuilding& b) {
    if (b.footprint.empty() || !std::isfinite(b.groundZ) || !std::isfinite(b.height) || b.height <= 0.0) return false;
    for (const auto& part : b.footprint) {
        if (part.outer.size() < 3) return false;
        for (const auto& p : part.outer)
            if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
    }
    return footprintArea(b.footprint) > 0.0;
}

// Douglas–Peucker on the open chain ring[first..last] (indices modulo n), keeping both ends.
void simplifyChain(const ClipperLib::Path& ring, std::size_t first, std::size_t last, double tolerance,
                   std::vector<bool>& keep) {
    const std::size_t n = ring.size();
    if ((last + n - first) % n < 2) return;
    const glm::dvec2 a(double(ring[first].X), double(ring[first].Y)), b(double(ring[last % n].X), double(ring[last % n].Y));
    double worst = -1.0;
    std::size_t worstAt = first;
    for (std::size_t i = (first + 1) % n; i != last % n; i = (i + 1) % n) {
        const double d = pointSegmentDistance(glm::dvec2(double(ring[i].X), double(ring[i].Y)), a, b);
        if (d > worst) worst = d, worstAt = i;
    }
    if (worst <= tolerance) return;
    keep[worstAt] = true;
    simplifyChain(ring, first, worstAt, tolerance, keep);
    simplifyChain(ring, worstAt, last, tolerance, keep);
}

// A closed ring simplified within `tolerance` (Clipper units); split at vertex 0 and the vertex farthest
// from it, so both halves are open chains. Unchanged when the result would lose more than half the area.
ClipperLib::Path simplifyRing(const ClipperLib::Path& ring, double tolerance) {
    const std::size_t n = ring.size();
    if (n <= 4) return ring;
    std::size_t far = 0;
    double farD = -1.0;
    for (std::size_t i = 1; i < n; ++i) {
        const double dx = double(ring[i].X - ring[0].X), dy = double(ring[i].Y - ring[0].Y);
        if (dx * dx + dy * dy > farD) farD = dx * dx + dy * dy, far = i;
    }
    std::vector<bool> keep(n, false);
    keep[0] = keep[far] = true;
    simplifyChain(ring, 0, far, tolerance, keep);
    simplifyChain(ring, far, n, tolerance, keep);
    ClipperLib::Path out;
    for (std::size_t i = 0; i < n; ++i)
        if (keep[i]) out.push_back(ring[i]);
    if (out.size() < 3 || std::abs(ClipperLib::Area(out)) < 0.5 * std::abs(ClipperLib::Area(ring))) return ring;
    return out;
}

} // namespace

namespace {

Result<AggregateResult> aggregate(std::span<const AggregateBuilding> buildings, const std::span<const AggregatePair>* given,
                                  const AggregateOptions& options) {
    if (!(options.distance > 0.0) || !std::isfinite(options.distance))
        return makeError(ErrorCode::InvalidInput, "footprint aggregation: the distance must be a positive number of metres");
    if (!(options.heightTolerance >= 0.0) || !std::isfinite(options.heightTolerance))
        return makeError(ErrorCode::InvalidInput, "footprint aggregation: the height tolerance must be >= 0");
    const double d = options.distance;
    const double tolerance = options.tolerance >= 0.0 ? options.tolerance : 0.5 * d;

    AggregateResult result;
    std::vector<std::size_t> members;  // indices into buildings that take part
    for (std::size_t i = 0; i < buildings.size(); ++i) {
        if (buildings[i].landmark || !usable(buildings[i]))
            result.apart.push_back(buildings[i].building);
        else
            members.push_back(i);
    }
    const std::size_t m = members.size();
    std::vector<Box2> box(m);
    std::vector<double> area(m);
    for (std::size_t k = 0; k < m; ++k) {
        const AggregateBuilding& b = buildings[members[k]];
        for (const auto& part : b.footprint)
            for (const auto& p : part.outer) box[k].add(p);
        area[k] = footprintArea(b.footprint);
    }

    // 1. Pairs: sweep over the boxes sorted by their low x; exact distances only for boxes within d.
    struct Pair {
        double gap;
        std::size_t a, b;
    };
    std::vector<Pair> pairs;
    if (given) {
        // Caller's pairs index `buildings`; members are a subset of it.
        std::vector<std::size_t> memberOf(buildings.size(), m);
        for (std::size_t k = 0; k < m; ++k) memberOf[members[k]] = k;
        for (const AggregatePair& p : *given) {
            if (p.a >= buildings.size() || p.b >= buildings.size() || !(p.gap <= d)) continue;
            const std::size_t a = memberOf[p.a], b = memberOf[p.b];
            if (a < m && b < m && a != b) pairs.push_back({std::max(p.gap, 0.0), std::min(a, b), std::max(a, b)});
        }
    } else {
        std::vector<std::size_t> byX(m);
        std::iota(byX.begin(), byX.end(), std::size_t(0));
        std::sort(byX.begin(), byX.end(), [&](std::size_t l, std::size_t r) { return box[l].lo.x < box[r].lo.x; });
        for (std::size_t i = 0; i < m; ++i) {
            const std::size_t a = byX[i];
            for (std::size_t j = i + 1; j < m && box[byX[j]].lo.x <= box[a].hi.x + d; ++j) {
                const std::size_t b = byX[j];
                if (box[b].lo.y > box[a].hi.y + d || box[a].lo.y > box[b].hi.y + d) continue;
                const double gap = footprintDistance(buildings[members[a]].footprint, buildings[members[b]].footprint);
                if (gap <= d) pairs.push_back({gap, std::min(a, b), std::max(a, b)});
            }
        }
    }
    std::sort(pairs.begin(), pairs.end(), [](const Pair& l, const Pair& r) {
        return l.gap != r.gap ? l.gap < r.gap : (l.a != r.a ? l.a < r.a : l.b < r.b);
    });

    // 2. Groups: nearest pairs first, as long as the joined group's heights stay within the tolerance.
    cluster::UnionFind sets(m);
    std::vector<double> lowH(m), highH(m);
    for (std::size_t k = 0; k < m; ++k) lowH[k] = highH[k] = buildings[members[k]].height;
    for (const Pair& p : pairs) {
        const std::size_t ra = sets.find(p.a), rb = sets.find(p.b);
        if (ra == rb) continue;
        const double lo = std::min(lowH[ra], lowH[rb]), hi = std::max(highH[ra], highH[rb]);
        if (hi - lo > std::max(d, options.heightTolerance * hi)) continue;
        sets.unite(ra, rb);
        const std::size_t r = sets.find(ra);
        lowH[r] = lo;
        highH[r] = hi;
    }
    std::vector<std::vector<std::size_t>> groupOf;
    {
        std::unordered_map<std::size_t, std::size_t> index;
        for (std::size_t k = 0; k < m; ++k) {
            const auto [it, fresh] = index.try_emplace(sets.find(k), groupOf.size());
            if (fresh) groupOf.emplace_back();
            groupOf[it->second].push_back(k);
        }
    }

    // 3-4. Outline and prism per group.
    const double r = 0.5 * d * kClipperScale + 1.0;  // + 1 mm: footprints exactly d apart still meet
    for (auto& group : groupOf) {
        std::stable_sort(group.begin(), group.end(), [&](std::size_t l, std::size_t rr) { return area[l] > area[rr]; });
        ClipperLib::Paths paths;
        double sumA = 0.0, sumATop = 0.0, ground = std::numeric_limits<double>::max();
        for (std::size_t k : group) {
            const AggregateBuilding& b = buildings[members[k]];
            for (const auto& part : b.footprint) {
                ClipperLib::Path outer = generalize::toClipperPath(part.outer);
                if (!ClipperLib::Orientation(outer)) ClipperLib::ReversePath(outer);
                paths.push_back(std::move(outer));
                for (const auto& hole : part.holes) {
                    ClipperLib::Path h = generalize::toClipperPath(hole);
                    if (ClipperLib::Orientation(h)) ClipperLib::ReversePath(h);
                    paths.push_back(std::move(h));
                }
            }
            sumA += area[k];
            sumATop += area[k] * (b.groundZ + b.height);
            ground = std::min(ground, b.groundZ);
        }
        ClipperLib::ClipperOffset grow(2.0);
        grow.AddPaths(paths, ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
        ClipperLib::Paths dilated;
        grow.Execute(dilated, r);
        ClipperLib::ClipperOffset shrink(2.0);
        shrink.AddPaths(dilated, ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
        ClipperLib::Paths closed;
        shrink.Execute(closed, -r);
        ClipperLib::Paths simplified;
        for (const auto& ring : closed) {
            ClipperLib::Path s = simplifyRing(ring, tolerance * kClipperScale);
            if (s.size() >= 3) simplified.push_back(std::move(s));
        }
        ClipperLib::Clipper clean;
        clean.AddPaths(simplified, ClipperLib::ptSubject, true);
        ClipperLib::PolyTree tree;
        clean.Execute(ClipperLib::ctUnion, tree, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
        std::vector<FootprintPolygon> outline;
        generalize::collectPolygons(tree, outline);
        const double top = sumATop / sumA;
        if (!(top > ground)) continue;
        NodeMesh prism;
        for (const auto& polygon : outline) generalize::extrudePolygon(polygon, ground, top, prism);
        if (prism.empty()) continue;
        const int feature = buildings[members[group.front()]].building;
        prism.features.assign(prism.positions.size(), std::uint32_t(feature));
        result.mesh.append(prism);
        std::vector<int> ids;
        for (std::size_t k : group) ids.push_back(buildings[members[k]].building);
        result.groups.push_back(std::move(ids));
    }
    if (!result.mesh.empty()) applyClassColours(result.mesh);
    return result;
}

} // namespace

Result<AggregateResult> aggregateFootprints(std::span<const AggregateBuilding> buildings, const AggregateOptions& options) {
    return aggregate(buildings, nullptr, options);
}

Result<AggregateResult> aggregateFootprints(std::span<const AggregateBuilding> buildings, std::span<const AggregatePair> pairs,
                                            const AggregateOptions& options) {
    return aggregate(buildings, &pairs, options);
}

} // namespace citylod
