// Per-style facade and roof images and the material table (see Generate.h).
//
// Roofs differ by style in hue and in texture variance on purpose (seed 002 classifies buildings by roof
// texture): terracotta tiles (hue ~12 deg, strong tile-to-tile shading), gravel (~40 deg, fine noise),
// green roofs (~100 deg, large patches), slate (~222 deg, almost uniform), corrugated metal (~195 deg,
// faint regular stripes), copper patina on landmarks (~165 deg). Images tile seamlessly (UVs wrap).

#include "citylod/preprocess/Generate.h"
#include "generate/GenUtil.h"
#include "generate/Shapes.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace citylod::gen {

namespace {
using namespace detail;

struct RoofRecipe {
    double hue, sat, val;
    int pattern;  // 0 gravel, 1 tiles, 2 patches, 3 slate, 4 stripes, 5 patina
    double amount;
};
struct FacadeRecipe {
    double hue, sat, val;
    double bayMetres;
    double windowW, windowH, sill;  // fractions of bay / storey
    bool curtainWall;
};
constexpr std::array<RoofRecipe, kStyleCount> kRoofs = {{
    {40, 0.30, 0.62, 0, 0.10},   // downtown: gravel
    {12, 0.70, 0.62, 1, 0.20},   // historic: terracotta tiles
    {100, 0.50, 0.45, 2, 0.28},  // garden: green roofs
    {222, 0.22, 0.38, 3, 0.04},  // suburb: slate
    {195, 0.12, 0.75, 4, 0.03},  // industrial: metal sheet
    {165, 0.40, 0.55, 5, 0.12},  // landmark: copper patina
}};
constexpr std::array<FacadeRecipe, kStyleCount> kFacades = {{
    {30, 0.08, 0.70, 3.5, 0.62, 0.62, 0.22, false},
    {40, 0.45, 0.80, 3.0, 0.40, 0.50, 0.30, false},
    {200, 0.05, 0.88, 3.2, 0.60, 0.45, 0.30, false},
    {20, 0.40, 0.62, 3.0, 0.38, 0.42, 0.32, false},
    {210, 0.06, 0.62, 4.0, 0.80, 0.18, 0.60, false},
    {205, 0.35, 0.40, 2.0, 0.90, 0.88, 0.06, true},
}};
constexpr std::array<double, kStyleCount> kStoreyMetres = {3.4, 3.3, 3.0, 2.9, 5.0, 3.6};

glm::dvec3 hsv(double h, double s, double v) {
    h = std::fmod(std::fmod(h, 360.0) + 360.0, 360.0) / 60.0;
    s = std::clamp(s, 0.0, 1.0);
    v = std::clamp(v, 0.0, 1.0);
    const int i = int(h);
    const double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    switch (i % 6) {
    case 0: return {v, t, p};
    case 1: return {q, v, p};
    case 2: return {p, v, t};
    case 3: return {p, q, v};
    case 4: return {t, p, v};
    default: return {v, p, q};
    }
}

void put(Image& img, int x, int y, const glm::dvec3& c) {
    std::uint8_t* px = img.at(x, y);
    for (int k = 0; k < 3; ++k) px[k] = std::uint8_t(std::lround(std::clamp(c[k], 0.0, 1.0) * 255.0));
}

// Tileable value noise in [-1, 1] with `cells` lattice cells across the image.
struct Noise {
    std::uint64_t seed;
    double lattice(int x, int y, int cells) const {
        x = ((x % cells) + cells) % cells;
        y = ((y % cells) + cells) % cells;
        std::uint64_t k = mixSeed(seed, std::uint64_t(x) * 73856093ull ^ std::uint64_t(y) * 19349663ull);
        return double(k >> 11) * 0x1.0p-53 * 2.0 - 1.0;
    }
    double at(double u, double v, int cells) const {  // u, v in [0, 1)
        const double x = u * cells, y = v * cells;
        const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
        const double fx = x - x0, fy = y - y0;
        const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
        const double a = lattice(x0, y0, cells), b = lattice(x0 + 1, y0, cells);
        const double c = lattice(x0, y0 + 1, cells), d = lattice(x0 + 1, y0 + 1, cells);
        return (a + (b - a) * sx) * (1 - sy) + (c + (d - c) * sx) * sy;
    }
};

Image roofImage(int style, int variant, int size, std::uint64_t seed) {
    const RoofRecipe& r = kRoofs[std::size_t(style)];
    Image img = makeImage(size, size, 3);
    Rng rng(mixSeed(seed, 0x600 + std::uint64_t(style) * 4 + std::uint64_t(variant)));
    const Noise noise{rng.next()};
    const double hue = r.hue + variant * 6.0, val = r.val - variant * 0.05;
    // Per-tile shades for the tile and slate patterns.
    const int tilesX = 16, tilesY = 24;
    std::vector<double> shade(std::size_t(tilesX * tilesY));
    for (auto& s : shade) s = rng.uniform(-1.0, 1.0);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const double u = double(x) / size, v = double(y) / size;
            double dv = 0.0, dh = 0.0;
            switch (r.pattern) {
            case 0: dv = r.amount * (0.6 * rng.uniform(-1, 1) + 0.4 * noise.at(u, v, 32)); break;
            case 1:
            case 3: {
                const int row = y * tilesY / size;
                const double shift = (row % 2) * 0.5;
                const int col = int(std::floor(u * tilesX + shift)) % tilesX;
                const double fx = std::fmod(u * tilesX + shift, 1.0);      // across one tile
                const double fy = std::fmod(double(y) * tilesY / size, 1.0); // down one tile
                dv = r.amount * shade[std::size_t(row * tilesX + col)];
                const bool tiles = r.pattern == 1;
                const double gap = (fy > (tiles ? 0.78 : 0.9) || fx < (tiles ? 0.06 : 0.03)) ? (tiles ? -0.30 : -0.10) : 0.0;
                dv += gap + 0.02 * rng.uniform(-1, 1);
                break;
            }
            case 2: {
                const double patch = noise.at(u, v, 8) + 0.5 * noise.at(u, v, 16);
                dv = r.amount * patch;
                dh = 25.0 * noise.at(v, u, 4);  // some moss-yellow and blue-green areas
                break;
            }
            case 4: dv = r.amount * std::sin(2 * kPi * 32 * u) + 0.01 * rng.uniform(-1, 1); break;
            default: dv = r.amount * noise.at(u, v, 16); dh = 10.0 * noise.at(v, u, 8); break;
            }
            put(img, x, y, hsv(hue + dh, r.sat, val + dv));
        }
    return img;
}

Image facadeImage(int style, int size, std::uint64_t seed) {
    const FacadeRecipe& f = kFacades[std::size_t(style)];
    Image img = makeImage(size, size, 3);
    Rng rng(mixSeed(seed, 0x700 + std::uint64_t(style)));
    const Noise noise{rng.next()};
    const int cell = size / 2;  // 2 bays x 2 storeys
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            // Image row 0 is the top; v (up the wall) grows towards row 0.
            const double bx = double(x % cell) / cell, sy = 1.0 - double(y % cell) / cell;
            const double x0 = 0.5 - f.windowW / 2, x1 = 0.5 + f.windowW / 2, y0 = f.sill, y1 = f.sill + f.windowH;
            const bool inWin = bx >= x0 && bx <= x1 && sy >= y0 && sy <= y1;
            const double frame = 0.025;
            const bool inFrame = inWin && (bx < x0 + frame || bx > x1 - frame || sy < y0 + frame || sy > y1 - frame ||
                                           std::abs(bx - 0.5) < frame * 0.5);
            glm::dvec3 c;
            if (inFrame) c = f.curtainWall ? hsv(210, 0.1, 0.25) : hsv(40, 0.05, 0.92);
            else if (inWin) c = hsv(210, 0.35, 0.22 + 0.12 * sy + 0.04 * noise.at(double(x) / size, double(y) / size, 16));
            else c = hsv(f.hue, f.sat, f.val + 0.04 * noise.at(double(x) / size, double(y) / size, 32) + 0.02 * rng.uniform(-1, 1));
            put(img, x, y, c);
        }
    return img;
}

glm::vec3 linear(const glm::dvec3& srgb) {
    return {float(std::pow(srgb.x, 2.2)), float(std::pow(srgb.y, 2.2)), float(std::pow(srgb.z, 2.2))};
}
} // namespace

namespace detail {
glm::dvec2 textureMetres(int texture) {
    const std::size_t style = std::size_t(std::clamp(texture / 3, 0, kStyleCount - 1));
    if (texture % 3 == 0) return {2.0 * kFacades[style].bayMetres, 2.0 * kStoreyMetres[style]};
    return {8.0, 8.0};
}
} // namespace detail

int facadeTexture(int style) { return style * 3; }
int roofTexture(int style, int variant) { return style * 3 + 1 + std::clamp(variant, 0, 1); }

std::vector<StyleTexture> makeTextures(const GenerateConfig& config) {
    std::vector<StyleTexture> out;
    const int size = std::clamp(config.textureSize, 16, 4096);
    for (int s = 0; s < kStyleCount; ++s) {
        const std::string name(styleName(s));
        StyleTexture f{"textures/" + name + "_facade.png", s, TextureKind::Facade, 0, facadeImage(s, size, config.seed),
                       {2.0 * kFacades[std::size_t(s)].bayMetres, 2.0 * kStoreyMetres[std::size_t(s)]}};
        out.push_back(std::move(f));
        for (int v = 0; v < 2; ++v)
            out.push_back({"textures/" + name + "_roof_" + std::to_string(v) + ".png", s, TextureKind::Roof, v,
                           roofImage(s, v, size, config.seed), {8.0, 8.0}});
    }
    return out;
}

const std::vector<MaterialDef>& materialTable() {
    static const std::vector<MaterialDef> table = [] {
        std::vector<MaterialDef> t;
        for (int s = 0; s < kStyleCount; ++s) {
            const auto& f = kFacades[std::size_t(s)];
            const auto& r = kRoofs[std::size_t(s)];
            t.push_back({std::string(styleName(s)) + "-wall", linear(hsv(f.hue, f.sat, f.val)), 0.0f});
            t.push_back({std::string(styleName(s)) + "-roof", linear(hsv(r.hue, r.sat, r.val)), 0.0f});
        }
        t.push_back({"ground", linear(hsv(30, 0.1, 0.45)), 0.0f});
        t.push_back({"glass", linear(hsv(210, 0.35, 0.30)), 0.4f});
        t.push_back({"interior", linear(hsv(35, 0.12, 0.85)), 0.0f});
        return t;
    }();
    return table;
}
int wallMaterial(int style) { return 2 * style; }
int roofMaterial(int style) { return 2 * style + 1; }
int groundMaterial() { return 2 * kStyleCount; }
int glassMaterial() { return 2 * kStyleCount + 1; }
int interiorMaterial() { return 2 * kStyleCount + 2; }

} // namespace citylod::gen
