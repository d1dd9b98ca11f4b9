// GeoJSON parsing helpers shared by the footprint and road readers.
#include "io/GeoJsonCommon.h"

#include <cmath>
#include <cstdlib>

namespace citylod::io {

using nlohmann::json;

Result<json> parseGeoJsonText(std::string_view text, const std::string& name) {
    try {
        return json::parse(text.begin(), text.end());
    } catch (const json::parse_error& e) {
        // e.byte is 1-based and points just past the offending character.
        const std::size_t offset = e.byte > 0 ? std::size_t(e.byte - 1) : 0;
        std::string reason = e.what();
        if (const auto at = reason.find("parse error"); at != std::string::npos) reason = reason.substr(at);
        return makeError(ErrorCode::InvalidInput,
                         name + ": line " + std::to_string(lineOfOffset(text, offset)) + ": not valid JSON (" +
                             reason + ")");
    }
}

Result<std::vector<const json*>> geoJsonFeatures(const json& root, const std::string& name) {
    std::vector<const json*> features;
    if (!root.is_object() || !root.contains("type") || !root["type"].is_string())
        return makeError(ErrorCode::InvalidInput, name + ": not a GeoJSON object (no \"type\")");
    const std::string type = root["type"].get<std::string>();
    if (type == "Feature") {
        features.push_back(&root);
        return features;
    }
    if (type != "FeatureCollection")
        return makeError(ErrorCode::InvalidInput,
                         name + ": GeoJSON type \"" + type + "\" is neither FeatureCollection nor Feature");
    const auto it = root.find("features");
    if (it == root.end() || !it->is_array())
        return makeError(ErrorCode::InvalidInput, name + ": FeatureCollection has no \"features\" array");
    for (std::size_t i = 0; i < it->size(); ++i) {
        const json& f = (*it)[i];
        if (!f.is_object())
            return makeError(ErrorCode::InvalidInput, name + ": features[" + std::to_string(i) + "] is not an object");
        features.push_back(&f);
    }
    return features;
}

std::string featurePlace(std::size_t index, const json& feature) {
    std::string place = "features[" + std::to_string(index) + "]";
    if (auto it = feature.find("id"); it != feature.end() && (it->is_string() || it->is_number()))
        place += " (id " + propertyText(*it) + ")";
    return place;
}

namespace {

// First [x, y, ...] position found depth-first in a coordinates array; nullptr when there is none.
const json* firstPosition(const json& coordinates, int depth = 0) {
    if (!coordinates.is_array() || coordinates.empty() || depth > 8) return nullptr;
    if (coordinates[0].is_number()) return &coordinates;
    for (const auto& child : coordinates)
        if (const json* p = firstPosition(child, depth + 1)) return p;
    return nullptr;
}

} // namespace

Result<GeoJsonPositions> GeoJsonPositions::create(const json& root, const std::vector<const json*>& features,
                                                  std::optional<int> targetEpsg, const std::string& name,
                                                  std::vector<std::string>& warnings) {
    GeoJsonPositions positions;
    std::optional<int> declared;
    if (auto crs = root.find("crs"); crs != root.end() && crs->is_object()) {
        const auto props = crs->find("properties");
        if (props != crs->end() && props->is_object() && props->contains("name") && (*props)["name"].is_string()) {
            const std::string crsName = (*props)["name"].get<std::string>();
            declared = epsgFromCrsName(crsName);
            if (!declared)
                return makeError(ErrorCode::Unsupported, name + ": crs \"" + crsName + "\" is not an EPSG code");
        }
    }
    const json* first = nullptr;
    for (const json* f : features) {
        if (auto g = f->find("geometry"); g != f->end() && g->is_object() && g->contains("coordinates"))
            first = firstPosition((*g)["coordinates"]);
        if (first) break;
    }
    if (!first || first->size() < 2 || !(*first)[1].is_number()) return positions;  // nothing to place
    const double x = (*first)[0].get<double>();
    const double y = (*first)[1].get<double>();
    const bool looksLonLat = std::abs(x) <= 180.0 && std::abs(y) <= 90.0;
    if (declared && *declared != 4326) {
        positions.epsg_ = declared;  // legacy GeoJSON in a projected CRS: keep the coordinates
        return positions;
    }
    if (!declared && !looksLonLat) {
        warnings.push_back(name + ": coordinates are not lon/lat and no crs member names their CRS; "
                                  "they are used as metres in an unknown CRS");
        return positions;
    }
    auto projector = LonLatProjector::create(targetEpsg, x, y);
    if (!projector) return makeError(projector.error().code, name + ": " + projector.error().message);
    positions.epsg_ = projector->epsg();
    positions.projector_.emplace(std::move(*projector));
    return positions;
}

Result<glm::dvec3> GeoJsonPositions::toMetric(const json& position, const std::string& where) const {
    if (!position.is_array() || position.size() < 2 || position.size() > 4 || !position[0].is_number() ||
        !position[1].is_number() || (position.size() >= 3 && !position[2].is_number()))
        return makeError(ErrorCode::InvalidInput, where + ": a position must be [x, y] or [x, y, z] numbers");
    const double x = position[0].get<double>();
    const double y = position[1].get<double>();
    const double z = position.size() >= 3 ? position[2].get<double>() : 0.0;
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
        return makeError(ErrorCode::InvalidInput, where + ": coordinate is not finite");
    if (!projector_) return glm::dvec3(x, y, z);
    auto p = projector_->project(x, y);
    if (!p) return makeError(ErrorCode::InvalidInput, where + ": " + p.error().message);
    return glm::dvec3(p->x, p->y, z);
}

std::optional<double> numberOrNumericText(const json& value) {
    double v = 0.0;
    if (value.is_number()) {
        v = value.get<double>();
    } else if (value.is_string()) {
        std::string text = value.get<std::string>();
        for (char& c : text)
            if (c == ',') c = '.';
        char* end = nullptr;
        v = std::strtod(text.c_str(), &end);
        if (end == text.c_str()) return std::nullopt;
        while (*end == ' ') ++end;
        if (*end != '\0' && std::string_view(end) != "m") return std::nullopt;
    } else {
        return std::nullopt;
    }
    if (!std::isfinite(v)) return std::nullopt;
    return v;
}

std::string propertyText(const json& value) {
    if (value.is_string()) return value.get<std::string>();
    return value.dump();
}

} // namespace citylod::io
