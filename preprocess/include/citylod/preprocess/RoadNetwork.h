#pragma once
// Road network input: GeoJSON LineStrings / MultiLineStrings and OSM XML ways with a `highway` tag, into
// CityModel::roads (Road in CityModel.h). The readers return a CityModel with roads and no buildings, in
// the CRS and local frame given by RoadReadOptions, so roads can be laid over a building model read
// separately: pass that model's epsg and origin and append the roads.
//
// Highway classes (OSM `highway=*`), the hierarchy level used to build road cells (0 = arterial, larger =
// finer) and the default width in metres when the source gives none (docs/formats.md repeats this table):
//
//   highway                                  RoadClass    hierarchy  width
//   motorway / trunk                         Motorway/Trunk   0       25 / 20
//   motorway_link / trunk_link               Motorway/Trunk   0        8
//   primary                                  Primary          1       14
//   secondary                                Secondary        1       12
//   primary_link / secondary_link            Primary/Secondary 1       7
//   tertiary (tertiary_link: 6 m)            Tertiary         2       10
//   residential, unclassified, road          Residential      3        7
//   living_street                            Residential      3        6
//   pedestrian                               Other            3        6
//   service                                  Service          3        4.5
//   track                                    Service          4        3
//   footway, cycleway, path, steps,          Other            4        2.5
//   bridleway, corridor, platform, busway
//   anything else that is a built way        Other            4        3
//   proposed, construction, abandoned,       not a road: skipped, counted in
//   disused, razed, raceway, no              skippedObjects["highway=<value>"]
//
// Width: the `width` tag in metres ("14", "14.5", "14 m") when it parses, else `lanes` x 3.25 m for
// classes of hierarchy <= 3, else the table.
//
// Coordinates: GeoJSON is lon/lat (RFC 7946; a legacy `crs` member naming another EPSG code means the
// coordinates are already in that CRS), OSM nodes are lat/lon. Lon/lat is projected with PROJ to
// options.targetEpsg, else to the UTM zone (WGS 84, EPSG:326zz / 327zz) of the first coordinate. The
// returned model's epsg is that CRS and its origin is options.origin, else the centre of the roads'
// projected bounding box rounded to whole metres.

#include "citylod/core/Result.h"
#include "citylod/preprocess/CityModel.h"

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace citylod {

struct RoadClassInfo {
    RoadClass roadClass = RoadClass::Other;
    int hierarchy = 4;
    double width = 3.0;  // metres
};

// The table above; nullopt for values that are not roads (proposed, construction, ...).
std::optional<RoadClassInfo> roadClassFromHighway(std::string_view highway);

// "motorway", "residential", ... for messages and JSON.
std::string_view toString(RoadClass roadClass);

struct RoadReadOptions {
    std::optional<int> targetEpsg;        // metric CRS to project lon/lat into (default: UTM zone)
    std::optional<glm::dvec3> origin;     // local origin in that CRS (default: centre of the roads)
    bool skipInvalid = false;             // drop a bad feature / way with a warning instead of failing
};

// GeoJSON FeatureCollection (or a single Feature) of LineString / MultiLineString features with a
// `highway` property. Features without `highway`, or of other geometry types, are counted in
// skippedObjects. Road::name from `name`, Road::highway the tag value. A MultiLineString gives one Road
// per line. Errors name the feature index (and its id when present) and the coordinate.
Result<CityModel> readRoadsGeoJson(const std::filesystem::path& path, const RoadReadOptions& options = {});
Result<CityModel> readRoadsGeoJsonFromString(std::string_view text, const std::string& name,
                                             const RoadReadOptions& options = {});

// OSM XML (<osm> with <node id lat lon> and <way> with <nd ref> and <tag k v>): every way with a
// `highway` tag becomes a Road. A way referring to a node that is not in the file is an error (with
// skipInvalid: the missing nodes are dropped and the way kept if 2 points remain). Errors carry the line.
Result<CityModel> readRoadsOsm(const std::filesystem::path& path, const RoadReadOptions& options = {});
Result<CityModel> readRoadsOsmFromString(std::string_view text, const std::string& name,
                                         const RoadReadOptions& options = {});

} // namespace citylod
