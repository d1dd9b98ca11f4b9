#pragma once
// City model readers: one per input format, each producing a CityModel (see CityModel.h for frames and
// units) or an Error whose message names the file, the place in it (JSON pointer, line, object id) and
// the reason. readCityModel() picks the reader from the file's extension and first bytes.
//
// Safety contract shared by every reader: hostile input (truncated, corrupted, out-of-range indices,
// non-finite numbers, deep nesting) gives an Error, never a crash, hang or out-of-bounds read. With
// ReadOptions::skipInvalid a bad city object is dropped with one warning in CityModel::warnings instead.
// Texture paths resolve relative to the input file's folder; absolute paths, paths escaping that folder
// ("..") and URLs are refused with a warning (the reader never touches the network); a missing image is
// kept as a TextureEntry with exists = false and warned once, so the surface draws in a flat colour.

#include "citylod/core/Result.h"
#include "citylod/preprocess/CityModel.h"

#include <filesystem>
#include <functional>
#include <string>

namespace citylod {

struct ReadOptions {
    // LoD chosen per building when the source offers several: "highest" (default), "lowest", or an exact
    // LoD such as "2.2" or "1". A building without the exact LoD falls back to its highest one (one
    // summary warning says how many did).
    std::string lod = "highest";
    // Drop a city object that fails validation (with a warning) instead of failing the whole read.
    bool skipInvalid = false;
    // Triangulate every surface after reading (triangulateModel); surfaces that cannot be triangulated
    // are dropped with a warning. Off only for tests and tools that want the raw polygons.
    bool triangulate = true;
    // CityJSON transportation objects (Road, Railway, TransportSquare, Waterway) become the road network:
    // the outline of each of their surfaces (highest LoD, projected on the ground) is added to
    // CityModel::roads as a closed polyline (hierarchy 3, width 0), so a file that models its streets as
    // surfaces (e.g. Delft) brings its own road cells. They are still counted in skippedObjects.
    bool transportationAsRoads = true;
};

enum class CityFormat { Unknown, CityJson, CityJsonSeq, CityGml, Gltf, Obj, GeoJson, OsmXml };

const char* toString(CityFormat format);

// Format from the extension (".json", ".city.json", ".jsonl", ".city.jsonl", ".gml", ".xml", ".gltf",
// ".glb", ".obj", ".geojson", ".osm") and, for ambiguous ones (.json, .xml), the first bytes: a JSON
// object whose "type" is "CityJSON", "CityJSONFeature" or "FeatureCollection". Unknown when unreadable.
CityFormat detectCityFormat(const std::filesystem::path& path);

// Reads any supported city format. Unsupported (with the format's name) for formats whose reader is
// not built in yet; NotFound when the file does not exist.
Result<CityModel> readCityModel(const std::filesystem::path& path, const ReadOptions& options = {});

// ---- CityJSON 1.1 / 2.0 (also 1.0 files, whose lods are numbers and whose vertices may be floats) ----
//
// Buildings: every object of the building family (Building, BuildingPart, BuildingInstallation,
// BuildingStorey, BuildingRoom, BuildingUnit, BuildingConstructiveElement, BuildingFurniture) without a
// building-family parent becomes one Building; its descendants (children/parents) are merged into it
// (Building::partIds lists them, each gets a Volume, and its surfaces point at that volume). Every other
// object is counted by type in CityModel::skippedObjects (its geometry is still validated).
// Geometry: MultiSurface, CompositeSurface, Solid (all shells; inner shells too), MultiSolid,
// CompositeSolid and GeometryInstance (template vertices transformed by transformationMatrix, a
// row-major 4x4, then offset by the reference point). MultiPoint / MultiLineString give no surfaces.
// Coordinates: vertex * transform.scale + transform.translate, then minus CityModel::origin, which is
// the floor of the smallest vertex coordinate (so local coordinates are small and non-negative).
// CRS: metadata.referenceSystem; the EPSG code is parsed from ".../EPSG/0/7415" or "EPSG:7415".
// Appearance: the first material theme and the first texture theme (in the object's order of themes)
// are used; every theme's indices are validated.
Result<CityModel> readCityJson(const std::filesystem::path& path, const ReadOptions& options = {});

// Same, from text already in memory; `name` stands for the file in messages and `baseDir` is where
// relative texture paths resolve (empty: textures are recorded as missing).
Result<CityModel> readCityJsonText(std::string_view text, const std::string& name,
                                   const std::filesystem::path& baseDir, const ReadOptions& options = {});

// ---- CityJSONSeq (.city.jsonl) ----
//
// The first JSON value is the CityJSON header (transform, CRS, appearance, geometry-templates); every
// following value is a CityJSONFeature whose "id" must name one of its CityObjects. Values are read one
// at a time (one per line normally; a pretty-printed value spanning lines is accepted), so memory holds
// one feature plus the appearance entries seen so far, whatever the file's size. A file starting with a
// feature (no header) is read with an identity transform. CityModel::origin is the floor of the header's
// transform.translate (the first feature's smallest vertex without one), fixed before any feature.
//
// onBuilding is called once per building, in file order, with the building triangulated (if asked) and
// `context`: the model read so far without buildings (materials, textures, CRS, origin, warnings), which
// the building's material and texture indices refer to. Returning an Error stops the read with it.
using BuildingCallback = std::function<Result<void>(Building&& building, const CityModel& context)>;

// Returns the context model (no buildings) after the last feature.
Result<CityModel> readCityJsonSeq(const std::filesystem::path& path, const ReadOptions& options,
                                  const BuildingCallback& onBuilding);
// Convenience: collects every building into the returned model.
Result<CityModel> readCityJsonSeq(const std::filesystem::path& path, const ReadOptions& options = {});

} // namespace citylod
