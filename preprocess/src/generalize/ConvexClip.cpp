// Convex polygon helpers for the roof-primitive generalization (seed 003): half-plane clipping
// (Sutherland-Hodgman on one plane, which keeps a convex polygon convex) with edge labels, so the pieces
// of a cell remember which of its sides they lie on.

#include "generalize/RoofPrimitives.h"

#include <algorithm>
#include <cmath>

namespace citylod::generalize {

double signedArea(std::span<const glm::dvec2> polygon) {
    double a = 0.0;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        const glm::dvec2 p = polygon[i], q = polygon[(i + 1) % polygon.size()];
        a += p.x * q.y - q.x * p.y;
    }
    return 0.5 * a;
}

Line2 inwardEdgeLine(std::span<const glm::dvec2> polygon, std::size_t i) {
    const glm::dvec2 a = polygon[i], b = polygon[(i + 1) % polygon.size()];
    const glm::dvec2 d = b - a;
    const double len = glm::length(d);
    if (!(len > 0.0)) return Line2{glm::dvec2(0.0), 0.0};
    const glm::dvec2 n = glm::dvec2(-d.y, d.x) / len;  // left of a -> b: inside for counter-clockwise
    return Line2{n, glm::dot(n, a)};
}

void clipConvex(std::vector<glm::dvec2>& polygon, std::vector<int>& tags, const Line2& line, int newTag) {
    // On-line tolerance in metres: eval is scaled by |n|.
    const double eps = 1e-9 * std::max(1e-12, glm::length(line.n));
    const std::size_t n = polygon.size();
    std::vector<glm::dvec2> out;
    std::vector<int> outTags;
    out.reserve(n + 2);
    outTags.reserve(n + 2);
    for (std::size_t k = 0; k < n; ++k) {
        const glm::dvec2 p = polygon[k], q = polygon[(k + 1) % n];
        const double sp = line.eval(p), sq = line.eval(q);
        const bool inP = sp <= eps, inQ = sq <= eps;
        if (inP && inQ) {
            out.push_back(p);
            outTags.push_back(tags[k]);
        } else if (inP) {  // leaving: p, then the crossing, from which the new edge runs along the line
            if (std::abs(sp) <= eps) {
                out.push_back(p);
                outTags.push_back(newTag);
            } else {
                out.push_back(p);
                outTags.push_back(tags[k]);
                out.push_back(p + (q - p) * (sp / (sp - sq)));
                outTags.push_back(newTag);
            }
        } else if (inQ) {  // entering: the crossing, then along the old edge to q (pushed next round)
            if (std::abs(sq) > eps) {
                out.push_back(p + (q - p) * (sp / (sp - sq)));
                outTags.push_back(tags[k]);
            }
        }
    }
    if (out.size() < 3 || std::abs(signedArea(out)) < 1e-10) {
        out.clear();
        outTags.clear();
    }
    polygon = std::move(out);
    tags = std::move(outTags);
}

} // namespace citylod::generalize
