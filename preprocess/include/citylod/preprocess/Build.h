#pragma once
// citylod build: city model + cluster tree -> 3D Tiles 1.1 tileset (tileset.json + tiles/<node>.glb).
//
// Nodes are built bottom-up, level by level, TBB-parallel over the nodes of a level: mesh (Hlod.h), atlas
// (Atlas.h), error (sampled Hausdorff against the node's leaves), GLB (TileWriter.h), each written atomically.
// After each node a line (GLB hash, size, measured error) is appended to build-journal.txt; at the end the
// manifest (build-manifest.json: input/option fingerprint and every node's line) is written atomically and
// the journal removed. --resume recomputes the
// (cheap, deterministic) geometry but skips the atlas, error and GLB of every node whose GLB exists and
// hashes to its manifest entry, so an interrupted build finishes with the same tileset.
// tileset.json: REPLACE, box volumes in the model's local frame, geometricError (monotonic: parent >= child),
// root transform = translation to CityModel::origin in the source CRS (not ECEF: globe placement is a later
// issue), extras.citylod per tile.

#include "citylod/core/Result.h"
#include "citylod/preprocess/Atlas.h"
#include "citylod/preprocess/Clustering.h"
#include "citylod/preprocess/Georeference.h"
#include "citylod/preprocess/Hlod.h"
#include "citylod/preprocess/Readers.h"

#include <filesystem>
#include <string>
#include <vector>

namespace citylod {

struct BuildOptions {
    std::filesystem::path out;
    HlodOptions hlod;
    AtlasOptions atlas;          // texelBudget is set per node from tau and texelFactor (leaves: leafTexelBudget)
    double tau = 120.0;          // pixel threshold of refinement (DESIGN.md)
    double texelFactor = 4.0;    // k in (τ·k)² texels per non-leaf node
    // Leaves are drawn from any distance, so no pixel bound applies; this caps what baking repeated UVs
    // costs (a facade repeating a 256² texture 10 times would need 2560 texels across).
    std::size_t leafTexelBudget = 512 * 512;
    int jpegQuality = 85;
    bool resume = false;
    std::string fingerprint;     // identifies inputs + options; a resume with another one rebuilds all
    bool compareConflationModes = true;  // also run `remove` on level-1 nodes to report its boundary edges
    TilesetFrame frame = TilesetFrame::Auto;  // root transform: ECEF when the CRS is known (Georeference.h)
};

// Per cluster level. A fan-out over the tree's limit is split into k-d halves at the parent's level; those
// intermediate nodes are counted apart (kdHalves, kdTriangles), so `triangles` is what the level's cut draws.
struct LevelStats {
    int level = 0;
    std::size_t nodes = 0, triangles = 0, bytes = 0, atlasTexels = 0;
    std::size_t kdHalves = 0, kdTriangles = 0;
    double minError = 0.0, maxError = 0.0;
    int largestAtlasSide = 0;
};

struct BuildReport {
    std::vector<LevelStats> levels;
    std::size_t nodesWritten = 0, nodesResumed = 0;
    std::size_t boundaryEdgesInput = 0, boundaryEdgesCollapse = 0, boundaryEdgesRemove = 0;  // level-1 nodes
    std::size_t missingTextureWarnings = 0;
    double secondsMeshes = 0.0, secondsAtlas = 0.0, secondsError = 0.0, secondsWrite = 0.0;  // summed over threads
    double secondsWall = 0.0;
    std::filesystem::path tileset;
};

Result<BuildReport> buildTileset(const CityModel& model, const ClusterTree& tree, const BuildOptions& options);

// Reads several city files into one model (the first file's CRS and origin; the others are shifted into it
// and must have the same EPSG code when they have one).
Result<CityModel> readCityModels(const std::vector<std::filesystem::path>& paths, const ReadOptions& options);

// 64-bit FNV-1a of bytes, as 16 hex digits (manifest hashes).
std::string hashHex(std::span<const std::uint8_t> bytes);

} // namespace citylod
