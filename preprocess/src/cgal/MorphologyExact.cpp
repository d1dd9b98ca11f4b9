// Exact morphology by the cube E(t) (seed 000 §4.1), the reference for the fast voxel backend: CGAL Nef
// polyhedra over an exact kernel, as the paper uses CGAL's Minkowski sums and Booleans.
//
// Instead of minkowski_sum_3 (which decomposes the whole solid into convex pieces) the boundary is
// dilated, which gives the same sets with less work for a convex, symmetric E:
//   A ⊕ E = A ∪ (∂A ⊕ E)     (a point p + e outside A: the segment from p crosses ∂A at q, and
//                              p + e = q + (1-λ)e with (1-λ)e ∈ E because E is convex and holds 0)
//   A ⊖ E = A \ (∂A ⊕ E)     (p + E ⊆ A iff the connected p + E misses ∂A, up to a boundary of measure 0;
//                              E = -E, so p + E meets ∂A iff p ∈ ∂A ⊕ E)
// and ∂A ⊕ E is the union over triangles T of T ⊕ E = conv(T's corners + E's corners), 24 points each.
// Unions are balanced (pairwise) and the result regularized. Slow by design: it is the reference.

#include "citylod/preprocess/Generalize.h"

#include "generalize/Attributes.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Nef_polyhedron_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/convert_nef_polyhedron_to_polygon_mesh.h>
#include <CGAL/convex_hull_3.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>

#include <array>
#include <exception>
#include <map>

namespace citylod {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = K::Point_3;
using Nef = CGAL::Nef_polyhedron_3<K>;
using Mesh = CGAL::Surface_mesh<Point>;

struct Soup {
    std::vector<Point> points;
    std::vector<std::vector<std::size_t>> triangles;
};

Nef boundaryDilation(const Soup& soup, const K::FT& r) {
    std::vector<Nef> pieces;
    pieces.reserve(soup.triangles.size());
    for (const auto& tri : soup.triangles) {
        std::vector<Point> cloud;
        cloud.reserve(24);
        for (std::size_t c : tri) {
            const Point& p = soup.points[c];
            for (int corner = 0; corner < 8; ++corner)
                cloud.emplace_back(p.x() + ((corner & 1) ? r : -r), p.y() + ((corner & 2) ? r : -r), p.z() + ((corner & 4) ? r : -r));
        }
        Mesh hull;
        CGAL::convex_hull_3(cloud.begin(), cloud.end(), hull);
        pieces.emplace_back(hull);
    }
    if (pieces.empty()) return Nef(Nef::EMPTY);
    while (pieces.size() > 1) {
        std::vector<Nef> next;
        next.reserve(pieces.size() / 2 + 1);
        for (std::size_t i = 0; i + 1 < pieces.size(); i += 2) next.push_back(pieces[i] + pieces[i + 1]);
        if (pieces.size() % 2) next.push_back(std::move(pieces.back()));
        pieces = std::move(next);
    }
    return pieces.front();
}

Soup toSoup(const Nef& nef) {
    Soup soup;
    if (nef.is_empty()) return soup;
    CGAL::convert_nef_polyhedron_to_polygon_soup(nef, soup.points, soup.triangles, true);
    return soup;
}

Nef toNef(const Soup& soup) {
    Mesh mesh;
    CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(soup.points, soup.triangles, mesh);
    return Nef(mesh);
}

} // namespace

Result<NodeMesh> exactMorphology(const NodeMesh& mesh, MorphologyOp op, double t) {
    if (!(t > 0.0)) return makeError(ErrorCode::InvalidInput, "exact morphology: t must be positive");
    if (mesh.empty()) return NodeMesh{};
    const MeshCheck check = checkMesh(mesh);
    if (!check.closedAndOriented())
        return makeError(ErrorCode::InvalidInput,
                         "exact morphology: the mesh is not a closed, consistently oriented 2-manifold (" +
                             std::to_string(check.boundaryEdges) + " boundary, " + std::to_string(check.nonManifoldEdges) +
                             " non-manifold, " + std::to_string(check.inconsistentEdges) + " inconsistent edges)");
    // Coordinates relative to the first vertex: exact either way, but small numbers keep the rationals short.
    const glm::dvec3 ref = mesh.positions[0];
    Soup soup;
    std::map<std::array<double, 3>, std::size_t> weld;
    for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        std::vector<std::size_t> tri;
        for (int c = 0; c < 3; ++c) {
            const glm::dvec3 p = mesh.positions[mesh.indices[i + std::size_t(c)]] - ref;
            auto [it, added] = weld.emplace(std::array<double, 3>{p.x, p.y, p.z}, soup.points.size());
            if (added) soup.points.emplace_back(p.x, p.y, p.z);
            tri.push_back(it->second);
        }
        soup.triangles.push_back(std::move(tri));
    }
    const K::FT r = K::FT(t) / 2;
    Nef result;
    try {
        const Nef solid = toNef(soup);
        const auto dilation = [&](const Nef& a, const Soup& boundary) { return (a + boundaryDilation(boundary, r)).regularization(); };
        const auto erosion = [&](const Nef& a, const Soup& boundary) { return (a - boundaryDilation(boundary, r)).regularization(); };
        switch (op) {
        case MorphologyOp::Dilate: result = dilation(solid, soup); break;
        case MorphologyOp::Erode: result = erosion(solid, soup); break;
        case MorphologyOp::Close: {
            const Nef d = dilation(solid, soup);
            result = erosion(d, toSoup(d));
            break;
        }
        case MorphologyOp::Open: {
            const Nef e = erosion(solid, soup);
            result = e.is_empty() ? e : dilation(e, toSoup(e));
            break;
        }
        }
    } catch (const std::exception& e) {
        return makeError(ErrorCode::Internal, std::string("exact morphology: CGAL failed: ") + e.what());
    }
    const Soup out = toSoup(result);
    NodeMesh m;
    for (const auto& tri : out.triangles) {
        if (tri.size() != 3) continue;
        glm::dvec3 p[3];
        for (int c = 0; c < 3; ++c) {
            const Point& q = out.points[tri[std::size_t(c)]];
            p[c] = glm::dvec3(CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z())) + ref;
        }
        const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
        const double len = glm::length(n);
        const glm::vec3 normal = len > 0.0 ? glm::vec3(n / len) : glm::vec3(0, 0, 1);
        for (int c = 0; c < 3; ++c) {
            m.indices.push_back(std::uint32_t(m.positions.size()));
            m.positions.push_back(p[c]);
            m.normals.push_back(normal);
        }
    }
    generalize::transferAttributes(mesh, m);
    return m;
}

} // namespace citylod
