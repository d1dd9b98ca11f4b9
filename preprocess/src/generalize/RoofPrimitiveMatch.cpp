// Roof primitive matching per ground plan cell (Kada, seed 003 §6.2). The original roof is sub-sampled
// so that the height and normal of the top surface are known at each sample point; every primitive type
// is instantiated on the cell and compared with the samples by the share of equal slopes (normals within
// 10°), and only when the best shares are about the same by the height differences.
// Primitives, all "eaves + slope · distance to the nearest eave edge" over the convex cell:
//   flat    no eave edge: one horizontal face
//   shed    one eave edge: a single plane rising away from it
//   gabled  (quadrilateral cells) two opposite eave edges: two planes meeting in a ridge
//   hipped  every edge an eave: equal slopes from all sides (the straight skeleton of a convex cell:
//           hipped on a rectangle, a pyramid on a square)
// The connecting primitives (L corner, T, cross) depend on the neighbours' primitives and are offered by
// the neighbour rules (RoofNeighbours.cpp) with the same fit and comparison (fitRoofShape,
// chooseRoofCandidate below).
// Simplified, stated: the paper matches all combinations of parameter values; here the two parameters
// of each primitive instance (eave height, slope) are fitted by least squares to the sampled heights.

#include "generalize/RoofPrimitives.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace citylod {
namespace {

using generalize::inwardEdgeLine;
using generalize::Line2;

constexpr double kTieScore = 0.05;    // "the highest percentages are about the same value"
constexpr double kTieRms = 0.05;      // metres: within this a simpler primitive wins
constexpr double kMinEave = 0.5;      // metres above the ground
constexpr double kMaxSlope = 5.67;    // tan 80°
constexpr std::size_t kMaxSamples = 4000;

// The rise per unit slope at p and the eave line that gives it (the active face's line; none: flat).
double activeDistance(const std::vector<std::vector<Line2>>& wings, glm::dvec2 p, const Line2** active) {
    double best = 0.0;
    if (active) *active = nullptr;
    bool any = false;
    for (const auto& wing : wings) {
        double f = 1e300;
        const Line2* arg = nullptr;
        for (const Line2& l : wing) {
            const double d = l.eval(p);
            if (d < f) {
                f = d;
                arg = &l;
            }
        }
        if (arg && (!any || f > best)) {
            best = f;
            any = true;
            if (active) *active = arg;
        }
    }
    return std::max(0.0, any ? best : 0.0);
}

} // namespace

const char* roofPrimitiveName(RoofPrimitive primitive) {
    switch (primitive) {
    case RoofPrimitive::Flat: return "flat";
    case RoofPrimitive::Shed: return "shed";
    case RoofPrimitive::Gabled: return "gabled";
    case RoofPrimitive::Hipped: return "hipped";
    case RoofPrimitive::Connecting: return "connecting";
    }
    return "flat";
}

double RoofMatch::heightAt(glm::dvec2 p) const {
    if (flat()) return eaveZ;
    return eaveZ + slope * generalize::roofDistance(wings, p);
}

namespace generalize {

bool sameLine(const Line2& a, const Line2& b) {
    return glm::length(a.n - b.n) < 1e-7 && std::abs(a.c - b.c) < 1e-6;
}

double roofDistance(const std::vector<std::vector<Line2>>& wings, glm::dvec2 p) { return activeDistance(wings, p, nullptr); }

RoofMatch fitRoofShape(std::span<const ShapeSamples> shapes, double groundZ, const RoofPrimitiveOptions& options) {
    RoofMatch m;
    double count = 0, sf = 0, sff = 0, sz = 0, sfz = 0;
    bool sloped = false;
    for (const ShapeSamples& shape : shapes) {
        sloped = sloped || !shape.wings->empty();
        for (const RoofSample& s : shape.samples) {
            const double f = activeDistance(*shape.wings, s.position, nullptr);
            count += 1.0;
            sf += f;
            sff += f * f;
            sz += s.z;
            sfz += f * s.z;
        }
    }
    if (count == 0.0) {
        m.eaveZ = groundZ + 3.0;
        return m;
    }
    // Least squares z ≈ eave + slope · f.
    const double det = count * sff - sf * sf;
    m.eaveZ = sz / count;
    if (sloped && det > 1e-9 * std::max(1.0, count * sff)) {
        const double slope = (count * sfz - sf * sz) / det;
        if (slope > 0.0) {
            m.slope = std::min(slope, kMaxSlope);
            m.eaveZ = (sz - m.slope * sf) / count;
        }
    }
    if (m.eaveZ < groundZ + kMinEave) {
        m.eaveZ = groundZ + kMinEave;
        m.slope = sff > 0.0 ? std::clamp((sfz - m.eaveZ * sf) / sff, 0.0, kMaxSlope) : 0.0;
    }
    const double cosTolerance = std::cos(options.slopeDegrees * std::numbers::pi / 180.0);
    double agree = 0.0, squared = 0.0;
    for (const ShapeSamples& shape : shapes)
        for (const RoofSample& s : shape.samples) {
            const Line2* active = nullptr;
            const double f = activeDistance(*shape.wings, s.position, &active);
            glm::dvec3 normal{0, 0, 1};
            if (active && m.slope > 0.0) {
                const glm::dvec2 g = m.slope * active->n;  // gradient of the height
                normal = glm::normalize(glm::dvec3(-g.x, -g.y, 1.0));
            }
            if (glm::dot(normal, s.normal) >= cosTolerance) agree += 1.0;
            const double dz = s.z - (m.eaveZ + m.slope * f);
            squared += dz * dz;
        }
    m.slopeScore = agree / count;
    m.rmsHeight = std::sqrt(squared / count);
    return m;
}

std::size_t chooseRoofCandidate(std::span<const RoofMatch> candidates) {
    double bestScore = 0.0;
    for (const RoofMatch& c : candidates) bestScore = std::max(bestScore, c.slopeScore);
    double bestRms = 1e300;
    for (const RoofMatch& c : candidates)
        if (c.slopeScore >= bestScore - kTieScore) bestRms = std::min(bestRms, c.rmsHeight);
    for (std::size_t i = 0; i < candidates.size(); ++i)
        if (candidates[i].slopeScore >= bestScore - kTieScore && candidates[i].rmsHeight <= bestRms + kTieRms) return i;
    return 0;
}

} // namespace generalize

std::vector<RoofSample> sampleRoof(const NodeMesh& building, std::span<const glm::dvec2> cell, double spacing) {
    std::vector<RoofSample> samples;
    if (cell.size() < 3 || !(spacing > 0.0)) return samples;
    // Grid frame along the longest edge.
    std::size_t longest = 0;
    for (std::size_t i = 0; i < cell.size(); ++i)
        if (glm::length(cell[(i + 1) % cell.size()] - cell[i]) > glm::length(cell[(longest + 1) % cell.size()] - cell[longest])) longest = i;
    const glm::dvec2 u = glm::normalize(cell[(longest + 1) % cell.size()] - cell[longest]), v(-u.y, u.x);
    double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
    for (const glm::dvec2& p : cell) {
        u0 = std::min(u0, glm::dot(p, u));
        u1 = std::max(u1, glm::dot(p, u));
        v0 = std::min(v0, glm::dot(p, v));
        v1 = std::max(v1, glm::dot(p, v));
    }
    spacing = std::max(spacing, std::sqrt((u1 - u0) * (v1 - v0) / double(kMaxSamples)));
    std::vector<Line2> inside;
    for (std::size_t i = 0; i < cell.size(); ++i) inside.push_back(inwardEdgeLine(cell, i));

    // The non-vertical triangles under the cell's box, with their planes.
    struct Top {
        glm::dvec2 a, b, c, lo, hi;
        glm::dvec3 p0, normal;
    };
    std::vector<Top> tops;
    glm::dvec2 clo(1e300), chi(-1e300);
    for (const glm::dvec2& p : cell) {
        clo = glm::min(clo, p);
        chi = glm::max(chi, p);
    }
    for (std::size_t t = 0; t + 2 < building.indices.size(); t += 3) {
        const glm::dvec3 a = building.positions[building.indices[t]], b = building.positions[building.indices[t + 1]],
                         c = building.positions[building.indices[t + 2]];
        const glm::dvec3 n = glm::cross(b - a, c - a);
        const double len = glm::length(n);
        if (!(len > 1e-12) || std::abs(n.z) < 1e-6 * len) continue;
        Top top{glm::dvec2(a), glm::dvec2(b), glm::dvec2(c), glm::dvec2(0.0), glm::dvec2(0.0), a, n / len};
        top.lo = glm::min(glm::min(top.a, top.b), top.c);
        top.hi = glm::max(glm::max(top.a, top.b), top.c);
        if (top.hi.x < clo.x || top.hi.y < clo.y || top.lo.x > chi.x || top.lo.y > chi.y) continue;
        if (top.normal.z < 0.0) top.normal = -top.normal;
        tops.push_back(top);
    }
    const auto cross2 = [](glm::dvec2 p, glm::dvec2 q, glm::dvec2 r) { return (q.x - p.x) * (r.y - p.y) - (r.x - p.x) * (q.y - p.y); };
    for (double su = u0 + 0.5 * spacing; su < u1; su += spacing)
        for (double sv = v0 + 0.5 * spacing; sv < v1; sv += spacing) {
            const glm::dvec2 p = su * u + sv * v;
            bool in = true;
            for (const Line2& l : inside) in = in && l.eval(p) >= 0.0;
            if (!in) continue;
            double best = -1e300;
            glm::dvec3 normal{0, 0, 1};
            for (const Top& t : tops) {
                if (p.x < t.lo.x || p.y < t.lo.y || p.x > t.hi.x || p.y > t.hi.y) continue;
                const double w0 = cross2(t.b, t.c, p), w1 = cross2(t.c, t.a, p), w2 = cross2(t.a, t.b, p);
                if (!((w0 >= 0 && w1 >= 0 && w2 >= 0) || (w0 <= 0 && w1 <= 0 && w2 <= 0))) continue;
                // Height on the triangle's plane: n · (x - p0) = 0.
                const double z = t.p0.z - (t.normal.x * (p.x - t.p0.x) + t.normal.y * (p.y - t.p0.y)) / t.normal.z;
                if (z > best) {
                    best = z;
                    normal = t.normal;
                }
            }
            if (best > -1e299) samples.push_back(RoofSample{p, best, normal});
        }
    return samples;
}

RoofMatch matchRoofPrimitive(std::span<const glm::dvec2> cell, std::span<const RoofSample> samples, double groundZ,
                             const RoofPrimitiveOptions& options) {
    RoofMatch fallback;
    fallback.eaveZ = groundZ + 3.0;
    if (samples.empty() || cell.size() < 3) return fallback;

    // Candidates, simplest first (the order decides near ties).
    std::vector<RoofMatch> candidates;
    const auto add = [&](RoofPrimitive type, std::vector<int> edges) {
        std::vector<std::vector<Line2>> wings;
        if (!edges.empty()) {
            wings.emplace_back();
            for (int e : edges) wings.back().push_back(inwardEdgeLine(cell, std::size_t(e)));
        }
        const generalize::ShapeSamples shape{&wings, samples};
        RoofMatch m = generalize::fitRoofShape(std::span(&shape, 1), groundZ, options);
        m.type = type;
        m.eaveEdges = std::move(edges);
        m.wings = std::move(wings);
        candidates.push_back(std::move(m));
    };
    const int n = int(cell.size());
    add(RoofPrimitive::Flat, {});
    for (int i = 0; i < n; ++i)
        if (glm::length(cell[std::size_t((i + 1) % n)] - cell[std::size_t(i)]) > 1e-3) add(RoofPrimitive::Shed, {i});
    if (n == 4) {
        add(RoofPrimitive::Gabled, {0, 2});
        add(RoofPrimitive::Gabled, {1, 3});
    }
    {
        std::vector<int> all;
        for (int i = 0; i < n; ++i) all.push_back(i);
        add(RoofPrimitive::Hipped, std::move(all));
    }
    return candidates[generalize::chooseRoofCandidate(candidates)];
}

} // namespace citylod
