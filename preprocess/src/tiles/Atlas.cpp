// Per-node texture atlas (seed 002 §3.6 step (4): "conflate the remaining triangles and compress their
// textures"): rectangles packed with stb_rect_pack's skyline packer, repeated UVs baked, scaled to the
// node's texel budget, padded by edge extrusion, encoded as JPEG (stb_image_write). See Atlas.h.

#include "citylod/preprocess/Atlas.h"

#include <stb_image_write.h>
#include <stb_rect_pack.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace citylod {

namespace {
std::uint8_t linearToSrgb(float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    const float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
    return std::uint8_t(std::lround(s * 255.0f));
}

// Bilinear sample with wrap-around (repeat) at source pixel coordinates (pixel centres at +0.5).
glm::vec3 sampleWrap(const Image& img, double x, double y) {
    const double fx = x - 0.5, fy = y - 0.5;
    const double x0 = std::floor(fx), y0 = std::floor(fy);
    const double tx = fx - x0, ty = fy - y0;
    auto texel = [&](long xi, long yi) {
        const long w = img.width, h = img.height;
        xi = ((xi % w) + w) % w;
        yi = ((yi % h) + h) % h;
        const std::uint8_t* p = img.at(int(xi), int(yi));
        if (img.channels >= 3) return glm::vec3(p[0], p[1], p[2]);
        return glm::vec3(p[0]);
    };
    const long ix = long(x0), iy = long(y0);
    const glm::vec3 a = texel(ix, iy), b = texel(ix + 1, iy), c = texel(ix, iy + 1), d = texel(ix + 1, iy + 1);
    return glm::mix(glm::mix(a, b, float(tx)), glm::mix(c, d, float(tx)), float(ty));
}

struct Region {
    std::uint32_t patch = 0;
    bool flat = false;
    glm::u8vec3 color{0};
    const Image* image = nullptr;
    double x0 = 0, y0 = 0, w = 0, h = 0;  // source texel box of the patch's UVs
    double s = 1.0;                       // this region's scale
    int rw = 0, rh = 0;                   // atlas size without padding
    int ax = 0, ay = 0;                   // packed position of the padded rectangle
};
} // namespace

std::size_t texelBudgetForPixels(double tau, double k) {
    const double side = std::max(1.0, tau * k);
    return std::size_t(side * side);
}

Result<std::vector<std::uint8_t>> encodeJpeg(const Image& image, int quality) {
    if (image.empty() || image.channels < 1 || image.channels > 4)
        return makeError(ErrorCode::Internal, "encodeJpeg: empty image or unsupported channel count");
    std::vector<std::uint8_t> out;
    auto sink = [](void* ctx, void* data, int size) {
        auto* v = static_cast<std::vector<std::uint8_t>*>(ctx);
        const auto* b = static_cast<const std::uint8_t*>(data);
        v->insert(v->end(), b, b + size);
    };
    if (!stbi_write_jpg_to_func(sink, &out, image.width, image.height, image.channels, image.pixels.data(), quality))
        return makeError(ErrorCode::Io, "encodeJpeg: stb_image_write failed for a " + std::to_string(image.width) + "x" +
                                            std::to_string(image.height) + " image");
    return out;
}

AtlasResult buildAtlas(const NodeMesh& mesh, const TexturePool& textures, const AtlasOptions& o) {
    AtlasResult result;
    if (mesh.empty()) return result;
    const int pad = std::max(0, o.padding);
    // Per patch: the source texel box of its vertices' UVs (textured) or its flat colour.
    std::vector<Region> regions(mesh.patchTable.size());
    std::vector<bool> used(mesh.patchTable.size(), false);
    std::vector<Box3> boxes(mesh.patchTable.size());
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
        const auto p = mesh.patches[v];
        used[p] = true;
        boxes[p].extend(glm::dvec3(mesh.uvs[v].x, 1.0 - double(mesh.uvs[v].y), 0.0));  // v flipped: top-left origin
    }
    std::map<int, bool> missing;
    double texturedArea = 0.0;
    for (std::size_t p = 0; p < regions.size(); ++p) {
        if (!used[p]) continue;
        Region& r = regions[p];
        r.patch = std::uint32_t(p);
        const MeshPatch& mp = mesh.patchTable[p];
        const Image* img = nullptr;
        if (mp.texture >= 0 && std::size_t(mp.texture) < textures.size()) {
            const Image& im = textures.image(mp.texture);
            if (!im.empty()) img = &im;
            else missing[mp.texture] = true;
        }
        r.color = glm::u8vec3(linearToSrgb(mp.color.x), linearToSrgb(mp.color.y), linearToSrgb(mp.color.z));
        if (!img) {
            r.flat = true;
            continue;
        }
        r.image = img;
        r.x0 = boxes[p].min.x * img->width;
        r.y0 = boxes[p].min.y * img->height;
        r.w = std::max(1.0, (boxes[p].max.x - boxes[p].min.x) * img->width);
        r.h = std::max(1.0, (boxes[p].max.y - boxes[p].min.y) * img->height);
        texturedArea += r.w * r.h;
    }
    for (const auto& [t, unusedFlag] : missing) result.missingTextures.push_back(t);

    double scale = 1.0;
    if (o.texelBudget > 0 && texturedArea > double(o.texelBudget)) scale = std::sqrt(double(o.texelBudget) / texturedArea);
    int width = 0, height = 0;
    std::vector<std::size_t> flatOfColor;  // region index carrying each distinct flat colour
    std::vector<std::size_t> order;
    for (int attempt = 0;; ++attempt) {
        // Sizes at this scale; too small regions become flat cells of their mean colour.
        order.clear();
        std::map<std::uint32_t, std::size_t> cellOfColor;
        for (std::size_t p = 0; p < regions.size(); ++p) {
            if (!used[p]) continue;
            Region& r = regions[p];
            if (r.image) {
                r.s = std::min(scale, double(o.maxRegionSide) / std::max(r.w, r.h));
                r.flat = std::max(r.w, r.h) * r.s < double(o.minRegionSide);
                if (r.flat) {
                    glm::vec3 sum(0.0f);
                    for (int i = 0; i < 8; ++i)
                        for (int j = 0; j < 8; ++j)
                            sum += sampleWrap(*r.image, r.x0 + (i + 0.5) / 8.0 * r.w, r.y0 + (j + 0.5) / 8.0 * r.h);
                    r.color = glm::u8vec3(glm::clamp(sum / 64.0f + 0.5f, 0.0f, 255.0f));
                } else {
                    r.rw = std::max(1, int(std::ceil(r.w * r.s)));
                    r.rh = std::max(1, int(std::ceil(r.h * r.s)));
                    order.push_back(p);
                    continue;
                }
            }
            const std::uint32_t key = (std::uint32_t(r.color.x) << 16) | (std::uint32_t(r.color.y) << 8) | r.color.z;
            if (!cellOfColor.count(key)) {
                cellOfColor[key] = p;
                r.rw = r.rh = 2;
                order.push_back(p);
            }
        }
        std::vector<stbrp_rect> rects(order.size());
        double area = 0.0;
        for (std::size_t i = 0; i < order.size(); ++i) {
            rects[i].id = int(i);
            rects[i].w = regions[order[i]].rw + 2 * pad;
            rects[i].h = regions[order[i]].rh + 2 * pad;
            area += double(rects[i].w) * rects[i].h;
        }
        int side = 16;
        while (side < o.maxSide && double(side) * side < area * 1.1) side *= 2;
        side = std::min(side, o.maxSide);
        bool packed = false;
        for (; !packed; side *= 2) {
            side = std::min(side, o.maxSide);
            std::vector<stbrp_node> nodes{std::size_t(side)};
            stbrp_context ctx;
            stbrp_init_target(&ctx, side, side, nodes.data(), side);
            for (auto& r : rects) r.was_packed = 0;
            packed = stbrp_pack_rects(&ctx, rects.data(), int(rects.size())) == 1;
            if (packed || side >= o.maxSide) break;
        }
        if (packed) {
            width = height = 0;
            for (const auto& r : rects) {
                Region& g = regions[order[std::size_t(r.id)]];
                g.ax = r.x, g.ay = r.y;
                width = std::max(width, r.x + r.w);
                height = std::max(height, r.y + r.h);
            }
            // Flat regions point at the cell of their colour.
            for (std::size_t p = 0; p < regions.size(); ++p) {
                if (!used[p] || !regions[p].flat) continue;
                const auto& c = regions[p].color;
                const std::size_t cell = cellOfColor[(std::uint32_t(c.x) << 16) | (std::uint32_t(c.y) << 8) | c.z];
                regions[p].ax = regions[cell].ax, regions[p].ay = regions[cell].ay;
                regions[p].rw = regions[cell].rw, regions[p].rh = regions[cell].rh;
            }
            result.flatCells = cellOfColor.size();
            break;
        }
        scale *= 0.75;  // does not fit the cap: shrink everything and pack again
        if (attempt > 64) scale = 0.0;  // everything flat: always fits
    }
    width = (width + 3) / 4 * 4;
    height = (height + 3) / 4 * 4;
    result.scale = scale;
    result.image = makeImage(std::max(width, 4), std::max(height, 4), 3, 0);
    Image& atlas = result.image;
    for (std::size_t i = 0; i < order.size(); ++i) {
        const Region& r = regions[order[i]];
        const int samples = r.flat ? 1 : std::clamp(int(std::ceil(1.0 / r.s)), 1, 2);  // 2x2 box: cheap anti-aliasing
        if (!r.flat) ++result.texturedRegions;
        for (int y = -pad; y < r.rh + pad; ++y) {
            for (int x = -pad; x < r.rw + pad; ++x) {
                std::uint8_t* dst = atlas.at(r.ax + pad + x, r.ay + pad + y);
                if (r.flat) {
                    dst[0] = r.color.x, dst[1] = r.color.y, dst[2] = r.color.z;
                    continue;
                }
                // Edge extrusion: padding texels repeat the region's border texels.
                const int cx = std::clamp(x, 0, r.rw - 1), cy = std::clamp(y, 0, r.rh - 1);
                glm::vec3 sum(0.0f);
                for (int sy = 0; sy < samples; ++sy)
                    for (int sx = 0; sx < samples; ++sx) {
                        const double ux = (cx + (sx + 0.5) / samples) / double(r.rw) * r.w;
                        const double uy = (cy + (sy + 0.5) / samples) / double(r.rh) * r.h;
                        sum += sampleWrap(*r.image, r.x0 + ux, r.y0 + uy);
                    }
                const glm::vec3 c = glm::clamp(sum / float(samples * samples) + 0.5f, 0.0f, 255.0f);
                dst[0] = std::uint8_t(c.x), dst[1] = std::uint8_t(c.y), dst[2] = std::uint8_t(c.z);
            }
        }
    }
    result.uvs.resize(mesh.vertexCount());
    const double W = atlas.width, H = atlas.height;
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
        const Region& r = regions[mesh.patches[v]];
        if (r.flat) {
            result.uvs[v] = glm::vec2(float((r.ax + pad + 0.5 * r.rw) / W), float((r.ay + pad + 0.5 * r.rh) / H));
            continue;
        }
        const double sx = (double(mesh.uvs[v].x) * r.image->width - r.x0) / r.w;   // 0..1 across the region
        const double sy = ((1.0 - double(mesh.uvs[v].y)) * r.image->height - r.y0) / r.h;
        result.uvs[v] = glm::vec2(float((r.ax + pad + sx * r.rw) / W), float((r.ay + pad + sy * r.rh) / H));
    }
    return result;
}

} // namespace citylod
