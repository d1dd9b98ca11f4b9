// Profile output: SVG in plane coordinates and GeoJSON in world coordinates (SectionProfile.h).
#include "citylod/preprocess/SectionProfile.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <limits>

namespace citylod {

namespace {

// sRGB hex of the same palette as the runtime's caps (Section.h capColor), so both outputs read alike.
const char* classColor(SemanticClass c) {
    switch (c) {
    case SemanticClass::Wall: return "#cf5a4f";
    case SemanticClass::Room: return "#f9dd5c";
    case SemanticClass::Installation: return "#5ab3ee";
    case SemanticClass::Terrain: return "#89c36a";
    default: return "#e85cdb";
    }
}

// Ids come from the source file: escape them for the only free text in the SVG (titles).
std::string xmlEscape(const std::string& text) {
    std::string out;
    for (char c : text) {
        switch (c) {
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '&': out += "&amp;"; break;
        case '"': out += "&quot;"; break;
        default: out += c;
        }
    }
    return out;
}

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6f", v);
    return buf;
}

} // namespace

std::string profileToSvg(const SectionProfile& profile) {
    glm::dvec3 u, v;
    profilePlaneBasis(profile.plane, u, v);
    glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    const auto uv = [&](const glm::dvec3& p) { return glm::dvec2(glm::dot(p, u), -glm::dot(p, v)); };  // y down
    for (const auto& poly : profile.polygons)
        for (const auto& p : poly.outer) lo = glm::min(lo, uv(p)), hi = glm::max(hi, uv(p));
    for (const auto& c : profile.openChains)
        for (const auto& p : c.points) lo = glm::min(lo, uv(p)), hi = glm::max(hi, uv(p));
    if (!(lo.x <= hi.x)) lo = hi = glm::dvec2(0.0);
    const glm::dvec2 size = glm::max(hi - lo, glm::dvec2(1e-3));
    std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"" +
                    num(lo.x) + " " + num(lo.y) + " " + num(size.x) + " " + num(size.y) +
                    "\">\n<!-- citylod section profile: plane n=(" + num(profile.plane.normal.x) + "," +
                    num(profile.plane.normal.y) + "," + num(profile.plane.normal.z) + ") d=" + num(profile.plane.d) +
                    "; metres in the plane's (u, v) basis, v up -->\n";
    // Outer features first so rooms and furniture paint over the building body they lie in.
    std::vector<const ProfilePolygon*> order;
    for (const auto& p : profile.polygons) order.push_back(&p);
    std::stable_sort(order.begin(), order.end(), [](auto* a, auto* b) { return a->depth < b->depth; });
    const double stroke = std::max(size.x, size.y) / 1000.0;
    for (const ProfilePolygon* poly : order) {
        s += "<path fill-rule=\"evenodd\" fill=\"" + std::string(classColor(poly->cls)) + "\" stroke=\"#333\" stroke-width=\"" +
             num(stroke) + "\" d=\"";
        const auto ring = [&](const std::vector<glm::dvec3>& r) {
            for (std::size_t i = 0; i < r.size(); ++i) {
                const glm::dvec2 q = uv(r[i]);
                s += (i ? " L" : "M") + num(q.x) + " " + num(q.y);
            }
            s += " Z ";
        };
        ring(poly->outer);
        for (const auto& h : poly->holes) ring(h);
        s += "\"><title>" + std::string(toString(poly->cls)) + " " + xmlEscape(poly->id) + " area " +
             num(poly->area) + " m2</title></path>\n";
    }
    for (const auto& c : profile.openChains) {
        s += "<polyline fill=\"none\" stroke=\"#ff0000\" stroke-width=\"" + num(stroke * 3) + "\" points=\"";
        for (const auto& p : c.points) {
            const glm::dvec2 q = uv(p);
            s += num(q.x) + "," + num(q.y) + " ";
        }
        s += "\"/>\n";
    }
    s += "</svg>\n";
    return s;
}

std::string profileToGeoJson(const SectionProfile& profile) {
    nlohmann::json features = nlohmann::json::array();
    const auto ring = [](const std::vector<glm::dvec3>& r) {
        nlohmann::json a = nlohmann::json::array();
        for (const auto& p : r) a.push_back({p.x, p.y, p.z});
        if (!r.empty()) a.push_back({r.front().x, r.front().y, r.front().z});  // GeoJSON rings repeat the first point
        return a;
    };
    for (const auto& poly : profile.polygons) {
        nlohmann::json coords = nlohmann::json::array({ring(poly.outer)});
        for (const auto& h : poly.holes) coords.push_back(ring(h));
        features.push_back({{"type", "Feature"},
                            {"geometry", {{"type", "Polygon"}, {"coordinates", coords}}},
                            {"properties",
                             {{"class", std::string(toString(poly.cls))},
                              {"id", poly.id},
                              {"building", poly.building},
                              {"area", poly.area},
                              {"holes", poly.holes.size()}}}});
    }
    for (const auto& c : profile.openChains) {
        nlohmann::json line = nlohmann::json::array();
        for (const auto& p : c.points) line.push_back({p.x, p.y, p.z});
        features.push_back({{"type", "Feature"},
                            {"geometry", {{"type", "LineString"}, {"coordinates", line}}},
                            {"properties", {{"id", c.id}, {"open", true}}}});
    }
    nlohmann::json doc = {{"type", "FeatureCollection"},
                          {"citylod:plane",
                           {{"normal", {profile.plane.normal.x, profile.plane.normal.y, profile.plane.normal.z}},
                            {"d", profile.plane.d}}},
                          {"citylod:solidsCut", profile.solidsCut},
                          {"citylod:openSolids", profile.openSolids},
                          {"features", features}};
    return doc.dump(1) + "\n";
}

} // namespace citylod
