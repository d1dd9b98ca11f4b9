#pragma once
// Readers for the city model formats other than CityJSON: CityGML, glTF/GLB as a city, OBJ+MTL and
// GeoJSON building footprints. (Roads: RoadNetwork.h. The dispatch by file type: Readers.h.)
//
// Common contract of every reader here:
//  - Returns a CityModel whose geometry is in the local frame (CityModel.h): absolute source coordinates
//    minus `origin`, metres, z up. `origin` is the centre of the data's bounding box rounded to whole
//    metres (z = 0), so a model in UTM coordinates ends up near zero and keeps sub-millimetre precision.
//  - Surfaces are triangulated with triangulateModel() (glTF: its triangles are kept as they are).
//  - An Error (InvalidInput, NotFound, Unsupported, Io) names the file, the place in it (a line number for
//    XML and text formats, a feature index or glTF object for JSON formats) and the reason. With
//    `skipInvalid` a bad building (or a bad polygon inside one) is dropped with one warning instead.
//  - Texture images are resolved relative to the input file's folder (resolveTexturePath); missing or
//    refused images are kept as TexturePool entries with exists = false and one warning each, so the
//    model still loads and draws flat.

#include "citylod/core/Result.h"
#include "citylod/preprocess/CityModel.h"

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace citylod {

enum class GltfBuildingUnit : std::uint8_t {
    Node,  // every node that has a mesh is one building (its world transform applied); id = node name
    Mesh,  // every mesh is one building, all nodes instancing it merged into it; id = mesh name
};

enum class ObjBuildingUnit : std::uint8_t {
    Auto,    // `o` statements when the file has any, else `g` groups, else the whole file
    Object,  // one building per `o` name; faces before the first `o` form a building named after the file
    Group,   // one building per `g` name (the first name when a `g` line lists several), likewise
};

struct FormatReadOptions {
    // LoD to keep per building when the source has several: "highest" (default), "lowest", or a number
    // ("2", "2.2": CityGML LoDs are integers, the part before the dot is used). A building that lacks the
    // requested LoD gets the highest one below it, else the lowest one above it.
    std::string lod = "highest";
    bool skipInvalid = false;

    GltfBuildingUnit gltfUnit = GltfBuildingUnit::Node;
    ObjBuildingUnit objUnit = ObjBuildingUnit::Auto;
    bool objYUp = false;  // OBJ files from CityJSON/3dfier tools are z-up; set for y-up exports (Blender)

    // GeoJSON footprints: metres per `building:levels` level, and the height used when a feature has
    // neither `height` nor `building:levels` (each such use is counted in one warning).
    double metresPerLevel = 3.0;
    double defaultHeight = 9.0;
    // Lon/lat GeoJSON is projected to this EPSG code when given, else to the UTM zone of the data.
    std::optional<int> targetEpsg;
};

// CityGML 2.0 and 1.0 (GML 3.1.1), buildings only: bldg:Building with its BuildingParts merged in (their
// ids in partIds, each part also a Volume of kind BuildingPart), boundary surfaces with their semantic
// class (Ground/Wall/Roof/Closure/InteriorWall/Floor/Ceiling/OuterFloor/OuterCeiling), openings (Window,
// Door), rooms (Volume kind Room; their boundary surfaces carry the room's volume index), furniture and
// installations (Volume kind Installation). Geometry from lod0..lod4 Solid / MultiSurface /
// CompositeSurface / Geometry, gml:Polygon (interior rings are holes), Triangle, OrientableSurface
// (orientation "-" reverses the rings), xlink:href to polygons defined elsewhere in the file. A polygon
// reached twice at the same LoD (e.g. by a boundary surface and by an lodNSolid's xlink) is emitted once,
// with the most specific semantic class. Appearance: app:X3DMaterial (diffuseColor, transparency,
// targets are polygons or any enclosing geometry) and app:ParameterizedTexture with TexCoordList (UVs per
// ring); the first theme that textures a polygon wins. Other city objects are counted in skippedObjects.
// CityGML 3.0 files are refused (Unsupported).
Result<CityModel> readCityGml(const std::filesystem::path& path, const FormatReadOptions& options = {});
// Same from text in memory; `name` is used in messages, `baseDir` resolves texture paths.
Result<CityModel> readCityGmlFromString(std::string_view text, const std::string& name,
                                        const std::filesystem::path& baseDir,
                                        const FormatReadOptions& options = {});

// glTF 2.0 / GLB as a city: one building per node or per mesh (options.gltfUnit). Triangle primitives
// only (strips and fans are converted, points and lines skipped with a warning); each triangle is one
// Surface of class Other (or the class in a `_SEMANTIC` vertex attribute when present, as citylod's own
// tiles carry it). y-up is turned into z-up ((x, y, z) -> (x, -z, y)); UVs are flipped to CityModel's
// bottom-left origin. Embedded images are kept encoded in the TexturePool and decoded on demand.
// Accessors, buffer views and indices are range-checked; a bad one is an Error naming it.
Result<CityModel> readGltfCity(const std::filesystem::path& path, const FormatReadOptions& options = {});

// Wavefront OBJ with its MTL libraries: buildings per options.objUnit, polygons with any number of
// vertices (v, v/vt, v//vn, v/vt/vn; negative indices count back from the latest vertex), `usemtl`
// materials (Kd, d / Tr) and `map_Kd` textures (UVs kept when every corner of a face has a `vt`).
// Semantics: Other (OBJ has none). Coordinates are taken as metres in an unknown CRS.
Result<CityModel> readObj(const std::filesystem::path& path, const FormatReadOptions& options = {});

// GeoJSON building footprints: Polygon / MultiPolygon features (other geometry types are counted in
// skippedObjects), extruded to LoD1 blocks: a ground polygon (facing down), a roof at base + height
// (facing up) and one wall quad per ring edge (facing out), with holes. Height from property `height`
// (number, or text such as "12.5" or "12.5 m"), else `building:levels` x metresPerLevel, else
// defaultHeight; the base is `min_height` when given, else the lowest z of the footprint (0 for 2D).
// Lon/lat input (RFC 7946, or a `crs` naming EPSG:4326 / CRS84) is projected to a metric CRS (see
// options.targetEpsg); a legacy `crs` member naming another EPSG code means coordinates are already in it.
Result<CityModel> readGeoJsonFootprints(const std::filesystem::path& path, const FormatReadOptions& options = {});
Result<CityModel> readGeoJsonFootprintsFromString(std::string_view text, const std::string& name,
                                                  const FormatReadOptions& options = {});

// Resolves a texture reference found in `inputFile` (an OBJ, CityGML, ...). Relative paths resolve against
// the input file's folder. Refused (entry.path empty, exists false, reason in `warning`): URLs
// ("scheme://"), absolute paths, and relative paths that escape the input folder ("../"). The returned
// entry's `exists` tells whether the file is there; a missing file also sets `warning`.
TextureEntry resolveTexturePath(const std::filesystem::path& inputFile, const std::string& reference,
                                std::string& warning);

// Moves the model into the local frame: computes the bounding box of every surface vertex (and road
// point), sets origin = its centre rounded to whole metres (z = 0) and subtracts it. Used by the readers
// above after they filled absolute coordinates.
void moveToLocalOrigin(CityModel& model);

} // namespace citylod
