// Proximity graph of building footprints (seed 002 §3.2.1 CDT and §3.2.2 visibility analysis).
//
// "A constraint Delaunay triangulation based on the footprints ... the triangles in the polygons are
// removed", "the triangles that intersect with roads are removed", and of the remaining triangles "the
// first category has one/two vertices on one polygon and the other two/one vertices on another polygon.
// The second category, which connects three polygons, was removed. Finally, if two buildings still had
// linking triangles, then they were connected."
//
// Why this is a visibility test: a CDT edge never crosses a footprint edge, so every triangle spans free
// space between the footprints at its corners. A triangle with corners on three buildings lies in the
// gap where a third building stands between (or beside) the other two: two buildings linked only through
// such triangles see each other past a third one, which the paper does not merge directly.
//
// Steps:
//   1. Footprint vertices of all buildings are snapped (points within snapTolerance merge, first come);
//      a merged point of two buildings records that they touch. Pairs whose footprints come within the
//      tolerance of each other or overlap (segment distance, or one inside the other) touch too: gap 0.
//   2. CDT of the snapped points (info: point index) with every ring edge as a constraint; crossing
//      constraints of overlapping footprints are split by the CDT (Exact_predicates_tag).
//   3. Faces get a nesting level by a flood from the infinite face across constraints; odd = inside a
//      footprint (removed), even = free space (courtyards with a building inside work too).
//   4. A free triangle is a bridge when its corners touch exactly two buildings, no corner is a
//      constraint crossing (those lie on two overlapping footprints, already linked at gap 0), its gap
//      is <= maxGap and no road segment meets it (segments come from a bounding-box grid).
//      Its gap: the smallest distance between the corner(s) of one building and the other building's
//      corners or footprint edge (a constrained triangle edge) inside the triangle.

#include "citylod/preprocess/ProximityGraph.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <exception>
#include <limits>
#include <map>
#include <unordered_map>
#include <utility>

namespace citylod {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using KPoint = Kernel::Point_2;
struct VertexInfo { int point = -1; };  // -1: created by the CDT where two constraints cross
struct FaceInfo { int nesting = -1; };
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, Kernel>;
using FaceBase = CGAL::Constrained_triangulation_face_base_2<
    Kernel, CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel>>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;

struct Box {
    glm::dvec2 lo{std::numeric_limits<double>::max()}, hi{std::numeric_limits<double>::lowest()};
    void add(glm::dvec2 p) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
    bool valid() const { return lo.x <= hi.x; }
    bool overlaps(const Box& o, double margin) const {
        return lo.x <= o.hi.x + margin && o.lo.x <= hi.x + margin && lo.y <= o.hi.y + margin && o.lo.y <= hi.y + margin;
    }
};

bool finite(glm::dvec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// Snapped footprint points: first-come clustering on a hash grid of cell size `tol`.
struct SnappedPoints {
    double tol;
    std::vector<glm::dvec2> points;
    std::vector<std::vector<int>> buildings;  // per point, the buildings whose footprint has it (sorted)
    std::unordered_map<long long, std::vector<int>> grid;

    long long cell(double v) const { return static_cast<long long>(std::floor(v / tol)); }
    static long long key(long long x, long long y) { return x * 73856093LL ^ y * 19349663LL; }
    int snap(glm::dvec2 p, int building) {
        const long long cx = cell(p.x), cy = cell(p.y);
        int best = -1;
        double bestD2 = tol * tol;
        for (long long dx = -1; dx <= 1; ++dx)
            for (long long dy = -1; dy <= 1; ++dy) {
                auto it = grid.find(key(cx + dx, cy + dy));
                if (it == grid.end()) continue;
                for (int id : it->second) {
                    const glm::dvec2 d = points[std::size_t(id)] - p;
                    if (d.x * d.x + d.y * d.y <= bestD2) { bestD2 = d.x * d.x + d.y * d.y; best = id; }
                }
            }
        if (best < 0) {
            best = int(points.size());
            points.push_back(p);
            buildings.emplace_back();
            grid[key(cx, cy)].push_back(best);
        }
        auto& list = buildings[std::size_t(best)];
        auto at = std::lower_bound(list.begin(), list.end(), building);
        if (at == list.end() || *at != building) list.insert(at, building);
        return best;
    }
};

// A uniform grid of road segments over a bounding box, for "does any road meet this triangle".
class RoadGrid {
public:
    RoadGrid(const std::vector<std::pair<glm::dvec2, glm::dvec2>>& segments, const Box& area) : box_(area) {
        for (const auto& [p, q] : segments) segments_.push_back(Kernel::Segment_2(KPoint(p.x, p.y), KPoint(q.x, q.y)));
        if (segments_.empty()) return;
        const glm::dvec2 size = glm::max(area.hi - area.lo, glm::dvec2(1.0));
        const double cellSize = std::max(std::sqrt(size.x * size.y / (4.0 * double(segments_.size()))), 1.0);
        nx_ = std::min(1024, int(size.x / cellSize) + 1);
        ny_ = std::min(1024, int(size.y / cellSize) + 1);
        cell_ = {size.x / nx_, size.y / ny_};
        cells_.resize(std::size_t(nx_) * std::size_t(ny_));
        for (std::size_t s = 0; s < segments_.size(); ++s) {
            const auto bb = segments_[s].bbox();
            forCells({bb.xmin(), bb.ymin()}, {bb.xmax(), bb.ymax()}, [&](std::vector<int>& c) { c.push_back(int(s)); });
        }
        stamp_.assign(segments_.size(), 0);
    }

    bool meets(const Kernel::Triangle_2& t) {
        if (segments_.empty()) return false;
        const auto bb = t.bbox();
        ++round_;
        bool hit = false;
        forCells({bb.xmin(), bb.ymin()}, {bb.xmax(), bb.ymax()}, [&](std::vector<int>& c) {
            for (int s : c) {
                if (hit || stamp_[std::size_t(s)] == round_) continue;
                stamp_[std::size_t(s)] = round_;
                hit = CGAL::do_intersect(t, segments_[std::size_t(s)]);
            }
        });
        return hit;
    }

private:
    template <class F> void forCells(glm::dvec2 lo, glm::dvec2 hi, F&& f) {
        const int x0 = clampX((lo.x - box_.lo.x) / cell_.x), x1 = clampX((hi.x - box_.lo.x) / cell_.x);
        const int y0 = clampY((lo.y - box_.lo.y) / cell_.y), y1 = clampY((hi.y - box_.lo.y) / cell_.y);
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) f(cells_[std::size_t(y) * std::size_t(nx_) + std::size_t(x)]);
    }
    int clampX(double v) const { return std::clamp(int(std::floor(v)), 0, nx_ - 1); }
    int clampY(double v) const { return std::clamp(int(std::floor(v)), 0, ny_ - 1); }

    Box box_;
    std::vector<Kernel::Segment_2> segments_;
    int nx_ = 1, ny_ = 1;
    glm::dvec2 cell_{1.0};
    std::vector<std::vector<int>> cells_;
    std::vector<unsigned> stamp_;
    unsigned round_ = 0;
};

using Ring = std::vector<int>;  // snapped point indices, closing point not repeated

bool insideRing(glm::dvec2 p, const Ring& ring, const std::vector<glm::dvec2>& pts) {
    bool inside = false;
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
        const glm::dvec2 a = pts[std::size_t(ring[i])], b = pts[std::size_t(ring[j])];
        if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) inside = !inside;
    }
    return inside;
}

// Footprints within `tol` of each other (including crossing) or one inside the other.
bool touching(const std::vector<Ring>& ra, const std::vector<Ring>& rb, const std::vector<glm::dvec2>& pts,
              double tol) {
    auto seg = [&](const Ring& r, std::size_t i) {
        const glm::dvec2 p = pts[std::size_t(r[i])], q = pts[std::size_t(r[(i + 1) % r.size()])];
        return Kernel::Segment_2(KPoint(p.x, p.y), KPoint(q.x, q.y));
    };
    for (const Ring& a : ra)
        for (std::size_t i = 0; i < a.size(); ++i)
            for (const Ring& b : rb)
                for (std::size_t j = 0; j < b.size(); ++j)
                    if (CGAL::squared_distance(seg(a, i), seg(b, j)) <= tol * tol) return true;
    // No boundaries meet: one footprint inside the other iff a vertex is inside an odd number of rings.
    auto inside = [&](const std::vector<Ring>& from, const std::vector<Ring>& in) {
        int count = 0;
        for (const Ring& r : in) count += insideRing(pts[std::size_t(from[0][0])], r, pts) ? 1 : 0;
        return count % 2 == 1;
    };
    return (!ra.empty() && inside(ra, rb)) || (!rb.empty() && inside(rb, ra));
}

void markNesting(Cdt& cdt) {
    std::deque<std::pair<Cdt::Face_handle, int>> border{{cdt.infinite_face(), 0}};
    while (!border.empty()) {
        auto [start, level] = border.front();
        border.pop_front();
        if (start->info().nesting != -1) continue;
        std::deque<Cdt::Face_handle> queue{start};
        while (!queue.empty()) {
            Cdt::Face_handle f = queue.front();
            queue.pop_front();
            if (f->info().nesting != -1) continue;
            f->info().nesting = level;
            for (int i = 0; i < 3; ++i) {
                Cdt::Face_handle n = f->neighbor(i);
                if (n->info().nesting != -1) continue;
                if (cdt.is_constrained(Cdt::Edge(f, i))) border.emplace_back(n, level + 1);
                else queue.push_back(n);
            }
        }
    }
}

double pointSegmentDistance(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
    const glm::dvec2 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

} // namespace

RoadSegmentIndex::RoadSegmentIndex(const std::vector<Road>& roads, double cellSize)
    : cellSize_(cellSize > 0.0 ? cellSize : 100.0) {
    auto cellOf = [&](double v) { return static_cast<long long>(std::floor(v / cellSize_)); };
    for (const Road& road : roads)
        for (std::size_t i = 0; i + 1 < road.points.size(); ++i) {
            const glm::dvec2 p = road.points[i], q = road.points[i + 1];
            if (!finite(p) || !finite(q)) continue;
            const int id = int(segments_.size());
            segments_.emplace_back(p, q);
            for (long long x = cellOf(std::min(p.x, q.x)); x <= cellOf(std::max(p.x, q.x)); ++x)
                for (long long y = cellOf(std::min(p.y, q.y)); y <= cellOf(std::max(p.y, q.y)); ++y)
                    cells_[x * 73856093LL ^ y * 19349663LL].push_back(id);
        }
}

std::vector<std::pair<glm::dvec2, glm::dvec2>> RoadSegmentIndex::query(glm::dvec2 lo, glm::dvec2 hi) const {
    std::vector<int> ids;
    auto cellOf = [&](double v) { return static_cast<long long>(std::floor(v / cellSize_)); };
    if (!finite(lo) || !finite(hi) || lo.x > hi.x || lo.y > hi.y) return {};
    const long long x0 = cellOf(lo.x), x1 = cellOf(hi.x), y0 = cellOf(lo.y), y1 = cellOf(hi.y);
    if (double(x1 - x0 + 1) * double(y1 - y0 + 1) > 4.0 * double(cells_.size()) + 16.0) {  // huge box: scan all
        for (std::size_t i = 0; i < segments_.size(); ++i) ids.push_back(int(i));
    } else {
        for (long long x = x0; x <= x1; ++x)
            for (long long y = y0; y <= y1; ++y) {
                auto it = cells_.find(x * 73856093LL ^ y * 19349663LL);
                if (it != cells_.end()) ids.insert(ids.end(), it->second.begin(), it->second.end());
            }
        std::sort(ids.begin(), ids.end());
        ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    }
    std::vector<std::pair<glm::dvec2, glm::dvec2>> out;
    for (int id : ids) {
        const auto& [p, q] = segments_[std::size_t(id)];
        if (std::max(p.x, q.x) >= lo.x && std::min(p.x, q.x) <= hi.x && std::max(p.y, q.y) >= lo.y &&
            std::min(p.y, q.y) <= hi.y)
            out.push_back(segments_[std::size_t(id)]);
    }
    return out;
}

ProximityGraph buildProximityGraph(const std::vector<BuildingFacts>& facts, const std::vector<int>& buildings,
                                   const std::vector<Road>& roads, const ProximityOptions& options) {
    return buildProximityGraph(facts, buildings, RoadSegmentIndex(roads), options);
}

ProximityGraph buildProximityGraph(const std::vector<BuildingFacts>& facts, const std::vector<int>& buildings,
                                   const RoadSegmentIndex& roads, const ProximityOptions& options) {
    ProximityGraph graph;
    std::vector<int> members;
    for (int b : buildings)
        if (b >= 0 && std::size_t(b) < facts.size()) members.push_back(b);
    std::sort(members.begin(), members.end());
    members.erase(std::unique(members.begin(), members.end()), members.end());
    graph.buildings = members;

    // 1. Snap footprint rings.
    SnappedPoints snapped{options.snapTolerance > 0.0 ? options.snapTolerance : 1e-9, {}, {}, {}};
    std::vector<std::vector<Ring>> rings(members.size());
    std::vector<Box> boxes(members.size());
    Box all;
    for (std::size_t m = 0; m < members.size(); ++m)
        for (const FootprintPolygon& part : facts[std::size_t(members[m])].footprint) {
            auto addRing = [&](const std::vector<glm::dvec2>& ring) {
                Ring ids;
                for (glm::dvec2 p : ring) {
                    if (!finite(p)) continue;
                    const int id = snapped.snap(p, members[m]);
                    if (ids.empty() || ids.back() != id) ids.push_back(id);
                    boxes[m].add(p);
                    all.add(p);
                }
                while (ids.size() > 1 && ids.front() == ids.back()) ids.pop_back();
                if (ids.size() >= 3) rings[m].push_back(std::move(ids));
            };
            addRing(part.outer);
            for (const auto& hole : part.holes) addRing(hole);
        }
    if (!all.valid()) return graph;

    struct PairState { double gap = std::numeric_limits<double>::infinity(); int triangles = 0; };
    std::map<std::pair<int, int>, PairState> pairs;
    auto touch = [&](int a, int b) { pairs[{std::min(a, b), std::max(a, b)}].gap = 0.0; };
    for (const auto& list : snapped.buildings)
        for (std::size_t i = 0; i < list.size(); ++i)
            for (std::size_t j = i + 1; j < list.size(); ++j) touch(list[i], list[j]);
    // Sweep over x for bounding boxes that come within the tolerance, then the exact test.
    std::vector<std::size_t> order;
    for (std::size_t m = 0; m < members.size(); ++m)
        if (boxes[m].valid() && !rings[m].empty()) order.push_back(m);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return boxes[a].lo.x < boxes[b].lo.x; });
    for (std::size_t i = 0; i < order.size(); ++i)
        for (std::size_t j = i + 1; j < order.size() && boxes[order[j]].lo.x <= boxes[order[i]].hi.x + snapped.tol; ++j) {
            const std::size_t a = order[i], b = order[j];
            if (boxes[a].overlaps(boxes[b], snapped.tol) && touching(rings[a], rings[b], snapped.points, snapped.tol))
                touch(members[a], members[b]);
        }

    // 2. CDT with the footprint rings as constraints.
    Cdt cdt;
    bool triangulated = true;
    try {
        std::vector<std::pair<KPoint, VertexInfo>> input;
        input.reserve(snapped.points.size());
        for (std::size_t i = 0; i < snapped.points.size(); ++i)
            input.emplace_back(KPoint(snapped.points[i].x, snapped.points[i].y), VertexInfo{int(i)});
        cdt.insert(input.begin(), input.end());
        std::vector<Cdt::Vertex_handle> handle(snapped.points.size());
        for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
            if (v->info().point >= 0) handle[std::size_t(v->info().point)] = v;
        for (const auto& list : rings)
            for (const Ring& ring : list)
                for (std::size_t i = 0; i < ring.size(); ++i) {
                    auto va = handle[std::size_t(ring[i])], vb = handle[std::size_t(ring[(i + 1) % ring.size()])];
                    if (va != Cdt::Vertex_handle() && vb != Cdt::Vertex_handle() && va != vb) cdt.insert_constraint(va, vb);
                }
        markNesting(cdt);
    } catch (const std::exception&) {
        triangulated = false;  // a CGAL precondition on degenerate input: keep the touch edges only
    }

    // 4. Bridges.
    if (triangulated) {
        Box area = all;
        area.lo -= glm::dvec2(1.0);
        area.hi += glm::dvec2(1.0);
        RoadGrid roadGrid(roads.query(area.lo, area.hi), area);
        for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
            if (f->info().nesting % 2 != 0) continue;
            int corner[3];
            bool crossing = false;
            std::vector<int> owners;
            for (int i = 0; i < 3; ++i) {
                corner[i] = f->vertex(i)->info().point;
                if (corner[i] < 0) { crossing = true; break; }
                for (int b : snapped.buildings[std::size_t(corner[i])])
                    if (std::find(owners.begin(), owners.end(), b) == owners.end()) owners.push_back(b);
            }
            if (crossing || owners.size() != 2) continue;
            const int A = owners[0], B = owners[1];
            auto has = [&](int c, int b) {
                const auto& l = snapped.buildings[std::size_t(c)];
                return std::binary_search(l.begin(), l.end(), b);
            };
            double gap = std::numeric_limits<double>::infinity();
            for (int i = 0; i < 3; ++i) {
                const int c = corner[i], n1 = corner[(i + 1) % 3], n2 = corner[(i + 2) % 3];
                const glm::dvec2 p = snapped.points[std::size_t(c)];
                if (has(c, A) && has(c, B)) gap = 0.0;
                for (int n : {n1, n2})  // corner to corner of the other building
                    if ((has(c, A) && has(n, B)) || (has(c, B) && has(n, A)))
                        gap = std::min(gap, glm::length(p - snapped.points[std::size_t(n)]));
                // corner to the opposite edge when that edge is the other building's footprint edge
                if (cdt.is_constrained(Cdt::Edge(f, i)))
                    for (int other : {A, B})
                        if (!has(c, other) && has(n1, other) && has(n2, other))
                            gap = std::min(gap, pointSegmentDistance(p, snapped.points[std::size_t(n1)],
                                                                     snapped.points[std::size_t(n2)]));
            }
            if (!(gap <= options.maxGap)) continue;
            if (roadGrid.meets(cdt.triangle(f))) continue;
            PairState& s = pairs[{std::min(A, B), std::max(A, B)}];
            s.gap = std::min(s.gap, gap);
            ++s.triangles;
        }
    }

    for (const auto& [key, s] : pairs)
        if (s.gap <= options.maxGap) graph.edges.push_back(ProximityEdge{key.first, key.second, s.gap, s.triangles});
    return graph;
}

} // namespace citylod
