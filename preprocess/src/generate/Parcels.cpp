// Blocks -> buildable areas -> parcels -> the rectangle a building may occupy (see Layout.h).

#include "generate/Layout.h"

#include <algorithm>
#include <array>

namespace citylod::gen::detail {

const ZoneParams& zoneParams(Zone z) {
    //                                 frontage      rowDepth  side  front
    static const std::array<ZoneParams, kZoneCount> table = {{
        {28.0, 44.0, 36.0, 0.5, 1.0},  // downtown: large lots, courtyard blocks
        {15.0, 25.0, 22.0, 0.6, 0.8},  // historic: narrow terraced lots
        {20.0, 32.0, 26.0, 2.5, 3.0},  // garden: mid-rise slabs with green between
        {14.0, 20.0, 24.0, 2.0, 4.0},  // suburb: detached houses with gardens
        {36.0, 60.0, 42.0, 4.0, 5.0},  // industrial: halls
    }};
    return table[std::size_t(z)];
}

Ring2 buildableArea(const EdgePoly& block, double sidewalk, double boundaryMargin) {
    Ring2 poly = block.pts;
    const std::size_t n = block.pts.size();
    for (std::size_t i = 0; i < n && poly.size() >= 3; ++i) {
        const glm::dvec2 a = block.pts[i], b = block.pts[(i + 1) % n];
        if (glm::length(b - a) < 1e-9) continue;
        const glm::dvec2 inward = perpLeft(glm::normalize(b - a));
        const double off = block.halfWidth[i] > 0 ? block.halfWidth[i] + sidewalk : boundaryMargin;
        poly = clipHalfPlane(poly, inward, glm::dot(inward, a) + off);
    }
    if (poly.size() < 3 || std::abs(signedArea(poly)) < 150.0) return {};
    return poly;
}

std::vector<Ring2> splitIntoParcels(const Ring2& buildable, const ZoneParams& zp, Rng& rng) {
    const Obb box = orientedBox(buildable);
    const glm::dvec2 u = box.u, v = perpLeft(u);
    std::vector<Ring2> rows;
    if (box.lenV > 1.7 * zp.rowDepth) {
        // Two rows back to back, split along the long axis through the middle.
        double v0 = 1e300, v1 = -1e300;
        for (const auto& p : buildable) {
            v0 = std::min(v0, glm::dot(p, v));
            v1 = std::max(v1, glm::dot(p, v));
        }
        const double mid = 0.5 * (v0 + v1);
        rows.push_back(clipHalfPlane(buildable, v, mid));
        rows.push_back(clipHalfPlane(buildable, -v, -mid));
    } else {
        rows.push_back(buildable);
    }
    std::vector<Ring2> parcels;
    for (const auto& row : rows) {
        if (row.size() < 3) continue;
        double u0 = 1e300, u1 = -1e300;
        for (const auto& p : row) {
            u0 = std::min(u0, glm::dot(p, u));
            u1 = std::max(u1, glm::dot(p, u));
        }
        double t = u0;
        while (u1 - t > 1e-6) {
            const double f = rng.uniform(zp.frontageMin, zp.frontageMax);
            const double next = (u1 - (t + f) < 0.6 * zp.frontageMin) ? u1 : t + f;
            Ring2 p = clipHalfPlane(row, u, t);
            p = clipHalfPlane(p, -u, -next);
            if (p.size() >= 3 && std::abs(signedArea(p)) > 40.0) parcels.push_back(std::move(p));
            t = next;
        }
    }
    return parcels;
}

namespace {
bool rectInside(const Ring2& q, glm::dvec2 c, double hx, double hy) {
    const std::array<glm::dvec2, 4> corners = {glm::dvec2{c.x - hx, c.y - hy}, glm::dvec2{c.x + hx, c.y - hy},
                                              glm::dvec2{c.x + hx, c.y + hy}, glm::dvec2{c.x - hx, c.y + hy}};
    for (const auto& k : corners)
        if (!pointInRing(q, k)) return false;
    for (const auto& p : q)
        if (std::abs(p.x - c.x) < hx && std::abs(p.y - c.y) < hy) return false;
    for (std::size_t i = 0, n = q.size(); i < n; ++i)
        for (int e = 0; e < 4; ++e)
            if (segmentsIntersect(q[i], q[(i + 1) % n], corners[std::size_t(e)], corners[std::size_t((e + 1) % 4)]))
                return false;
    return true;
}
} // namespace

FrameRect inscribedRect(const Ring2& poly, const glm::dvec2& u) {
    const glm::dvec2 v = perpLeft(u);
    Ring2 q;
    q.reserve(poly.size());
    for (const auto& p : poly) q.push_back({glm::dot(p, u), glm::dot(p, v)});
    const glm::dvec2 c = centroid(q);
    double bx = 0.0, by = 0.0;
    for (const auto& p : q) {
        bx = std::max(bx, std::abs(p.x - c.x));
        by = std::max(by, std::abs(p.y - c.y));
    }
    FrameRect r;
    r.u = u;
    r.centre = c.x * u + c.y * v;
    if (!pointInRing(q, c)) return r;
    // Uniform scale first, then grow each half-extent alone.
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 22; ++it) {
        const double m = 0.5 * (lo + hi);
        (rectInside(q, c, m * bx, m * by) ? lo : hi) = m;
    }
    double hx = lo * bx, hy = lo * by;
    for (int axis = 0; axis < 2; ++axis) {
        double a = axis == 0 ? hx : hy, b = axis == 0 ? bx : by;
        for (int it = 0; it < 18; ++it) {
            const double m = 0.5 * (a + b);
            const bool ok = axis == 0 ? rectInside(q, c, m, hy) : rectInside(q, c, hx, m);
            (ok ? a : b) = m;
        }
        (axis == 0 ? hx : hy) = a;
    }
    r.halfU = hx;
    r.halfV = hy;
    return r;
}

bool offsetIsValid(const Ring2& ring, const Ring2& offset) {
    if (ring.size() != offset.size() || ring.size() < 3) return false;
    if ((signedArea(ring) > 0) != (signedArea(offset) > 0)) return false;
    for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
        const glm::dvec2 e = ring[(i + 1) % n] - ring[i], f = offset[(i + 1) % n] - offset[i];
        if (glm::dot(e, f) <= 0.0 || glm::length(f) < 0.05) return false;
    }
    return true;
}

} // namespace citylod::gen::detail
