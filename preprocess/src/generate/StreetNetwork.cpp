// Hierarchical street network by recursive splitting of the district square (see Layout.h).
//
// Level 0 splits make arterials until cells are at most T0 long (these cells are the neighbourhoods),
// level 1 collectors until T1, level 2 local streets until T2; leaves are blocks. Each split cuts a cell
// across its longer side near the middle with a small random tilt, so the pattern is grid-like but never a
// grid; the very first split is a diagonal avenue. The warp bends everything afterwards.

#include "generate/Layout.h"

#include <algorithm>
#include <array>
#include <limits>
#include <string>

namespace citylod::gen::detail {

double streetWidth(StreetClass c) {
    switch (c) {
    case StreetClass::Arterial: return 24.0;
    case StreetClass::Collector: return 15.0;
    case StreetClass::Local: return 9.0;
    }
    return 9.0;
}

Obb orientedBox(const Ring2& poly) {
    Obb best;
    double bestArea = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
        const glm::dvec2 e = poly[(i + 1) % n] - poly[i];
        if (glm::length(e) < 1e-9) continue;
        const glm::dvec2 u = glm::normalize(e), v = perpLeft(u);
        double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
        for (const auto& p : poly) {
            u0 = std::min(u0, glm::dot(p, u));
            u1 = std::max(u1, glm::dot(p, u));
            v0 = std::min(v0, glm::dot(p, v));
            v1 = std::max(v1, glm::dot(p, v));
        }
        const double area = (u1 - u0) * (v1 - v0);
        if (area < bestArea - 1e-9) {
            bestArea = area;
            if (u1 - u0 >= v1 - v0) best = {u, u1 - u0, v1 - v0};
            else best = {v, v1 - v0, u1 - u0};
        }
    }
    return best;
}

namespace {

// Sutherland-Hodgman that carries edge attributes; the new edge along the cut gets cutHalfWidth.
EdgePoly clipEdgePoly(const EdgePoly& poly, const glm::dvec2& n, double c, double cutHalfWidth) {
    EdgePoly out;
    const std::size_t m = poly.pts.size();
    for (std::size_t i = 0; i < m; ++i) {
        const glm::dvec2& p = poly.pts[i];
        const glm::dvec2& q = poly.pts[(i + 1) % m];
        const double dp = glm::dot(n, p) - c, dq = glm::dot(n, q) - c;
        const bool pin = dp >= 0, qin = dq >= 0;
        const glm::dvec2 x = (pin != qin) ? p + (q - p) * (dp / (dp - dq)) : p;
        if (pin) {
            out.pts.push_back(p);
            out.halfWidth.push_back(poly.halfWidth[i]);
            if (!qin) {
                out.pts.push_back(x);
                out.halfWidth.push_back(cutHalfWidth);
            }
        } else if (qin) {
            out.pts.push_back(x);
            out.halfWidth.push_back(poly.halfWidth[i]);
        }
    }
    // Remove zero-length edges (a cut through a vertex).
    EdgePoly clean;
    for (std::size_t i = 0; i < out.pts.size(); ++i) {
        const glm::dvec2& nextP = out.pts[(i + 1) % out.pts.size()];
        if (glm::length(nextP - out.pts[i]) < 1e-7) continue;
        clean.pts.push_back(out.pts[i]);
        clean.halfWidth.push_back(out.halfWidth[i]);
    }
    return clean;
}

constexpr std::array<const char*, 24> kNameStems = {
    "Linden", "Birken", "Eichen", "Ahorn", "Kastanien", "Rosen", "Garten", "Muehl", "Kirch", "Schul",
    "Berg", "Wiesen", "Wald", "Brunnen", "Markt", "Hafen", "Bahnhof", "Sonnen", "Ulmen", "Weiden",
    "Hopfen", "Lerchen", "Tannen", "Flieder"};

std::string streetName(StreetClass c, Rng& rng, int serial) {
    const char* stem = kNameStems[std::size_t(rng.range(0, int(kNameStems.size()) - 1))];
    std::string name = stem;
    switch (c) {
    case StreetClass::Arterial: name += (serial % 2 ? "allee" : "strasse"); break;
    case StreetClass::Collector: name += "gasse"; break;
    case StreetClass::Local: name += "weg"; break;
    }
    return name + " " + std::to_string(serial);
}

struct Splitter {
    Rng rng;
    std::array<double, 3> target{};
    StreetLayout* out = nullptr;
    std::vector<std::pair<std::array<glm::dvec2, 2>, StreetClass>> chords;
    bool firstSplit = true;

    void run(const EdgePoly& cell, int level, int hood) {
        if (level == 3) {
            out->blocks.push_back({cell, hood});
            return;
        }
        const Obb box = orientedBox(cell.pts);
        const double area = std::abs(signedArea(cell.pts));
        if (box.lenU <= target[std::size_t(level)] || area < 900.0) {
            if (level == 0) {  // a neighbourhood is born
                hood = int(out->hoodCentres.size());
                out->hoodCentres.push_back(centroid(cell.pts));
            }
            run(cell, level + 1, hood);
            return;
        }
        // Cut across the long axis u: the cut's normal is u tilted a little (a diagonal the first time).
        const double tilt = firstSplit ? rng.uniform(0.55, 0.8) * (rng.chance(0.5) ? 1 : -1)
                                       : rng.uniform(-1.0, 1.0) * (level == 0 ? 0.16 : level == 1 ? 0.10 : 0.05);
        firstSplit = false;
        const glm::dvec2 n{box.u.x * std::cos(tilt) - box.u.y * std::sin(tilt),
                           box.u.x * std::sin(tilt) + box.u.y * std::cos(tilt)};
        const glm::dvec2 at = centroid(cell.pts) + box.u * (rng.uniform(-0.12, 0.12) * box.lenU);
        const double c = glm::dot(n, at);
        const StreetClass cls = StreetClass(level);
        const double hw = 0.5 * streetWidth(cls);
        EdgePoly a = clipEdgePoly(cell, n, c, hw);
        EdgePoly b = clipEdgePoly(cell, -n, -c, hw);
        if (a.pts.size() < 3 || b.pts.size() < 3) {
            run(cell, level + 1, hood);
            return;
        }
        // The chord: the cut edge of `a` (the edge with the cut half-width whose ends lie on the line).
        std::array<glm::dvec2, 2> chord{};
        for (std::size_t i = 0; i < a.pts.size(); ++i) {
            const glm::dvec2 p = a.pts[i], q = a.pts[(i + 1) % a.pts.size()];
            if (std::abs(glm::dot(n, p) - c) < 1e-6 && std::abs(glm::dot(n, q) - c) < 1e-6) chord = {p, q};
        }
        chords.push_back({chord, cls});
        run(a, level, hood);
        run(b, level, hood);
    }
};

} // namespace

StreetLayout layoutStreets(double extent, std::uint64_t seed) {
    StreetLayout layout;
    Splitter s{Rng(mixSeed(seed, 0x5757)), {}, &layout, {}, true};
    const double t0 = std::clamp(extent / 3.2, 150.0, 650.0);
    s.target = {t0, std::clamp(t0 / 2.2, 110.0, 260.0), 95.0};
    const double h = 0.5 * extent;
    EdgePoly root{{{-h, -h}, {h, -h}, {h, h}, {-h, h}}, {0.0, 0.0, 0.0, 0.0}};
    s.run(root, 0, 0);

    // Warp: wavelengths a fraction of the district, slope a*k ~ 0.15.
    Rng wr(mixSeed(seed, 0x3a3a));
    const double lambda = std::clamp(extent * 0.8, 400.0, 1600.0);
    const double k = 2.0 * kPi / lambda;
    const double amp = 0.15 / k;
    layout.warp = {amp, k * wr.uniform(0.9, 1.1), wr.uniform(0, 2 * kPi), amp * 0.7, k * wr.uniform(0.8, 1.0),
                   wr.uniform(0, 2 * kPi)};

    Rng nameRng(mixSeed(seed, 0x4e4e));
    int serial = 1;
    for (const auto& [chord, cls] : s.chords) {
        Street st;
        st.cls = cls;
        st.width = streetWidth(cls);
        st.name = streetName(cls, nameRng, serial++);
        for (const auto& p : densify({chord[0], chord[1]}, 8.0, false)) st.points.push_back(layout.warp(p));
        layout.streets.push_back(std::move(st));
    }
    return layout;
}

} // namespace citylod::gen::detail
