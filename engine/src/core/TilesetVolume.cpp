// Bounding-volume math for tiles: world spheres and boxes (what selection and culling use), WGS84 ECEF.
#include "citylod/core/Tileset.h"

#include <algorithm>
#include <cmath>

namespace citylod {

glm::dvec3 geodeticToEcef(double longitude, double latitude, double height) {
    constexpr double a = 6378137.0;                  // WGS84 semi-major axis
    constexpr double f = 1.0 / 298.257223563;         // flattening
    constexpr double e2 = f * (2.0 - f);              // first eccentricity squared
    const double sinLat = std::sin(latitude), cosLat = std::cos(latitude);
    const double n = a / std::sqrt(1.0 - e2 * sinLat * sinLat);  // prime vertical radius of curvature
    return {(n + height) * cosLat * std::cos(longitude), (n + height) * cosLat * std::sin(longitude),
            (n * (1.0 - e2) + height) * sinLat};
}

namespace {

// An upper bound on how much the linear part of m stretches any vector: exact (the largest column length)
// for rotation times per-axis scale, the Frobenius norm (always >= the spectral norm) otherwise.
double maxScale(const glm::dmat3& m) {
    const double c0 = glm::length(m[0]), c1 = glm::length(m[1]), c2 = glm::length(m[2]);
    const double cmax = std::max({c0, c1, c2});
    const double tol = 1e-9 * cmax * cmax;
    const bool orthogonal = std::abs(glm::dot(m[0], m[1])) <= tol && std::abs(glm::dot(m[0], m[2])) <= tol &&
                            std::abs(glm::dot(m[1], m[2])) <= tol;
    return orthogonal ? cmax : std::sqrt(c0 * c0 + c1 * c1 + c2 * c2);
}

Sphere transformSphere(const Sphere& s, const glm::dmat4& world) {
    return {glm::dvec3(world * glm::dvec4(s.center, 1.0)), s.radius * maxScale(glm::dmat3(world))};
}

// Bounds the surface patch point(a, b, height), a and b in [0, 1], between two heights by a 9x9 grid of
// samples on both height surfaces. Between samples the surface bulges outwards by less than the sample
// spacing, so padding by the largest spacing keeps the sphere conservative.
template <class PointFn> Sphere sampledSphere(double minHeight, double maxHeight, PointFn point) {
    constexpr int n = 9;
    std::vector<glm::dvec3> pts;
    pts.reserve(2 * n * n);
    for (double h : {minHeight, maxHeight})
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) pts.push_back(point(i / double(n - 1), j / double(n - 1), h));
    Box3 box;
    for (const auto& p : pts) box.extend(p);
    const glm::dvec3 c = box.center();
    double r = 0.0, spacing = 0.0;
    for (std::size_t k = 0; k < pts.size(); ++k) {
        r = std::max(r, glm::length(pts[k] - c));
        if (k % n != n - 1) spacing = std::max(spacing, glm::length(pts[k + 1] - pts[k]));
        if ((k / n) % n != n - 1) spacing = std::max(spacing, glm::length(pts[k + n] - pts[k]));
    }
    return {c, r + spacing};
}

Sphere regionSphere(const GeoRegion& g) {
    double east = g.east;
    if (east < g.west) east += 2.0 * 3.14159265358979323846;  // crosses the antimeridian
    return sampledSphere(g.minimumHeight, g.maximumHeight, [&](double a, double b, double h) {
        return geodeticToEcef(g.west + (east - g.west) * a, g.south + (g.north - g.south) * b, h);
    });
}

Sphere s2Sphere(const S2Volume& v) {
    return sampledSphere(v.minimumHeight, v.maximumHeight, [&](double a, double b, double h) {
        const glm::dvec3 d = s2CellPoint(v.cellId, a, b);  // S2 points are geocentric directions
        return geodeticToEcef(std::atan2(d.y, d.x), std::atan2(d.z, std::hypot(d.x, d.y)), h);
    });
}

Sphere boxSphere(const OrientedBox& b) {
    const glm::dvec3 &x = b.halfAxes[0], &y = b.halfAxes[1], &z = b.halfAxes[2];
    // Corners are c ± x ± y ± z; the farthest is one of these four (exact for any parallelepiped).
    const double r = std::max({glm::length(x + y + z), glm::length(x + y - z), glm::length(x - y + z),
                               glm::length(-x + y + z)});
    return {b.center, r};
}

} // namespace

Sphere worldBoundingSphere(const TileNode& node, const glm::dmat4& worldFromTileset) {
    if (node.citylod) return transformSphere(node.citylod->sphere, node.worldTransform);
    switch (node.boundingVolume.kind) {
    case BoundingVolumeKind::Box: return boxSphere(*worldBoundingBox(node));  // exact after the transform
    case BoundingVolumeKind::Sphere: return transformSphere(node.boundingVolume.sphere, node.worldTransform);
    case BoundingVolumeKind::Region: return transformSphere(regionSphere(node.boundingVolume.region), worldFromTileset);
    case BoundingVolumeKind::S2: return transformSphere(s2Sphere(node.boundingVolume.s2), worldFromTileset);
    }
    return {};
}

std::optional<OrientedBox> worldBoundingBox(const TileNode& node) {
    if (node.boundingVolume.kind != BoundingVolumeKind::Box) return std::nullopt;
    const glm::dmat3 linear(node.worldTransform);
    OrientedBox b;
    b.center = glm::dvec3(node.worldTransform * glm::dvec4(node.boundingVolume.box.center, 1.0));
    b.halfAxes = linear * node.boundingVolume.box.halfAxes;
    return b;
}

} // namespace citylod
