// Polygon-with-holes triangulation by CGAL's constrained Delaunay triangulation (CDT).
//
// Why a CDT and not ear clipping: city polygons come with holes (windows cut into walls, courtyards),
// collinear runs of vertices (walls split where a neighbour's wall ends) and small non-planarity. A CDT
// with every ring edge as a constraint handles all three without special cases, and the in/out marking by
// nesting level (the CGAL "polygon_triangulation" recipe) gives holes for free: a face is inside the
// polygon when an odd number of constraint edges separate it from the infinite face.

#include "citylod/preprocess/Triangulate.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <tbb/parallel_for.h>

#include <cmath>
#include <deque>
#include <exception>
#include <string>

namespace citylod {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
constexpr std::uint32_t kNoIndex = 0xffffffffu;

struct FaceInfo {
    int nestingLevel = -1;  // -1: not visited yet
    bool inDomain() const { return nestingLevel % 2 == 1; }
};

using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, Kernel>;
using FaceBaseInfo = CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel>;
using FaceBase = CGAL::Constrained_triangulation_face_base_2<Kernel, FaceBaseInfo>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
// The default intersection tag refuses (throws) when two constraints cross, because resolving a crossing
// would construct a vertex that is not in the input rings; a self-intersecting ring is invalid input.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds>;

// Breadth-first flood from `start`, giving every face reachable without crossing a constraint `level`;
// faces across a constraint edge are queued for level + 1.
void markDomain(Cdt& cdt, Cdt::Face_handle start, int level, std::deque<Cdt::Edge>& border) {
    std::deque<Cdt::Face_handle> queue{start};
    while (!queue.empty()) {
        Cdt::Face_handle face = queue.front();
        queue.pop_front();
        if (face->info().nestingLevel != -1) continue;
        face->info().nestingLevel = level;
        for (int i = 0; i < 3; ++i) {
            Cdt::Edge edge(face, i);
            Cdt::Face_handle neighbour = face->neighbor(i);
            if (neighbour->info().nestingLevel != -1) continue;
            if (cdt.is_constrained(edge))
                border.push_back(edge);
            else
                queue.push_back(neighbour);
        }
    }
}

void markDomains(Cdt& cdt) {
    std::deque<Cdt::Edge> border;
    markDomain(cdt, cdt.infinite_face(), 0, border);
    while (!border.empty()) {
        Cdt::Edge edge = border.front();
        border.pop_front();
        Cdt::Face_handle across = edge.first->neighbor(edge.second);
        if (across->info().nestingLevel == -1)
            markDomain(cdt, across, edge.first->info().nestingLevel + 1, border);
    }
}

// Newell's normal of a ring: its length is twice the ring's area, its direction the one from which the
// ring runs counter-clockwise. Robust to collinear and slightly non-planar vertices.
glm::dvec3 newellNormal(const std::vector<glm::dvec3>& ring, const glm::dvec3& reference) {
    glm::dvec3 n(0.0);
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const glm::dvec3 a = ring[i] - reference;
        const glm::dvec3 b = ring[(i + 1) % ring.size()] - reference;
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    return n;
}

Error invalid(std::string reason) { return makeError(ErrorCode::InvalidInput, std::move(reason)); }

} // namespace

Result<void> triangulateSurface(Surface& surface) {
    surface.triangles.clear();
    if (surface.rings.empty()) return invalid("polygon has no rings");
    std::size_t total = 0;
    for (std::size_t r = 0; r < surface.rings.size(); ++r) {
        const auto& ring = surface.rings[r];
        if (ring.size() < 3)
            return invalid("ring " + std::to_string(r) + " has " + std::to_string(ring.size()) +
                           " vertices (at least 3 needed)");
        for (const auto& p : ring)
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                return invalid("ring " + std::to_string(r) + " has a non-finite coordinate");
        total += ring.size();
    }
    if (total >= kNoIndex) return invalid("polygon has too many vertices");

    // Plane of the outer ring. Work relative to its first vertex so large coordinates keep precision.
    const auto& outer = surface.rings[0];
    const glm::dvec3 reference = outer[0];
    const glm::dvec3 normal = newellNormal(outer, reference);
    double extent = 0.0;
    for (const auto& p : outer) extent = std::max(extent, glm::length(p - reference));
    const double normalLength = glm::length(normal);
    // |normal| = 2 * area; an area below 1e-12 of the ring's squared extent is zero up to rounding.
    if (!(extent > 0.0) || !(normalLength > 1e-12 * extent * extent))
        return invalid("outer ring has zero area (collinear or repeated vertices)");
    const glm::dvec3 w = normal / normalLength;
    // (u, v, w) is right-handed, so a ring counter-clockwise seen from +w is counter-clockwise in (u, v),
    // and the CDT's counter-clockwise faces keep the outer ring's orientation.
    const glm::dvec3 helper = std::abs(w.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 u = glm::normalize(glm::cross(helper, w));
    const glm::dvec3 v = glm::cross(w, u);

    Cdt cdt;
    try {
        std::uint32_t index = 0;
        for (const auto& ring : surface.rings) {
            std::vector<Cdt::Vertex_handle> handles;
            handles.reserve(ring.size());
            for (const auto& p : ring) {
                const glm::dvec3 d = p - reference;
                const std::size_t before = cdt.number_of_vertices();
                Cdt::Vertex_handle h = cdt.insert(Kernel::Point_2(glm::dot(d, u), glm::dot(d, v)));
                // A point already present (a repeated vertex, or a hole touching the outer ring) keeps
                // the index it was first inserted with.
                if (cdt.number_of_vertices() != before) h->info() = index;
                handles.push_back(h);
                ++index;
            }
            for (std::size_t i = 0; i < handles.size(); ++i) {
                const auto& a = handles[i];
                const auto& b = handles[(i + 1) % handles.size()];
                if (a != b) cdt.insert_constraint(a, b);
            }
        }
    } catch (const std::exception&) {
        // CGAL throws when constraints cross (a self-intersecting ring, or a hole crossing the outer ring).
        return invalid("rings intersect themselves or each other");
    }

    markDomains(cdt);
    for (auto face = cdt.finite_faces_begin(); face != cdt.finite_faces_end(); ++face) {
        if (!face->info().inDomain()) continue;
        surface.triangles.push_back(
            {face->vertex(0)->info(), face->vertex(1)->info(), face->vertex(2)->info()});
    }
    if (surface.triangles.empty()) return invalid("polygon covers no area after removing holes");
    return {};
}

std::size_t triangulateModel(CityModel& model) {
    std::vector<std::vector<std::string>> warnings(model.buildings.size());
    tbb::parallel_for(std::size_t(0), model.buildings.size(), [&](std::size_t b) {
        Building& building = model.buildings[b];
        std::vector<Surface> kept;
        kept.reserve(building.surfaces.size());
        for (std::size_t s = 0; s < building.surfaces.size(); ++s) {
            Surface& surface = building.surfaces[s];
            auto done = triangulateSurface(surface);
            if (done)
                kept.push_back(std::move(surface));
            else
                warnings[b].push_back("building " + building.id + " surface " + std::to_string(s) +
                                      ": " + done.error().message + "; surface dropped");
        }
        building.surfaces = std::move(kept);
    });
    std::size_t dropped = 0;
    for (auto& list : warnings) {
        dropped += list.size();
        for (auto& w : list) model.warnings.push_back(std::move(w));
    }
    return dropped;
}

} // namespace citylod
