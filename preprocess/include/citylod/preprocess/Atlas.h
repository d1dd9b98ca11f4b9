#pragma once
// One texture atlas per node (stb_rect_pack), sized for the distance the node is drawn from.
//
// Each patch of the mesh (one source surface's texture, or a flat colour) maps into a rectangle: the texel
// bounding box of its UVs in the source image. UVs outside [0,1] (repeating textures) are BAKED: the
// rectangle covers the whole repeated range, sampled with wrap-around, so the atlas needs no repeat mode.
// Because the source repeats, a patch's UVs may be shifted by whole periods without changing what it shows:
// each patch is shifted so its box starts in [0,1), and patches of one image whose shifted boxes overlap
// share one rectangle (the walls of a building that all repeat one facade texture bake it once, not once
// per wall), as long as the shared box is no larger than the boxes apart.
// Sampling: each rectangle reads one bilinear sample per texel from the level of the source's box-filtered
// mip chain (MipCache) whose texel spacing is nearest below the rectangle's scale, so a downscaled bake
// neither aliases nor pays for supersampling.
// Scale: a node that is refined once it covers τ pixels never shows more than ~(τ·k)² texels, so all
// rectangles together are scaled down to texelBudget (0: no budget, e.g. leaves); one rectangle never
// exceeds maxRegionSide; the atlas never exceeds maxSide² (rectangles shrink until they fit). Rectangles
// that would be smaller than minRegionSide, and patches without a usable image (missing files), become
// flat-colour cells (the image's mean colour, or the material's). Every rectangle is padded by `padding`
// texels of edge extrusion so mip levels do not bleed between neighbours.
// UVs of the result are atlas coordinates with (0,0) at the image's top-left (glTF).

#include "citylod/core/Image.h"
#include "citylod/preprocess/Hlod.h"

#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

namespace citylod {

struct AtlasOptions {
    int maxSide = 4096;
    std::size_t texelBudget = 0;
    int maxRegionSide = 1024;
    int minRegionSide = 3;
    int padding = 4;
};

struct AtlasResult {
    Image image;                      // RGB, sRGB-encoded; empty when the mesh is empty
    std::vector<glm::vec2> uvs;       // per vertex, atlas space, top-left origin
    std::size_t texturedRegions = 0;  // rectangles baked from images
    std::size_t flatCells = 0;        // flat colour cells
    double scale = 1.0;               // common scale applied to the texel rectangles
    std::vector<int> missingTextures; // texture indices whose images could not be used
};

// texelBudgetForPixels(τ, k) = (τ·k)²: the most texels a node drawn at ≤ τ·k pixels can show.
std::size_t texelBudgetForPixels(double tau, double k);

// Box-filtered mip chains of source images, built once per image on first use and shared by all nodes of a
// build (thread-safe). Keys are the images' addresses: TexturePool keeps decoded images at fixed addresses
// while the pool lives, so a cache must not outlive the pool whose images it has seen.
class MipCache {
public:
    // levels[0] is `source` as RGB; each next level halves width and height (at least 1) by 2x2 box
    // filtering, down to 1x1.
    const std::vector<Image>& levels(const Image& source);

private:
    std::mutex mutex_;
    std::unordered_map<const Image*, std::shared_ptr<const std::vector<Image>>> chains_;
};

// The chain MipCache::levels builds (exposed for tests).
std::vector<Image> buildMipChain(const Image& source);

// mips: a cache shared across calls (nullptr: a private one for this call).
AtlasResult buildAtlas(const NodeMesh& mesh, const TexturePool& textures, const AtlasOptions& options = {},
                       MipCache* mips = nullptr);

// Encodes a grey, RGB or RGBA image (alpha dropped) as baseline JPEG in memory (libjpeg-turbo), quality 1..100.
// Errors: an empty image, another channel count, or a libjpeg failure (its message included).
Result<std::vector<std::uint8_t>> encodeJpeg(const Image& image, int quality = 85);

} // namespace citylod
