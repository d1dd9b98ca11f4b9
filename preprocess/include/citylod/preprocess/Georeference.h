#pragma once
// Georeferencing a build: the root transform of the tileset, from the model's local frame (metres,
// x east, y north, z up: source CRS coordinates minus CityModel::origin) to ECEF on WGS84 (EPSG:4978),
// the frame CesiumJS and every 3D Tiles client place tilesets in.
//
// With PROJ, an anchor point (the centre of the model's footprint, where the map is exact) and points
// 100 m either side of it along each local axis go from the source CRS (EPSG:<model.epsg>) to WGS84
// lon/lat (EPSG:4326), then with the height to ECEF (EPSG:4979 -> EPSG:4978). The transform's linear
// part is the central differences (the Jacobian of CRS -> ECEF at the anchor): the east-north-up frame
// there times the grid's meridian convergence and scale factor; its translation makes the anchor land
// on PROJ's ECEF position. So CRS coordinates land where PROJ puts them, horizontally to centimetres
// across several kilometres; the frame is a tangent plane, so heights d metres from the anchor rise by
// about d^2 / (2 R): 0.08 m at 1 km, 2 m at 5 km.
// Heights are taken as ellipsoidal (geoid undulation is not applied: no geoid grids offline), which moves
// a model vertically by the local undulation (tens of metres) but not horizontally.
// glTF content stays y-up: 3D Tiles clients rotate glTF y-up to z-up before the tile transforms, so the
// root transform is the z-up local -> ECEF map and nothing else.

#include "citylod/core/Result.h"
#include "citylod/preprocess/CityModel.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace citylod {

enum class TilesetFrame : std::uint8_t {
    Auto,   // Ecef when the model's CRS is known, else Local
    Ecef,   // georeferenced; an error when the CRS is unknown
    Local,  // no root transform: the tileset frame is the model's local frame
};

// "auto", "ecef" or "local"; nullopt otherwise.
std::optional<TilesetFrame> tilesetFrameFromName(const std::string& name);

struct Georeference {
    glm::dmat4 rootTransform{1.0};   // local model frame -> tileset frame (ECEF when geocentric)
    bool geocentric = false;
    double longitude = 0.0, latitude = 0.0, height = 0.0;  // the origin: degrees, metres (geocentric only)
    double convergenceDegrees = 0.0;  // angle from true east to the grid's x axis, counter-clockwise
    double scaleFactor = 1.0;         // metres on the ellipsoid per grid metre (horizontal)
    std::string note;                 // why the frame is local, for the build log (empty when geocentric)
};

// The georeference of a model with CRS `epsg` (a projected, metric CRS) and local origin `origin` (in that
// CRS). Errors: Ecef with no EPSG code (InvalidInput, says to pass --frame local); PROJ not knowing the
// code or failing to transform (Unsupported); a geographic (lon/lat) CRS (InvalidInput).
// `anchor` is in the local frame (CRS - origin). `longitude`, `latitude`, `height` report where the local
// origin (0, 0, 0) lands.
Result<Georeference> georeference(std::optional<int> epsg, const glm::dvec3& origin, TilesetFrame frame,
                                  const glm::dvec3& anchor = glm::dvec3(0.0));
// The anchor is the centre of the model's bounding box at the origin's height (z = 0).
Result<Georeference> georeference(const CityModel& model, TilesetFrame frame);

// PROJ: a point in EPSG:<epsg> to WGS84 longitude, latitude (degrees) and height (z unchanged).
Result<glm::dvec3> projectToLonLat(int epsg, const glm::dvec3& p);

} // namespace citylod
