// Per-building facts (seed 002 §3.1): footprint, centroid, height, ground, volume, roof triangles and roof
// texture features. Buildings are independent, so the model is analysed in parallel.

#include "SurfaceVertices.h"
#include "citylod/preprocess/BuildingFacts.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace citylod {

namespace {
glm::dvec2 footprintCentroid(const std::vector<FootprintPolygon>& polys, double& areaOut) {
    // Area centroid of all rings (holes contribute negatively thanks to their clockwise orientation).
    double a = 0.0;
    glm::dvec2 c(0.0);
    auto addRing = [&](const std::vector<glm::dvec2>& r) {
        for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
            const double cross = r[j].x * r[i].y - r[i].x * r[j].y;
            a += cross;
            c += (r[j] + r[i]) * cross;
        }
    };
    for (const auto& p : polys) {
        addRing(p.outer);
        for (const auto& h : p.holes) addRing(h);
    }
    areaOut = 0.5 * a;
    if (std::abs(a) < 1e-12) return glm::dvec2(std::numeric_limits<double>::quiet_NaN());
    return c / (3.0 * a);
}
} // namespace

BuildingFacts analyzeBuilding(const CityModel& model, int index, const AnalysisOptions& o) {
    BuildingFacts f;
    f.building = index;
    const Building& b = model.buildings.at(std::size_t(index));
    f.footprint = computeFootprint(b, o.footprintResolution);

    double area = 0.0;
    f.centroid = footprintCentroid(f.footprint, area);
    f.footprintArea = std::max(area, 0.0);

    double minZ = std::numeric_limits<double>::infinity(), maxZ = -minZ, groundMin = minZ;
    Box3 box;
    double signedVolume = 0.0;
    const double cosLimit = std::cos(o.roofZenithDegrees * std::numbers::pi / 180.0);
    bool hasRoofSemantics = false;
    if (o.useRoofSemantics)
        for (const Surface& s : b.surfaces) hasRoofSemantics |= s.semantic == SemanticClass::Roof;
    for (const Surface& s : b.surfaces)
        for (const auto& ring : s.rings)
            for (const auto& p : ring) {
                minZ = std::min(minZ, p.z);
                maxZ = std::max(maxZ, p.z);
                if (s.semantic == SemanticClass::Ground) groundMin = std::min(groundMin, p.z);
                box.extend(p);
            }
    for (const Surface& s : b.surfaces) {
        const auto v = analysis::flatVertices(s);
        for (const auto& t : s.triangles) {
            if (t[0] >= v.size() || t[1] >= v.size() || t[2] >= v.size()) continue;
            const glm::dvec3 a = v[t[0]] - box.min, bb = v[t[1]] - box.min, c = v[t[2]] - box.min;
            ++f.triangleCount;
            // Divergence theorem; relative to the box corner to keep the products small.
            signedVolume += glm::dot(a, glm::cross(bb, c)) / 6.0;
            const glm::dvec3 n = glm::cross(bb - a, c - a);
            const double len = glm::length(n);
            const bool roof = hasRoofSemantics ? s.semantic == SemanticClass::Roof : (len > 0.0 && n.z / len >= cosLimit);
            if (roof) {
                ++f.roofTriangleCount;
                f.roofArea += 0.5 * len;
            }
        }
    }
    f.volume = std::abs(signedVolume);
    if (std::isfinite(minZ)) {
        f.groundZ = std::isfinite(groundMin) ? groundMin : minZ;
        f.topZ = maxZ;
        f.height = maxZ - f.groundZ;
    }
    if (!std::isfinite(f.centroid.x)) f.centroid = box.empty() ? glm::dvec2(0.0) : glm::dvec2(box.center());
    f.roof = computeRoofFeatures(model, b, o);
    return f;
}

std::vector<BuildingFacts> analyzeModel(const CityModel& model, const AnalysisOptions& o) {
    std::vector<BuildingFacts> facts(model.buildings.size());
    tbb::parallel_for(std::size_t(0), facts.size(), [&](std::size_t i) { facts[i] = analyzeBuilding(model, int(i), o); });
    return facts;
}

} // namespace citylod
