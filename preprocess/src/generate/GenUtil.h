#pragma once
// Internal helpers of the generator: a portable random stream and small 2D polygon operations.
// Random numbers never go through std::*_distribution (their output differs between standard libraries).

#include <glm/glm.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

namespace citylod::gen::detail {

constexpr double kPi = 3.14159265358979323846;

inline std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

// Derives an independent stream seed from a base seed and a key (building index, purpose tag, ...).
inline std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t key) {
    std::uint64_t x = seed ^ (key * 0xD1B54A32D192ED03ull + 0x8CB92BA72F3D8DD7ull);
    splitmix64(x);
    return splitmix64(x);
}

// xoshiro256** (Blackman & Vigna), seeded through splitmix64.
class Rng {
public:
    explicit Rng(std::uint64_t seed) {
        for (auto& v : s_) v = splitmix64(seed);
    }
    std::uint64_t next() {
        const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
        const std::uint64_t t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = rotl(s_[3], 45);
        return result;
    }
    double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
    double uniform(double a, double b) { return a + (b - a) * uniform(); }
    int range(int lo, int hiInclusive) { return lo + int(next() % std::uint64_t(hiInclusive - lo + 1)); }
    bool chance(double p) { return uniform() < p; }
    // Index drawn with the given (non-negative, not all zero) weights.
    template <class W> int weighted(const W& weights) {
        double total = 0.0;
        for (double w : weights) total += w;
        double r = uniform() * total;
        int i = 0;
        for (double w : weights) {
            if (r < w) return i;
            r -= w;
            ++i;
        }
        return i - 1;
    }

private:
    static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    std::uint64_t s_[4];
};

using Ring2 = std::vector<glm::dvec2>;

inline double cross2(const glm::dvec2& a, const glm::dvec2& b) { return a.x * b.y - a.y * b.x; }
inline glm::dvec2 perpLeft(const glm::dvec2& d) { return {-d.y, d.x}; }

// Signed area (> 0 counter-clockwise).
double signedArea(const Ring2& r);
glm::dvec2 centroid(const Ring2& r);
// Even-odd rule; points on the boundary count as outside or inside arbitrarily.
bool pointInRing(const Ring2& r, const glm::dvec2& p);
bool segmentsIntersect(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c, const glm::dvec2& d);
double pointSegmentDistance(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b);
double segmentSegmentDistance(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c, const glm::dvec2& d);
// Keeps the part of a convex polygon where dot(n, p) >= c (Sutherland-Hodgman).
Ring2 clipHalfPlane(const Ring2& poly, const glm::dvec2& n, double c);
// Offsets a ring to its left by d (inwards for CCW outer rings and CW holes); valid while d is smaller than
// half the narrowest part. Vertices where consecutive edges are parallel are dropped first.
Ring2 offsetLeft(const Ring2& ring, double d);
// Inserts points so no edge is longer than maxLen.
Ring2 densify(const Ring2& ring, double maxLen, bool closed);

} // namespace citylod::gen::detail
