#pragma once
// Parsing and coordinate handling shared by the GeoJSON footprint and road readers. Internal.

#include "citylod/core/Result.h"
#include "io/Projection.h"

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace citylod::io {

// Parses JSON text; a syntax error becomes "<name>: line L: <reason>".
Result<nlohmann::json> parseGeoJsonText(std::string_view text, const std::string& name);

// The features of a FeatureCollection, or the object itself when it is a single Feature. Fails when the
// root is neither, or `features` is not an array of objects.
Result<std::vector<const nlohmann::json*>> geoJsonFeatures(const nlohmann::json& root, const std::string& name);

// "features[12] (id 483167828)" for messages.
std::string featurePlace(std::size_t index, const nlohmann::json& feature);

// Turns GeoJSON positions into metric coordinates: lon/lat is projected (LonLatProjector), coordinates
// already in a declared projected CRS are passed through. epsg is the CRS of the results when known.
class GeoJsonPositions {
public:
    // Looks at the root's legacy `crs` member and the first position of the first feature. `warnings`
    // receives a line when the CRS of projected coordinates is unknown.
    static Result<GeoJsonPositions> create(const nlohmann::json& root,
                                           const std::vector<const nlohmann::json*>& features,
                                           std::optional<int> targetEpsg, const std::string& name,
                                           std::vector<std::string>& warnings);
    // A position [x, y] or [x, y, z] (z = 0 when absent); `where` names it in errors.
    Result<glm::dvec3> toMetric(const nlohmann::json& position, const std::string& where) const;
    std::optional<int> epsg() const { return epsg_; }

private:
    std::optional<LonLatProjector> projector_;
    std::optional<int> epsg_;
};

// Number or numeric text ("12.5", "12.5 m", "12,5") as a finite double; nullopt otherwise.
std::optional<double> numberOrNumericText(const nlohmann::json& value);

// Scalar property values as text (strings unquoted, numbers and booleans as JSON); nested ones as JSON.
std::string propertyText(const nlohmann::json& value);

} // namespace citylod::io
