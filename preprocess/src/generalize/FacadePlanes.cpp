// Facade planes of one building by buffer merging, then parallel / right-angle snapping.
// Kada, "Generalisation of 3D building models by cell decomposition and primitive instancing" (seed 003),
// §4.3. A buffer is two parallel vertical planes around facade polygons; it may grow up to the
// generalisation distance g. Every polygon inside a buffer is consumed by it (so facade details narrower
// than g disappear into the plane of the big wall next to them), but only polygons parallel to the buffer
// count for its importance and its averaged plane.
// Simplified: the paper sorts single-polygon buffers by importance and merges them pairwise; here the
// buffer grows from the most important remaining element by trying the others in decreasing importance,
// which is that merge with one side always a single element.

#include "citylod/preprocess/Generalize.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

namespace citylod {
namespace {

// Elements whose normals differ by less than this count as parallel to a buffer (the paper's "almost
// parallel"; the same 10° the matcher uses for equal slopes).
constexpr double kParallelCountDegrees = 10.0;

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

// One facade polygon: coplanar facade triangles of the input grouped (a wall quad is two triangles).
struct Element {
    glm::dvec2 normal{0.0};  // area-weighted, unit after grouping
    glm::dvec2 centroid{0.0};
    double area = 0.0;
    std::vector<glm::dvec2> points;  // the triangles' corners projected on z = 0
};

std::vector<Element> facadeElements(const NodeMesh& mesh, double tiltDegrees) {
    const double maxNz = std::sin(radians(tiltDegrees));
    // Group by direction (0.5°) and offset (5 cm); a wall split by a rounding boundary becomes two
    // elements, which the buffer then merges again.
    std::map<std::pair<long long, long long>, Element> groups;
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const glm::dvec3 a = mesh.positions[mesh.indices[t]], b = mesh.positions[mesh.indices[t + 1]],
                         c = mesh.positions[mesh.indices[t + 2]];
        const glm::dvec3 cr = glm::cross(b - a, c - a);
        const double twice = glm::length(cr);
        if (!(twice > 1e-12)) continue;
        const glm::dvec3 n = cr / twice;
        if (std::abs(n.z) > maxNz) continue;
        const glm::dvec2 n2 = glm::normalize(glm::dvec2(n.x, n.y));
        const glm::dvec2 centroid = glm::dvec2((a + b + c) / 3.0);
        const double angle = std::atan2(n2.y, n2.x) * 180.0 / std::numbers::pi;
        const auto key = std::make_pair(std::llround(angle * 2.0), std::llround(glm::dot(n2, centroid) * 20.0));
        Element& e = groups[key];
        const double area = 0.5 * twice;
        e.normal += area * n2;
        e.centroid += area * centroid;
        e.area += area;
        for (const glm::dvec3& p : {a, b, c}) e.points.emplace_back(p.x, p.y);
    }
    std::vector<Element> out;
    out.reserve(groups.size());
    for (auto& [key, e] : groups) {
        if (glm::length(e.normal) < 1e-12) continue;
        e.normal = glm::normalize(e.normal);
        e.centroid /= e.area;
        out.push_back(std::move(e));
    }
    // Most important first (stable: equal areas keep the map's deterministic key order).
    std::stable_sort(out.begin(), out.end(), [](const Element& x, const Element& y) { return x.area > y.area; });
    return out;
}

} // namespace

std::vector<FacadePlane> facadePlanes(const NodeMesh& building, const RoofPrimitiveOptions& options) {
    const double g = options.distance;
    std::vector<FacadePlane> planes;
    if (!(g > 0.0)) return planes;
    const std::vector<Element> elements = facadeElements(building, options.facadeTiltDegrees);
    const double parallelCos = std::cos(radians(kParallelCountDegrees));
    std::vector<bool> used(elements.size(), false);
    for (std::size_t s = 0; s < elements.size(); ++s) {
        if (used[s]) continue;
        const glm::dvec2 n = elements[s].normal;
        const auto extent = [&](const Element& e) {
            double lo = 1e300, hi = -1e300;
            for (const glm::dvec2& p : e.points) {
                const double d = glm::dot(n, p);
                lo = std::min(lo, d);
                hi = std::max(hi, d);
            }
            return std::make_pair(lo, hi);
        };
        auto [lo, hi] = extent(elements[s]);
        std::vector<std::size_t> members{s};
        for (std::size_t e = s + 1; e < elements.size(); ++e) {
            if (used[e]) continue;
            const auto [elo, ehi] = extent(elements[e]);
            const double nlo = std::min(lo, elo), nhi = std::max(hi, ehi);
            if (nhi - nlo > g) continue;  // would make the buffer thicker than g
            lo = nlo;
            hi = nhi;
            members.push_back(e);
        }
        FacadePlane plane;
        glm::dvec2 normalSum{0.0}, centroidSum{0.0};
        for (std::size_t m : members) {
            used[m] = true;
            const Element& e = elements[m];
            const double c = glm::dot(e.normal, n);
            if (std::abs(c) < parallelCos) continue;  // consumed, but not counted
            normalSum += e.area * (c < 0.0 ? -e.normal : e.normal);
            centroidSum += e.area * e.centroid;
            plane.importance += e.area;
        }
        if (plane.importance < g * g) continue;  // too small to hold a facade of side g
        plane.normal = glm::normalize(normalSum);
        plane.centroid = centroidSum / plane.importance;
        plane.offset = glm::dot(plane.normal, plane.centroid);
        planes.push_back(plane);
    }
    std::stable_sort(planes.begin(), planes.end(), [](const FacadePlane& a, const FacadePlane& b) { return a.importance > b.importance; });
    return planes;
}

void snapFacadePlanes(std::vector<FacadePlane>& planes, const RoofPrimitiveOptions& options) {
    std::stable_sort(planes.begin(), planes.end(), [](const FacadePlane& a, const FacadePlane& b) { return a.importance > b.importance; });
    const double g = options.distance;
    std::vector<FacadePlane> kept;
    for (FacadePlane p : planes) {
        for (const FacadePlane& q : kept) {
            const double c = glm::dot(p.normal, q.normal);
            const double angle = std::acos(std::min(1.0, std::abs(c))) * 180.0 / std::numbers::pi;  // [0, 90]
            if (angle < options.parallelDegrees) {
                p.normal = c < 0.0 ? -q.normal : q.normal;
            } else if (90.0 - angle < options.rightAngleDegrees) {
                const glm::dvec2 t(-q.normal.y, q.normal.x);
                p.normal = glm::dot(p.normal, t) < 0.0 ? -t : t;
            } else {
                continue;
            }
            // Rotated about the centroid of its facade elements, so the plane stays where its walls are.
            p.offset = glm::dot(p.normal, p.centroid);
            break;
        }
        bool duplicate = false;
        for (const FacadePlane& q : kept) {
            const double c = glm::dot(p.normal, q.normal);
            if (std::abs(std::abs(c) - 1.0) > 1e-12) continue;
            const double qOffset = c < 0.0 ? -q.offset : q.offset;
            if (std::abs(p.offset - qOffset) < g) duplicate = true;  // parallel and closer than g
        }
        if (!duplicate) kept.push_back(p);
    }
    planes = std::move(kept);
}

} // namespace citylod
