// Per-node texture atlas (seed 002 §3.6 step (4): "conflate the remaining triangles and compress their
// textures"): rectangles packed with stb_rect_pack's skyline packer, repeated UVs baked (patches of one
// image share a rectangle after whole-period UV shifts), sampled from box-filtered mip chains at the
// node's texel budget, padded by edge extrusion, encoded as JPEG (JpegEncode.cpp). See Atlas.h.

#include "citylod/preprocess/Atlas.h"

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

// One atlas rectangle: a box of one source image (texel units, top-left origin, may run past the image's
// edges where the source repeats) shared by one or more patches, or a flat colour cell.
struct Region {
    const Image* image = nullptr;         // null: flat colour cell
    glm::u8vec3 color{0};                 // flat cells; a textured region's mean colour once it is too small
    bool hasMean = false;
    double x0 = 0, y0 = 0, w = 0, h = 0;  // source texel box
    double s = 1.0;                       // this region's scale (atlas texels per source texel)
    bool flat = false;                    // textured but too small at this scale: drawn as its mean colour
    int rw = 0, rh = 0;                   // atlas size without padding
    int ax = 0, ay = 0;                   // packed position of the padded rectangle
};

// Where a patch's vertices go: a textured region (after shifting its UVs by whole periods) or a flat cell.
struct PatchPlace {
    int region = -1;        // index into the textured regions, -1: flat (no usable image)
    glm::dvec2 shift{0.0};  // whole periods subtracted from (u, 1 - v)
    glm::u8vec3 color{0};   // sRGB material colour, for flat patches
    int cell = -1;          // flat cell, once packed
};

std::uint32_t colorKey(glm::u8vec3 c) { return (std::uint32_t(c.x) << 16) | (std::uint32_t(c.y) << 8) | c.z; }

// Bakes region r of the atlas (padding included: edge extrusion) from the mip level whose texel spacing
// suits the region's scale, one bilinear sample per texel; column and row lookups are computed once.
void bakeRegion(Image& atlas, const Region& r, const std::vector<Image>& levels, int pad) {
    const double step = 1.0 / r.s;  // source texels per atlas texel
    int level = 0;
    while (level + 1 < int(levels.size()) && step >= double(2 << level)) ++level;
    const Image& src = levels[std::size_t(level)];
    const double kx = double(src.width) / double(levels[0].width), ky = double(src.height) / double(levels[0].height);
    struct Tap {
        int i0, i1;
        float t;
    };
    auto taps = [&](int count, double origin, double extent, int size, double k) {
        std::vector<Tap> out;
        out.reserve(std::size_t(count + 2 * pad));
        for (int a = -pad; a < count + pad; ++a) {
            const int c = std::clamp(a, 0, count - 1);
            const double x = (origin + (c + 0.5) / double(count) * extent) * k - 0.5;
            const double f = std::floor(x);
            auto wrap = [size](long i) { return int(((i % size) + size) % size); };
            out.push_back({wrap(long(f)), wrap(long(f) + 1), float(x - f)});
        }
        return out;
    };
    const std::vector<Tap> cols = taps(r.rw, r.x0, r.w, src.width, kx);
    const std::vector<Tap> rows = taps(r.rh, r.y0, r.h, src.height, ky);
    for (std::size_t y = 0; y < rows.size(); ++y) {
        const Tap& ty = rows[y];
        const std::uint8_t* row0 = src.at(0, ty.i0);
        const std::uint8_t* row1 = src.at(0, ty.i1);
        std::uint8_t* dst = atlas.at(r.ax, r.ay + int(y));
        for (const Tap& tx : cols) {
            for (int ch = 0; ch < 3; ++ch) {
                const float a = row0[tx.i0 * 3 + ch], b = row0[tx.i1 * 3 + ch];
                const float c = row1[tx.i0 * 3 + ch], d = row1[tx.i1 * 3 + ch];
                const float top = a + (b - a) * tx.t, bottom = c + (d - c) * tx.t;
                dst[ch] = std::uint8_t(std::clamp(top + (bottom - top) * ty.t + 0.5f, 0.0f, 255.0f));
            }
            dst += 3;
        }
    }
}
} // namespace

std::size_t texelBudgetForPixels(double tau, double k) {
    const double side = std::max(1.0, tau * k);
    return std::size_t(side * side);
}

std::vector<Image> buildMipChain(const Image& source) {
    std::vector<Image> levels;
    if (source.empty()) return levels;
    Image base = makeImage(source.width, source.height, 3, 0);
    for (int y = 0; y < source.height; ++y)
        for (int x = 0; x < source.width; ++x) {
            const std::uint8_t* p = source.at(x, y);
            std::uint8_t* d = base.at(x, y);
            for (int c = 0; c < 3; ++c) d[c] = source.channels >= 3 ? p[c] : p[0];
        }
    levels.push_back(std::move(base));
    while (levels.back().width > 1 || levels.back().height > 1) {
        const Image& prev = levels.back();
        Image next = makeImage(std::max(1, prev.width / 2), std::max(1, prev.height / 2), 3, 0);
        for (int y = 0; y < next.height; ++y)
            for (int x = 0; x < next.width; ++x) {
                const int x0 = std::min(2 * x, prev.width - 1), x1 = std::min(2 * x + 1, prev.width - 1);
                const int y0 = std::min(2 * y, prev.height - 1), y1 = std::min(2 * y + 1, prev.height - 1);
                std::uint8_t* d = next.at(x, y);
                for (int c = 0; c < 3; ++c)
                    d[c] = std::uint8_t((prev.at(x0, y0)[c] + prev.at(x1, y0)[c] + prev.at(x0, y1)[c] + prev.at(x1, y1)[c] + 2) / 4);
            }
        levels.push_back(std::move(next));
    }
    return levels;
}

const std::vector<Image>& MipCache::levels(const Image& source) {
    {
        std::lock_guard lock(mutex_);
        auto it = chains_.find(&source);
        if (it != chains_.end()) return *it->second;
    }
    // Built outside the lock so threads baking other images do not wait; a rare duplicate is dropped.
    auto chain = std::make_shared<const std::vector<Image>>(buildMipChain(source));
    std::lock_guard lock(mutex_);
    return *chains_.try_emplace(&source, std::move(chain)).first->second;
}

AtlasResult buildAtlas(const NodeMesh& mesh, const TexturePool& textures, const AtlasOptions& o, MipCache* mips) {
    AtlasResult result;
    if (mesh.empty()) return result;
    MipCache privateCache;
    MipCache& cache = mips ? *mips : privateCache;
    const int pad = std::max(0, o.padding);
    // Per patch: the box of its vertices' UVs in (u, 1 - v), i.e. with a top-left origin.
    const std::size_t patchCount = mesh.patchTable.size();
    std::vector<bool> used(patchCount, false);
    std::vector<Box3> boxes(patchCount);
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
        const auto p = mesh.patches[v];
        used[p] = true;
        boxes[p].extend(glm::dvec3(mesh.uvs[v].x, 1.0 - double(mesh.uvs[v].y), 0.0));
    }
    std::vector<PatchPlace> place(patchCount);
    std::vector<Region> regions;                                  // textured regions
    std::unordered_map<const Image*, std::vector<int>> byImage;   // regions of each image
    std::map<int, bool> missing;
    for (std::size_t p = 0; p < patchCount; ++p) {
        if (!used[p]) continue;
        const MeshPatch& mp = mesh.patchTable[p];
        PatchPlace& pp = place[p];
        pp.color = glm::u8vec3(linearToSrgb(mp.color.x), linearToSrgb(mp.color.y), linearToSrgb(mp.color.z));
        const Image* img = nullptr;
        if (mp.texture >= 0 && std::size_t(mp.texture) < textures.size()) {
            const Image& im = textures.image(mp.texture);
            if (!im.empty()) img = &im;
            else missing[mp.texture] = true;
        }
        if (img && mp.flatMean) {  // UVs meaningless: the image's mean colour (its 1x1 mip level)
            const std::uint8_t* mean = cache.levels(*img).back().at(0, 0);
            pp.color = glm::u8vec3(mean[0], mean[1], mean[2]);
            continue;
        }
        if (!img) continue;
        pp.shift = glm::floor(glm::dvec2(boxes[p].min));
        const double bx = (boxes[p].min.x - pp.shift.x) * img->width, by = (boxes[p].min.y - pp.shift.y) * img->height;
        const double bw = std::max(1.0, (boxes[p].max.x - boxes[p].min.x) * img->width);
        const double bh = std::max(1.0, (boxes[p].max.y - boxes[p].min.y) * img->height);
        // Share a region of the same image when the union is no larger than the two apart.
        auto& candidates = byImage[img];
        for (int ri : candidates) {
            Region& r = regions[std::size_t(ri)];
            const double ux0 = std::min(r.x0, bx), uy0 = std::min(r.y0, by);
            const double ux1 = std::max(r.x0 + r.w, bx + bw), uy1 = std::max(r.y0 + r.h, by + bh);
            if ((ux1 - ux0) * (uy1 - uy0) <= r.w * r.h + bw * bh) {
                r.x0 = ux0, r.y0 = uy0, r.w = ux1 - ux0, r.h = uy1 - uy0;
                pp.region = ri;
                break;
            }
        }
        if (pp.region < 0) {
            pp.region = int(regions.size());
            candidates.push_back(pp.region);
            Region r;
            r.image = img;
            r.x0 = bx, r.y0 = by, r.w = bw, r.h = bh;
            regions.push_back(r);
        }
    }
    for (const auto& [t, unusedFlag] : missing) result.missingTextures.push_back(t);
    double texturedArea = 0.0;
    for (const Region& r : regions) texturedArea += r.w * r.h;

    double scale = 1.0;
    if (o.texelBudget > 0 && texturedArea > double(o.texelBudget)) scale = std::sqrt(double(o.texelBudget) / texturedArea);
    std::vector<Region> cells;  // flat colour cells, one per distinct colour
    int width = 0, height = 0;
    for (int attempt = 0;; ++attempt) {
        // Sizes at this scale; regions that would be too small become flat cells of their mean colour.
        cells.clear();
        std::map<std::uint32_t, int> cellOfColor;
        auto cellFor = [&](glm::u8vec3 c) {
            auto [it, added] = cellOfColor.try_emplace(colorKey(c), int(cells.size()));
            if (added) {
                Region cell;
                cell.color = c;
                cell.rw = cell.rh = 2;
                cells.push_back(cell);
            }
            return it->second;
        };
        for (Region& r : regions) {
            r.s = std::min(scale, double(o.maxRegionSide) / std::max(r.w, r.h));
            r.flat = std::max(r.w, r.h) * r.s < double(o.minRegionSide);
            if (r.flat && !r.hasMean) {
                glm::vec3 sum(0.0f);
                for (int i = 0; i < 8; ++i)
                    for (int j = 0; j < 8; ++j)
                        sum += sampleWrap(*r.image, r.x0 + (i + 0.5) / 8.0 * r.w, r.y0 + (j + 0.5) / 8.0 * r.h);
                r.color = glm::u8vec3(glm::clamp(sum / 64.0f + 0.5f, 0.0f, 255.0f));
                r.hasMean = true;
            }
            if (!r.flat) {
                r.rw = std::max(1, int(std::ceil(r.w * r.s)));
                r.rh = std::max(1, int(std::ceil(r.h * r.s)));
            }
        }
        for (std::size_t p = 0; p < patchCount; ++p) {
            if (!used[p]) continue;
            PatchPlace& pp = place[p];
            if (pp.region < 0) pp.cell = cellFor(pp.color);
            else if (regions[std::size_t(pp.region)].flat) pp.cell = cellFor(regions[std::size_t(pp.region)].color);
            else pp.cell = -1;
        }
        std::vector<Region*> packed;
        for (Region& r : regions)
            if (!r.flat) packed.push_back(&r);
        for (Region& c : cells) packed.push_back(&c);
        std::vector<stbrp_rect> rects(packed.size());
        double area = 0.0;
        for (std::size_t i = 0; i < packed.size(); ++i) {
            rects[i].id = int(i);
            rects[i].w = packed[i]->rw + 2 * pad;
            rects[i].h = packed[i]->rh + 2 * pad;
            area += double(rects[i].w) * rects[i].h;
        }
        int side = 16;
        while (side < o.maxSide && double(side) * side < area * 1.1) side *= 2;
        side = std::min(side, o.maxSide);
        bool fits = false;
        for (;; side *= 2) {
            side = std::min(side, o.maxSide);
            std::vector<stbrp_node> nodes{std::size_t(side)};
            stbrp_context ctx;
            stbrp_init_target(&ctx, side, side, nodes.data(), side);
            for (auto& r : rects) r.was_packed = 0;
            fits = stbrp_pack_rects(&ctx, rects.data(), int(rects.size())) == 1;
            if (fits || side >= o.maxSide) break;
        }
        if (fits) {
            width = height = 0;
            for (const auto& r : rects) {
                Region& g = *packed[std::size_t(r.id)];
                g.ax = r.x, g.ay = r.y;
                width = std::max(width, r.x + r.w);
                height = std::max(height, r.y + r.h);
            }
            result.flatCells = cells.size();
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
    for (const Region& r : regions) {
        if (r.flat) continue;
        bakeRegion(atlas, r, cache.levels(*r.image), pad);
        ++result.texturedRegions;
    }
    for (const Region& c : cells)
        for (int y = 0; y < c.rh + 2 * pad; ++y)
            for (int x = 0; x < c.rw + 2 * pad; ++x) {
                std::uint8_t* dst = atlas.at(c.ax + x, c.ay + y);
                dst[0] = c.color.x, dst[1] = c.color.y, dst[2] = c.color.z;
            }
    result.uvs.resize(mesh.vertexCount());
    const double W = atlas.width, H = atlas.height;
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
        const PatchPlace& pp = place[mesh.patches[v]];
        if (pp.cell >= 0) {
            const Region& c = cells[std::size_t(pp.cell)];
            result.uvs[v] = glm::vec2(float((c.ax + pad + 0.5 * c.rw) / W), float((c.ay + pad + 0.5 * c.rh) / H));
            continue;
        }
        const Region& r = regions[std::size_t(pp.region)];
        const double sx = ((double(mesh.uvs[v].x) - pp.shift.x) * r.image->width - r.x0) / r.w;  // 0..1 across the region
        const double sy = ((1.0 - double(mesh.uvs[v].y) - pp.shift.y) * r.image->height - r.y0) / r.h;
        result.uvs[v] = glm::vec2(float((r.ax + pad + sx * r.rw) / W), float((r.ay + pad + sy * r.rh) / H));
    }
    return result;
}

} // namespace citylod
