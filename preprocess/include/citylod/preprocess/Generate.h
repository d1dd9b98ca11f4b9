#pragma once
// citylod generate: a reproducible procedural city district (streets, blocks, parcels, buildings with
// roofs, landmarks, interiors, per-neighbourhood textures) written as CityJSON 2.0 (+ CityJSONSeq) and
// roads as GeoJSON.
//
// Pipeline (each step a plain function, all deterministic in the seed):
//   planDistrict      street network (recursive split of the district: arterials -> collectors -> local
//                     streets, one diagonal avenue, all bent by a smooth warp so long streets curve), blocks,
//                     parcels, one building per used parcel (footprint, zone, style, heights, roof), landmarks
//   buildFeature      the CityJSON objects of one building: the Building solid (ground, walls, roofs) and,
//                     when planned, its interior (storeys, rooms, interior walls, slabs) and detail (window
//                     openings, ledges)
//   makeTextures      shared facade/roof images per neighbourhood style (UVs per building)
//   generateDistrict  all of the above, streamed to files in bounded memory
//
// Reproducibility: the same config gives byte-identical files. Random numbers come from our own
// xoshiro256** seeded per building from (seed, building index), never from std distributions (which
// differ between standard libraries), so parallel generation does not depend on thread scheduling.
//
// Frames: local metres, x east, y north, z up, ground at z = 0, district centred on (0, 0). The CRS is
// EPSG:32633 (WGS 84 / UTM zone 33N, metric); `origin` places the local origin in it (default: Vienna,
// E 601000 N 5340000). Heights are metres above the (flat) local ground.

#include "citylod/core/Image.h"
#include "citylod/core/Result.h"
#include "citylod/core/Semantics.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace citylod::gen {

struct GenerateConfig {
    std::size_t buildings = 1000;  // exact number of Building objects written (landmarks included)
    std::uint64_t seed = 1;
    bool detail = false;       // window openings (recessed panes + reveals) and ledges as geometry
    int interiors = 8;         // buildings that get storeys, rooms, interior walls and slabs (clamped to N)
    bool seq = false;          // also write city.city.jsonl; automatic when buildings > seqThreshold
    std::size_t seqThreshold = 20000;
    int epsg = 32633;
    glm::dvec2 origin{601000.0, 5340000.0};  // CRS coordinates of the local origin
    int textureSize = 256;     // side of each generated texture image (pixels)
};

// ---- plan -------------------------------------------------------------------------------------------

enum class StreetClass : std::uint8_t { Arterial, Collector, Local };
std::string_view toString(StreetClass c);  // "arterial", "collector", "local"
std::string_view highwayTag(StreetClass c); // OSM-style: "primary", "secondary", "residential"

struct Street {
    std::vector<glm::dvec2> points;  // local frame, >= 2, densified every ~8 m (curved by the warp)
    StreetClass cls = StreetClass::Local;
    double width = 9.0;              // carriageway width, metres; buildings keep >= width/2 + 2 m away
    std::string name;
};

// Neighbourhood zones; each has one texture style of the same index (styles 0..4), landmarks use 5.
enum class Zone : std::uint8_t { Downtown, Historic, Garden, Suburb, Industrial };
constexpr int kZoneCount = 5;
constexpr int kLandmarkStyle = 5;
constexpr int kStyleCount = 6;
std::string_view toString(Zone z);
std::string_view styleName(int style);  // "downtown", ..., "landmark"

enum class FootprintShape : std::uint8_t { Rectangle, LShape, UShape, Courtyard, Rotated, Circle };
enum class RoofShape : std::uint8_t { Flat, Shed, Gabled, Hipped, Mansard, Pyramid, Dome };
std::string_view toString(FootprintShape s);
std::string_view toString(RoofShape r);

struct PlannedBuilding {
    std::string id;  // "B000042"
    Zone zone = Zone::Suburb;
    int style = 0;
    FootprintShape shape = FootprintShape::Rectangle;
    RoofShape roof = RoofShape::Flat;
    // Local frame. [0] is the outer ring (counter-clockwise from above), the rest holes (clockwise).
    std::vector<std::vector<glm::dvec2>> footprint;
    // The building's rectangle frame: `axis` (unit) runs along the long side `width` >= `depth`; the
    // footprint lies inside the width x depth rectangle centred on `center`. Pitched roofs use it.
    glm::dvec2 center{0.0}, axis{1.0, 0.0};
    double width = 0.0, depth = 0.0;
    double eaveHeight = 0.0;   // top of the walls
    double roofHeight = 0.0;   // ridge / apex above the eaves (0 for flat roofs)
    double storeyHeight = 3.0;
    int storeys = 1;
    bool landmark = false;
    bool interiors = false;
    int roofVariant = 0;       // which of the style's two roof images
    std::uint64_t seed = 0;    // per-building stream for geometry details
    double totalHeight() const { return eaveHeight + roofHeight; }
};

struct DistrictPlan {
    GenerateConfig config;
    double extent = 0.0;  // side of the square district, metres
    std::vector<Street> streets;
    std::vector<std::vector<glm::dvec2>> blocks;   // buildable block areas (street buffers removed)
    std::vector<std::vector<glm::dvec2>> parcels;  // every parcel, used or left empty
    std::vector<PlannedBuilding> buildings;        // exactly config.buildings
};

// Landmarks are >= 5x (planned 5.8..8.5x) taller than the mean total height of the non-landmark
// buildings whose centres lie within this radius (twice it when there are fewer than 3 such).
constexpr double kLandmarkNeighbourRadius = 200.0;
// Every footprint vertex and edge keeps at least width/2 + this from every street centreline.
constexpr double kStreetClearance = 2.0;

// Fails with InvalidInput for buildings == 0 or > 5,000,000.
Result<DistrictPlan> planDistrict(const GenerateConfig& config);

// ---- geometry of one building -------------------------------------------------------------------------

struct GenSurface {
    // Planar polygon: [0] outer ring, counter-clockwise seen from outside the solid; holes clockwise.
    std::vector<std::vector<glm::dvec3>> rings;
    SemanticClass semantic = SemanticClass::Other;
    int material = -1;  // index into materialTable()
    int texture = -1;   // index into the texture list of makeTextures(); uvs then has the rings' shape
    std::vector<std::vector<glm::dvec2>> uvs;
};

struct GenObject {
    std::string id;
    std::string type;  // CityJSON type: Building, BuildingRoom, BuildingStorey, BuildingConstructiveElement, ...
    std::string parent;
    std::vector<std::string> children;
    // Attributes as (name, JSON text of the value), written verbatim in this order.
    std::vector<std::pair<std::string, std::string>> attributes;
    // Closed shells: one -> CityJSON "Solid", several -> "MultiSolid", none -> no geometry.
    std::vector<std::vector<GenSurface>> solids;
    std::string lod = "2";
};

// The Building first, then its children in a fixed order.
std::vector<GenObject> buildFeature(const DistrictPlan& plan, std::size_t buildingIndex);

// ---- appearance -------------------------------------------------------------------------------------

struct MaterialDef {
    std::string name;
    glm::vec3 diffuse{0.8f};
    float transparency = 0.0f;
};
const std::vector<MaterialDef>& materialTable();
// Material index for a style's walls / roofs, and for fixed ones.
int wallMaterial(int style);
int roofMaterial(int style);
int groundMaterial();
int glassMaterial();
int interiorMaterial();

enum class TextureKind : std::uint8_t { Facade, Roof };
struct StyleTexture {
    std::string file;  // relative to the output folder, e.g. "textures/historic_roof_0.png"
    int style = 0;
    TextureKind kind = TextureKind::Facade;
    int variant = 0;
    Image image;       // RGB
    // What one image covers in metres (facades: 2 window bays x 2 storeys; roofs: a square of tiles).
    // UVs are metres / size and wrap (CityJSON wrapMode "wrap").
    glm::dvec2 metres{6.0, 6.0};
};
// Index into makeTextures()' list.
int facadeTexture(int style);
int roofTexture(int style, int variant);  // variant 0 or 1
std::vector<StyleTexture> makeTextures(const GenerateConfig& config);

// ---- files --------------------------------------------------------------------------------------------

struct GenerateSummary {
    std::size_t buildings = 0, landmarks = 0, withInteriors = 0, cityObjects = 0, vertices = 0,
                surfaces = 0, textures = 0, streets = 0, parcels = 0;
    double extent = 0.0;
    std::map<std::string, std::size_t> objectsByType, roofs, footprints, styles, streetsByClass;
    bool wroteSeq = false;
    std::vector<std::string> files;  // relative to the output folder
};

// Writes into outDir (created when missing):
//   city.json          CityJSON 2.0: transform, metadata (referenceSystem EPSG, extent), semantics,
//                      materials, textures (appearance + vertices-texture); streamed, never held as a DOM
//   city.city.jsonl    CityJSONSeq (config.seq or buildings > seqThreshold): header line, then one
//                      CityJSONFeature per building with its own vertices and appearance subset
//   roads.geojson      LineStrings with highway, class, width, name; "crs" member names EPSG:32633
//   textures/*.png     shared per-style images
//   summary.json       counts (no timings, so reruns stay byte-identical)
// Every file is written to a temporary name and renamed when complete. Logs progress every 10%.
Result<GenerateSummary> generateDistrict(const GenerateConfig& config, const std::filesystem::path& outDir);

} // namespace citylod::gen
