#pragma once
// The 3D Tiles 1.1 tileset model (tileset.json) as a flat tile tree, with its reader and writer.
//
// Reading (readTileset) follows external tilesets (a content uri ending in ".json") and splices their
// roots in as children of the referencing tile, so the runtime sees one tree. It validates what a reader
// must rely on and rejects the rest with an Error naming the file, the JSON pointer and the reason:
//   - the file is JSON (a UTF-8 BOM is tolerated), an object, asset.version is "1.0" or "1.1";
//   - every number used is finite; box has 12 numbers, sphere 4 (radius >= 0), region 6 (west/east in
//     [-pi, pi], south <= north in [-pi/2, pi/2], minimum height <= maximum height); a bounding volume has
//     one of them; transform has 16 numbers, is affine (last row 0 0 0 1) and invertible;
//   - geometricError (tileset and every tile) is present and >= 0; refine is "REPLACE" or "ADD" exactly;
//   - children is an array of objects; content is an object with a string uri; content and contents are
//     not both present; extensions is an object of objects;
//   - every entry of extensionsRequired is one citylod understands (see knownRequiredExtensions()),
//     else Unsupported; gzip-compressed JSON and more than one content per tile are Unsupported too;
//   - implicit tiling (QUADTREE/OCTREE, subtree files, availability bitstreams) is expanded into explicit
//     tiles as the file is read, eagerly (engine/src/core/TilesetImplicit.h), within maxNodes;
//   - external tilesets: a cycle, more than maxExternalDepth nested files, more than maxTileDepth tile
//     levels or more than maxNodes tiles in total are errors (no hang or stack overflow on hostile input).
// Deliberately not checked (validator-only concerns; the meaning stays unambiguous for a reader): metadata,
// schemas, groups, statistics and properties; extensionsUsed consistency, duplicates and empty arrays;
// a child's geometricError larger than its parent's; content bounding volumes lying inside tile volumes;
// glTF/b3dm content itself (the streamer decodes content and fails only that tile).
// A root tile without refine gets REPLACE (the validator only warns about it); other tiles inherit refine.
//
// Writing (writeTileset) produces asset version 1.1 through writeFileAtomic: every tile gets an explicit
// refine, its bounding volume (citylod's builder makes boxes; volumes read as sphere or region are written
// back unchanged), geometricError, transform when not identity, content uri, and citylod extras under
// tile.extras.citylod. External tilesets read earlier are written flattened into the one file.

#include "citylod/core/Bounds.h"
#include "citylod/core/Result.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace citylod {

enum class Refine : std::uint8_t { Replace, Add };

// 3D Tiles box: centre plus three half-axis vectors (columns of halfAxes), in the tile's local frame.
struct OrientedBox {
    glm::dvec3 center{0.0};
    glm::dmat3 halfAxes{0.0};
};

// 3D Tiles region: EPSG:4979 longitude/latitude in radians and heights in metres above WGS84. Tile
// transforms do not apply to regions.
struct GeoRegion {
    double west = 0.0, south = 0.0, east = 0.0, north = 0.0;
    double minimumHeight = 0.0, maximumHeight = 0.0;
};

// 3DTILES_bounding_volume_S2: an S2 cell (64-bit id, from the hex token) between two heights above
// WGS84. Like regions, not affected by tile transforms.
struct S2Volume {
    std::uint64_t cellId = 0;
    double minimumHeight = 0.0, maximumHeight = 0.0;
};

enum class BoundingVolumeKind : std::uint8_t { Box, Sphere, Region, S2 };

struct BoundingVolume {
    BoundingVolumeKind kind = BoundingVolumeKind::Box;
    OrientedBox box;    // kind == Box
    Sphere sphere;      // kind == Sphere (local frame)
    GeoRegion region;   // kind == Region
    S2Volume s2;        // kind == S2 (used only when the tile has no box, sphere or region)
};

// citylod's own per-tile data (tile.extras.citylod). Optional on reading (foreign tilesets lack it), but
// when present all five keys are required: level, operator, sphere [x, y, z, r], buildingIds, triangleCount.
struct CitylodExtras {
    int level = 0;                         // 0 = original building, larger = coarser (DESIGN.md "Levels")
    std::string op;                        // generalization operator that made the mesh, e.g. "conflate"
    Sphere sphere;                         // tight bounding sphere in the tile's local frame (pixel metric)
    std::vector<std::string> buildingIds;  // source ids of the buildings the node's mesh represents
    std::uint64_t triangleCount = 0;
};

struct TileNode {
    std::int32_t parent = -1;              // -1 for the root
    std::vector<std::uint32_t> children;   // indices into TileTree::nodes
    BoundingVolume boundingVolume;         // in the tile's local frame (after its own transform)
    double geometricError = 0.0;           // metres
    Refine refine = Refine::Replace;       // resolved: inherited from the parent when absent
    std::string contentUri;                // relative to TileTree::baseDir, '/'-separated; empty: none
    glm::dmat4 transform{1.0};             // this tile's own transform (column-major as in the file)
    glm::dmat4 worldTransform{1.0};        // parent's worldTransform * transform
    std::optional<CitylodExtras> citylod;
};

struct TileTree {
    std::vector<TileNode> nodes;           // nodes[root] is the root; a parent precedes its children
    std::uint32_t root = 0;
    std::filesystem::path baseDir;         // folder of the root tileset.json (content uris are relative)
    std::string assetVersion = "1.1";
    double geometricError = 0.0;           // the tileset's top-level geometricError
    std::vector<std::string> extensionsRequired;  // union over the root and external files, as read
    // Maps the tileset frame (ECEF for a georeferenced tileset) to the frame worldTransform leads to.
    // Identity as read; placeInLocalFrame sets it. Regions and S2 cells (always ECEF) go through it.
    glm::dmat4 worldFromTileset{1.0};

    std::filesystem::path contentPath(std::uint32_t node) const { return baseDir / nodes[node].contentUri; }
};

struct TilesetReadOptions {
    int maxExternalDepth = 16;        // nested external tileset files below the root file
    int maxTileDepth = 512;           // tile levels in the whole tree
    std::size_t maxNodes = 20'000'000;
};

// Extensions that may appear in extensionsRequired: 3DTILES_content_gltf (glTF content in 1.0 files;
// core in 1.1), 3DTILES_bounding_volume_S2 (read and written back) and content-format extensions that
// only change how a tile's content is decoded (MAXAR_content_3tz, MAXAR_content_geojson): the tree
// reads, and the streamer fails such tiles individually, which keeps their parents drawn.
const std::vector<std::string>& knownRequiredExtensions();

Result<TileTree> readTileset(const std::filesystem::path& tilesetJson, const TilesetReadOptions& options = {});

// Parses tileset JSON text; `name` is used in error messages and `baseDir` resolves external tilesets.
Result<TileTree> parseTileset(std::string_view json, const std::string& name, const std::filesystem::path& baseDir,
                              const TilesetReadOptions& options = {});

// Moves a geocentric tileset (CesiumJS's frame: ECEF metres, as citylod's georeferenced builds and most
// foreign tilesets are) into a local east-north-up frame, so the runtime keeps its z-up metric world and
// float vertices near zero. The frame's origin is the point the root transform maps (0, 0, 0) to when
// that point lies near the WGS84 surface (citylod builds: the model origin), else the root bounding
// volume's centre when that does (regions, S2, or ECEF boxes). Then every worldTransform is premultiplied
// by the inverse ENU frame and worldFromTileset set to it. A local tileset (neither near the surface,
// e.g. built with --frame local) is left as it is and false is returned.
bool placeInLocalFrame(TileTree& tree);

// Checks the tree (indices, finite numbers, geometricError >= 0) and writes it atomically.
Result<void> writeTileset(const TileTree& tree, const std::filesystem::path& tilesetJson);
// The JSON text writeTileset would write.
Result<std::string> tilesetToJson(const TileTree& tree);

// World-frame bounding sphere of a tile: the citylod sphere when present (tighter), otherwise one that
// contains the bounding volume. Boxes and spheres go through worldTransform (a non-uniform scale grows
// the radius by the largest axis scale); regions and S2 cells are converted to WGS84 ECEF and bounded by
// sampling (a 9x9 grid on both height surfaces, padded by the largest sample spacing so the bound is
// conservative).
// `worldFromTileset` (TileTree::worldFromTileset) places regions and S2 cells, which are ECEF.
Sphere worldBoundingSphere(const TileNode& node, const glm::dmat4& worldFromTileset = glm::dmat4(1.0));
// World-frame oriented box of a box volume (worldTransform applied); nullopt for spheres and regions.
std::optional<OrientedBox> worldBoundingBox(const TileNode& node);
// S2 cell token ("89c25", trailing zeros dropped) to cell id; nullopt when it is not a valid cell.
std::optional<std::uint64_t> s2CellFromToken(const std::string& token);
std::string s2TokenFromCell(std::uint64_t cellId);
// Unit-sphere direction of the point (s, t) in [0, 1]^2 of an S2 cell (corners at 0 and 1).
glm::dvec3 s2CellPoint(std::uint64_t cellId, double s, double t);
// WGS84 geodetic (radians, metres) to ECEF metres.
glm::dvec3 geodeticToEcef(double longitude, double latitude, double height);

} // namespace citylod
