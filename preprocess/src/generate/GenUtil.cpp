// 2D polygon helpers for the generator (see GenUtil.h).

#include "generate/GenUtil.h"

#include <algorithm>

namespace citylod::gen::detail {

double signedArea(const Ring2& r) {
    double a = 0.0;
    for (std::size_t i = 0, n = r.size(); i < n; ++i) a += cross2(r[i], r[(i + 1) % n]);
    return 0.5 * a;
}

glm::dvec2 centroid(const Ring2& r) {
    double a = 0.0;
    glm::dvec2 c{0.0};
    const glm::dvec2 o = r.empty() ? glm::dvec2(0.0) : r[0];  // relative to r[0] for precision
    for (std::size_t i = 0, n = r.size(); i < n; ++i) {
        const glm::dvec2 p = r[i] - o, q = r[(i + 1) % n] - o;
        const double w = cross2(p, q);
        a += w;
        c += (p + q) * w;
    }
    if (std::abs(a) < 1e-12) {
        glm::dvec2 m{0.0};
        for (const auto& p : r) m += p;
        return r.empty() ? m : m / double(r.size());
    }
    return o + c / (3.0 * a);
}

bool pointInRing(const Ring2& r, const glm::dvec2& p) {
    bool inside = false;
    for (std::size_t i = 0, n = r.size(), j = n - 1; i < n; j = i++) {
        const glm::dvec2& a = r[i];
        const glm::dvec2& b = r[j];
        if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) inside = !inside;
    }
    return inside;
}

bool segmentsIntersect(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c, const glm::dvec2& d) {
    auto orient = [](const glm::dvec2& p, const glm::dvec2& q, const glm::dvec2& r) { return cross2(q - p, r - p); };
    auto onSeg = [](const glm::dvec2& p, const glm::dvec2& q, const glm::dvec2& r) {
        return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
               r.y <= std::max(p.y, q.y);
    };
    const double d1 = orient(c, d, a), d2 = orient(c, d, b), d3 = orient(a, b, c), d4 = orient(a, b, d);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
    if (d1 == 0 && onSeg(c, d, a)) return true;
    if (d2 == 0 && onSeg(c, d, b)) return true;
    if (d3 == 0 && onSeg(a, b, c)) return true;
    if (d4 == 0 && onSeg(a, b, d)) return true;
    return false;
}

double pointSegmentDistance(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b) {
    const glm::dvec2 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

double segmentSegmentDistance(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c, const glm::dvec2& d) {
    if (segmentsIntersect(a, b, c, d)) return 0.0;
    return std::min({pointSegmentDistance(a, c, d), pointSegmentDistance(b, c, d), pointSegmentDistance(c, a, b),
                     pointSegmentDistance(d, a, b)});
}

Ring2 clipHalfPlane(const Ring2& poly, const glm::dvec2& n, double c) {
    Ring2 out;
    out.reserve(poly.size() + 1);
    for (std::size_t i = 0, m = poly.size(); i < m; ++i) {
        const glm::dvec2& p = poly[i];
        const glm::dvec2& q = poly[(i + 1) % m];
        const double dp = glm::dot(n, p) - c, dq = glm::dot(n, q) - c;
        if (dp >= 0) out.push_back(p);
        if ((dp >= 0) != (dq >= 0)) out.push_back(p + (q - p) * (dp / (dp - dq)));
    }
    // Drop near-duplicate consecutive points the clip can create.
    Ring2 clean;
    for (const auto& p : out)
        if (clean.empty() || glm::length(p - clean.back()) > 1e-9) clean.push_back(p);
    if (clean.size() > 1 && glm::length(clean.front() - clean.back()) <= 1e-9) clean.pop_back();
    return clean;
}

Ring2 offsetLeft(const Ring2& ringIn, double d) {
    // Remove vertices whose edges are (nearly) collinear: their offset lines would not intersect.
    Ring2 ring;
    for (std::size_t i = 0, n = ringIn.size(); i < n; ++i) {
        const glm::dvec2 a = ringIn[(i + n - 1) % n], b = ringIn[i], c = ringIn[(i + 1) % n];
        const glm::dvec2 u = glm::normalize(b - a), v = glm::normalize(c - b);
        if (std::abs(cross2(u, v)) > 1e-6) ring.push_back(b);
    }
    Ring2 out;
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec2 a = ring[(i + n - 1) % n], b = ring[i], c = ring[(i + 1) % n];
        const glm::dvec2 u = glm::normalize(b - a), v = glm::normalize(c - b);
        const glm::dvec2 p1 = a + perpLeft(u) * d, p2 = b + perpLeft(v) * d;
        // Intersect p1 + s u with p2 + t v.
        const double s = cross2(p2 - p1, v) / cross2(u, v);
        out.push_back(p1 + s * u);
    }
    return out;
}

Ring2 densify(const Ring2& ring, double maxLen, bool closed) {
    Ring2 out;
    const std::size_t n = ring.size();
    const std::size_t edges = closed ? n : (n == 0 ? 0 : n - 1);
    for (std::size_t i = 0; i < edges; ++i) {
        const glm::dvec2 a = ring[i], b = ring[(i + 1) % n];
        const int steps = std::max(1, int(std::ceil(glm::length(b - a) / maxLen)));
        for (int k = 0; k < steps; ++k) out.push_back(a + (b - a) * (double(k) / steps));
    }
    if (!closed && n > 0) out.push_back(ring.back());
    return out;
}

} // namespace citylod::gen::detail
