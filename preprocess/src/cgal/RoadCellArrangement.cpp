// Road cells: the faces of the planar arrangement of the road polylines (seed 001 §21.3.1.1 "Parceling":
// "CGAL is used to intersect the curves defined by the streets and to calculate the cell geometry ...
// CGAL supports aggregated point location queries and returns the hit cell for each point").
//
// How:
//   1. Road points are snapped: a point within `snapTolerance` of an earlier point becomes that point, so
//      nearly-touching ends connect and duplicated nodes coincide exactly. The snap is done once for all
//      roads, so every level sees the same coordinates and a coarse level's segments are exactly a subset
//      of a finer level's: every coarse cell is then a union of finer cells, without tolerance games.
//   2. Per hierarchy threshold, the segments of the selected roads go into one CGAL::insert call
//      (aggregated insertion, a sweep: crossings, overlaps, duplicates and T-junctions are resolved
//      exactly with the Epeck kernel).
//   3. Every face becomes a RoadCell. Edges with the same face on both sides (dead ends, isolated
//      streets, "antennas") are skipped while walking a face's boundary, so they neither split a cell nor
//      appear in its polygon; what is left splits into closed cycles: the counter-clockwise one is the
//      outer ring, the clockwise ones are holes.
//   4. Building centroids are located in the finest arrangement by batched point location (one sweep).
//      Coarser levels take the parent of the finer cell, so a building is in exactly one cell per level
//      and the levels nest by construction.
//   5. Parent links: the midpoint of the longest outer edge of each finer face is located in the coarser
//      arrangement. The midpoint of a fine edge is never a coarse vertex (coarse vertices are fine
//      vertices), so it lies in a coarse face (that face contains the fine face) or on a coarse edge; then
//      the coarse face on the fine face's side is the one left of the coarse halfedge running the same way.

#include "citylod/preprocess/RoadCells.h"

#include <CGAL/Arr_batched_point_location.h>
#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace citylod {
namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Traits = CGAL::Arr_segment_traits_2<Kernel>;
// Face data: the cell a face belongs to; `sliver` faces (see buildLevel) belong to a neighbour's cell.
struct FaceData {
    int cell = -1;
    bool sliver = false;
};
using Dcel = CGAL::Arr_face_extended_dcel<Traits, FaceData>;
using Arrangement = CGAL::Arrangement_2<Traits, Dcel>;
using Point = Kernel::Point_2;
using Halfedge = Arrangement::Halfedge_const_handle;
using Face = Arrangement::Face_const_handle;
using LocateResult = std::pair<Point, CGAL::Arr_point_location_result<Arrangement>::Type>;

// First-come clustering of points on a hash grid of cell size `tolerance`: a point within the tolerance
// of an existing representative takes that representative's index.
class PointSnapper {
public:
    explicit PointSnapper(double tolerance) : tol_(tolerance > 0.0 ? tolerance : 1e-9) {}

    int snap(glm::dvec2 p) {
        const long long cx = cellOf(p.x), cy = cellOf(p.y);
        int best = -1;
        double bestD2 = tol_ * tol_;
        for (long long dx = -1; dx <= 1; ++dx)
            for (long long dy = -1; dy <= 1; ++dy) {
                auto it = grid_.find(key(cx + dx, cy + dy));
                if (it == grid_.end()) continue;
                for (int id : it->second) {
                    const glm::dvec2 d = points_[std::size_t(id)] - p;
                    const double d2 = d.x * d.x + d.y * d.y;
                    if (d2 <= bestD2) { bestD2 = d2; best = id; }
                }
            }
        if (best >= 0) return best;
        points_.push_back(p);
        grid_[key(cx, cy)].push_back(int(points_.size() - 1));
        return int(points_.size() - 1);
    }
    const std::vector<glm::dvec2>& points() const { return points_; }
    // A point that is not merged with anything (connectors' far ends, see closeUndershoots).
    int addUnsnapped(glm::dvec2 p) {
        points_.push_back(p);
        return int(points_.size() - 1);
    }

private:
    long long cellOf(double v) const { return static_cast<long long>(std::floor(v / tol_)); }
    static long long key(long long x, long long y) { return x * 73856093LL ^ y * 19349663LL; }
    double tol_;
    std::vector<glm::dvec2> points_;
    std::unordered_map<long long, std::vector<int>> grid_;
};

bool isAntenna(Halfedge h) { return h->face() == h->twin()->face(); }

// The next boundary halfedge of h's face after h, skipping every antenna subtree hanging off the
// vertex in between (walk into the antenna's twin and continue around the vertex).
Halfedge successor(Halfedge h, std::size_t guard) {
    Halfedge n = h->next();
    while (isAntenna(n) && guard-- > 0) n = n->twin()->next();
    return n;
}

double signedArea(const std::vector<glm::dvec2>& ring) {
    double a = 0.0;
    for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
        const glm::dvec2 &p = ring[i], &q = ring[(i + 1) % n];
        a += p.x * q.y - q.x * p.y;
    }
    return 0.5 * a;
}

// Outer ring (counter-clockwise) and holes (clockwise) of one face, antennas removed.
FootprintPolygon faceBoundary(Face face, std::size_t halfedgeCount) {
    std::vector<Halfedge> starts;
    for (auto it = face->outer_ccbs_begin(); it != face->outer_ccbs_end(); ++it) starts.push_back(*it);
    for (auto it = face->inner_ccbs_begin(); it != face->inner_ccbs_end(); ++it) starts.push_back(*it);

    std::vector<std::vector<glm::dvec2>> cycles;
    std::unordered_set<const void*> visited;
    for (Halfedge start : starts) {
        Halfedge h = start;
        do {  // every halfedge of this CCB is a possible cycle start
            if (!isAntenna(h) && visited.insert(&*h).second) {
                std::vector<glm::dvec2> ring;
                Halfedge c = h;
                for (std::size_t steps = 0; steps <= halfedgeCount; ++steps) {
                    ring.emplace_back(CGAL::to_double(c->source()->point().x()),
                                      CGAL::to_double(c->source()->point().y()));
                    c = successor(c, halfedgeCount);
                    if (c == h || !visited.insert(&*c).second) break;
                }
                if (ring.size() >= 3) cycles.push_back(std::move(ring));
            }
            h = h->next();
        } while (h != start);
    }

    FootprintPolygon polygon;
    std::size_t outer = cycles.size();
    if (!face->is_unbounded()) {
        double bestArea = 0.0;
        for (std::size_t i = 0; i < cycles.size(); ++i) {
            const double a = signedArea(cycles[i]);
            if (a > bestArea) { bestArea = a; outer = i; }
        }
    }
    for (std::size_t i = 0; i < cycles.size(); ++i) {
        if (i == outer) {
            polygon.outer = std::move(cycles[i]);
            continue;
        }
        if (signedArea(cycles[i]) > 0.0) std::reverse(cycles[i].begin(), cycles[i].end());
        polygon.holes.push_back(std::move(cycles[i]));
    }
    return polygon;
}

// The face a located point belongs to. `direction` (source, target) picks the side when the point lies
// on an edge: the face left of the halfedge running that way; without it the located halfedge's face.
Face faceOf(const CGAL::Arr_point_location_result<Arrangement>::Type& obj,
            const std::pair<Point, Point>* direction) {
    if (const Face* f = boost::get<Face>(&obj)) return *f;
    if (const Halfedge* h = boost::get<Halfedge>(&obj)) {
        if (!direction) return (*h)->face();
        const bool same = CGAL::compare_xy((*h)->source()->point(), (*h)->target()->point()) ==
                          CGAL::compare_xy(direction->first, direction->second);
        return same ? (*h)->face() : (*h)->twin()->face();
    }
    const auto* v = boost::get<Arrangement::Vertex_const_handle>(&obj);
    if ((*v)->is_isolated()) return (*v)->face();
    return (*v)->incident_halfedges()->face();
}

// Dead ends that stop within `tolerance` of another road's segment (an undershot T-junction) get a
// short connector: to the segment's end point when that is the closest point, else across the segment
// (to a point `tolerance / 4` beyond it), so the exact arrangement joins them; the overshoot is an
// antenna and changes no face. The connector belongs to the dead end's road, so levels without that
// road do not see it.
void closeUndershoots(std::vector<std::vector<std::pair<int, int>>>& roadSegments, PointSnapper& snapper,
                      double tolerance) {
    if (!(tolerance > 0.0)) return;
    const std::vector<glm::dvec2> pts = snapper.points();  // copy: snapping below may add points
    std::vector<std::vector<int>> neighbours(pts.size());
    std::vector<std::pair<int, int>> unique;
    for (const auto& segs : roadSegments)
        for (auto [a, b] : segs) {
            auto& na = neighbours[std::size_t(a)];
            if (std::find(na.begin(), na.end(), b) != na.end()) continue;
            na.push_back(b);
            neighbours[std::size_t(b)].push_back(a);
            unique.emplace_back(a, b);
        }
    const double cell = std::max(50.0, 4.0 * tolerance);
    auto cellKey = [&](long long x, long long y) { return x * 73856093LL ^ y * 19349663LL; };
    auto cellOf = [&](double v) { return static_cast<long long>(std::floor(v / cell)); };
    std::unordered_map<long long, std::vector<int>> grid;
    for (std::size_t s = 0; s < unique.size(); ++s) {
        const glm::dvec2 p = pts[std::size_t(unique[s].first)], q = pts[std::size_t(unique[s].second)];
        for (long long x = cellOf(std::min(p.x, q.x)); x <= cellOf(std::max(p.x, q.x)); ++x)
            for (long long y = cellOf(std::min(p.y, q.y)); y <= cellOf(std::max(p.y, q.y)); ++y)
                grid[cellKey(x, y)].push_back(int(s));
    }
    for (auto& segs : roadSegments) {
        if (segs.empty()) continue;
        std::vector<std::pair<int, int>> added;
        for (int end : {segs.front().first, segs.back().second}) {
            if (neighbours[std::size_t(end)].size() != 1) continue;
            const glm::dvec2 e = pts[std::size_t(end)];
            double best = tolerance;
            glm::dvec2 foot{0.0}, normal{0.0};
            int targetPoint = -1;
            bool found = false;
            for (long long x = cellOf(e.x - tolerance); x <= cellOf(e.x + tolerance); ++x)
                for (long long y = cellOf(e.y - tolerance); y <= cellOf(e.y + tolerance); ++y) {
                    auto it = grid.find(cellKey(x, y));
                    if (it == grid.end()) continue;
                    for (int s : it->second) {
                        const auto [a, b] = unique[std::size_t(s)];
                        if (a == end || b == end) continue;
                        const glm::dvec2 p = pts[std::size_t(a)], d = pts[std::size_t(b)] - p;
                        const double t = std::clamp(glm::dot(e - p, d) / glm::dot(d, d), 0.0, 1.0);
                        const glm::dvec2 q = p + t * d;
                        const double dist = glm::length(e - q);
                        if (dist > best || (found && dist == best)) continue;
                        best = dist;
                        found = true;
                        targetPoint = t <= 0.0 ? a : t >= 1.0 ? b : -1;
                        // Across the segment: along the normal from e's side to the other side.
                        glm::dvec2 n = glm::normalize(glm::dvec2(-d.y, d.x));
                        if (glm::dot(e - p, n) > 0.0) n = -n;
                        foot = q;
                        normal = n;
                    }
                }
            if (!found) continue;
            if (targetPoint >= 0) added.emplace_back(end, targetPoint);
            else {
                added.emplace_back(end, snapper.addUnsnapped(foot + normal * (0.25 * tolerance)));
                // e (almost) on the segment's line: which side it is on is a rounding question, so reach
                // across both ways; the one on e's own side is a harmless antenna.
                if (best < 0.01 * tolerance) added.emplace_back(end, snapper.addUnsnapped(foot - normal * (0.25 * tolerance)));
            }
        }
        segs.insert(segs.end(), added.begin(), added.end());
    }
}

struct Level {
    int maxHierarchy = 0;
    std::unique_ptr<Arrangement> arrangement;
    RoadCellPartition partition;
};

// A bounded face whose outer boundary fits in a box of diagonal `tolerance`: the sliver left where three
// streets cross almost, but not exactly, at one point (common where polylines cross without a shared
// node). Millimetre cells are no blocks, so slivers join a neighbouring cell.
bool isSliver(Arrangement::Face_handle f, double tolerance) {
    if (f->is_unbounded() || !f->has_outer_ccb()) return false;
    glm::dvec2 lo{std::numeric_limits<double>::max()}, hi{std::numeric_limits<double>::lowest()};
    auto h = f->outer_ccb();
    do {
        const glm::dvec2 p{CGAL::to_double(h->source()->point().x()), CGAL::to_double(h->source()->point().y())};
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    } while (++h != f->outer_ccb());
    return glm::length(hi - lo) <= tolerance;
}

// The longest non-antenna halfedge on a face's outer boundary: its midpoint is well inside the cell's
// extent, away from slivers at the corners.
Halfedge longestOuterHalfedge(Face f) {
    Halfedge best = *f->outer_ccbs_begin();
    Kernel::FT bestLength = -1;
    auto h = *f->outer_ccbs_begin();
    do {
        if (!isAntenna(h)) {
            const Kernel::FT l = CGAL::squared_distance(h->source()->point(), h->target()->point());
            if (l > bestLength) { bestLength = l; best = h; }
        }
        h = h->next();
    } while (h != *f->outer_ccbs_begin());
    return best;
}

Level buildLevel(const std::vector<std::pair<int, int>>& segments, const std::vector<glm::dvec2>& points,
                 int maxHierarchy, double tolerance) {
    Level level;
    level.maxHierarchy = maxHierarchy;
    level.arrangement = std::make_unique<Arrangement>();
    std::vector<Traits::Curve_2> curves;
    curves.reserve(segments.size());
    for (auto [a, b] : segments) {
        const glm::dvec2 p = points[std::size_t(a)], q = points[std::size_t(b)];
        curves.emplace_back(Point(p.x, p.y), Point(q.x, q.y));
    }
    CGAL::insert(*level.arrangement, curves.begin(), curves.end());

    Arrangement& arr = *level.arrangement;
    RoadCellPartition& part = level.partition;
    part.maxHierarchy = maxHierarchy;
    // Cell 0 is the unbounded face; the bounded faces follow in the arrangement's order, slivers last
    // (they take the cell of the first non-sliver face found across their edges).
    arr.unbounded_face()->set_data(FaceData{0, false});
    part.cells.emplace_back();
    part.cells[0].unbounded = true;
    std::vector<Arrangement::Face_handle> slivers;
    for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
        if (f->is_unbounded()) continue;
        if (isSliver(f, tolerance)) {
            f->set_data(FaceData{-1, true});
            slivers.push_back(f);
            continue;
        }
        f->set_data(FaceData{int(part.cells.size()), false});
        part.cells.emplace_back();
        part.cells.back().boundary = faceBoundary(f, arr.number_of_halfedges());
    }
    arr.unbounded_face()->data().cell = 0;
    part.cells[0].boundary = faceBoundary(arr.unbounded_face(), arr.number_of_halfedges());
    for (auto start : slivers) {  // breadth-first across edges to the nearest non-sliver face
        std::vector<Arrangement::Face_handle> queue{start};
        std::unordered_set<const void*> seen{&*start};
        for (std::size_t i = 0; i < queue.size() && start->data().cell < 0; ++i) {
            auto h = queue[i]->outer_ccb();
            do {
                auto n = h->twin()->face();
                if (n->data().cell >= 0 && !n->data().sliver) {
                    start->data().cell = n->data().cell;
                    break;
                }
                if (seen.insert(&*n).second) queue.push_back(n);
            } while (++h != queue[i]->outer_ccb());
        }
        if (start->data().cell < 0) start->data().cell = 0;  // unreachable: the unbounded face ends any walk
    }
    return level;
}

// Parent of every cell of `fine` in `coarse` (see step 5 above).
void linkParents(Level& fine, const Level& coarse) {
    std::vector<Point> queries;
    std::vector<std::pair<Point, Point>> directions;
    std::vector<int> cellOfQuery;
    for (auto f = fine.arrangement->faces_begin(); f != fine.arrangement->faces_end(); ++f) {
        if (f->data().sliver) continue;  // not a cell of its own
        RoadCell& cell = fine.partition.cells[std::size_t(f->data().cell)];
        if (f->is_unbounded()) {
            cell.parent = 0;  // outside the fine network is outside the coarse one
            continue;
        }
        Halfedge h = longestOuterHalfedge(f);
        directions.emplace_back(h->source()->point(), h->target()->point());
        queries.push_back(CGAL::midpoint(h->source()->point(), h->target()->point()));
        cellOfQuery.push_back(f->data().cell);
    }
    std::vector<LocateResult> located;
    located.reserve(queries.size());
    CGAL::locate(*coarse.arrangement, queries.begin(), queries.end(), std::back_inserter(located));
    // The batched sweep reports in its own order: match results to queries by point.
    // Two faces can share the edge they query (from both sides), so one point may stand for several.
    std::map<Point, std::vector<std::size_t>> queriesAt;
    for (std::size_t i = 0; i < queries.size(); ++i) queriesAt[queries[i]].push_back(i);
    for (const LocateResult& r : located)
        for (std::size_t i : queriesAt.at(r.first))
            fine.partition.cells[std::size_t(cellOfQuery[i])].parent = faceOf(r.second, &directions[i])->data().cell;
}

bool finite(glm::dvec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

} // namespace

Result<RoadCellHierarchy> buildRoadCells(const std::vector<Road>& roads, const std::vector<BuildingFacts>& facts,
                                         const RoadCellOptions& options) {
    for (std::size_t r = 0; r < roads.size(); ++r)
        for (glm::dvec2 p : roads[r].points)
            if (!finite(p))
                return makeError(ErrorCode::InvalidInput, "road cells: road " + std::to_string(r) +
                                                              (roads[r].name.empty() ? "" : " (" + roads[r].name + ")") +
                                                              " has a non-finite coordinate");
    for (std::size_t i = 0; i < facts.size(); ++i)
        if (!finite(facts[i].centroid))
            return makeError(ErrorCode::InvalidInput,
                             "road cells: building " + std::to_string(i) + " has a non-finite centroid");

    // 1. Snap all road points once; segments per road as pairs of snapped point indices.
    PointSnapper snapper(options.snapTolerance);
    std::vector<std::vector<std::pair<int, int>>> roadSegments(roads.size());
    for (std::size_t r = 0; r < roads.size(); ++r) {
        int previous = -1;
        for (glm::dvec2 p : roads[r].points) {
            const int id = snapper.snap(p);
            if (previous >= 0 && id != previous) roadSegments[r].emplace_back(previous, id);
            previous = id;
        }
    }

    closeUndershoots(roadSegments, snapper, options.snapTolerance);

    // 2. One arrangement per threshold whose road set differs from the previous level's; the levels are
    //    independent, so they are built in parallel.
    struct Spec {
        int maxHierarchy = 0;
        std::vector<std::pair<int, int>> segments;
    };
    std::vector<Spec> specs;
    std::vector<std::size_t> previousSet;
    for (int threshold : options.hierarchyThresholds) {
        std::vector<std::size_t> selected;
        Spec spec;
        spec.maxHierarchy = std::numeric_limits<int>::min();
        for (std::size_t r = 0; r < roads.size(); ++r) {
            if (roads[r].hierarchy > threshold || roadSegments[r].empty()) continue;
            selected.push_back(r);
            spec.segments.insert(spec.segments.end(), roadSegments[r].begin(), roadSegments[r].end());
            spec.maxHierarchy = std::max(spec.maxHierarchy, roads[r].hierarchy);
        }
        if (selected.empty() || selected == previousSet) continue;
        previousSet = std::move(selected);
        specs.push_back(std::move(spec));
    }
    std::vector<Level> levels(specs.size());
    tbb::parallel_for(std::size_t(0), specs.size(), [&](std::size_t l) {
        levels[l] = buildLevel(specs[l].segments, snapper.points(), specs[l].maxHierarchy, options.snapTolerance);
    });

    RoadCellHierarchy hierarchy;
    if (levels.empty()) return hierarchy;

    for (std::size_t l = 0; l + 1 < levels.size(); ++l) linkParents(levels[l], levels[l + 1]);

    // 4. Locate the centroids in the finest level, then follow the parents upwards.
    std::vector<Point> centroids;
    centroids.reserve(facts.size());
    for (const BuildingFacts& f : facts) centroids.emplace_back(f.centroid.x, f.centroid.y);
    std::vector<LocateResult> located;
    located.reserve(centroids.size());
    CGAL::locate(*levels[0].arrangement, centroids.begin(), centroids.end(), std::back_inserter(located));
    std::map<Point, int> cellOfPoint;
    for (const LocateResult& r : located) cellOfPoint.emplace(r.first, faceOf(r.second, nullptr)->data().cell);

    for (std::size_t l = 0; l < levels.size(); ++l) {
        RoadCellPartition& part = levels[l].partition;
        part.cellOfBuilding.assign(facts.size(), -1);
        for (std::size_t i = 0; i < facts.size(); ++i) {
            int cell = l == 0 ? cellOfPoint.at(centroids[i])
                              : levels[l - 1].partition.cells[std::size_t(
                                    levels[l - 1].partition.cellOfBuilding[i])].parent;
            if (cell < 0) cell = 0;  // defensive: every finer cell gets a parent in linkParents
            part.cellOfBuilding[i] = cell;
            part.cells[std::size_t(cell)].buildings.push_back(int(i));
        }
    }
    for (Level& level : levels) hierarchy.levels.push_back(std::move(level.partition));
    return hierarchy;
}

} // namespace citylod
