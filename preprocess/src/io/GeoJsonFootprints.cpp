// GeoJSON building footprints extruded to LoD1 blocks (ground, walls, roof).
#include "citylod/preprocess/FormatReaders.h"

#include "citylod/preprocess/Triangulate.h"
#include "io/GeoJsonCommon.h"
#include "io/RoadsCommon.h"

#include <algorithm>
#include <cmath>

namespace citylod {
namespace {

using nlohmann::json;

// Twice the signed area of a ring in the xy plane: positive for counter-clockwise seen from above.
double signedArea2(const std::vector<glm::dvec3>& ring) {
    double a = 0.0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const glm::dvec3& p = ring[i];
        const glm::dvec3& q = ring[(i + 1) % ring.size()];
        a += (p.x - ring[0].x) * (q.y - ring[0].y) - (q.x - ring[0].x) * (p.y - ring[0].y);
    }
    return a;
}

// Reads one GeoJSON polygon (array of rings) into rings without closing vertex, outer ring
// counter-clockwise and holes clockwise seen from above (RFC 7946 asks for it; not every file obeys).
Result<std::vector<std::vector<glm::dvec3>>> readPolygon(const json& polygon, const io::GeoJsonPositions& positions,
                                                         const std::string& where) {
    if (!polygon.is_array() || polygon.empty())
        return makeError(ErrorCode::InvalidInput, where + ": a polygon must be a non-empty array of rings");
    std::vector<std::vector<glm::dvec3>> rings;
    for (std::size_t r = 0; r < polygon.size(); ++r) {
        const std::string ringWhere = where + "[" + std::to_string(r) + "]";
        if (!polygon[r].is_array()) return makeError(ErrorCode::InvalidInput, ringWhere + ": a ring must be an array");
        std::vector<glm::dvec3> ring;
        for (std::size_t p = 0; p < polygon[r].size(); ++p) {
            auto point = positions.toMetric(polygon[r][p], ringWhere + "[" + std::to_string(p) + "]");
            if (!point) return point.error();
            const bool closing = p + 1 == polygon[r].size() && !ring.empty() && *point == ring.front();
            if (closing || (!ring.empty() && *point == ring.back())) continue;
            ring.push_back(*point);
        }
        if (ring.size() < 3)
            return makeError(ErrorCode::InvalidInput, ringWhere + ": ring has " + std::to_string(ring.size()) +
                                                          " distinct positions (at least 3 needed)");
        const double area = signedArea2(ring);
        if (area == 0.0) return makeError(ErrorCode::InvalidInput, ringWhere + ": ring has zero area");
        if ((r == 0) != (area > 0.0)) std::reverse(ring.begin(), ring.end());
        rings.push_back(std::move(ring));
    }
    return rings;
}

// Ground (facing down), roof (facing up) and one wall quad per edge (facing out) of a footprint.
void extrude(const std::vector<std::vector<glm::dvec3>>& rings, double base, double top, Building& building) {
    Surface ground, roof;
    ground.semantic = SemanticClass::Ground;
    roof.semantic = SemanticClass::Roof;
    for (const auto& ring : rings) {
        std::vector<glm::dvec3> low, high;
        for (const auto& p : ring) {
            low.emplace_back(p.x, p.y, base);
            high.emplace_back(p.x, p.y, top);
        }
        // Outer rings are counter-clockwise from above, so walls (a0, b0, b1, a1) face out, holes' walls
        // (clockwise rings) face into the hole, i.e. out of the solid as well.
        for (std::size_t i = 0; i < ring.size(); ++i) {
            const std::size_t j = (i + 1) % ring.size();
            Surface wall;
            wall.semantic = SemanticClass::Wall;
            wall.rings = {{low[i], low[j], high[j], high[i]}};
            building.surfaces.push_back(std::move(wall));
        }
        std::reverse(low.begin(), low.end());
        ground.rings.push_back(std::move(low));
        roof.rings.push_back(std::move(high));
    }
    building.surfaces.push_back(std::move(ground));
    building.surfaces.push_back(std::move(roof));
}

} // namespace

Result<CityModel> readGeoJsonFootprintsFromString(std::string_view text, const std::string& name,
                                                  const FormatReadOptions& options) {
    auto root = io::parseGeoJsonText(text, name);
    if (!root) return root.error();
    auto features = io::geoJsonFeatures(*root, name);
    if (!features) return features.error();
    CityModel model;
    auto positions = io::GeoJsonPositions::create(*root, *features, options.targetEpsg, name, model.warnings);
    if (!positions) return positions.error();
    model.epsg = positions->epsg();
    if (model.epsg) model.crs = "EPSG:" + std::to_string(*model.epsg);
    std::size_t defaulted = 0;

    for (std::size_t i = 0; i < features->size(); ++i) {
        const json& feature = *(*features)[i];
        const std::string place = name + ": " + io::featurePlace(i, feature);
        const auto geometry = feature.find("geometry");
        const std::string type = geometry != feature.end() && geometry->is_object() && geometry->contains("type") &&
                                         (*geometry)["type"].is_string()
                                     ? (*geometry)["type"].get<std::string>()
                                     : std::string("no geometry");
        if (type != "Polygon" && type != "MultiPolygon") {
            ++model.skippedObjects[type];
            continue;
        }
        static const json kNoProperties = json::object();
        const auto propsIt = feature.find("properties");
        const json& props = propsIt != feature.end() && propsIt->is_object() ? *propsIt : kNoProperties;

        Building building;
        building.type = "Footprint";
        building.lod = "1";
        building.lodsAvailable = {"1"};
        if (auto id = feature.find("id"); id != feature.end() && !id->is_null()) building.id = io::propertyText(*id);
        else if (props.contains("id")) building.id = io::propertyText(props["id"]);
        else building.id = "feature " + std::to_string(i);
        for (const auto& [key, value] : props.items())
            if (!value.is_null()) building.attributes[key] = io::propertyText(value);

        std::optional<double> height;
        if (props.contains("height")) height = io::numberOrNumericText(props["height"]);
        if (!height && props.contains("building:levels"))
            if (auto levels = io::numberOrNumericText(props["building:levels"])) height = *levels * options.metresPerLevel;
        if (height && !(*height > 0.0)) height.reset();
        if (height) building.sourceHeight = *height;
        else ++defaulted;
        const double h = height.value_or(options.defaultHeight);

        const json& coordinates = (*geometry)["coordinates"];
        std::vector<std::vector<std::vector<glm::dvec3>>> polygons;
        Result<void> status;
        if (!coordinates.is_array()) {
            status = makeError(ErrorCode::InvalidInput, place + ": geometry.coordinates is not an array");
        } else if (type == "Polygon") {
            auto p = readPolygon(coordinates, *positions, place + ": coordinates");
            if (p) polygons.push_back(std::move(*p));
            else status = p.error();
        } else {
            for (std::size_t k = 0; status && k < coordinates.size(); ++k) {
                auto p = readPolygon(coordinates[k], *positions, place + ": coordinates[" + std::to_string(k) + "]");
                if (p) polygons.push_back(std::move(*p));
                else status = p.error();
            }
        }
        if (!status) {
            if (!options.skipInvalid) return status.error();
            model.warnings.push_back(status.error().message + "; building skipped");
            continue;
        }
        for (const auto& rings : polygons) {
            double base = std::numeric_limits<double>::infinity();
            for (const auto& p : rings[0]) base = std::min(base, p.z);
            if (props.contains("min_height"))
                if (auto minHeight = io::numberOrNumericText(props["min_height"])) base = *minHeight;
            extrude(rings, base, base + h, building);
        }
        model.buildings.push_back(std::move(building));
    }
    if (defaulted > 0)
        model.warnings.push_back(name + ": " + std::to_string(defaulted) +
                                 " footprints have neither height nor building:levels; " +
                                 std::to_string(options.defaultHeight) + " m used");
    moveToLocalOrigin(model);
    triangulateModel(model);
    return model;
}

Result<CityModel> readGeoJsonFootprints(const std::filesystem::path& path, const FormatReadOptions& options) {
    auto text = io::readWholeFile(path);
    if (!text) return text.error();
    return readGeoJsonFootprintsFromString(*text, path.filename().string(), options);
}

} // namespace citylod
