// Footprint = union of the building's triangles projected on the ground plane (seed 002 §3.1 step 1; the
// paper merges projected polygons with GEOS, we use Clipper's exact integer union).

#include "SurfaceVertices.h"
#include "citylod/preprocess/BuildingFacts.h"

#include <clipper.hpp>

#include <cmath>

namespace citylod {

namespace {
double ringSignedArea(const std::vector<glm::dvec2>& r) {
    double a = 0.0;
    for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) a += r[j].x * r[i].y - r[i].x * r[j].y;
    return 0.5 * a;
}
} // namespace

double polygonArea(const FootprintPolygon& p) {
    if (p.outer.size() < 3) return 0.0;
    double a = std::abs(ringSignedArea(p.outer));
    for (const auto& h : p.holes)
        if (h.size() >= 3) a -= std::abs(ringSignedArea(h));
    return std::max(a, 0.0);
}

std::vector<FootprintPolygon> computeFootprint(const Building& building, double resolution) {
    const double scale = 1.0 / resolution;
    ClipperLib::Paths triangles;
    for (const Surface& s : building.surfaces) {
        const auto v = analysis::flatVertices(s);
        for (const auto& t : s.triangles) {
            if (t[0] >= v.size() || t[1] >= v.size() || t[2] >= v.size()) continue;
            ClipperLib::Path path;
            for (int k = 0; k < 3; ++k) {
                const glm::dvec3& p = v[t[std::size_t(k)]];
                path.emplace_back(ClipperLib::cInt(std::llround(p.x * scale)), ClipperLib::cInt(std::llround(p.y * scale)));
            }
            // Vertical walls project to segments (zero area): they add nothing to the union.
            if (ClipperLib::Area(path) == 0.0) continue;
            if (!ClipperLib::Orientation(path)) ClipperLib::ReversePath(path);
            triangles.push_back(std::move(path));
        }
    }
    std::vector<FootprintPolygon> out;
    if (triangles.empty()) return out;
    ClipperLib::Clipper clipper;
    clipper.AddPaths(triangles, ClipperLib::ptSubject, true);
    ClipperLib::PolyTree tree;
    clipper.Execute(ClipperLib::ctUnion, tree, ClipperLib::pftNonZero, ClipperLib::pftNonZero);

    auto toRing = [&](const ClipperLib::Path& path) {
        ClipperLib::Path cleaned;
        ClipperLib::CleanPolygon(path, cleaned, 1.415);  // drops near-duplicate and collinear points (1 unit)
        std::vector<glm::dvec2> ring;
        ring.reserve(cleaned.size());
        for (const auto& ip : cleaned) ring.emplace_back(double(ip.X) * resolution, double(ip.Y) * resolution);
        return ring;
    };
    // Outer rings sit at even depth in the tree, their holes are their direct children.
    std::vector<const ClipperLib::PolyNode*> stack;
    for (const ClipperLib::PolyNode* child : tree.Childs) stack.push_back(child);
    while (!stack.empty()) {
        const ClipperLib::PolyNode* node = stack.back();
        stack.pop_back();
        if (node->IsHole()) continue;
        FootprintPolygon poly;
        poly.outer = toRing(node->Contour);
        if (poly.outer.size() < 3) continue;
        if (ringSignedArea(poly.outer) < 0) std::reverse(poly.outer.begin(), poly.outer.end());
        for (const ClipperLib::PolyNode* hole : node->Childs) {
            auto ring = toRing(hole->Contour);
            if (ring.size() >= 3) {
                if (ringSignedArea(ring) > 0) std::reverse(ring.begin(), ring.end());
                poly.holes.push_back(std::move(ring));
            }
            for (const ClipperLib::PolyNode* island : hole->Childs) stack.push_back(island);
        }
        out.push_back(std::move(poly));
    }
    return out;
}

} // namespace citylod
