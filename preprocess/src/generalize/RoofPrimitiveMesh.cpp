// The closed mesh of a roof-primitive generalization (Kada, seed 003 §3 step 5: "a union operation of the
// resulting primitives composes the final 3D building model"). The cells come from one line arrangement,
// so two building cells meet along whole arrangement edges; the union is built directly instead of by
// Booleans:
//   ground  each cell at groundZ, facing down
//   roof    each cell's primitive faces (the convex pieces of the cell where one eave line gives the
//           height; a connecting piece's corners are also put on the edges of its other pieces)
//   walls   along a cell edge, from the neighbour's roof (or the ground, outside) up to the cell's own
//           roof wherever the cell is higher; the lower cell contributes nothing there
// Watertightness by construction: every point where a roof profile along a shared edge bends, on either
// side, or where the two profiles cross, is inserted into both cells' roof faces and into the wall
// between them; at every corner the vertical wall edges carry every height that some cell or the ground
// has there. Positions closer than 1e-4 m are welded at the end, so rounding differences between the
// clips of neighbouring faces meet exactly; triangles that collapse are dropped.

#include "generalize/RoofPrimitives.h"

#include "citylod/preprocess/Triangulate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace citylod::generalize {
namespace {

constexpr double kWeld = 1e-4;  // metres
constexpr double kUp = 1e-6;    // a wall needs at least this height difference

// Points within kWeld share an id (first come is the representative).
class Welder {
public:
    std::uint32_t id(const glm::dvec3& p) {
        const std::array<long long, 3> k = key(p);
        for (long long dx = -1; dx <= 1; ++dx)
            for (long long dy = -1; dy <= 1; ++dy)
                for (long long dz = -1; dz <= 1; ++dz) {
                    const auto it = grid_.find({k[0] + dx, k[1] + dy, k[2] + dz});
                    if (it == grid_.end()) continue;
                    for (std::uint32_t i : it->second)
                        if (glm::length(points_[i] - p) <= kWeld) return i;
                }
        const auto i = std::uint32_t(points_.size());
        points_.push_back(p);
        grid_[k].push_back(i);
        return i;
    }
    const glm::dvec3& point(std::uint32_t i) const { return points_[i]; }
    std::size_t size() const { return points_.size(); }

private:
    static std::array<long long, 3> key(const glm::dvec3& p) {
        return {std::llround(std::floor(p.x / kWeld)), std::llround(std::floor(p.y / kWeld)), std::llround(std::floor(p.z / kWeld))};
    }
    std::map<std::array<long long, 3>, std::vector<std::uint32_t>> grid_;
    std::vector<glm::dvec3> points_;
};

using SideKey = std::pair<std::uint32_t, std::uint32_t>;
SideKey sideKey(std::uint32_t a, std::uint32_t b) { return {std::min(a, b), std::max(a, b)}; }

struct Face {
    std::vector<glm::dvec2> points;
    std::vector<int> tags;  // cell edge the face edge lies on, -1 inside the roof
};

void appendPolygon(NodeMesh& out, std::vector<glm::dvec3> ring, SemanticClass semantic, std::uint32_t feature) {
    std::vector<glm::dvec3> clean;
    for (const glm::dvec3& p : ring)
        if (clean.empty() || glm::length(p - clean.back()) > 1e-9) clean.push_back(p);
    while (clean.size() > 1 && glm::length(clean.front() - clean.back()) <= 1e-9) clean.pop_back();
    if (clean.size() < 3) return;
    Surface s;
    s.rings = {clean};
    if (!triangulateSurface(s)) return;  // zero area: nothing to close
    glm::dvec3 normal{0.0};
    for (std::size_t i = 0; i < clean.size(); ++i) {
        const glm::dvec3 &p = clean[i], &q = clean[(i + 1) % clean.size()];
        normal += glm::dvec3((p.y - q.y) * (p.z + q.z), (p.z - q.z) * (p.x + q.x), (p.x - q.x) * (p.y + q.y));
    }
    const glm::vec3 n = glm::length(normal) > 0.0 ? glm::vec3(glm::normalize(normal)) : glm::vec3(0, 0, 1);
    const auto base = std::uint32_t(out.positions.size());
    for (const glm::dvec3& p : clean) {
        out.positions.push_back(p);
        out.normals.push_back(n);
        out.uvs.emplace_back(0.0f);
        out.features.push_back(feature);
        out.semantics.push_back(semantic);
        out.patches.push_back(0);
    }
    for (const auto& t : s.triangles) out.indices.insert(out.indices.end(), {base + t[0], base + t[1], base + t[2]});
}

// The planar pieces of a cell's roof. With wings W and h = max_w min_{l in w} l(p), the line l of wing w
// gives the height where l is the smallest of w's lines and, for every other wing w', some line l' of w'
// (the smallest of w') is no larger than l: one convex clip per (w, l, choice of l' per w'). A line that
// two wings share belongs to the first of them. Without wings: the whole cell.
std::vector<Face> roofFaces(const std::vector<glm::dvec2>& cell, const RoofMatch& roof) {
    std::vector<int> allTags(cell.size());
    for (std::size_t k = 0; k < cell.size(); ++k) allTags[k] = int(k);
    if (roof.flat()) return {Face{cell, allTags}};
    const auto& wings = roof.wings;
    const auto keepBelow = [](Face& f, const Line2& a, const Line2& b) {  // keep a(p) <= b(p)
        if (!f.points.empty()) clipConvex(f.points, f.tags, Line2{a.n - b.n, a.c - b.c}, -1);
    };
    std::vector<Face> faces;
    for (std::size_t w = 0; w < wings.size(); ++w)
        for (std::size_t i = 0; i < wings[w].size(); ++i) {
            const Line2& l = wings[w][i];
            Face base{cell, allTags};
            for (std::size_t j = 0; j < wings[w].size(); ++j)
                if (j != i) keepBelow(base, l, wings[w][j]);
            if (base.points.empty()) continue;
            // Odometer over the other wings' choices.
            std::vector<std::size_t> others, choice;
            for (std::size_t v = 0; v < wings.size(); ++v)
                if (v != w && !wings[v].empty()) others.push_back(v);
            choice.assign(others.size(), 0);
            for (;;) {
                Face f = base;
                bool owned = true;
                for (std::size_t o = 0; o < others.size() && !f.points.empty(); ++o) {
                    const auto& other = wings[others[o]];
                    const Line2& lo = other[choice[o]];
                    for (std::size_t j = 0; j < other.size(); ++j)
                        if (j != choice[o]) keepBelow(f, lo, other[j]);
                    if (!sameLine(lo, l)) keepBelow(f, lo, l);
                    else if (others[o] < w) owned = false;  // the earlier wing draws it
                }
                if (owned && !f.points.empty()) faces.push_back(std::move(f));
                std::size_t o = 0;
                while (o < others.size() && ++choice[o] == wings[others[o]].size()) choice[o++] = 0;
                if (o == others.size()) break;
            }
        }
    return faces;
}

} // namespace

void weldCells(std::vector<std::vector<glm::dvec2>>& cells) {
    Welder weld;
    for (auto& cell : cells) {
        std::vector<glm::dvec2> out;
        std::vector<std::uint32_t> seen;
        for (const glm::dvec2& p : cell) {
            const std::uint32_t id = weld.id(glm::dvec3(p, 0.0));
            if (!seen.empty() && seen.back() == id) continue;
            seen.push_back(id);
            out.push_back(glm::dvec2(weld.point(id)));
        }
        while (seen.size() > 1 && seen.front() == seen.back()) {
            seen.pop_back();
            out.pop_back();
        }
        if (out.size() < 3 || signedArea(out) < 1e-8) out.clear();
        cell = std::move(out);
    }
}

NodeMesh buildRoofPrimitiveMesh(std::span<const std::vector<glm::dvec2>> cells, std::span<const RoofMatch> roofs,
                                double groundZ, std::uint32_t feature) {
    NodeMesh out;
    const std::size_t cellCount = std::min(cells.size(), roofs.size());
    Welder corners;
    std::vector<std::vector<std::uint32_t>> ids(cellCount);
    for (std::size_t c = 0; c < cellCount; ++c)
        for (const glm::dvec2& p : cells[c]) ids[c].push_back(corners.id(glm::dvec3(p, 0.0)));
    const auto height = [&](std::size_t c, glm::dvec2 p) { return roofs[c].heightAt(p); };
    const auto corner = [&](std::uint32_t id) { return glm::dvec2(corners.point(id)); };

    std::map<SideKey, std::vector<std::pair<std::size_t, std::size_t>>> sides;  // -> (cell, edge)
    for (std::size_t c = 0; c < cellCount; ++c)
        for (std::size_t k = 0; k < ids[c].size(); ++k) sides[sideKey(ids[c][k], ids[c][(k + 1) % ids[c].size()])].emplace_back(c, k);

    // Roof faces: the pieces of the cell on which one eave line gives the height (flat: the whole cell).
    std::vector<std::vector<Face>> faces(cellCount);
    for (std::size_t c = 0; c < cellCount; ++c) faces[c] = roofFaces(cells[c], roofs[c]);

    // Break points of every side, ordered from its lower corner id to its higher one.
    std::map<SideKey, std::vector<glm::dvec2>> breaks;
    for (const auto& [key, refs] : sides) {
        const glm::dvec2 a = corner(key.first), b = corner(key.second), dir = b - a;
        const double len2 = glm::dot(dir, dir);
        if (!(len2 > 0.0)) continue;
        const double tol = kWeld / std::sqrt(len2);
        std::vector<double> ts{0.0, 1.0};
        for (const auto& [c, k] : refs)
            for (const Face& f : faces[c])
                for (std::size_t m = 0; m < f.points.size(); ++m)
                    if (f.tags[m] == int(k))
                        for (const glm::dvec2& p : {f.points[m], f.points[(m + 1) % f.points.size()]}) {
                            const double t = glm::dot(p - a, dir) / len2;
                            if (t > tol && t < 1.0 - tol) ts.push_back(t);
                        }
        const auto unique = [&] {
            std::sort(ts.begin(), ts.end());
            std::vector<double> u;
            for (double t : ts)
                if (u.empty() || t - u.back() > tol) u.push_back(t);
            if (u.back() < 1.0) u.back() = 1.0;
            ts = std::move(u);
        };
        unique();
        if (refs.size() == 2) {  // where the two roofs cross, a wall changes sides
            const std::size_t c0 = refs[0].first, c1 = refs[1].first;
            std::vector<double> crossings;
            for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
                const glm::dvec2 p = a + ts[i] * dir, q = a + ts[i + 1] * dir;
                const double d0 = height(c0, p) - height(c1, p), d1 = height(c0, q) - height(c1, q);
                if ((d0 > 1e-9 && d1 < -1e-9) || (d0 < -1e-9 && d1 > 1e-9)) crossings.push_back(ts[i] + (ts[i + 1] - ts[i]) * d0 / (d0 - d1));
            }
            ts.insert(ts.end(), crossings.begin(), crossings.end());
            unique();
        }
        std::vector<glm::dvec2> points;
        for (double t : ts) points.push_back(t <= 0.0 ? a : t >= 1.0 ? b : a + t * dir);
        breaks[key] = std::move(points);
    }
    // The side's points from cell c's corner k to corner k + 1.
    const auto sidePoints = [&](std::size_t c, std::size_t k) {
        const std::uint32_t from = ids[c][k], to = ids[c][(k + 1) % ids[c].size()];
        std::vector<glm::dvec2> pts = breaks[sideKey(from, to)];
        if (from > to) std::reverse(pts.begin(), pts.end());
        return pts;
    };

    // Every height a vertical wall edge at a corner may need to stop at.
    std::vector<std::vector<double>> cornerHeights(corners.size());
    for (std::size_t c = 0; c < cellCount; ++c)
        for (std::uint32_t id : ids[c]) {
            cornerHeights[id].push_back(groundZ);
            cornerHeights[id].push_back(height(c, corner(id)));
        }
    for (auto& h : cornerHeights) {
        std::sort(h.begin(), h.end());
        h.erase(std::unique(h.begin(), h.end()), h.end());
    }
    // Heights strictly between `from` and `to` at a corner, in the direction from -> to.
    const auto vertical = [&](std::uint32_t id, double from, double to, std::vector<glm::dvec3>& ring) {
        const glm::dvec2 p = corner(id);
        const auto& h = cornerHeights[id];
        if (from < to) {
            for (double z : h)
                if (z > from + 1e-9 && z < to - 1e-9) ring.emplace_back(p, z);
        } else {
            for (auto it = h.rbegin(); it != h.rend(); ++it)
                if (*it < from - 1e-9 && *it > to + 1e-9) ring.emplace_back(p, *it);
        }
    };

    for (std::size_t c = 0; c < cellCount; ++c) {
        const std::size_t n = ids[c].size();
        // Roof faces with every break point of the sides they lie on.
        for (const Face& f : faces[c]) {
            std::vector<glm::dvec3> ring;
            for (std::size_t m = 0; m < f.points.size(); ++m) {
                const glm::dvec2 u = f.points[m], w = f.points[(m + 1) % f.points.size()];
                ring.emplace_back(u, height(c, u));
                if (f.tags[m] < 0) {
                    // Inside the cell: the corners of the cell's other faces on this edge (a connecting
                    // piece's faces need not meet corner to corner), so the roof has no T-junctions.
                    const glm::dvec2 dir = w - u;
                    const double len2 = glm::dot(dir, dir);
                    if (!(len2 > 0.0)) continue;
                    const double len = std::sqrt(len2), tol = kWeld / len;
                    std::vector<std::pair<double, glm::dvec2>> on;
                    for (const Face& g : faces[c]) {
                        if (&g == &f) continue;
                        for (const glm::dvec2& q : g.points) {
                            const double t = glm::dot(q - u, dir) / len2;
                            const double off = std::abs(dir.x * (q.y - u.y) - dir.y * (q.x - u.x)) / len;
                            if (t > tol && t < 1.0 - tol && off < kWeld) on.emplace_back(t, q);
                        }
                    }
                    std::sort(on.begin(), on.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
                    for (std::size_t i = 0; i < on.size(); ++i)
                        if (i == 0 || on[i].first - on[i - 1].first > tol) ring.emplace_back(on[i].second, height(c, on[i].second));
                    continue;
                }
                const auto k = std::size_t(f.tags[m]);
                const glm::dvec2 a = corner(ids[c][k]), dir = corner(ids[c][(k + 1) % n]) - a;
                const double len2 = glm::dot(dir, dir);
                if (!(len2 > 0.0)) continue;
                const double tol = kWeld / std::sqrt(len2);
                const double su = glm::dot(u - a, dir) / len2, sw = glm::dot(w - a, dir) / len2;
                for (const glm::dvec2& q : sidePoints(c, k)) {
                    const double sq = glm::dot(q - a, dir) / len2;
                    if (sq > su + tol && sq < sw - tol) ring.emplace_back(q, height(c, q));
                }
            }
            appendPolygon(out, std::move(ring), SemanticClass::Roof, feature);
        }
        // Ground, facing down.
        {
            std::vector<glm::dvec3> ring;
            for (std::size_t k = n; k-- > 0;) ring.emplace_back(corner(ids[c][k]), groundZ);
            appendPolygon(out, std::move(ring), SemanticClass::Ground, feature);
        }
        // Walls.
        for (std::size_t k = 0; k < n; ++k) {
            const std::uint32_t ia = ids[c][k], ib = ids[c][(k + 1) % n];
            if (ia == ib) continue;
            const auto& refs = sides[sideKey(ia, ib)];
            std::size_t other = cellCount;
            if (refs.size() == 2) other = refs[0].first == c ? refs[1].first : refs[0].first;
            const std::vector<glm::dvec2> pts = sidePoints(c, k);
            const auto lower = [&](glm::dvec2 p) { return other < cellCount ? height(other, p) : groundZ; };
            if (other == cellCount) {  // outside: from the ground up to this roof
                std::vector<glm::dvec3> ring{glm::dvec3(pts.front(), groundZ), glm::dvec3(pts.back(), groundZ)};
                vertical(ib, groundZ, height(c, pts.back()), ring);
                for (auto it = pts.rbegin(); it != pts.rend(); ++it) ring.emplace_back(*it, height(c, *it));
                vertical(ia, height(c, pts.front()), groundZ, ring);
                appendPolygon(out, std::move(ring), SemanticClass::Wall, feature);
                continue;
            }
            std::vector<double> d(pts.size());
            for (std::size_t i = 0; i < pts.size(); ++i) d[i] = height(c, pts[i]) - lower(pts[i]);
            const auto up = [&](std::size_t i) { return 0.5 * (d[i] + d[i + 1]) > kUp; };
            for (std::size_t i = 0; i + 1 < pts.size();) {
                if (!up(i)) {
                    ++i;
                    continue;
                }
                const std::size_t s = i;
                std::size_t e = i + 1;
                while (e + 1 < pts.size() && up(e) && d[e] > kUp) ++e;
                // Bottom along the neighbour's roof, top back along this one.
                std::vector<glm::dvec3> ring;
                for (std::size_t j = s; j <= e; ++j) ring.emplace_back(pts[j], lower(pts[j]));
                if (d[e] > kUp && e + 1 == pts.size()) vertical(ib, lower(pts[e]), height(c, pts[e]), ring);
                for (std::size_t j = e + 1; j-- > s;) {
                    if ((j == e || j == s) && d[j] <= kUp) continue;  // the top meets the bottom there
                    ring.emplace_back(pts[j], height(c, pts[j]));
                }
                if (d[s] > kUp && s == 0) vertical(ia, height(c, pts[s]), lower(pts[s]), ring);
                appendPolygon(out, std::move(ring), SemanticClass::Wall, feature);
                i = e;
            }
        }
    }

    // Weld, drop collapsed triangles.
    Welder weld;
    std::vector<std::uint32_t> rep(out.positions.size());
    for (std::size_t v = 0; v < out.positions.size(); ++v) {
        rep[v] = weld.id(out.positions[v]);
        out.positions[v] = weld.point(rep[v]);
    }
    std::vector<std::uint32_t> kept;
    kept.reserve(out.indices.size());
    for (std::size_t t = 0; t + 2 < out.indices.size(); t += 3) {
        const std::uint32_t a = out.indices[t], b = out.indices[t + 1], c = out.indices[t + 2];
        if (rep[a] == rep[b] || rep[b] == rep[c] || rep[a] == rep[c]) continue;
        kept.insert(kept.end(), {a, b, c});
    }
    out.indices = std::move(kept);
    out.compact();
    return out;
}

} // namespace citylod::generalize
