// Roof texture features (seed 002 §3.3.1): the texels under each roof triangle (eq. 2: texture
// coordinates scaled by the image size) are collected, converted to HSV, and summarised by mean and
// spread (eq. 3–4). Hue is an angle, so its mean and spread are circular; each texel's hue is weighted by
// its saturation so that grey texels (whose hue is arbitrary) do not pull the mean.

#include "SurfaceVertices.h"
#include "citylod/preprocess/BuildingFacts.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace citylod {

glm::dvec3 rgbToHsv(double r, double g, double b) {
    r /= 255.0;
    g /= 255.0;
    b /= 255.0;
    const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), d = mx - mn;
    double h = 0.0;
    if (d > 0.0) {
        if (mx == r) h = 60.0 * std::fmod((g - b) / d, 6.0);
        else if (mx == g) h = 60.0 * ((b - r) / d + 2.0);
        else h = 60.0 * ((r - g) / d + 4.0);
        if (h < 0.0) h += 360.0;
    }
    return {h, mx > 0.0 ? d / mx : 0.0, mx};
}

namespace {

struct Accumulator {
    double weight = 0, hueCos = 0, hueSin = 0, hueWeight = 0, sat = 0, value = 0, value2 = 0;
    std::size_t samples = 0;
    void add(const glm::dvec3& hsv, double w) {
        const double a = hsv.x * std::numbers::pi / 180.0;
        const double hw = w * hsv.y;
        hueCos += hw * std::cos(a);
        hueSin += hw * std::sin(a);
        hueWeight += hw;
        sat += w * hsv.y;
        value += w * hsv.z;
        value2 += w * hsv.z * hsv.z;
        weight += w;
        ++samples;
    }
};

bool isRoofTriangle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, double cosLimit) {
    const glm::dvec3 n = glm::cross(b - a, c - a);
    const double len = glm::length(n);
    return len > 0.0 && n.z / len >= cosLimit;  // eq. 1: zenith angle of the normal below the limit
}

// Linear material colour -> 8-bit sRGB-ish (gamma 2.2), the space texels are in.
glm::dvec3 materialRgb(const CityModel& model, int material) {
    glm::dvec3 c(0.8);
    if (material >= 0 && std::size_t(material) < model.materials.size()) c = glm::dvec3(model.materials[std::size_t(material)].diffuse);
    return glm::pow(glm::clamp(c, 0.0, 1.0), glm::dvec3(1.0 / 2.2)) * 255.0;
}

} // namespace

RoofTextureFeatures computeRoofFeatures(const CityModel& model, const Building& building, const AnalysisOptions& o) {
    bool hasRoofSemantics = false;
    if (o.useRoofSemantics)
        for (const Surface& s : building.surfaces) hasRoofSemantics |= s.semantic == SemanticClass::Roof;
    const double cosLimit = std::cos(o.roofZenithDegrees * std::numbers::pi / 180.0);

    struct TexturedTri {
        const Image* image;
        glm::dvec2 uv[3];
    };
    std::vector<TexturedTri> textured;
    Accumulator acc;
    double texelArea = 0.0;
    for (const Surface& s : building.surfaces) {
        if (hasRoofSemantics && s.semantic != SemanticClass::Roof) continue;
        const auto v = analysis::flatVertices(s);
        const auto uv = analysis::flatUvs(s);
        const Image* image = s.texture >= 0 ? &model.textures.image(s.texture) : nullptr;
        const bool useTexture = image && !image->empty() && uv.size() == v.size();
        for (const auto& t : s.triangles) {
            if (t[0] >= v.size() || t[1] >= v.size() || t[2] >= v.size()) continue;
            if (!hasRoofSemantics && !isRoofTriangle(v[t[0]], v[t[1]], v[t[2]], cosLimit)) continue;
            if (useTexture) {
                TexturedTri tt{image, {uv[t[0]], uv[t[1]], uv[t[2]]}};
                const glm::dvec2 e1 = (tt.uv[1] - tt.uv[0]) * glm::dvec2(image->width, image->height);
                const glm::dvec2 e2 = (tt.uv[2] - tt.uv[0]) * glm::dvec2(image->width, image->height);
                texelArea += 0.5 * std::abs(e1.x * e2.y - e1.y * e2.x);
                textured.push_back(tt);
            } else {
                // Flat colour, weighted by the triangle's area in texel-comparable units (1 per m²).
                const double area = 0.5 * glm::length(glm::cross(v[t[1]] - v[t[0]], v[t[2]] - v[t[0]]));
                const glm::dvec3 rgb = materialRgb(model, s.material);
                if (area > 0.0) acc.add(rgbToHsv(rgb.x, rgb.y, rgb.z), area);
            }
        }
    }

    RoofTextureFeatures f;
    // Texels: a grid of pixel centres inside each UV triangle (eq. 2 maps uv to pixels; v grows upwards in
    // city formats while image rows grow downwards). A stride > 1 keeps at most maxRoofSamples texels.
    const double stride = std::max(1.0, std::sqrt(texelArea / double(std::max<std::size_t>(o.maxRoofSamples, 1))));
    Accumulator tex;
    for (const TexturedTri& tt : textured) {
        const Image& img = *tt.image;
        glm::dvec2 p[3];
        for (int k = 0; k < 3; ++k) {
            const glm::dvec2 u = tt.uv[k] - glm::floor(tt.uv[0]);  // repeat: shift into the first tile
            p[k] = {u.x * img.width, (1.0 - u.y) * img.height};
        }
        const double minX = std::floor(std::min({p[0].x, p[1].x, p[2].x}));
        const double maxX = std::ceil(std::max({p[0].x, p[1].x, p[2].x}));
        const double minY = std::floor(std::min({p[0].y, p[1].y, p[2].y}));
        const double maxY = std::ceil(std::max({p[0].y, p[1].y, p[2].y}));
        const double den = (p[1].y - p[2].y) * (p[0].x - p[2].x) + (p[2].x - p[1].x) * (p[0].y - p[2].y);
        bool any = false;
        auto sample = [&](double x, double y) {
            int ix = int(std::floor(x)) % img.width, iy = int(std::floor(y)) % img.height;
            if (ix < 0) ix += img.width;
            if (iy < 0) iy += img.height;
            const std::uint8_t* px = img.at(ix, iy);
            tex.add(rgbToHsv(px[0], px[1], px[2]), 1.0);
        };
        if (std::abs(den) > 1e-12) {
            for (double y = minY + 0.5 * stride; y < maxY; y += stride)
                for (double x = minX + 0.5 * stride; x < maxX; x += stride) {
                    const double l1 = ((p[1].y - p[2].y) * (x - p[2].x) + (p[2].x - p[1].x) * (y - p[2].y)) / den;
                    const double l2 = ((p[2].y - p[0].y) * (x - p[2].x) + (p[0].x - p[2].x) * (y - p[2].y)) / den;
                    if (l1 < 0 || l2 < 0 || l1 + l2 > 1) continue;
                    sample(x, y);
                    any = true;
                }
        }
        // A triangle smaller than the sampling grid still contributes its centre texel.
        if (!any) sample((p[0].x + p[1].x + p[2].x) / 3.0, (p[0].y + p[1].y + p[2].y) / 3.0);
    }
    const Accumulator& use = tex.samples > 0 ? tex : acc;
    f.fromTexture = tex.samples > 0;
    f.samples = use.samples;
    if (use.weight <= 0.0) return f;
    f.saturationMean = use.sat / use.weight;
    f.valueMean = use.value / use.weight;
    f.valueDeviation = std::sqrt(std::max(0.0, use.value2 / use.weight - f.valueMean * f.valueMean));
    if (use.hueWeight > 1e-12) {
        const double c = use.hueCos / use.hueWeight, s = use.hueSin / use.hueWeight;
        double mean = std::atan2(s, c) * 180.0 / std::numbers::pi;
        if (mean < 0.0) mean += 360.0;
        f.hueMean = mean;
        const double r = std::clamp(std::sqrt(c * c + s * s), 1e-12, 1.0);
        f.hueDeviation = std::sqrt(-2.0 * std::log(r)) * 180.0 / std::numbers::pi;  // circular std. deviation
    }
    return f;
}

} // namespace citylod
