// Convex-hull generalization (seed 001 §21.3.2): each building (feature id) is replaced by the convex hull
// of its vertices, a closed, outward-oriented mesh of at most 2V - 4 triangles that keeps the building's
// extent and height but none of its concavities. CGAL's quickhull with exact predicates.

#include "citylod/preprocess/Generalize.h"

#include "generalize/Attributes.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <map>

namespace citylod {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
} // namespace

Result<NodeMesh> convexHulls(const NodeMesh& mesh, const ConvexHullOptions& options) {
    // Group vertices used by triangles, by feature (or all in one group).
    std::map<std::uint32_t, std::vector<glm::dvec3>> groups;
    for (std::uint32_t v : mesh.indices) {
        const std::uint32_t f = options.perFeature && v < mesh.features.size() ? mesh.features[v] : 0u;
        groups[f].push_back(mesh.positions[v]);
    }
    NodeMesh out;
    for (const auto& [feature, points] : groups) {
        // Relative to the group's first point so the hull's inexact constructions stay precise far from 0.
        const glm::dvec3 ref = points.front();
        std::vector<K::Point_3> cloud;
        cloud.reserve(points.size());
        for (const auto& p : points) cloud.emplace_back(p.x - ref.x, p.y - ref.y, p.z - ref.z);
        Mesh hull;
        CGAL::convex_hull_3(cloud.begin(), cloud.end(), hull);
        if (hull.number_of_faces() < 4 || !CGAL::is_closed(hull))
            return makeError(ErrorCode::InvalidInput, "convex hull: feature " + std::to_string(feature) +
                                                          " is flat (fewer than 4 affinely independent points)");
        for (auto f : hull.faces()) {
            glm::dvec3 p[3];
            int c = 0;
            for (auto v : hull.vertices_around_face(hull.halfedge(f))) {
                if (c == 3) break;
                const auto& q = hull.point(v);
                p[c++] = glm::dvec3(q.x(), q.y(), q.z()) + ref;
            }
            if (c != 3) continue;
            const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
            const double len = glm::length(n);
            const glm::vec3 normal = len > 0.0 ? glm::vec3(n / len) : glm::vec3(0, 0, 1);
            for (int k = 0; k < 3; ++k) {
                out.indices.push_back(std::uint32_t(out.positions.size()));
                out.positions.push_back(p[k]);
                out.normals.push_back(normal);
            }
        }
    }
    generalize::transferAttributes(mesh, out);
    return out;
}

} // namespace citylod
