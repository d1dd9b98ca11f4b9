#pragma once
// What a GpuModel holds: GL objects per primitive and per texture. Internal to the renderer.

#include "../gl/Buffer.h"
#include "../gl/Texture.h"
#include "../gl/VertexArray.h"
#include "citylod/engine/OcclusionBuffer.h"
#include "citylod/engine/Renderer.h"

#include <vector>

namespace citylod {

struct GpuPrimitive {
    gl::VertexArray vao;
    // Interleaved floats (kPreparedVertexFloats): position(3) normal(3) uv(2) semantic(1) capable(1:
    // kCapOpen/Outward/Inward) flatColor(1: -1 samples the texture; else the sRGB colour of a point-UV
    // triangle as the integer r·65536 + g·256 + b, exact in a float).
    gl::Buffer vertices;
    gl::Buffer indices;   // uint32
    GLsizei indexCount = 0;
    glm::dvec3 origin{0.0};
    glm::vec4 baseColor{1.0f};
    int texture = -1;  // index into GpuModel::Impl::textures
    bool doubleSided = false;
    bool anyCapable = false;  // some vertex belongs to a closed feature (section passes skip it otherwise)
    bool anyInward = false;   // some closed feature faces inward (its stencil pass runs with swapped ops)
};

constexpr std::size_t kPreparedVertexFloats = 11;

// PreparedModel's CPU data, one entry per GpuPrimitive / gl::Texture to be.
struct PreparedPrimitive {
    std::vector<float> interleaved;  // the GpuPrimitive::vertices layout
    std::vector<std::uint32_t> indices;
    glm::dvec3 origin{0.0};
    glm::vec4 baseColor{1.0f};
    int texture = -1;
    bool doubleSided = false;
    bool anyCapable = false;
    bool anyInward = false;
    std::size_t triangles = 0;
};

struct PreparedModel::Impl {
    std::vector<PreparedPrimitive> primitives;
    std::vector<std::vector<Image>> textures;  // RGBA mip chains, finest kept level first
    std::size_t trimmedLevels = 0;             // leading levels left out, over all textures
    Box3 bounds;
    OccludeeTree occludees;  // occludeeTreeSortingIndices (OccludeeTree.h): `primitives` indices are sorted by it
    std::size_t closedFeatures = 0, openFeatures = 0;
    std::size_t bytes = 0;
};

// RGBA8 sRGB mip chain of `image` (1-4 channels): level 0 expanded to RGBA, then each level the 2x2 box
// average of the one above in linear light (alpha linearly), sizes max(1, floor(size / 2)) as GL's.
std::vector<Image> srgbMipChain(const Image& image);

// The renderer's display encoding: colours leave the mesh shader as linear^(1/kDisplayGamma). Its
// textures are stored in that encoding (GL_RGBA8, sampled as they are), not as sRGB: since
// (albedo * light)^(1/g) = albedo^(1/g) * light^(1/g), the plain variant multiplies a raw texel by a light
// the vertex stage encoded and needs no decode, no per-fragment lighting and no pow per fragment
// (docs/benchmarks.md, session 13). The fog variant decodes with pow(texel, kDisplayGamma).
constexpr double kDisplayGamma = 2.2;
// Re-encodes the RGB bytes of an RGBA8 sRGB image in the display encoding (alpha unchanged), by table.
void encodeSrgbForDisplay(Image& image);

struct GpuModel::Impl {
    std::vector<GpuPrimitive> primitives;
    std::vector<gl::Texture> textures;
    std::size_t triangles = 0;
    std::size_t bytes = 0;
    Box3 bounds;
    OccludeeTree occludees;
    std::size_t closedFeatures = 0, openFeatures = 0;  // closedFeatureVertices (Section.h)
};

} // namespace citylod
