#pragma once
// CityModel: the one in-memory city model every reader produces and every later stage (analysis,
// clustering, generalization, tiles) consumes, whatever the source format.
//
// Frames and units: coordinates are metres in a local frame, x east, y north, z up:
//     local = source CRS coordinate - CityModel::origin
// so geometry is held in doubles near zero without precision loss. `origin` is in the source CRS
// (EPSG code in `epsg` when known). Readers of lon/lat input project to a metric CRS first.
//
// Ownership: plain values, movable, no pointers between objects; cross references are indices into the
// vectors of the same CityModel (materials, textures) or of the same Building (volumes).

#include "citylod/core/Bounds.h"
#include "citylod/core/Image.h"
#include "citylod/core/Semantics.h"

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace citylod {

// One planar polygon with holes, a semantic class, and an appearance.
struct Surface {
    // rings[0] is the outer ring, the rest are holes. Each ring lists distinct vertices (the closing
    // vertex is not repeated), at least 3 of them, counter-clockwise seen from outside the solid for the
    // outer ring when the source says so (readers do not reorient).
    std::vector<std::vector<glm::dvec3>> rings;
    SemanticClass semantic = SemanticClass::Other;
    int material = -1;  // index into CityModel::materials, -1 for none
    int texture = -1;   // index into CityModel::textures, -1 for none
    // Texture coordinates, same shape as rings when texture >= 0 (else empty). (0,0) is the image's
    // bottom-left, as in CityJSON and CityGML.
    std::vector<std::vector<glm::dvec2>> uvs;
    int volume = -1;  // index into Building::volumes this surface bounds (room, wall, ...), -1 for none

    // Triangulation of the polygon, filled by triangulateSurface(): indices into the rings' vertices
    // counted in order (ring 0's vertices first, then ring 1's, ...). Empty until triangulated.
    std::vector<std::array<std::uint32_t, 3>> triangles;
};

enum class VolumeKind : std::uint8_t { BuildingPart, Storey, Room, Wall, Slab, Installation, Other };

// A volumetric feature that keeps its identity for cross-sections (seed 004): a room, a wall, a storey.
struct Volume {
    std::string id;
    VolumeKind kind = VolumeKind::Other;
    SemanticClass semantic = SemanticClass::Other;  // the class a cut through it gets
    int parent = -1;  // enclosing volume in Building::volumes (e.g. room -> storey), -1 for none
};

struct Building {
    std::string id;    // the source's identifier (CityJSON object id, gml:id, OBJ object name, ...)
    std::string type;  // source type: "Building", "BuildingPart" merged under it keeps its parent's
    std::map<std::string, std::string> attributes;  // scalar attributes as text; nested values as JSON
    std::vector<std::string> partIds;  // ids of the parts merged into this building (CityJSON children)
    std::string lod;                   // the LoD chosen for this building ("2.2", "1", ...)
    std::vector<std::string> lodsAvailable;  // every LoD the source offered
    std::vector<Surface> surfaces;     // of the building and all its parts
    std::vector<Volume> volumes;
    // Measured height and ground when the source gives them (e.g. CityJSON attributes), else NaN;
    // analysis computes its own from the geometry.
    double sourceHeight = std::numeric_limits<double>::quiet_NaN();
};

struct Material {
    std::string name;
    glm::vec3 diffuse{0.8f};   // linear RGB
    float transparency = 0.0f;
};

// Textures are resolved to files when read and decoded only on demand, so a district with thousands of
// facade images does not hold them all in memory.
struct TextureEntry {
    std::string name;             // as written in the source (for messages)
    std::filesystem::path path;   // resolved absolute path; empty when refused (URL, absolute, escape)
    bool exists = false;          // the file was found when the model was read
    // Encoded image bytes for images embedded in the source (e.g. a GLB's bufferViews), decoded on demand
    // like a file; path is then empty and exists true. Null for images in files.
    std::shared_ptr<const std::vector<std::uint8_t>> encoded;
};

class TexturePool {
public:
    int add(TextureEntry entry);
    // Index of the file texture added under this source name (TextureEntry::name), or -1. Embedded images
    // are never found: each is its own.
    int findFile(const std::string& name) const;
    std::size_t size() const { return entries_.size(); }
    const TextureEntry& entry(int index) const { return entries_.at(std::size_t(index)); }
    // Decodes the image (cached, thread-safe); an empty Image when missing or undecodable (warned once by
    // the caller). The reference stays valid as long as any copy of the pool lives.
    const Image& image(int index) const;
    std::size_t missingCount() const;

private:
    // Decoded images, shared by copies of the pool and guarded for use from worker threads.
    struct Cache;
    std::vector<TextureEntry> entries_;
    std::map<std::string, int> byName_;  // file textures by source name
    std::shared_ptr<Cache> cache_;
};

// Road classes ordered from the most important; the hierarchy level groups them for road cells.
enum class RoadClass : std::uint8_t { Motorway, Trunk, Primary, Secondary, Tertiary, Residential, Service, Other };

struct Road {
    std::vector<glm::dvec2> points;  // local frame, metres, at least 2
    RoadClass roadClass = RoadClass::Other;
    std::string highway;  // the source tag (OSM highway=..., or our generator's class name)
    double width = 6.0;   // metres, from the source or the class table
    int hierarchy = 3;    // 0 = most important (arterials) ... larger = finer streets
    std::string name;
};

struct CityModel {
    std::vector<Building> buildings;
    std::vector<Material> materials;
    TexturePool textures;
    std::vector<Road> roads;

    std::optional<int> epsg;     // CRS of `origin`, when known
    std::string crs;             // the source's CRS text (URL, srsName), for messages
    glm::dvec3 origin{0.0};      // source CRS coordinates of the local frame's origin

    // Objects the reader met but did not turn into buildings, by source type (e.g. "Road": 143).
    std::map<std::string, int> skippedObjects;
    std::vector<std::string> warnings;  // non-fatal problems, one line each (missing textures, ...)

    std::size_t surfaceCount() const;
    std::size_t triangleCount() const;  // of triangulated surfaces
    Box3 bounds() const;                // local frame
};

} // namespace citylod
