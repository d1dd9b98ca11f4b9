#pragma once
// A tiny 3D Tiles 1.1 tileset for streaming and rendering tests, written with core's tileset writer and a
// minimal GLB writer: a 3-level quadtree of boxes over a 64 m x 64 m block.
//   level 2 (root): one box over the whole block, as tall as the tallest building
//   level 1: four 32 m cells, each one box over its four buildings
//   level 0: sixteen 10 m x 10 m buildings (heights 8..29 m) in 16 m cells
// Content is y-up glTF inside the z-up tileset (as 3D Tiles specifies); the root transform translates the
// block to `origin`, so tests also cover transform composition. Tile files: tiles/L<level>_<index>.glb.

#include "citylod/core/Bounds.h"
#include "citylod/core/Result.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace citylod::test {

struct BoxMesh {
    glm::dvec3 min{0.0}, max{0.0};  // z-up, tile-local metres
};

// GLB bytes of a glTF 2.0 file with one primitive holding the boxes (flat normals, uint32 indices) and one
// material of the given linear base colour. z-up input is written y-up: (x, y, z) -> (x, z, -y).
std::vector<std::uint8_t> makeBoxesGlb(const std::vector<BoxMesh>& boxes, const glm::vec3& baseColor);

// Texturing for makeBoxesGlb: every side face maps the image `repeats` times across (UVs 0..repeats);
// every top face samples the single point `roofUv` (a flat-coloured roof, as the atlas builder writes).
struct BoxTexture {
    std::string imageUri;  // relative to the GLB
    float repeats = 1.0f;
    glm::vec2 roofUv{0.0f};
};
std::vector<std::uint8_t> makeBoxesGlb(const std::vector<BoxMesh>& boxes, const glm::vec3& baseColor,
                                       const BoxTexture& texture);

struct TestTilesetOptions {
    glm::dvec3 origin{500.0, -300.0, 10.0};  // root transform translation
    int corruptLeaf = -1;   // leaf index 0..15 whose GLB is truncated to half its size
    int missingLeaf = -1;   // leaf index 0..15 whose GLB is not written
    bool rootHoldsBuildings = false;  // the root's content is all sixteen buildings (192 triangles), not one box
    // Every tile textured with tiles/texture.png (kTestTextureSize square: a 2-texel checker of white and
    // dark blue, texels (0..1, 0..1) red), side faces repeating it 16 times, roofs at the red texels'
    // point (BoxTexture): dense enough that inner tiles drop levels (TextureLevels.h), and a red that
    // survives only as a vertex colour once level 1 is left out.
    bool textured = false;
};

constexpr int kTestTextureSize = 512;

struct TestTileset {
    std::filesystem::path dir;      // holds tileset.json and tiles/
    std::filesystem::path tileset;  // dir / "tileset.json"
    Box3 worldBounds;               // every box, world frame
    std::vector<Box3> leafWorldBoxes;
    std::filesystem::path leafFile(int leaf) const { return dir / "tiles" / ("L0_" + std::to_string(leaf) + ".glb"); }
};

// Writes the tileset into `dir` (created; existing files are replaced).
Result<TestTileset> writeTestTileset(const std::filesystem::path& dir, const TestTilesetOptions& options = {});

} // namespace citylod::test
