// WGS84 geodesy: geodetic <-> ECEF and east-north-up frames (formulas as in EPSG Guidance Note 7-2,
// section 4.1.1, and Bowring 1976 for the inverse's starting latitude).
#include "citylod/core/Geodesy.h"

#include "citylod/core/Tileset.h"

#include <cmath>

namespace citylod {

Geodetic ecefToGeodetic(const glm::dvec3& p) {
    constexpr double a = kWgs84SemiMajorAxis, f = kWgs84Flattening;
    constexpr double b = a * (1.0 - f), e2 = f * (2.0 - f), ep2 = e2 / (1.0 - e2);
    const double r = std::hypot(p.x, p.y);
    Geodetic g;
    g.longitude = std::atan2(p.y, p.x);
    if (r < 1e-9 && std::abs(p.z) < 1e-9) return {g.longitude, 0.0, -a};  // the centre: any latitude
    // Bowring's parametric start, then Newton steps on the latitude (h follows from it).
    const double beta = std::atan2(a * p.z, b * r);
    double lat = std::atan2(p.z + ep2 * b * std::pow(std::sin(beta), 3), r - e2 * a * std::pow(std::cos(beta), 3));
    for (int i = 0; i < 5; ++i) {
        const double s = std::sin(lat);
        const double n = a / std::sqrt(1.0 - e2 * s * s);
        const double h = std::abs(std::cos(lat)) > 1e-12 ? r / std::cos(lat) - n : std::abs(p.z) - b;
        const double next = std::atan2(p.z, r * (1.0 - e2 * n / (n + h)));
        if (std::abs(next - lat) < 1e-15) {
            lat = next;
            break;
        }
        lat = next;
    }
    const double s = std::sin(lat), c = std::cos(lat);
    const double n = a / std::sqrt(1.0 - e2 * s * s);
    g.latitude = lat;
    // Away from the poles h = r / cos(lat) - N; near them z / sin(lat) - N(1 - e2) is the stable form.
    g.height = std::abs(c) > std::abs(s) ? r / c - n : p.z / s - n * (1.0 - e2);
    return g;
}

glm::dmat4 eastNorthUpToEcef(const Geodetic& at) {
    const double sl = std::sin(at.longitude), cl = std::cos(at.longitude);
    const double sp = std::sin(at.latitude), cp = std::cos(at.latitude);
    const glm::dvec3 east(-sl, cl, 0.0);
    const glm::dvec3 north(-sp * cl, -sp * sl, cp);
    const glm::dvec3 up(cp * cl, cp * sl, sp);
    const glm::dvec3 origin = geodeticToEcef(at.longitude, at.latitude, at.height);
    return glm::dmat4(glm::dvec4(east, 0.0), glm::dvec4(north, 0.0), glm::dvec4(up, 0.0), glm::dvec4(origin, 1.0));
}

bool nearEllipsoidSurface(const glm::dvec3& ecef, double tolerance) {
    if (!std::isfinite(ecef.x) || !std::isfinite(ecef.y) || !std::isfinite(ecef.z)) return false;
    if (glm::length(ecef) < 0.5 * kWgs84SemiMajorAxis) return false;  // deep inside: not a surface point
    return std::abs(ecefToGeodetic(ecef).height) <= tolerance;
}

} // namespace citylod
