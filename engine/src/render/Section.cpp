// Section state: plane parsing, section-box planes, culling tests and the cap class rule (GL-free).
// Seed 004 (semantics-constrained profiling, §3.4-3.5): the cut of a volumetric feature keeps the
// feature's semantics; here the class is read from the nearest surface behind the cut (see Section.h).
#include "citylod/engine/Section.h"

#include "citylod/core/Scene.h"

#include <array>
#include <charconv>
#include <cmath>
#include <string>
#include <unordered_map>

namespace citylod {

namespace {

Result<std::vector<double>> parseNumbers(std::string_view text, std::size_t count, std::string_view what) {
    const std::string original(text);
    std::vector<double> out;
    std::size_t pos = 0;
    while (pos <= text.size()) {
        const std::size_t comma = text.find(',', pos);
        const std::string_view item = text.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos);
        double v = 0.0;
        const char* first = item.data();
        const char* last = item.data() + item.size();
        while (first < last && *first == ' ') ++first;
        if (first < last && *first == '+') ++first;
        const auto r = std::from_chars(first, last, v);
        if (r.ec != std::errc() || r.ptr != last || !std::isfinite(v))
            return makeError(ErrorCode::InvalidInput, std::string(what) + " '" + original + "': '" + std::string(item) +
                                                          "' is not a finite number");
        out.push_back(v);
        if (comma == std::string_view::npos) break;
        pos = comma + 1;
    }
    if (out.size() != count)
        return makeError(ErrorCode::InvalidInput, std::string(what) + " '" + original + "': expected " +
                                                      std::to_string(count) + " comma-separated numbers, got " +
                                                      std::to_string(out.size()));
    return out;
}

std::string_view stripPrefix(std::string_view text, std::string_view prefix) {
    if (text.substr(0, prefix.size()) == prefix) text.remove_prefix(prefix.size());
    return text;
}

double extentAlong(const glm::dvec3& n, const OrientedBox& box) {
    return std::abs(glm::dot(n, box.halfAxes[0])) + std::abs(glm::dot(n, box.halfAxes[1])) +
           std::abs(glm::dot(n, box.halfAxes[2]));
}

PlaneSide sideOf(double centerDistance, double extent) {
    if (centerDistance >= extent) return PlaneSide::Kept;
    if (centerDistance < -extent) return PlaneSide::Cut;
    return PlaneSide::Crossing;
}

} // namespace

Result<Plane> parseSectionPlane(std::string_view text) {
    auto v = parseNumbers(stripPrefix(text, "plane:"), 4, "section plane");
    if (!v) return v.error();
    const glm::dvec3 n((*v)[0], (*v)[1], (*v)[2]);
    const double len = glm::length(n);
    if (!(len > 1e-12))
        return makeError(ErrorCode::InvalidInput, "section plane '" + std::string(text) + "': the normal is zero");
    return Plane{n / len, (*v)[3] / len};
}

Result<Box3> parseSectionBox(std::string_view text) {
    auto v = parseNumbers(stripPrefix(text, "box:"), 6, "section box");
    if (!v) return v.error();
    Box3 b;
    b.min = glm::dvec3((*v)[0], (*v)[1], (*v)[2]);
    b.max = glm::dvec3((*v)[3], (*v)[4], (*v)[5]);
    for (int a = 0; a < 3; ++a)
        if (!(b.min[a] < b.max[a]))
            return makeError(ErrorCode::InvalidInput, "section box '" + std::string(text) + "': min " + "xyz"[a] +
                                                          " is not below max");
    return b;
}

std::vector<Plane> sectionBoxPlanes(const Box3& box) {
    // Keep x <= max.x: n = -x, d = max.x  (-x + max.x >= 0), and so on: every normal points into the box.
    return {Plane{{-1, 0, 0}, box.max.x}, Plane{{1, 0, 0}, -box.min.x}, Plane{{0, -1, 0}, box.max.y},
            Plane{{0, 1, 0}, -box.min.y}, Plane{{0, 0, -1}, box.max.z}, Plane{{0, 0, 1}, -box.min.z}};
}

Result<void> addSectionPlane(SectionState& state, const Plane& plane) {
    if (state.planes.size() >= std::size_t(kMaxSectionPlanes))
        return makeError(ErrorCode::InvalidInput, "at most " + std::to_string(kMaxSectionPlanes) + " section planes");
    state.planes.push_back(plane);
    return {};
}

Result<glm::dvec3> parseSectionOrigin(std::string_view text, const Box3& bounds) {
    if (text == "world") return glm::dvec3(0.0);
    if (text == "center" || text == "centre") {
        if (bounds.empty())
            return makeError(ErrorCode::InvalidInput, "section origin 'center': the model has no bounds (nothing to draw)");
        const glm::dvec3 c = bounds.center();
        return glm::dvec3(c.x, c.y, bounds.min.z);
    }
    auto v = parseNumbers(text, 3, "section origin (world, center or x,y,z)");
    if (!v) return v.error();
    return glm::dvec3((*v)[0], (*v)[1], (*v)[2]);
}

Plane planeFromOrigin(const Plane& relative, const glm::dvec3& origin) {
    return Plane{relative.normal, relative.d - glm::dot(relative.normal, origin)};
}

PlaneSide classify(const Plane& plane, const Sphere& sphere) {
    return sideOf(plane.signedDistance(sphere.center), sphere.radius);
}

PlaneSide classify(const Plane& plane, const OrientedBox& box) {
    return sideOf(plane.signedDistance(box.center), extentAlong(plane.normal, box));
}

PlaneSide classify(const Plane& plane, const Box3& box) {
    if (box.empty()) return PlaneSide::Kept;
    const glm::dvec3 half = 0.5 * (box.max - box.min);
    const double extent = std::abs(plane.normal.x) * half.x + std::abs(plane.normal.y) * half.y +
                          std::abs(plane.normal.z) * half.z;
    return sideOf(plane.signedDistance(box.center()), extent);
}

bool entirelyCut(const std::vector<Plane>& planes, const Sphere& sphere) {
    for (const Plane& p : planes)
        if (classify(p, sphere) == PlaneSide::Cut) return true;
    return false;
}

bool entirelyCut(const std::vector<Plane>& planes, const OrientedBox& box) {
    for (const Plane& p : planes)
        if (classify(p, box) == PlaneSide::Cut) return true;
    return false;
}

void planeBasis(const Plane& plane, glm::dvec3& u, glm::dvec3& v) {
    const glm::dvec3 n = plane.normal;
    // u = z × n is horizontal; for a horizontal plane (n ≈ ±z) take x instead.
    glm::dvec3 a = glm::cross(glm::dvec3(0, 0, 1), n);
    if (glm::length(a) < 1e-6) a = glm::cross(n, glm::dvec3(0, 1, 0));
    u = glm::normalize(a);
    v = glm::normalize(glm::cross(n, u));
}

SemanticClass capClass(SemanticClass surface, bool backFace) {
    switch (surface) {
    case SemanticClass::InteriorWall:
    case SemanticClass::Floor:
    case SemanticClass::Ceiling:
    case SemanticClass::Door:
    case SemanticClass::Room:
        return backFace ? SemanticClass::Room : SemanticClass::Wall;
    case SemanticClass::Installation:
        return backFace ? SemanticClass::Installation : SemanticClass::Room;
    case SemanticClass::Terrain: return backFace ? SemanticClass::Terrain : SemanticClass::Wall;
    default: return SemanticClass::Wall;
    }
}

glm::vec3 capColor(SemanticClass c) {
    switch (c) {
    case SemanticClass::Wall: return {0.62f, 0.10f, 0.08f};          // brick red: the building body
    case SemanticClass::Room: return {0.95f, 0.72f, 0.10f};          // yellow: rooms
    case SemanticClass::Installation: return {0.10f, 0.45f, 0.85f};  // blue: furniture, installations
    case SemanticClass::Terrain: return {0.25f, 0.55f, 0.15f};
    case SemanticClass::Roof: return {0.35f, 0.20f, 0.55f};
    case SemanticClass::InteriorWall: return {0.55f, 0.55f, 0.55f};
    default: return {0.80f, 0.10f, 0.70f};                           // magenta: anything else
    }
}

namespace {
struct GridKey {
    std::int64_t x, y, z;
    bool operator==(const GridKey&) const = default;
};
struct GridHash {
    std::size_t operator()(const GridKey& k) const {
        std::uint64_t h = std::uint64_t(k.x) * 0x9E3779B97F4A7C15ull;
        h ^= std::uint64_t(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
        h ^= std::uint64_t(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
        return std::size_t(h);
    }
};
struct EdgeKey {
    std::uint32_t feature, a, b;
    bool operator==(const EdgeKey&) const = default;
};
struct EdgeHash {
    std::size_t operator()(const EdgeKey& k) const {
        return std::size_t((std::uint64_t(k.feature) * 0x9E3779B97F4A7C15ull) ^ (std::uint64_t(k.a) << 32 | k.b));
    }
};
} // namespace

CapabilityReport closedFeatureVertices(const Scene& scene) {
    constexpr double kGrid = 1e-4;  // metres: welds float round-off across primitive origins
    constexpr std::uint32_t kNoFeature = 0xFFFFFFFFu;
    std::unordered_map<GridKey, std::uint32_t, GridHash> weld;
    std::unordered_map<EdgeKey, std::uint32_t, EdgeHash> edges;
    std::vector<std::vector<std::uint32_t>> welded(scene.primitives.size());
    // Without feature ids each primitive is its own feature (numbered from the top so they never meet ids).
    const auto featureOf = [&](std::size_t pi, std::uint32_t v) {
        const MeshPrimitive& p = scene.primitives[pi];
        return p.featureIds.size() == p.positions.size() ? p.featureIds[v] : kNoFeature - std::uint32_t(pi);
    };
    for (std::size_t pi = 0; pi < scene.primitives.size(); ++pi) {
        const MeshPrimitive& p = scene.primitives[pi];
        auto& ids = welded[pi];
        ids.resize(p.positions.size());
        for (std::size_t v = 0; v < p.positions.size(); ++v) {
            const glm::dvec3 w = p.origin + glm::dvec3(p.positions[v]);
            const GridKey k{std::llround(w.x / kGrid), std::llround(w.y / kGrid), std::llround(w.z / kGrid)};
            ids[v] = weld.emplace(k, std::uint32_t(weld.size())).first->second;
        }
        for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
            for (int e = 0; e < 3; ++e) {
                const std::uint32_t i0 = p.indices[t + std::size_t(e)], i1 = p.indices[t + std::size_t((e + 1) % 3)];
                if (i0 >= ids.size() || i1 >= ids.size()) continue;
                std::uint32_t a = ids[i0], b = ids[i1];
                if (a == b) continue;  // degenerate edge: bounds nothing
                if (a > b) std::swap(a, b);
                ++edges[EdgeKey{featureOf(pi, i0), a, b}];
            }
        }
    }
    std::unordered_map<std::uint32_t, bool> open;  // feature -> has an odd edge
    for (const auto& [k, n] : edges) {
        bool& o = open[k.feature];
        o = o || (n % 2 != 0);
    }
    // Signed volume per feature, relative to the scene centre so large coordinates lose nothing.
    std::unordered_map<std::uint32_t, double> volume;
    const glm::dvec3 ref = scene.bounds.empty() ? glm::dvec3(0.0) : scene.bounds.center();
    for (std::size_t pi = 0; pi < scene.primitives.size(); ++pi) {
        const MeshPrimitive& p = scene.primitives[pi];
        const glm::dvec3 o = p.origin - ref;
        for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
            const std::uint32_t i0 = p.indices[t], i1 = p.indices[t + 1], i2 = p.indices[t + 2];
            if (i0 >= p.positions.size() || i1 >= p.positions.size() || i2 >= p.positions.size()) continue;
            const glm::dvec3 a = o + glm::dvec3(p.positions[i0]), b = o + glm::dvec3(p.positions[i1]),
                             c = o + glm::dvec3(p.positions[i2]);
            volume[featureOf(pi, i0)] += glm::dot(a, glm::cross(b, c)) / 6.0;
        }
    }
    CapabilityReport r;
    for (const auto& [f, o] : open) {
        (o ? r.openFeatures : r.closedFeatures) += 1;
        if (!o && volume[f] < 0.0) ++r.inwardFeatures;
    }
    r.capable.resize(scene.primitives.size());
    for (std::size_t pi = 0; pi < scene.primitives.size(); ++pi) {
        const MeshPrimitive& p = scene.primitives[pi];
        r.capable[pi].resize(p.positions.size(), 0);
        for (std::size_t v = 0; v < p.positions.size(); ++v) {
            const std::uint32_t f = featureOf(pi, std::uint32_t(v));
            const auto it = open.find(f);
            if (it == open.end() || it->second) continue;  // open (or without triangles)
            r.capable[pi][v] = volume[f] < 0.0 ? kCapInward : kCapOutward;
        }
    }
    return r;
}

} // namespace citylod
