// Road class table (RoadNetwork.h) and the GeoJSON road reader.
#include "citylod/preprocess/RoadNetwork.h"

#include "citylod/preprocess/FormatReaders.h"
#include "io/GeoJsonCommon.h"
#include "io/RoadsCommon.h"

#include <array>
#include <fstream>
#include <sstream>

namespace citylod {

namespace {

struct HighwayRow {
    std::string_view highway;
    RoadClass roadClass;
    int hierarchy;
    double width;
};

// The table documented in RoadNetwork.h and docs/formats.md; keep the three in step.
constexpr std::array kHighways{
    HighwayRow{"motorway", RoadClass::Motorway, 0, 25.0},    HighwayRow{"motorway_link", RoadClass::Motorway, 0, 8.0},
    HighwayRow{"trunk", RoadClass::Trunk, 0, 20.0},          HighwayRow{"trunk_link", RoadClass::Trunk, 0, 8.0},
    HighwayRow{"primary", RoadClass::Primary, 1, 14.0},      HighwayRow{"primary_link", RoadClass::Primary, 1, 7.0},
    HighwayRow{"secondary", RoadClass::Secondary, 1, 12.0},  HighwayRow{"secondary_link", RoadClass::Secondary, 1, 7.0},
    HighwayRow{"tertiary", RoadClass::Tertiary, 2, 10.0},    HighwayRow{"tertiary_link", RoadClass::Tertiary, 2, 6.0},
    HighwayRow{"residential", RoadClass::Residential, 3, 7.0}, HighwayRow{"unclassified", RoadClass::Residential, 3, 7.0},
    HighwayRow{"road", RoadClass::Residential, 3, 7.0},      HighwayRow{"living_street", RoadClass::Residential, 3, 6.0},
    HighwayRow{"pedestrian", RoadClass::Other, 3, 6.0},      HighwayRow{"service", RoadClass::Service, 3, 4.5},
    HighwayRow{"track", RoadClass::Service, 4, 3.0},         HighwayRow{"footway", RoadClass::Other, 4, 2.5},
    HighwayRow{"cycleway", RoadClass::Other, 4, 2.5},        HighwayRow{"path", RoadClass::Other, 4, 2.5},
    HighwayRow{"steps", RoadClass::Other, 4, 2.5},           HighwayRow{"bridleway", RoadClass::Other, 4, 2.5},
    HighwayRow{"corridor", RoadClass::Other, 4, 2.5},        HighwayRow{"platform", RoadClass::Other, 4, 2.5},
    HighwayRow{"busway", RoadClass::Other, 4, 2.5},
};

// Values that tag something that is not (or not yet, or no longer) a usable way.
constexpr std::array<std::string_view, 7> kNotRoads{"proposed", "construction", "abandoned", "disused",
                                                    "razed",    "raceway",      "no"};

} // namespace

std::optional<RoadClassInfo> roadClassFromHighway(std::string_view highway) {
    for (const auto& row : kHighways)
        if (row.highway == highway) return RoadClassInfo{row.roadClass, row.hierarchy, row.width};
    for (const auto& value : kNotRoads)
        if (value == highway) return std::nullopt;
    if (highway.empty()) return std::nullopt;
    return RoadClassInfo{RoadClass::Other, 4, 3.0};
}

std::string_view toString(RoadClass roadClass) {
    switch (roadClass) {
    case RoadClass::Motorway: return "motorway";
    case RoadClass::Trunk: return "trunk";
    case RoadClass::Primary: return "primary";
    case RoadClass::Secondary: return "secondary";
    case RoadClass::Tertiary: return "tertiary";
    case RoadClass::Residential: return "residential";
    case RoadClass::Service: return "service";
    case RoadClass::Other: return "other";
    }
    return "other";
}

namespace io {

std::optional<Road> makeRoad(std::string_view highway, const std::string& name,
                             const std::optional<std::string>& widthTag, const std::optional<std::string>& lanesTag,
                             CityModel& model) {
    const auto info = roadClassFromHighway(highway);
    if (!info) {
        ++model.skippedObjects["highway=" + std::string(highway)];
        return std::nullopt;
    }
    Road road;
    road.highway = std::string(highway);
    road.roadClass = info->roadClass;
    road.hierarchy = info->hierarchy;
    road.width = info->width;
    road.name = name;
    std::optional<double> width;
    if (widthTag) width = numberOrNumericText(nlohmann::json(*widthTag));
    if (width && *width > 0.0 && *width < 200.0) {
        road.width = *width;
    } else if (lanesTag && info->hierarchy <= 3) {
        const auto lanes = numberOrNumericText(nlohmann::json(*lanesTag));
        if (lanes && *lanes >= 1.0 && *lanes <= 16.0) road.width = *lanes * 3.25;
    }
    return road;
}

Result<void> finishRoadPoints(Road& road, std::vector<glm::dvec2> points, const std::string& where) {
    road.points.clear();
    for (const auto& p : points)
        if (road.points.empty() || road.points.back() != p) road.points.push_back(p);
    if (road.points.size() < 2)
        return makeError(ErrorCode::InvalidInput, where + ": a road needs at least 2 distinct points");
    return {};
}

void placeRoads(CityModel& model, const RoadReadOptions& options) {
    if (!options.origin) {
        moveToLocalOrigin(model);
        return;
    }
    model.origin = *options.origin;
    for (auto& road : model.roads)
        for (auto& p : road.points) p -= glm::dvec2(*options.origin);
}

Result<std::string> readWholeFile(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        std::error_code ec;
        const bool exists = std::filesystem::exists(path, ec);
        return makeError(exists ? ErrorCode::Io : ErrorCode::NotFound,
                         path.string() + (exists ? ": cannot be read" : ": no such file"));
    }
    std::ostringstream buffer;
    buffer << in.rdbuf();
    if (in.bad()) return makeError(ErrorCode::Io, path.string() + ": read failed");
    return buffer.str();
}

} // namespace io

Result<CityModel> readRoadsGeoJsonFromString(std::string_view text, const std::string& name,
                                             const RoadReadOptions& options) {
    using nlohmann::json;
    auto root = io::parseGeoJsonText(text, name);
    if (!root) return root.error();
    auto features = io::geoJsonFeatures(*root, name);
    if (!features) return features.error();
    CityModel model;
    auto positions = io::GeoJsonPositions::create(*root, *features, options.targetEpsg, name, model.warnings);
    if (!positions) return positions.error();
    model.epsg = positions->epsg();
    if (model.epsg) model.crs = "EPSG:" + std::to_string(*model.epsg);

    for (std::size_t i = 0; i < features->size(); ++i) {
        const json& feature = *(*features)[i];
        const std::string place = name + ": " + io::featurePlace(i, feature);
        const auto props = feature.find("properties");
        const auto geometry = feature.find("geometry");
        const bool hasHighway = props != feature.end() && props->is_object() && props->contains("highway") &&
                                (*props)["highway"].is_string();
        const std::string type = geometry != feature.end() && geometry->is_object() && geometry->contains("type") &&
                                         (*geometry)["type"].is_string()
                                     ? (*geometry)["type"].get<std::string>()
                                     : std::string("no geometry");
        if (!hasHighway || (type != "LineString" && type != "MultiLineString")) {
            ++model.skippedObjects[hasHighway ? type : "feature without highway"];
            continue;
        }
        auto text_of = [&](const char* key) -> std::optional<std::string> {
            if (!props->contains(key)) return std::nullopt;
            return io::propertyText((*props)[key]);
        };
        const auto road0 = io::makeRoad((*props)["highway"].get<std::string>(), text_of("name").value_or(""),
                                        text_of("width"), text_of("lanes"), model);
        if (!road0) continue;
        const json& coordinates = (*geometry)["coordinates"];
        std::vector<const json*> lines;
        bool shapeOk = coordinates.is_array();
        if (shapeOk && type == "LineString") lines.push_back(&coordinates);
        if (shapeOk && type == "MultiLineString")
            for (const auto& line : coordinates) {
                if (!line.is_array()) shapeOk = false;
                lines.push_back(&line);
            }
        Result<void> status;
        std::vector<Road> roads;
        if (!shapeOk) status = makeError(ErrorCode::InvalidInput, place + ": coordinates are not an array of lines");
        for (std::size_t l = 0; status && l < lines.size(); ++l) {
            std::vector<glm::dvec2> points;
            for (std::size_t p = 0; status && p < lines[l]->size(); ++p) {
                const std::string where = place + ": coordinates" +
                                          (type == "MultiLineString" ? "[" + std::to_string(l) + "]" : "") + "[" +
                                          std::to_string(p) + "]";
                auto metric = positions->toMetric((*lines[l])[p], where);
                if (!metric) status = metric.error();
                else points.emplace_back(metric->x, metric->y);
            }
            Road road = *road0;
            if (status) status = io::finishRoadPoints(road, std::move(points), place);
            if (status) roads.push_back(std::move(road));
        }
        if (!status) {
            if (!options.skipInvalid) return status.error();
            model.warnings.push_back(status.error().message + "; road skipped");
            continue;
        }
        for (auto& r : roads) model.roads.push_back(std::move(r));
    }
    io::placeRoads(model, options);
    return model;
}

Result<CityModel> readRoadsGeoJson(const std::filesystem::path& path, const RoadReadOptions& options) {
    auto text = io::readWholeFile(path);
    if (!text) return text.error();
    return readRoadsGeoJsonFromString(*text, path.filename().string(), options);
}

} // namespace citylod
