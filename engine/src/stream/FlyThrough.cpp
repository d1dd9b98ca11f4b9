// The default fly-through over a tileset (contract in citylod/engine/TilesetView.h).
#include "citylod/engine/TilesetView.h"

#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cmath>

namespace citylod {

namespace {
// Leaves with content carry the buildings; their world boxes are what the camera must stay above.
template <class F> void forEachLeafBox(const LodTree& lod, F&& f) {
    for (const LodNode& n : lod.nodes)
        if (n.childCount == 0 && n.hasContent) f(nodeWorldBox(n));
}

double distanceToFootprint(const Box3& b, const glm::dvec2& p) {
    const double dx = std::max({b.min.x - p.x, 0.0, p.x - b.max.x});
    const double dy = std::max({b.min.y - p.y, 0.0, p.y - b.max.y});
    return std::sqrt(dx * dx + dy * dy);
}
} // namespace

double heightAbove(const LodTree& lod, const glm::dvec2& xy, double radius) {
    double ground = std::numeric_limits<double>::infinity();
    double top = -std::numeric_limits<double>::infinity();
    forEachLeafBox(lod, [&](const Box3& b) {
        ground = std::min(ground, b.min.z);
        if (distanceToFootprint(b, xy) <= radius) top = std::max(top, b.max.z);
    });
    if (!std::isfinite(ground)) ground = nodeWorldBox(lod.nodes[lod.root]).min.z;
    return std::isfinite(top) ? top : ground;
}

Result<CameraPath> makeDefaultFlyThrough(const LodTree& lod, const FlyThroughOptions& o) {
    if (lod.nodes.empty()) return makeError(ErrorCode::InvalidInput, "fly-through: the tileset has no tiles");
    if (!(o.streetSpeed > 0.0) || !(o.keyframeSpacing > 0.0) || !(o.orbitSeconds > 0.0) || !(o.clearance >= 0.0))
        return makeError(ErrorCode::InvalidInput, "fly-through: speed, spacing and orbit time must be positive");
    Box3 area;
    forEachLeafBox(lod, [&](const Box3& b) { area.extend(b); });
    if (area.empty()) area = nodeWorldBox(lod.nodes[lod.root]);
    const glm::dvec3 size = area.size();
    const glm::dvec3 centre = area.center();
    const bool alongX = size.x >= size.y;
    const double longSide = std::max({size.x, size.y, 1.0});
    const glm::dvec2 dir = alongX ? glm::dvec2(1, 0) : glm::dvec2(0, 1);
    const glm::dvec2 mid(centre.x, centre.y);
    const glm::dvec2 a = mid - dir * (0.4 * longSide), b = mid + dir * (0.4 * longSide);
    const double lookahead = std::max(10.0, 0.03 * longSide);

    std::vector<CameraKeyframe> keys;
    // Street-level pass: low over the roofs along the long axis, looking ahead and slightly down.
    const double streetSeconds = glm::length(b - a) / o.streetSpeed;
    const int streetKeys = std::max(4, static_cast<int>(std::ceil(streetSeconds / o.keyframeSpacing)) + 1);
    std::vector<double> heights(static_cast<std::size_t>(streetKeys));
    for (int i = 0; i < streetKeys; ++i) {
        const glm::dvec2 p = a + (b - a) * (double(i) / (streetKeys - 1));
        heights[std::size_t(i)] = heightAbove(lod, p, lookahead) + o.clearance;
    }
    // A keyframe's height also covers its neighbours' so the spline never dips into a roof between them.
    std::vector<double> safe = heights;
    for (std::size_t i = 0; i < heights.size(); ++i) {
        if (i > 0) safe[i] = std::max(safe[i], heights[i - 1]);
        if (i + 1 < heights.size()) safe[i] = std::max(safe[i], heights[i + 1]);
    }
    const double ahead = std::max(20.0, 3.0 * lookahead);
    for (int i = 0; i < streetKeys; ++i) {
        const glm::dvec2 p = a + (b - a) * (double(i) / (streetKeys - 1));
        CameraKeyframe k;
        k.time = streetSeconds * i / (streetKeys - 1);
        k.eye = {p.x, p.y, safe[std::size_t(i)]};
        k.target = {p.x + dir.x * ahead, p.y + dir.y * ahead, safe[std::size_t(i)] - 0.25 * ahead};
        k.fovyDegrees = o.fovyDegrees;
        keys.push_back(k);
    }
    // Bird's-eye pass: rise above the end of the street pass, then orbit the centre high above every roof.
    const double maxTop = area.max.z;
    const double orbitHeight = maxTop + 0.5 * longSide;
    const double orbitRadius = 0.6 * longSide;
    const glm::dvec3 look(centre.x, centre.y, area.min.z + 0.2 * size.z);
    double t = keys.back().time;
    const double riseSeconds = std::max(2.0, (orbitHeight - keys.back().eye.z) / (2.0 * o.streetSpeed));
    CameraKeyframe rise = keys.back();
    t += riseSeconds;
    rise.time = t;
    rise.eye.z = orbitHeight;
    rise.target = look;
    keys.push_back(rise);
    const double startAngle = std::atan2(rise.eye.y - centre.y, rise.eye.x - centre.x);
    const int orbitKeys = std::max(4, static_cast<int>(std::ceil(o.orbitSeconds / o.keyframeSpacing)));
    for (int i = 1; i <= orbitKeys; ++i) {
        const double angle = startAngle + 1.5 * glm::pi<double>() * i / orbitKeys;
        CameraKeyframe k;
        k.time = t + o.orbitSeconds * i / orbitKeys;
        k.eye = {centre.x + orbitRadius * std::cos(angle), centre.y + orbitRadius * std::sin(angle), orbitHeight};
        k.target = look;
        k.fovyDegrees = o.fovyDegrees;
        keys.push_back(k);
    }
    return CameraPath::fromKeyframes(std::move(keys));
}

} // namespace citylod
