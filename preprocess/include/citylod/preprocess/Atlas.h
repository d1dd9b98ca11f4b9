#pragma once
// One texture atlas per node (stb_rect_pack), sized for the distance the node is drawn from.
//
// Each patch of the mesh (one source surface's texture, or a flat colour) becomes a rectangle: the texel
// bounding box of its UVs in the source image. UVs outside [0,1] (repeating textures) are BAKED: the
// rectangle covers the whole repeated range, sampled with wrap-around, so the atlas needs no repeat mode.
// Scale: a node that is refined once it covers τ pixels never shows more than ~(τ·k)² texels, so all
// rectangles together are scaled down to texelBudget (0: no budget, e.g. leaves); one rectangle never
// exceeds maxRegionSide; the atlas never exceeds maxSide² (rectangles shrink until they fit). Rectangles
// that would be smaller than minRegionSide, and patches without a usable image (missing files), become
// flat-colour cells (the image's mean colour, or the material's). Every rectangle is padded by `padding`
// texels of edge extrusion so mip levels do not bleed between neighbours.
// UVs of the result are atlas coordinates with (0,0) at the image's top-left (glTF).

#include "citylod/core/Image.h"
#include "citylod/preprocess/Hlod.h"

#include <string>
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

AtlasResult buildAtlas(const NodeMesh& mesh, const TexturePool& textures, const AtlasOptions& options = {});

// Encodes an RGB/RGBA image as baseline JPEG in memory.
Result<std::vector<std::uint8_t>> encodeJpeg(const Image& image, int quality = 85);

} // namespace citylod
