// Exact plane profiles of volumetric features: seed 004 (Zhao et al., "A semantics-constrained profiling
// approach to complex 3D city models") §3.4 geometric profiling and §3.5 semantic reconstruction (each
// profile polygon inherits the class and id of the feature it cuts). Instead of the paper's BSP Boolean
// operation we intersect each closed triangle solid with the plane directly, which for a single plane is
// exact and linear in the triangle count; robustness rules are in SectionProfile.h.
#include "../hlod/PositionHash.h"
#include "citylod/preprocess/SectionProfile.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace citylod {

void profilePlaneBasis(const ProfilePlane& plane, glm::dvec3& u, glm::dvec3& v) {
    const glm::dvec3 n = plane.normal;
    glm::dvec3 a = glm::cross(glm::dvec3(0, 0, 1), n);
    if (glm::length(a) < 1e-6) a = glm::cross(n, glm::dvec3(0, 1, 0));
    u = glm::normalize(a);
    v = glm::normalize(glm::cross(n, u));
}

namespace {

using Key3 = hlod::GridKey;
using Key3Hash = hlod::GridKeyHash;

double signedArea(const std::vector<glm::dvec2>& ring) {
    double a = 0.0;
    for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
        const glm::dvec2& p = ring[i];
        const glm::dvec2& q = ring[(i + 1) % n];
        a += p.x * q.y - q.x * p.y;
    }
    return 0.5 * a;
}

bool inside(const std::vector<glm::dvec2>& ring, const glm::dvec2& p) {
    bool in = false;
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
        const glm::dvec2 &a = ring[i], &b = ring[j];
        if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
    }
    return in;
}

// Removes points lying on the straight line through their neighbours (where the plane crosses a face's
// triangulation diagonal), which carry no shape; `closed` treats the first and last as neighbours.
void dropCollinear(std::vector<glm::dvec3>& pts, bool closed = true) {
    bool changed = true;
    while (changed && pts.size() > (closed ? 3u : 2u)) {
        changed = false;
        for (std::size_t i = closed ? 0 : 1; i < (closed ? pts.size() : pts.size() - 1); ++i) {
            const glm::dvec3& a = pts[(i + pts.size() - 1) % pts.size()];
            const glm::dvec3& c = pts[(i + 1) % pts.size()];
            const glm::dvec3 ab = pts[i] - a, ac = c - a;
            const double l2 = glm::dot(ac, ac);
            if (l2 > 0.0 && glm::length(glm::cross(ab, ac)) <= 1e-12 * l2 && glm::dot(ab, ac) >= 0.0 &&
                glm::dot(ab, ab) <= l2) {
                pts.erase(pts.begin() + std::ptrdiff_t(i));
                changed = true;
                break;
            }
        }
    }
}

struct Loop {
    std::vector<glm::dvec3> points;
    std::vector<glm::dvec2> uv;
    double area = 0.0;  // signed
};

// Cuts one solid: closed loops and open chains.
void cutSolid(const SectionSolid& solid, const ProfilePlane& plane, const ProfileOptions& o, std::vector<Loop>& loops,
              std::vector<std::vector<glm::dvec3>>& chains) {
    // 1. Weld.
    std::unordered_map<Key3, std::uint32_t, Key3Hash> weld;
    std::vector<std::uint32_t> id(solid.positions.size());
    std::vector<glm::dvec3> pos;
    for (std::size_t i = 0; i < solid.positions.size(); ++i) {
        const glm::dvec3& p = solid.positions[i];
        const Key3 k{std::llround(p.x / o.weldGrid), std::llround(p.y / o.weldGrid), std::llround(p.z / o.weldGrid)};
        auto [it, fresh] = weld.emplace(k, std::uint32_t(pos.size()));
        if (fresh) pos.push_back(p);
        id[i] = it->second;
    }
    std::vector<double> dist(pos.size());
    for (std::size_t i = 0; i < pos.size(); ++i) {
        const double d = plane.signedDistance(pos[i]);
        dist[i] = std::abs(d) < o.planeEpsilon ? 0.0 : d;
    }
    const auto kept = [&](std::uint32_t v) { return dist[v] >= 0.0; };  // on the plane counts as kept
    // 2-3. Segments between edge crossings, keyed by welded edge; points computed once per edge.
    std::unordered_map<std::uint64_t, std::uint32_t> nodeOf;
    std::vector<glm::dvec3> nodePoint;
    const auto crossing = [&](std::uint32_t a, std::uint32_t b) {
        if (a > b) std::swap(a, b);
        // An edge from a vertex on the plane crosses at that vertex: key the node by the vertex, so every
        // edge leaving it meets in one node (keyed by edge, they would be distinct nodes at one point).
        if (dist[a] == 0.0) b = a;
        else if (dist[b] == 0.0) a = b;
        const std::uint64_t key = std::uint64_t(a) << 32 | b;
        auto [it, fresh] = nodeOf.emplace(key, std::uint32_t(nodePoint.size()));
        if (fresh) {
            if (a == b) {
                nodePoint.push_back(pos[a]);
            } else {
                const double t = dist[a] / (dist[a] - dist[b]);
                nodePoint.push_back(t <= 0.0 ? pos[a] : t >= 1.0 ? pos[b] : pos[a] + t * (pos[b] - pos[a]));
            }
        }
        return it->second;
    };
    struct Segment {
        std::uint32_t from, to;
    };
    std::vector<Segment> segments;
    for (const auto& t : solid.triangles) {
        if (t[0] >= id.size() || t[1] >= id.size() || t[2] >= id.size()) continue;
        const std::uint32_t v[3] = {id[t[0]], id[t[1]], id[t[2]]};
        if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;  // collapsed by the weld
        std::uint32_t ends[2];
        int n = 0;
        for (int e = 0; e < 3; ++e) {
            const std::uint32_t a = v[e], b = v[(e + 1) % 3];
            if (kept(a) == kept(b)) continue;
            if (n < 2) ends[n] = crossing(a, b);  // a triangle has 0 or 2 crossed edges (binary sides)
            ++n;
        }
        if (n != 2) continue;
        // Orient along n × N_face: then the solid's cut lies to the left, so outer loops run
        // counter-clockwise in the plane's (u, v) basis (u × v = n).
        const glm::dvec3 faceNormal = glm::cross(pos[v[1]] - pos[v[0]], pos[v[2]] - pos[v[0]]);
        const glm::dvec3 dir = glm::cross(plane.normal, faceNormal);
        if (ends[0] == ends[1]) continue;  // the face only touches the plane at a vertex
        Segment s{ends[0], ends[1]};
        if (glm::dot(nodePoint[s.to] - nodePoint[s.from], dir) < 0.0) std::swap(s.from, s.to);
        segments.push_back(s);
    }
    if (segments.empty()) return;
    // 4. Trace: chains from nodes with more out than in first (they are open ends), then loops.
    std::vector<std::vector<std::uint32_t>> out(nodePoint.size());
    std::vector<int> balance(nodePoint.size(), 0);
    for (std::uint32_t i = 0; i < segments.size(); ++i) {
        out[segments[i].from].push_back(i);
        ++balance[segments[i].from];
        --balance[segments[i].to];
    }
    std::vector<char> used(segments.size(), 0);
    std::vector<std::size_t> cursor(nodePoint.size(), 0);
    const auto nextUnused = [&](std::uint32_t node) -> std::int64_t {
        auto& c = cursor[node];
        while (c < out[node].size() && used[out[node][c]]) ++c;
        return c < out[node].size() ? std::int64_t(out[node][c]) : -1;
    };
    const auto walk = [&](std::uint32_t firstSegment) {
        std::vector<std::uint32_t> nodes{segments[firstSegment].from};
        std::int64_t s = firstSegment;
        while (s >= 0) {
            used[std::size_t(s)] = 1;
            const std::uint32_t to = segments[std::size_t(s)].to;
            if (to == nodes.front()) {  // closed
                Loop loop;
                for (std::uint32_t nd : nodes) loop.points.push_back(nodePoint[nd]);
                loops.push_back(std::move(loop));
                return;
            }
            nodes.push_back(to);
            s = nextUnused(to);
        }
        std::vector<glm::dvec3> chain;
        for (std::uint32_t nd : nodes) chain.push_back(nodePoint[nd]);
        chains.push_back(std::move(chain));
    };
    for (std::uint32_t nd = 0; nd < nodePoint.size(); ++nd)
        while (balance[nd] > 0) {
            const std::int64_t s = nextUnused(nd);
            if (s < 0) break;
            --balance[nd];
            walk(std::uint32_t(s));
        }
    for (std::uint32_t i = 0; i < segments.size(); ++i)
        if (!used[i]) walk(i);
}

} // namespace

SectionProfile sectionProfile(const std::vector<SectionSolid>& solids, const ProfilePlane& plane, const ProfileOptions& o) {
    SectionProfile profile;
    profile.plane = plane;
    glm::dvec3 u, v;
    profilePlaneBasis(plane, u, v);
    for (std::size_t si = 0; si < solids.size(); ++si) {
        const SectionSolid& solid = solids[si];
        std::vector<Loop> loops;
        std::vector<std::vector<glm::dvec3>> chains;
        cutSolid(solid, plane, o, loops, chains);
        if (loops.empty() && chains.empty()) continue;
        ++profile.solidsCut;
        if (!chains.empty()) ++profile.openSolids;
        for (auto& c : chains) {
            dropCollinear(c, false);
            profile.openChains.push_back(OpenChain{si, solid.id, std::move(c)});
        }
        // Drop degenerate loops (zero area: a plane touching an edge), project the rest.
        std::vector<Loop> real;
        for (Loop& l : loops) {
            dropCollinear(l.points);
            for (const auto& p : l.points) l.uv.push_back({glm::dot(p, u), glm::dot(p, v)});
            l.area = signedArea(l.uv);
            if (l.points.size() >= 3 && std::abs(l.area) > 1e-12) real.push_back(std::move(l));
        }
        // 5. Nesting decides the role; holes go to the smallest enclosing outer ring.
        const std::size_t n = real.size();
        std::vector<int> depth(n, 0);
        for (std::size_t i = 0; i < n; ++i) {
            // A test point just inside the loop's first edge, so touching loops do not confuse it.
            const glm::dvec2 a = real[i].uv[0], b = real[i].uv[1];
            glm::dvec2 probe = 0.5 * (a + b);
            const glm::dvec2 e = b - a;
            const double len = glm::length(e);
            if (len > 0) probe += glm::dvec2(-e.y, e.x) / len * (real[i].area > 0 ? 1e-7 : -1e-7);
            for (std::size_t j = 0; j < n; ++j)
                if (j != i && std::abs(real[j].area) > std::abs(real[i].area) && inside(real[j].uv, probe)) ++depth[i];
        }
        std::vector<std::size_t> polygonOf(n, SIZE_MAX);
        for (std::size_t i = 0; i < n; ++i) {
            if (depth[i] % 2 != 0) continue;
            ProfilePolygon poly;
            poly.solid = si;
            poly.id = solid.id;
            poly.building = solid.building;
            poly.cls = solid.cls;
            poly.depth = solid.depth;
            poly.outer = real[i].points;
            if (real[i].area < 0) std::reverse(poly.outer.begin(), poly.outer.end());
            poly.area = std::abs(real[i].area);
            polygonOf[i] = profile.polygons.size();
            profile.polygons.push_back(std::move(poly));
        }
        for (std::size_t i = 0; i < n; ++i) {
            if (depth[i] % 2 == 0) continue;
            std::size_t best = SIZE_MAX;
            for (std::size_t j = 0; j < n; ++j)
                if (polygonOf[j] != SIZE_MAX && depth[j] == depth[i] - 1 && inside(real[j].uv, real[i].uv[0]) &&
                    (best == SIZE_MAX || std::abs(real[j].area) < std::abs(real[best].area)))
                    best = j;
            if (best == SIZE_MAX) continue;  // cannot happen for a proper nesting; skip rather than guess
            ProfilePolygon& poly = profile.polygons[polygonOf[best]];
            std::vector<glm::dvec3> hole = real[i].points;
            if (real[i].area > 0) std::reverse(hole.begin(), hole.end());
            poly.holes.push_back(std::move(hole));
            poly.area -= std::abs(real[i].area);
        }
    }
    return profile;
}

} // namespace citylod
