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

double distanceToEaves(std::span<const Line2> eaves, glm::dvec2 p, int* nearest) {
    double f = 1e300;
    for (std::size_t i = 0; i < eaves.size(); ++i) {
        const double d = eaves[i].eval(p);
        if (d < f) {
            f = d;
            if (nearest) *nearest = int(i);
        }
    }
    return std::max(0.0, f);
}

struct Candidate {
    RoofMatch match;
    std::vector<Line2> lines;
};

} // namespace

const char* roofPrimitiveName(RoofPrimitive primitive) {
    switch (primitive) {
    case RoofPrimitive::Flat: return "flat";
    case RoofPrimitive::Shed: return "shed";
    case RoofPrimitive::Gabled: return "gabled";
    case RoofPrimitive::Hipped: return "hipped";
    }
    return "flat";
}

double RoofMatch::heightAt(std::span<const glm::dvec2> cell, glm::dvec2 p) const {
    if (eaveEdges.empty() || slope == 0.0) return eaveZ;
    double f = 1e300;
    for (int e : eaveEdges) f = std::min(f, inwardEdgeLine(cell, std::size_t(e)).eval(p));
    return eaveZ + slope * std::max(0.0, f);
}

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
    std::vector<Candidate> candidates;
    const auto add = [&](RoofPrimitive type, std::vector<int> edges) {
        Candidate c;
        c.match.type = type;
        c.match.eaveEdges = std::move(edges);
        for (int e : c.match.eaveEdges) c.lines.push_back(inwardEdgeLine(cell, std::size_t(e)));
        candidates.push_back(std::move(c));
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

    const double cosTolerance = std::cos(options.slopeDegrees * std::numbers::pi / 180.0);
    const double count = double(samples.size());
    for (Candidate& c : candidates) {
        RoofMatch& m = c.match;
        // Least squares z ≈ eave + slope · f.
        double sf = 0, sff = 0, sz = 0, sfz = 0;
        std::vector<double> f(samples.size());
        for (std::size_t k = 0; k < samples.size(); ++k) {
            f[k] = c.lines.empty() ? 0.0 : distanceToEaves(c.lines, samples[k].position, nullptr);
            sf += f[k];
            sff += f[k] * f[k];
            sz += samples[k].z;
            sfz += f[k] * samples[k].z;
        }
        const double det = count * sff - sf * sf;
        m.slope = 0.0;
        m.eaveZ = sz / count;
        if (!c.lines.empty() && det > 1e-9 * std::max(1.0, count * sff)) {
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
        double agree = 0.0, squared = 0.0;
        for (std::size_t k = 0; k < samples.size(); ++k) {
            int nearest = 0;
            glm::dvec3 normal{0, 0, 1};
            if (!c.lines.empty() && m.slope > 0.0) {
                distanceToEaves(c.lines, samples[k].position, &nearest);
                const glm::dvec2 g = m.slope * c.lines[std::size_t(nearest)].n;  // gradient of the height
                normal = glm::normalize(glm::dvec3(-g.x, -g.y, 1.0));
            }
            if (glm::dot(normal, samples[k].normal) >= cosTolerance) agree += 1.0;
            const double dz = samples[k].z - (m.eaveZ + m.slope * f[k]);
            squared += dz * dz;
        }
        m.slopeScore = agree / count;
        m.rmsHeight = std::sqrt(squared / count);
    }

    double bestScore = 0.0;
    for (const Candidate& c : candidates) bestScore = std::max(bestScore, c.match.slopeScore);
    double bestRms = 1e300;
    for (const Candidate& c : candidates)
        if (c.match.slopeScore >= bestScore - kTieScore) bestRms = std::min(bestRms, c.match.rmsHeight);
    for (const Candidate& c : candidates)
        if (c.match.slopeScore >= bestScore - kTieScore && c.match.rmsHeight <= bestRms + kTieRms) return c.match;
    return candidates.front().match;
}

} // namespace citylod
