// Section handle geometry (SectionGizmo.h): plane ∩ box polygons, convex clipping and the line batches the
// viewer draws. The plane ∩ box polygon is the classic one of volume slicing (the plane meets the box's 12
// edges in 3 to 6 points, which are convex and so ordered by angle about their centroid; e.g. Rezk-Salama
// and Kolb, "A vertex program for efficient box-plane intersection", VMV 2005); the clip is Sutherland and
// Hodgman's (1974) against one plane.
#include "citylod/engine/SectionGizmo.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace citylod {

namespace {
std::array<glm::dvec3, 8> corners(const Box3& b) {
    std::array<glm::dvec3, 8> c;
    for (int i = 0; i < 8; ++i)
        c[std::size_t(i)] = {(i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z};
    return c;
}

// The 12 edges as corner index pairs (corners(): bit 0 x, bit 1 y, bit 2 z): each pair differs in one bit.
constexpr std::array<std::pair<int, int>, 12> kEdges{{{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                                      {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}}};

void addSegment(std::vector<glm::dvec3>& out, const glm::dvec3& a, const glm::dvec3& b) {
    out.push_back(a);
    out.push_back(b);
}

void addOutline(std::vector<glm::dvec3>& out, const std::vector<glm::dvec3>& polygon) {
    for (std::size_t i = 0; i < polygon.size(); ++i) addSegment(out, polygon[i], polygon[(i + 1) % polygon.size()]);
}

glm::dvec3 centroid(const std::vector<glm::dvec3>& points) {
    glm::dvec3 c(0.0);
    for (const glm::dvec3& p : points) c += p;
    return c / double(points.size());
}

// An arrow from `base` along unit `dir`, `length` long, with a four-pronged head (visible from any side).
void addArrow(std::vector<glm::dvec3>& out, const glm::dvec3& base, const glm::dvec3& dir, double length) {
    const glm::dvec3 tip = base + dir * length;
    addSegment(out, base, tip);
    glm::dvec3 u, v;
    planeBasis(Plane{dir, 0.0}, u, v);
    const glm::dvec3 back = tip - dir * (0.3 * length);
    for (const glm::dvec3& side : {u, -u, v, -v}) addSegment(out, tip, back + side * (0.15 * length));
}

double largestSide(const Box3& b) {
    const glm::dvec3 s = b.size();
    return std::max({s.x, s.y, s.z});
}
} // namespace

std::vector<glm::dvec3> planeBoxPolygon(const Plane& plane, const Box3& box) {
    std::vector<glm::dvec3> points;
    if (box.empty()) return points;
    const double eps = 1e-9 * std::max(largestSide(box), 1e-300);
    const auto c = corners(box);
    std::array<double, 8> dist;
    for (std::size_t i = 0; i < 8; ++i) dist[i] = plane.signedDistance(c[i]);
    auto add = [&](const glm::dvec3& p) {
        for (const glm::dvec3& q : points)
            if (glm::distance(p, q) <= eps) return;
        points.push_back(p);
    };
    // Corners on the plane count once (they end several edges); an edge whose ends lie strictly on
    // opposite sides adds its crossing point.
    for (std::size_t i = 0; i < 8; ++i)
        if (std::abs(dist[i]) <= eps) add(c[i]);
    for (const auto& [a, b] : kEdges) {
        const double da = dist[std::size_t(a)], db = dist[std::size_t(b)];
        if (std::abs(da) <= eps || std::abs(db) <= eps || (da > 0.0) == (db > 0.0)) continue;
        const double t = da / (da - db);
        add(c[std::size_t(a)] + (c[std::size_t(b)] - c[std::size_t(a)]) * t);
    }
    if (points.size() < 3) return {};
    // Convex and in the plane: sort by angle about the centroid in the plane's (u, v) basis, which is
    // right-handed about the normal (u × v = n), so increasing angle is counter-clockwise seen from the
    // kept side.
    glm::dvec3 u, v;
    planeBasis(plane, u, v);
    const glm::dvec3 m = centroid(points);
    std::vector<std::pair<double, glm::dvec3>> byAngle;
    byAngle.reserve(points.size());
    for (const glm::dvec3& p : points) byAngle.push_back({std::atan2(glm::dot(p - m, v), glm::dot(p - m, u)), p});
    std::sort(byAngle.begin(), byAngle.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (std::size_t i = 0; i < points.size(); ++i) points[i] = byAngle[i].second;
    return points;
}

std::vector<glm::dvec3> clipPolygon(const std::vector<glm::dvec3>& polygon, const Plane& plane) {
    std::vector<glm::dvec3> out;
    const std::size_t n = polygon.size();
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec3& a = polygon[i];
        const glm::dvec3& b = polygon[(i + 1) % n];
        const double da = plane.signedDistance(a), db = plane.signedDistance(b);
        if (da >= 0.0) out.push_back(a);
        if ((da >= 0.0) != (db >= 0.0)) out.push_back(a + (b - a) * (da / (da - db)));
    }
    if (out.size() < 3) out.clear();
    return out;
}

std::vector<HandleLines> sectionHandleLines(const SectionState& state, const Box3& bounds) {
    HandleLines normal{{}, kHandleColor}, active{{}, kActiveHandleColor};
    if (state.box && !state.box->empty()) {
        const Box3& box = *state.box;
        const auto c = corners(box);
        for (const auto& [a, b] : kEdges) addSegment(normal.segments, c[std::size_t(a)], c[std::size_t(b)]);
        const glm::dvec3 size = box.size();
        const glm::dvec3 mid = box.center();
        for (int face = 0; face < 6; ++face) {
            const int axis = face / 2;
            const double sign = face % 2 == 0 ? 1.0 : -1.0;  // 2a: the max face of axis a, 2a + 1 the min face
            const int i = (axis + 1) % 3, j = (axis + 2) % 3;
            glm::dvec3 centre = mid, out(0.0), ei(0.0), ej(0.0);
            centre[axis] = sign > 0.0 ? box.max[axis] : box.min[axis];
            out[axis] = sign;
            // Mark: a square a tenth of the box's largest side, but at most 40 % of the face, so marks of
            // a thin box stay inside their faces; the tick points outwards, the way a drag grows the box.
            const double half = std::min(0.05 * largestSide(box), 0.2 * std::min(size[i], size[j]));
            ei[i] = half;
            ej[j] = half;
            HandleLines& batch = face == state.activeHandle ? active : normal;
            const std::vector<glm::dvec3> square{centre - ei - ej, centre + ei - ej, centre + ei + ej, centre - ei + ej};
            addOutline(batch.segments, square);
            addSegment(batch.segments, centre, centre + out * (2.0 * half));
            if (face == state.activeHandle) {  // the face's own outline in the highlight colour
                glm::dvec3 fi(0.0), fj(0.0);
                fi[i] = 0.5 * size[i];
                fj[j] = 0.5 * size[j];
                addOutline(batch.segments, {centre - fi - fj, centre + fi - fj, centre + fi + fj, centre - fi + fj});
            }
        }
    } else if (!bounds.empty()) {
        const double arrow = 0.12 * largestSide(bounds);
        for (std::size_t p = 0; p < state.planes.size(); ++p) {
            const std::vector<glm::dvec3> whole = planeBoxPolygon(state.planes[p], bounds);
            if (whole.empty()) continue;
            std::vector<glm::dvec3> shown = whole;
            for (std::size_t q = 0; q < state.planes.size() && !shown.empty(); ++q)
                if (q != p) shown = clipPolygon(shown, state.planes[q]);
            // A plane the others cut away entirely is still drawn (whole), so it can be found and moved back.
            if (shown.empty()) shown = whole;
            HandleLines& batch = int(p) == state.activeHandle ? active : normal;
            addOutline(batch.segments, shown);
            addArrow(batch.segments, centroid(shown), state.planes[p].normal, arrow);
        }
    }
    std::vector<HandleLines> out;
    if (!normal.segments.empty()) out.push_back(std::move(normal));
    if (!active.segments.empty()) out.push_back(std::move(active));
    return out;
}

} // namespace citylod
