#pragma once
// Internal to TilesetRead.cpp: 3D Tiles 1.1 implicit tiling (a tile with "implicitTiling") expanded into
// explicit TileNodes when the tileset is read.
//
// Simplification, stated plainly: the whole implicit tree is expanded eagerly (every subtree file reachable
// through available child subtrees is read), where CesiumJS loads subtrees on demand. This keeps the
// runtime's one flat TileTree; it is bounded by TilesetReadOptions::maxNodes and maxTileDepth, so a
// tileset with millions of available tiles is refused with an error rather than read lazily.
//
// Supported: QUADTREE and OCTREE; box and region root volumes (S2 is Unsupported, a sphere is invalid);
// subtree files in binary ("subt" header) or JSON form; availability as a constant or a bitstream in a
// bufferView of the internal binary chunk or an external buffer file; one content template. Metadata
// (propertyTables, tileMetadata, contentMetadata, subtreeMetadata) is not read.

#include "TilesetJson.h"
#include "citylod/core/Tileset.h"

#include <filesystem>
#include <string>

namespace citylod::implicit_tiling {

struct ImplicitRoot {
    const tileset_json::Json* tiling = nullptr; // the tile's "implicitTiling" object
    std::string file;                           // tileset file, as named in messages
    std::string pointer;                        // JSON pointer of the tile, e.g. "/root"
    std::filesystem::path relDir;               // the tileset file's folder relative to TileTree::baseDir
    std::string contentTemplate;                // the content uri template as written; empty: no content
    std::string contentPointer;                 // JSON pointer of that uri (for messages)
    std::uint32_t node = 0;                     // the implicit root, already in the tree (volume, error,
                                                // refine and transforms set; no children, no content)
    int depth = 0;                              // its depth in the whole tree (for maxTileDepth)
};

// Checks the implicitTiling object and the root's volume, reads the subtrees from `tree.baseDir`, sets
// the root's content uri when its content is available and appends every available descendant tile
// (parents before children, children in Morton order): bounding volume subdivided from the root's
// (boxes split along their first two axes, or all three for OCTREE; regions split in longitude and
// latitude, and height for OCTREE), geometricError = root's / 2^level, the root's refine and world
// transform, content uri from the template with {level}, {x}, {y}, {z} substituted.
// Errors name the file and JSON pointer: the tileset file for the implicitTiling object, a template or a
// subtree that cannot be read; the subtree file for defects inside it (a bitstream shorter than its
// tiles need, a bufferView outside its buffer, a buffer file missing or short).
Result<void> expand(const ImplicitRoot& root, TileTree& tree, const TilesetReadOptions& options);

} // namespace citylod::implicit_tiling
