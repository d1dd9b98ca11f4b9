// Cluster tree as JSON and as an SVG map: people would rather look at a clustering than read it.

#include "citylod/core/FileIo.h"
#include "citylod/preprocess/Clustering.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace citylod {

Result<void> writeClusterTreeJson(const std::filesystem::path& path, const CityModel& model, const ClusteringResult& r) {
    nlohmann::json doc;
    doc["format"] = "citylod-cluster-tree";
    doc["version"] = 1;
    doc["fallback"] = r.tree.fallback;
    doc["levels"] = r.tree.levels;
    doc["root"] = r.tree.root;
    nlohmann::json& nodes = doc["nodes"] = nlohmann::json::array();
    for (std::size_t i = 0; i < r.tree.nodes.size(); ++i) {
        const ClusterNode& n = r.tree.nodes[i];
        nodes.push_back({{"id", i},
                         {"level", n.level},
                         {"parent", n.parent},
                         {"children", n.children},
                         {"buildings", n.buildings},
                         {"reason", n.reason},
                         {"landmark", n.landmark},
                         {"centroid", {n.centroid.x, n.centroid.y}}});
    }
    nlohmann::json& buildings = doc["buildings"] = nlohmann::json::array();
    for (std::size_t b = 0; b < r.facts.size(); ++b) {
        const BuildingFacts& f = r.facts[b];
        buildings.push_back({{"index", b},
                             {"id", b < model.buildings.size() ? model.buildings[b].id : std::string()},
                             {"leaf", r.tree.leafOfBuilding[b]},
                             {"group", r.groupOfBuilding.empty() ? -1 : r.groupOfBuilding[b]},
                             {"textureClass", r.textureClass.empty() ? -1 : r.textureClass[b]},
                             {"landmark", r.landmark.empty() ? false : bool(r.landmark[b])},
                             {"height", f.height},
                             {"footprintArea", f.footprintArea},
                             {"roofHue", f.roof.hueMean},
                             {"roofHueDeviation", f.roof.hueDeviation}});
    }
    return writeFileAtomic(path, doc.dump(1) + "\n");
}

namespace {

// Distinct, stable colours: golden-angle hue steps.
std::string colour(int index, double saturation, double lightness) {
    if (index < 0) return "#bbbbbb";
    const double h = std::fmod(index * 137.50776, 360.0);
    char buf[48];
    std::snprintf(buf, sizeof buf, "hsl(%.0f,%.0f%%,%.0f%%)", h, saturation * 100, lightness * 100);
    return buf;
}

void ringPath(std::ostringstream& out, const std::vector<glm::dvec2>& ring) {
    for (std::size_t i = 0; i < ring.size(); ++i)
        out << (i ? 'L' : 'M') << ring[i].x << ',' << ring[i].y;
    out << 'Z';
}

} // namespace

Result<void> writeClusterSvg(const std::filesystem::path& path, const CityModel& model, const ClusteringResult& r) {
    Box3 box;
    for (const auto& f : r.facts)
        for (const auto& p : f.footprint)
            for (const auto& q : p.outer) box.extend(glm::dvec3(q, 0));
    for (const Road& road : model.roads)
        for (const auto& q : road.points) box.extend(glm::dvec3(q, 0));
    if (box.empty()) box.extend(glm::dvec3(0.0));
    const double margin = 10.0 + 0.02 * std::max(box.size().x, box.size().y);
    const double w = box.size().x + 2 * margin, h = box.size().y + 2 * margin;
    const double unit = std::max(w, h) / 1500.0;  // one "pixel" of a 1500 px wide picture, in metres

    std::ostringstream s;
    s.precision(2);
    s << std::fixed;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << (w >= h ? 1500.0 : 1500.0 * w / h) << "\" height=\""
      << (w >= h ? 1500.0 * h / w : 1500.0) << "\" viewBox=\"0 0 " << w << ' ' << h << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"#f7f5ef\"/>\n"
      // Map y points north: flip about the box.
      << "<g transform=\"translate(" << margin - box.min.x << ',' << h - margin + box.min.y << ") scale(1,-1)\">\n";

    // Road cells: finest thin, coarser thicker.
    for (std::size_t level = 0; level < r.cells.levels.size(); ++level) {
        s << "<g fill=\"none\" stroke=\"#9a8f7a\" stroke-opacity=\"0.6\" stroke-width=\"" << unit * (1.0 + 1.5 * level)
          << "\" stroke-dasharray=\"" << unit * 6 << ',' << unit * 3 << "\">\n";
        for (const RoadCell& c : r.cells.levels[level].cells) {
            if (c.unbounded || c.boundary.outer.size() < 3) continue;
            s << "<path d=\"";
            ringPath(s, c.boundary.outer);
            s << "\"/>\n";
        }
        s << "</g>\n";
    }
    s << "<g fill=\"none\" stroke=\"#c9c2b2\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
    for (const Road& road : model.roads) {
        if (road.points.size() < 2) continue;
        s << "<polyline stroke-width=\"" << std::max(road.width, unit) << "\" points=\"";
        for (const auto& q : road.points) s << q.x << ',' << q.y << ' ';
        s << "\"/>\n";
    }
    s << "</g>\n";

    // Footprints: fill by group, outline by texture class; landmarks outlined in red.
    for (std::size_t b = 0; b < r.facts.size(); ++b) {
        const int group = r.groupOfBuilding.empty() ? -1 : r.groupOfBuilding[b];
        const int cls = r.textureClass.empty() ? -1 : r.textureClass[b];
        const bool landmark = !r.landmark.empty() && r.landmark[b];
        for (const auto& poly : r.facts[b].footprint) {
            s << "<path fill-rule=\"evenodd\" fill=\"" << colour(group, 0.55, 0.62) << "\" stroke=\""
              << (landmark ? std::string("#d01010") : colour(cls * 7 + 3, 0.8, 0.3)) << "\" stroke-width=\""
              << unit * (landmark ? 3.0 : 1.2) << "\" d=\"";
            ringPath(s, poly.outer);
            for (const auto& hole : poly.holes) ringPath(s, hole);
            s << "\"/>\n";
        }
    }
    auto edges = [&](const std::vector<ProximityEdge>& list, const char* stroke, double width) {
        s << "<g stroke=\"" << stroke << "\" stroke-width=\"" << unit * width << "\" stroke-linecap=\"round\">\n";
        for (const ProximityEdge& e : list) {
            const auto& a = r.facts[std::size_t(e.a)].centroid;
            const auto& b2 = r.facts[std::size_t(e.b)].centroid;
            s << "<line x1=\"" << a.x << "\" y1=\"" << a.y << "\" x2=\"" << b2.x << "\" y2=\"" << b2.y << "\"/>\n";
        }
        s << "</g>\n";
    };
    edges(r.proximity, "#6fa8dc", 0.8);
    edges(r.mst, "#1c4587", 2.0);
    s << "<g fill=\"#d01010\">\n";
    for (std::size_t b = 0; b < r.facts.size(); ++b)
        if (!r.landmark.empty() && r.landmark[b])
            s << "<circle cx=\"" << r.facts[b].centroid.x << "\" cy=\"" << r.facts[b].centroid.y << "\" r=\"" << unit * 6 << "\"/>\n";
    s << "</g>\n</g>\n";

    // Legend, in picture space (not flipped).
    const double fs = unit * 16;
    s << "<g font-family=\"sans-serif\" font-size=\"" << fs << "\" fill=\"#222\">\n"
      << "<text x=\"" << fs << "\" y=\"" << 1.5 * fs << "\">citylod cluster: " << r.facts.size() << " buildings, "
      << r.tree.nodes.size() << " nodes, " << r.tree.levels << " levels"
      << (r.tree.fallback.empty() ? "" : " (fallback: " + r.tree.fallback + ")") << "</text>\n"
      << "<text x=\"" << fs << "\" y=\"" << 3 * fs
      << "\">fill = Gestalt group, outline = roof texture class, red = landmark, light blue = proximity graph, "
         "dark blue = MST, dashed = road cells</text>\n</g>\n</svg>\n";
    return writeFileAtomic(path, s.str());
}

} // namespace citylod
