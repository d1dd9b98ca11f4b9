// Renderer::prepare: the CPU half of an upload (no GL), so tile streaming workers do it and the render
// thread only copies bytes into buffers and textures. See PreparedModel in citylod/engine/Renderer.h.
#include "GpuModelImpl.h"
#include "citylod/engine/OcclusionBuffer.h"

#include "citylod/engine/Section.h"
#include "citylod/engine/TextureLevels.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>

#include <meshoptimizer.h>

namespace citylod {

PreparedModel::PreparedModel() : impl_(std::make_unique<Impl>()) {}
PreparedModel::~PreparedModel() = default;
PreparedModel::PreparedModel(PreparedModel&&) noexcept = default;
PreparedModel& PreparedModel::operator=(PreparedModel&&) noexcept = default;
std::size_t PreparedModel::gpuBytes() const { return impl_->bytes; }
std::size_t PreparedModel::trimmedTextureLevels() const { return impl_->trimmedLevels; }

namespace {

// sRGB transfer function (IEC 61966-2-1) in both directions, by table: 256 entries to linear, 4096 back.
struct SrgbTables {
    std::array<float, 256> toLinear{};
    std::array<std::uint8_t, 4096> fromLinear{};
    std::array<std::uint8_t, 256> toDisplay{};  // sRGB byte -> linear^(1/kDisplayGamma) byte
    SrgbTables() {
        for (int i = 0; i < 256; ++i) {
            const double c = i / 255.0;
            const double l = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
            toLinear[std::size_t(i)] = float(l);
            toDisplay[std::size_t(i)] = std::uint8_t(std::clamp(std::lround(255.0 * std::pow(l, 1.0 / kDisplayGamma)), 0L, 255L));
        }
        for (int i = 0; i < 4096; ++i) {
            const double l = (i + 0.5) / 4096.0;
            const double c = l <= 0.0031308 ? l * 12.92 : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
            fromLinear[std::size_t(i)] = std::uint8_t(std::clamp(std::lround(c * 255.0), 0L, 255L));
        }
    }
};
const SrgbTables& srgb() {
    static const SrgbTables tables;
    return tables;
}

Image toRgba(const Image& image) {
    if (image.channels == 4) return image;
    Image rgba = makeImage(image.width, image.height, 4, 255);
    const std::size_t n = std::size_t(image.width) * image.height;
    const std::uint8_t* s = image.pixels.data();
    std::uint8_t* d = rgba.pixels.data();
    for (std::size_t i = 0; i < n; ++i, s += image.channels, d += 4) {
        if (image.channels >= 3) {
            d[0] = s[0]; d[1] = s[1]; d[2] = s[2];
        } else {
            d[0] = d[1] = d[2] = s[0];
            if (image.channels == 2) d[3] = s[1];
        }
    }
    return rgba;
}

Image halve(const Image& src) {
    const SrgbTables& t = srgb();
    const int w = std::max(1, src.width / 2), h = std::max(1, src.height / 2);
    Image dst = makeImage(w, h, 4);
    for (int y = 0; y < h; ++y) {
        const int y0 = std::min(2 * y, src.height - 1), y1 = std::min(2 * y + 1, src.height - 1);
        for (int x = 0; x < w; ++x) {
            const int x0 = std::min(2 * x, src.width - 1), x1 = std::min(2 * x + 1, src.width - 1);
            const std::uint8_t* p[4] = {src.at(x0, y0), src.at(x1, y0), src.at(x0, y1), src.at(x1, y1)};
            std::uint8_t* d = dst.at(x, y);
            for (int c = 0; c < 3; ++c) {
                const float l = 0.25f * (t.toLinear[p[0][c]] + t.toLinear[p[1][c]] + t.toLinear[p[2][c]] + t.toLinear[p[3][c]]);
                d[c] = t.fromLinear[std::size_t(std::clamp(int(l * 4096.0f), 0, 4095))];
            }
            d[3] = std::uint8_t((p[0][3] + p[1][3] + p[2][3] + p[3][3] + 2) / 4);
        }
    }
    return dst;
}

} // namespace

std::vector<Image> srgbMipChain(const Image& image) {
    std::vector<Image> levels;
    if (image.empty()) return levels;
    levels.push_back(toRgba(image));
    while (levels.back().width > 1 || levels.back().height > 1) levels.push_back(halve(levels.back()));
    return levels;
}

void encodeSrgbForDisplay(Image& image) {
    if (image.channels != 4) return;
    const SrgbTables& t = srgb();
    std::uint8_t* p = image.pixels.data();
    const std::size_t n = std::size_t(image.width) * std::size_t(image.height);
    for (std::size_t i = 0; i < n; ++i, p += 4) {
        p[0] = t.toDisplay[p[0]];
        p[1] = t.toDisplay[p[1]];
        p[2] = t.toDisplay[p[2]];
    }
}

namespace {

// Level 0 of an RGBA8 sRGB chain sampled at `uv` as GL's bilinear magnification does (texel centres at
// half-integers, REPEAT wrap, filtered in linear light), back in sRGB bytes.
glm::u8vec3 sampleLevelZero(const Image& rgba, glm::vec2 uv) {
    const SrgbTables& t = srgb();
    const double x = double(uv.x) * rgba.width - 0.5, y = double(uv.y) * rgba.height - 0.5;
    const double fx = std::floor(x), fy = std::floor(y);
    const double wx = x - fx, wy = y - fy;
    const auto wrap = [](long i, int n) { return int(((i % n) + n) % n); };
    const int x0 = wrap(long(fx), rgba.width), x1 = wrap(long(fx) + 1, rgba.width);
    const int y0 = wrap(long(fy), rgba.height), y1 = wrap(long(fy) + 1, rgba.height);
    const std::uint8_t* p[4] = {rgba.at(x0, y0), rgba.at(x1, y0), rgba.at(x0, y1), rgba.at(x1, y1)};
    const double w[4] = {(1 - wx) * (1 - wy), wx * (1 - wy), (1 - wx) * wy, wx * wy};
    glm::u8vec3 out;
    for (int c = 0; c < 3; ++c) {
        double l = 0.0;
        for (int k = 0; k < 4; ++k) l += w[k] * t.toLinear[p[k][c]];
        out[c] = t.fromLinear[std::size_t(std::clamp(int(l * 4096.0), 0, 4095))];
    }
    return out;
}

// The vertex attribute of a point-UV triangle's colour: its sRGB bytes re-encoded for display (like the
// textures), packed r·65536 + g·256 + b (exact in a float).
float packFlatColor(glm::u8vec3 c) {
    const SrgbTables& t = srgb();
    c = {t.toDisplay[c.x], t.toDisplay[c.y], t.toDisplay[c.z]};
    return float((std::uint32_t(c.x) << 16) | (std::uint32_t(c.y) << 8) | c.z);
}

// Renumbers a primitive's vertices in order of first use by its index buffer (meshopt_optimizeVertexFetch),
// dropping unused ones; returns the bytes saved. Left as it is when an index is out of range (the
// reader rejects such files; this never guesses).
std::size_t orderVerticesByFirstUse(PreparedPrimitive& g) {
    const std::size_t vertexCount = g.interleaved.size() / kPreparedVertexFloats;
    if (vertexCount == 0 || g.indices.empty()) return 0;
    for (std::uint32_t i : g.indices)
        if (i >= vertexCount) return 0;
    std::vector<float> ordered(g.interleaved.size());
    const std::size_t used = meshopt_optimizeVertexFetch(ordered.data(), g.indices.data(), g.indices.size(), g.interleaved.data(),
                                                         vertexCount, kPreparedVertexFloats * sizeof(float));
    ordered.resize(used * kPreparedVertexFloats);
    const std::size_t saved = (g.interleaved.size() - ordered.size()) * sizeof(float);
    g.interleaved = std::move(ordered);
    return saved;
}

} // namespace

PreparedModel Renderer::prepare(const Scene& scene, double maxPixelsPerMetre) {
    PreparedModel prepared;
    auto& m = prepared.impl();
    std::vector<int> textureSlot(scene.textures.size(), -1);
    for (std::size_t i = 0; i < scene.textures.size(); ++i) {
        if (scene.textures[i].image.empty()) continue;
        textureSlot[i] = int(m.textures.size());
        m.textures.push_back(srgbMipChain(scene.textures[i].image));
    }
    const CapabilityReport closed = closedFeatureVertices(scene);
    m.closedFeatures = closed.closedFeatures;
    m.openFeatures = closed.openFeatures;
    std::vector<const MeshPrimitive*> sources;      // per prepared primitive
    std::vector<std::vector<glm::vec3>> extraPositions;  // per prepared primitive: positions of duplicated vertices
    std::vector<std::uint8_t> use;                  // per vertex: 1 point-UV triangles, 2 textured ones
    std::vector<std::uint32_t> duplicate;
    for (std::size_t pi = 0; pi < scene.primitives.size(); ++pi) {
        const MeshPrimitive& p = scene.primitives[pi];
        if (p.indices.empty() || p.positions.empty()) continue;
        sources.push_back(&p);
        PreparedPrimitive g;
        g.indices = p.indices;
        g.origin = p.origin;
        int sceneTexture = -1;
        if (p.material >= 0 && std::size_t(p.material) < scene.materials.size()) {
            const SceneMaterial& mat = scene.materials[std::size_t(p.material)];
            g.baseColor = mat.baseColor;
            g.doubleSided = mat.doubleSided;
            if (mat.texture >= 0 && std::size_t(mat.texture) < textureSlot.size() && !p.uvs.empty()) {
                g.texture = textureSlot[std::size_t(mat.texture)];
                if (g.texture >= 0) sceneTexture = mat.texture;
            }
        } else {
            g.baseColor = glm::vec4(0.8f, 0.8f, 0.8f, 1.0f);
        }
        const std::size_t n = p.positions.size();
        const auto writeVertex = [&](float* out, std::size_t i, float flatColor) {
            const glm::vec3 nrm = i < p.normals.size() ? p.normals[i] : glm::vec3(0, 0, 1);
            const glm::vec2 uv = i < p.uvs.size() ? p.uvs[i] : glm::vec2(0.0f);
            const std::uint8_t capable = closed.capable[pi][i];
            g.anyCapable = g.anyCapable || capable != kCapOpen;
            g.anyInward = g.anyInward || capable == kCapInward;
            out[0] = p.positions[i].x; out[1] = p.positions[i].y; out[2] = p.positions[i].z;
            out[3] = nrm.x; out[4] = nrm.y; out[5] = nrm.z;
            out[6] = uv.x; out[7] = uv.y;
            out[8] = i < p.semantics.size() ? float(p.semantics[i]) : 0.0f;
            out[9] = float(capable);
            out[10] = flatColor;
        };
        // Point-UV triangles (TextureLevels.h) get the colour GL would sample there as a vertex colour, so
        // the level they sample may be left out. A vertex shared with a textured triangle is duplicated.
        use.assign(n, 0);
        if (sceneTexture >= 0) {
            const Image& image = scene.textures[std::size_t(sceneTexture)].image;
            for (std::size_t t = 0; t + 3 <= g.indices.size(); t += 3) {
                const std::uint8_t kind = isPointUvTriangle(p, t, image.width, image.height) ? 1 : 2;
                for (int k = 0; k < 3; ++k)
                    if (g.indices[t + k] < n) use[g.indices[t + k]] |= kind;
            }
        }
        const Image* level0 = sceneTexture >= 0 ? &m.textures[std::size_t(g.texture)].front() : nullptr;
        const auto flatColorOf = [&](std::size_t i) {
            return level0 && i < p.uvs.size() ? packFlatColor(sampleLevelZero(*level0, p.uvs[i])) : -1.0f;
        };
        g.interleaved.resize(n * kPreparedVertexFloats);
        for (std::size_t i = 0; i < n; ++i)
            writeVertex(&g.interleaved[i * kPreparedVertexFloats], i, use[i] == 1 ? flatColorOf(i) : -1.0f);
        std::vector<glm::vec3> extra;
        if (sceneTexture >= 0) {
            duplicate.assign(n, UINT32_MAX);
            const Image& image = scene.textures[std::size_t(sceneTexture)].image;
            for (std::size_t t = 0; t + 3 <= g.indices.size(); t += 3) {
                if (!isPointUvTriangle(p, t, image.width, image.height)) continue;
                for (int k = 0; k < 3; ++k) {
                    const std::uint32_t v = g.indices[t + k];
                    if (v >= n || use[v] != 3) continue;
                    if (duplicate[v] == UINT32_MAX) {
                        duplicate[v] = std::uint32_t(n + extra.size());
                        extra.push_back(p.positions[v]);
                        g.interleaved.resize(g.interleaved.size() + kPreparedVertexFloats);
                        writeVertex(&g.interleaved[g.interleaved.size() - kPreparedVertexFloats], v, flatColorOf(v));
                    }
                    g.indices[t + k] = duplicate[v];
                }
            }
        }
        if (!extra.empty()) {
            extra.insert(extra.begin(), p.positions.begin(), p.positions.end());
            extraPositions.push_back(std::move(extra));
        } else {
            extraPositions.emplace_back();
        }
        g.triangles = p.triangleCount();
        m.bytes += g.interleaved.size() * sizeof(float) + g.indices.size() * sizeof(std::uint32_t);
        m.primitives.push_back(std::move(g));
    }
    // Leading levels no view of a model this small samples (TextureLevels.h), now that point-UV triangles
    // no longer read level 0.
    for (std::size_t i = 0; i < scene.textures.size(); ++i) {
        if (textureSlot[i] < 0) continue;
        std::vector<Image>& chain = m.textures[std::size_t(textureSlot[i])];
        int skip = 0;
        if (std::isfinite(maxPixelsPerMetre) && maxPixelsPerMetre > 0.0) {
            skip = unneededMipLevels(sparsestTexelsPerMetre(scene, int(i)), maxPixelsPerMetre, int(chain.size()));
            while (skip > 0 && std::min(chain[std::size_t(skip)].width, chain[std::size_t(skip)].height) < kMinTrimmedTextureSide)
                --skip;
        }
        chain.erase(chain.begin(), chain.begin() + skip);
        m.trimmedLevels += std::size_t(skip);
        for (Image& level : chain) {
            encodeSrgbForDisplay(level);  // last: the flat colours and level trimming above read sRGB
            m.bytes += level.byteSize();
        }
    }
    m.bounds = scene.bounds;
    // The occludee tree, with each index buffer sorted by its leaves so a tile can be drawn in parts.
    std::vector<OccludeeMesh> meshes;
    for (std::size_t i = 0; i < m.primitives.size(); ++i) {
        const std::span<const glm::vec3> positions =
            extraPositions[i].empty() ? std::span<const glm::vec3>(sources[i]->positions) : std::span<const glm::vec3>(extraPositions[i]);
        meshes.push_back({sources[i]->origin, positions, &m.primitives[i].indices});
    }
    m.occludees = occludeeTreeSortingIndices(meshes, scene.bounds);
    // The sort scattered each primitive's triangles over its vertex buffer (class by class, leaf by
    // leaf); vertices in order of first use again make the vertex fetch stream through memory
    // (docs/benchmarks.md, session 8: the bird's-eye camera 90 -> 71 ms on llvmpipe).
    for (PreparedPrimitive& g : m.primitives) m.bytes -= orderVerticesByFirstUse(g);
    return prepared;
}

} // namespace citylod
