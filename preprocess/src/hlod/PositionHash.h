#pragma once
// Welding positions: a hash of exact double positions (identical vertices: conflation, simplification)
// and a key of positions snapped to a grid (vertices within round-off: closing volumes, section profiles).

#include <glm/glm.hpp>

#include <cmath>
#include <cstdint>
#include <functional>

namespace citylod::hlod {

struct PositionHash {
    std::size_t operator()(const glm::dvec3& p) const {
        std::size_t h = std::hash<double>()(p.x);
        h = h * 1000003u ^ std::hash<double>()(p.y);
        return h * 1000003u ^ std::hash<double>()(p.z);
    }
};

// A position snapped to a grid of `step` metres (llround per axis); equal keys weld.
struct GridKey {
    std::int64_t x, y, z;
    bool operator==(const GridKey&) const = default;
    static GridKey of(const glm::dvec3& p, double step) {
        return {std::llround(p.x / step), std::llround(p.y / step), std::llround(p.z / step)};
    }
};
struct GridKeyHash {
    std::size_t operator()(const GridKey& k) const {
        std::uint64_t h = std::uint64_t(k.x) * 0x9E3779B97F4A7C15ull;
        h ^= std::uint64_t(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
        h ^= std::uint64_t(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
        return std::size_t(h);
    }
};

} // namespace citylod::hlod
