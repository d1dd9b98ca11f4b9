// Clipper paths and closed prisms over footprint polygons (Prism.h).

#include "generalize/Prism.h"

#include "citylod/preprocess/Triangulate.h"

#include <cmath>

namespace citylod::generalize {

ClipperLib::Path toClipperPath(const std::vector<glm::dvec2>& ring) {
    ClipperLib::Path path;
    path.reserve(ring.size());
    for (const auto& p : ring)
        path.emplace_back(ClipperLib::cInt(std::llround(p.x * kClipperScale)), ClipperLib::cInt(std::llround(p.y * kClipperScale)));
    return path;
}

std::vector<glm::dvec2> fromClipperPath(const ClipperLib::Path& path) {
    std::vector<glm::dvec2> ring;
    ring.reserve(path.size());
    for (const auto& p : path) ring.emplace_back(double(p.X) / kClipperScale, double(p.Y) / kClipperScale);
    return ring;
}

void collectPolygons(const ClipperLib::PolyNode& node, std::vector<FootprintPolygon>& out) {
    for (const ClipperLib::PolyNode* child : node.Childs) {
        // Children of the root are outers; their children holes; the holes' children outers again.
        FootprintPolygon polygon;
        polygon.outer = fromClipperPath(child->Contour);
        for (const ClipperLib::PolyNode* hole : child->Childs) {
            polygon.holes.push_back(fromClipperPath(hole->Contour));
            collectPolygons(*hole, out);
        }
        out.push_back(std::move(polygon));
    }
}

bool extrudePolygon(const FootprintPolygon& polygon, double z0, double z1, NodeMesh& out) {
    Surface cap;
    cap.rings.emplace_back();
    for (const auto& p : polygon.outer) cap.rings.back().emplace_back(p.x, p.y, z1);
    for (const auto& hole : polygon.holes) {
        cap.rings.emplace_back();
        for (const auto& p : hole) cap.rings.back().emplace_back(p.x, p.y, z1);
    }
    if (!triangulateSurface(cap)) return false;  // a sliver Clipper kept: nothing to draw
    const auto add = [&](glm::dvec3 p, SemanticClass c, glm::vec3 n) {
        out.positions.push_back(p);
        out.normals.push_back(n);
        out.semantics.push_back(c);
        return std::uint32_t(out.positions.size() - 1);
    };
    std::vector<glm::dvec3> flat;
    for (const auto& r : cap.rings) flat.insert(flat.end(), r.begin(), r.end());
    const auto top = std::uint32_t(out.positions.size());
    for (const auto& p : flat) add(p, SemanticClass::Roof, {0, 0, 1});
    const auto bottom = std::uint32_t(out.positions.size());
    for (const auto& p : flat) add({p.x, p.y, z0}, SemanticClass::Ground, {0, 0, -1});
    for (const auto& t : cap.triangles) {
        out.indices.insert(out.indices.end(), {top + t[0], top + t[1], top + t[2]});
        out.indices.insert(out.indices.end(), {bottom + t[0], bottom + t[2], bottom + t[1]});
    }
    for (const auto& ring : cap.rings)
        for (std::size_t i = 0; i < ring.size(); ++i) {
            const glm::dvec3 a = ring[i], b = ring[(i + 1) % ring.size()];
            const glm::dvec3 n = glm::dvec3(b.y - a.y, a.x - b.x, 0.0);
            const glm::vec3 normal = glm::length(n) > 0.0 ? glm::vec3(glm::normalize(n)) : glm::vec3(1, 0, 0);
            const auto v0 = add({a.x, a.y, z0}, SemanticClass::Wall, normal), v1 = add({b.x, b.y, z0}, SemanticClass::Wall, normal);
            const auto v2 = add({b.x, b.y, z1}, SemanticClass::Wall, normal), v3 = add({a.x, a.y, z1}, SemanticClass::Wall, normal);
            out.indices.insert(out.indices.end(), {v0, v1, v2, v0, v2, v3});
        }
    return true;
}

} // namespace citylod::generalize
