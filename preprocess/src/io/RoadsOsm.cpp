// OSM XML roads: <way>s with a highway tag, their <nd ref> resolved to <node lat lon>, projected to metres.
#include "citylod/preprocess/RoadNetwork.h"

#include "io/Projection.h"
#include "io/RoadsCommon.h"

#include <pugixml.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <unordered_map>

namespace citylod {

namespace {

struct LonLat {
    double lon = 0.0;
    double lat = 0.0;
};

// A strictly parsed finite double attribute; nullopt when absent, malformed or not finite.
std::optional<double> doubleAttribute(const pugi::xml_node& node, const char* name) {
    const pugi::xml_attribute a = node.attribute(name);
    if (!a) return std::nullopt;
    const char* text = a.value();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
    return v;
}

} // namespace

Result<CityModel> readRoadsOsmFromString(std::string_view text, const std::string& name,
                                         const RoadReadOptions& options) {
    pugi::xml_document doc;
    const pugi::xml_parse_result parsed = doc.load_buffer(text.data(), text.size(), pugi::parse_default);
    if (!parsed)
        return makeError(ErrorCode::InvalidInput, name + ": line " +
                                                      std::to_string(io::lineOfOffset(text, std::size_t(parsed.offset))) +
                                                      ": not well-formed XML (" + parsed.description() + ")");
    const pugi::xml_node osm = doc.child("osm");
    if (!osm) return makeError(ErrorCode::InvalidInput, name + ": not OSM XML (no <osm> root element)");
    auto lineOf = [&](const pugi::xml_node& n) {
        return name + ": line " + std::to_string(io::lineOfOffset(text, std::size_t(std::max<std::ptrdiff_t>(n.offset_debug(), 0))));
    };

    std::unordered_map<std::string, LonLat> nodes;
    for (const pugi::xml_node n : osm.children("node")) {
        const auto lat = doubleAttribute(n, "lat");
        const auto lon = doubleAttribute(n, "lon");
        const std::string id = n.attribute("id").value();
        if (id.empty() || !lat || !lon || std::abs(*lat) > 90.0 || std::abs(*lon) > 180.0) {
            const Error e = makeError(ErrorCode::InvalidInput,
                                      lineOf(n) + ": <node id=\"" + id + "\"> needs an id and lat/lon in degrees");
            if (!options.skipInvalid) return e;
            continue;  // a way using it reports the missing node
        }
        nodes[id] = LonLat{*lon, *lat};
    }

    CityModel model;
    std::optional<io::LonLatProjector> projector;
    for (const pugi::xml_node way : osm.children("way")) {
        std::optional<std::string> highway, wayName, width, lanes;
        for (const pugi::xml_node tag : way.children("tag")) {
            const std::string_view k = tag.attribute("k").value();
            if (k == "highway") highway = tag.attribute("v").value();
            else if (k == "name") wayName = tag.attribute("v").value();
            else if (k == "width") width = tag.attribute("v").value();
            else if (k == "lanes") lanes = tag.attribute("v").value();
        }
        if (!highway) {
            ++model.skippedObjects["way without highway"];
            continue;
        }
        const std::string place = lineOf(way) + ": way " + way.attribute("id").value();
        auto road = io::makeRoad(*highway, wayName.value_or(""), width, lanes, model);
        if (!road) continue;
        std::vector<glm::dvec2> points;
        Result<void> status;
        for (const pugi::xml_node nd : way.children("nd")) {
            const std::string ref = nd.attribute("ref").value();
            const auto it = nodes.find(ref);
            if (it == nodes.end()) {
                if (options.skipInvalid) {
                    model.warnings.push_back(lineOf(nd) + ": way " + way.attribute("id").value() +
                                             " refers to node " + ref + " which is not in the file; point dropped");
                    continue;
                }
                status = makeError(ErrorCode::InvalidInput,
                                   lineOf(nd) + ": way " + way.attribute("id").value() + " refers to node \"" + ref +
                                       "\" which is not in the file");
                break;
            }
            if (!projector) {
                auto created = io::LonLatProjector::create(options.targetEpsg, it->second.lon, it->second.lat);
                if (!created) return makeError(created.error().code, name + ": " + created.error().message);
                projector.emplace(std::move(*created));
                model.epsg = projector->epsg();
                model.crs = "EPSG:" + std::to_string(*model.epsg);
            }
            auto p = projector->project(it->second.lon, it->second.lat);
            if (!p) {
                status = makeError(ErrorCode::InvalidInput, lineOf(nd) + ": " + p.error().message);
                break;
            }
            points.push_back(*p);
        }
        if (status) status = io::finishRoadPoints(*road, std::move(points), place);
        if (!status) {
            if (!options.skipInvalid) return status.error();
            model.warnings.push_back(status.error().message + "; road skipped");
            continue;
        }
        model.roads.push_back(std::move(*road));
    }
    io::placeRoads(model, options);
    return model;
}

Result<CityModel> readRoadsOsm(const std::filesystem::path& path, const RoadReadOptions& options) {
    auto text = io::readWholeFile(path);
    if (!text) return text.error();
    return readRoadsOsmFromString(*text, path.filename().string(), options);
}

} // namespace citylod
