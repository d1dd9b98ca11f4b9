// Ground plan cell decomposition (Kada, seed 003 §4.4): a solid twice the size of the building's bounding
// box is subdivided by the vertical facade planes into convex cells; a cell is a building cell when its
// overlap with the ground plan, area(cell ∩ ground plan) / area(cell), reaches 50 %. The planes have no
// horizontal component, so the subdivision is 2D. The overlap is exact: the ground plan is the union of
// the projected non-vertical triangles and the intersection is computed with Clipper (integer mm).

#include "generalize/RoofPrimitives.h"

#include <clipper.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace citylod {
namespace {

using generalize::Line2;

constexpr double kScale = 1000.0;  // Clipper: integer millimetres

ClipperLib::IntPoint toInt(glm::dvec2 p, glm::dvec2 origin) {
    return {ClipperLib::cInt(std::llround((p.x - origin.x) * kScale)), ClipperLib::cInt(std::llround((p.y - origin.y) * kScale))};
}

} // namespace

std::vector<GroundCell> decomposeGroundPlan(const NodeMesh& building, std::span<const FacadePlane> planes,
                                            const RoofPrimitiveOptions& options) {
    std::vector<GroundCell> cells;
    // Ground plan: union of the projected non-vertical triangles, each made counter-clockwise.
    glm::dvec2 lo(1e300), hi(-1e300);
    std::vector<std::array<glm::dvec2, 3>> projected;
    for (std::size_t t = 0; t + 2 < building.indices.size(); t += 3) {
        std::array<glm::dvec2, 3> p;
        for (int c = 0; c < 3; ++c) p[std::size_t(c)] = glm::dvec2(building.positions[building.indices[t + std::size_t(c)]]);
        const double twice = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y);
        if (std::abs(twice) < 1e-8) continue;  // vertical (a wall): no ground plan area
        if (twice < 0.0) std::swap(p[1], p[2]);
        for (const glm::dvec2& q : p) {
            lo = glm::min(lo, q);
            hi = glm::max(hi, q);
        }
        projected.push_back(p);
    }
    if (projected.empty()) return cells;
    const glm::dvec2 origin = 0.5 * (lo + hi);
    ClipperLib::Paths triangles;
    triangles.reserve(projected.size());
    for (const auto& p : projected) triangles.push_back({toInt(p[0], origin), toInt(p[1], origin), toInt(p[2], origin)});
    ClipperLib::Paths plan;
    {
        ClipperLib::Clipper clipper;
        clipper.AddPaths(triangles, ClipperLib::ptSubject, true);
        clipper.Execute(ClipperLib::ctUnion, plan, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    }

    // The box twice the size of the footprint's box, cut by every plane.
    const glm::dvec2 half = glm::max(hi - lo, glm::dvec2(1e-3));  // twice the half extent
    const glm::dvec2 b0 = origin - half, b1 = origin + half;
    std::vector<std::vector<glm::dvec2>> pieces{{{b0.x, b0.y}, {b1.x, b0.y}, {b1.x, b1.y}, {b0.x, b1.y}}};
    for (const FacadePlane& plane : planes) {
        const Line2 line{plane.normal, plane.offset};
        const Line2 other{-plane.normal, -plane.offset};
        std::vector<std::vector<glm::dvec2>> next;
        next.reserve(pieces.size() * 2);
        for (const auto& piece : pieces) {
            for (const Line2& side : {line, other}) {
                std::vector<glm::dvec2> part = piece;
                std::vector<int> tags(part.size(), 0);
                generalize::clipConvex(part, tags, side, 0);
                if (!part.empty()) next.push_back(std::move(part));
            }
        }
        pieces = std::move(next);
    }

    cells.reserve(pieces.size());
    for (auto& piece : pieces) {
        GroundCell cell;
        const double area = generalize::signedArea(piece);
        ClipperLib::Path path;
        for (const glm::dvec2& p : piece) path.push_back(toInt(p, origin));
        ClipperLib::Clipper clipper;
        clipper.AddPath(path, ClipperLib::ptSubject, true);
        clipper.AddPaths(plan, ClipperLib::ptClip, true);
        ClipperLib::Paths inside;
        clipper.Execute(ClipperLib::ctIntersection, inside, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
        double insideArea = 0.0;
        for (const auto& q : inside) insideArea += ClipperLib::Area(q);  // holes are negative
        insideArea /= kScale * kScale;
        cell.overlap = area > 0.0 ? std::clamp(insideArea / area, 0.0, 1.0) : 0.0;
        cell.building = cell.overlap >= options.overlap;
        cell.polygon = std::move(piece);
        cells.push_back(std::move(cell));
    }
    return cells;
}

} // namespace citylod
