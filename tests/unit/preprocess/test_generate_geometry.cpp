// Generator geometry and textures: every solid is closed and outward-oriented, buildings have ground,
// wall and roof surfaces, flat-roofed volumes equal footprint area x height, interiors have rooms with
// floors, ceilings, interior walls and doors, and roof textures differ by style in hue and variance.

#include "citylod/preprocess/Generate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

using namespace citylod;
using namespace citylod::gen;

namespace {
using Key = std::array<long long, 3>;
Key key(const glm::dvec3& p) { return {std::llround(p.x * 1000), std::llround(p.y * 1000), std::llround(p.z * 1000)}; }

glm::dvec3 newell(const std::vector<glm::dvec3>& r) {
    glm::dvec3 n{0.0};
    for (std::size_t i = 0; i < r.size(); ++i) {
        const auto &p = r[i], &q = r[(i + 1) % r.size()];
        n += glm::dvec3((p.y - q.y) * (p.z + q.z), (p.z - q.z) * (p.x + q.x), (p.x - q.x) * (p.y + q.y));
    }
    return 0.5 * n;  // vector area
}

// A closed, consistently oriented shell uses every directed edge once and its reverse once. Its volume
// (divergence theorem over planar faces: V = 1/3 sum(area_vector . point)) is then positive when faces
// point outwards.
void expectClosed(const std::vector<GenSurface>& shell, const std::string& what, double* volume = nullptr) {
    std::map<std::pair<Key, Key>, int> edges;
    double v = 0.0;
    for (const auto& s : shell) {
        glm::dvec3 area{0.0};
        for (const auto& r : s.rings) {
            area += newell(r);
            for (std::size_t i = 0; i < r.size(); ++i) ++edges[{key(r[i]), key(r[(i + 1) % r.size()])}];
        }
        v += glm::dot(area, s.rings[0][0]) / 3.0;
    }
    int bad = 0;
    for (const auto& [e, count] : edges) {
        auto rev = edges.find({e.second, e.first});
        if (count != 1 || rev == edges.end() || rev->second != 1) ++bad;
    }
    EXPECT_EQ(bad, 0) << what << ": " << bad << " edges not matched by exactly one reverse edge";
    EXPECT_GT(v, 0.0) << what << ": faces point inwards";
    if (volume) *volume = v;
}

double ringArea(const std::vector<glm::dvec2>& r) {
    double a = 0;
    for (std::size_t i = 0; i < r.size(); ++i) a += r[i].x * r[(i + 1) % r.size()].y - r[(i + 1) % r.size()].x * r[i].y;
    return 0.5 * a;
}

DistrictPlan plan(std::size_t n, bool detail, int interiors) {
    GenerateConfig c;
    c.buildings = n;
    c.seed = 21;
    c.detail = detail;
    c.interiors = interiors;
    auto p = planDistrict(c);
    EXPECT_TRUE(p.ok());
    return std::move(p.value());
}
} // namespace

TEST(GenerateGeometry, EveryBuildingIsAClosedSolidWithGroundWallsAndRoof) {
    for (bool detail : {false, true}) {
        const DistrictPlan p = plan(detail ? 60 : 200, detail, 3);
        std::size_t windows = 0;
        for (std::size_t i = 0; i < p.buildings.size(); ++i) {
            const auto objs = buildFeature(p, i);
            ASSERT_FALSE(objs.empty());
            const GenObject& b = objs.front();
            ASSERT_EQ(b.type, "Building");
            ASSERT_EQ(b.solids.size(), 1u);
            std::map<SemanticClass, int> sem;
            for (const auto& s : b.solids[0]) ++sem[s.semantic];
            EXPECT_EQ(sem[SemanticClass::Ground], 1) << b.id;
            EXPECT_GE(sem[SemanticClass::Wall], 3) << b.id;
            EXPECT_GE(sem[SemanticClass::Roof], 1) << b.id;
            windows += std::size_t(sem[SemanticClass::Window]);
            double v = 0;
            expectClosed(b.solids[0], b.id, &v);
            const auto& pb = p.buildings[i];
            if (pb.roof == RoofShape::Flat && !detail) {
                // Flat roof: volume = (outer area - courtyard area) x height.
                double area = 0;
                for (const auto& r : pb.footprint) area += ringArea(r);
                EXPECT_NEAR(v, area * pb.eaveHeight, 1e-3 * area * pb.eaveHeight + 0.5) << b.id;
            }
            for (const auto& s : b.solids[0]) {
                if (s.texture >= 0) {
                    ASSERT_EQ(s.uvs.size(), s.rings.size()) << b.id;
                }
            }
            for (std::size_t k = 1; k < objs.size(); ++k)
                for (std::size_t m = 0; m < objs[k].solids.size(); ++m) expectClosed(objs[k].solids[m], objs[k].id);
        }
        if (detail) {
            EXPECT_GT(windows, 100u) << "--detail must model windows";
        } else {
            EXPECT_EQ(windows, 0u);
        }
    }
}

TEST(GenerateGeometry, InteriorsHaveStoreysRoomsDoorsAndSlabs) {
    const DistrictPlan p = plan(150, false, 2);
    int with = 0;
    for (std::size_t i = 0; i < p.buildings.size(); ++i) {
        if (!p.buildings[i].interiors) continue;
        ++with;
        const auto objs = buildFeature(p, i);
        std::map<std::string, int> types;
        std::map<SemanticClass, int> sem;
        for (const auto& o : objs) {
            ++types[o.type];
            if (o.type != "Building") {
                EXPECT_EQ(o.parent, objs.front().id);
            }
            if (o.type == "BuildingRoom")
                for (const auto& s : o.solids.at(0)) ++sem[s.semantic];
        }
        const int storeys = p.buildings[i].storeys;
        EXPECT_EQ(types["BuildingStorey"], storeys);
        EXPECT_GE(types["BuildingRoom"], 2 * storeys);
        // One slab per storey plus the roof slab, and interior walls between rooms.
        EXPECT_GE(types["BuildingConstructiveElement"], storeys + 1 + storeys);
        EXPECT_EQ(objs.front().children.size(), objs.size() - 1);
        EXPECT_EQ(sem[SemanticClass::Floor], types["BuildingRoom"]);
        EXPECT_EQ(sem[SemanticClass::Ceiling], types["BuildingRoom"]);
        EXPECT_GE(sem[SemanticClass::InteriorWall], 4 * types["BuildingRoom"]);
        // Two doors per wall between rooms (one on each side).
        EXPECT_EQ(sem[SemanticClass::Door], 2 * (types["BuildingRoom"] - storeys));
    }
    EXPECT_EQ(with, 2);
}

namespace {
// Saturation-weighted circular mean hue (degrees) and the standard deviation of luma of an RGB image.
std::pair<double, double> hueAndSpread(const Image& img) {
    double sx = 0, sy = 0, sum = 0, sum2 = 0;
    const std::size_t n = std::size_t(img.width) * std::size_t(img.height);
    for (std::size_t i = 0; i < n; ++i) {
        const double r = img.pixels[3 * i] / 255.0, g = img.pixels[3 * i + 1] / 255.0, b = img.pixels[3 * i + 2] / 255.0;
        const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), c = mx - mn;
        const double luma = 0.299 * r + 0.587 * g + 0.114 * b;
        sum += luma;
        sum2 += luma * luma;
        if (c < 1e-6) continue;
        double h = mx == r ? std::fmod((g - b) / c, 6.0) : mx == g ? (b - r) / c + 2 : (r - g) / c + 4;
        h *= 60.0 * 3.14159265358979 / 180.0;
        sx += c * std::cos(h);
        sy += c * std::sin(h);
    }
    double hue = std::atan2(sy, sx) * 180.0 / 3.14159265358979;
    if (hue < 0) hue += 360;
    const double mean = sum / double(n);
    return {hue, std::sqrt(std::max(0.0, sum2 / double(n) - mean * mean))};
}
} // namespace

TEST(GenerateTextures, RoofHueAndVarianceDifferByStyle) {
    GenerateConfig c;
    c.textureSize = 128;
    const auto tex = makeTextures(c);
    ASSERT_EQ(tex.size(), std::size_t(3 * kStyleCount));
    std::vector<double> hues, spreads;
    for (int s = 0; s < kStyleCount; ++s) {
        const auto& roof = tex[std::size_t(roofTexture(s, 0))];
        ASSERT_EQ(roof.kind, TextureKind::Roof);
        ASSERT_EQ(roof.style, s);
        auto [h, sd] = hueAndSpread(roof.image);
        hues.push_back(h);
        spreads.push_back(sd);
    }
    for (std::size_t a = 0; a < hues.size(); ++a)
        for (std::size_t b = a + 1; b < hues.size(); ++b) {
            double d = std::abs(hues[a] - hues[b]);
            d = std::min(d, 360 - d);
            EXPECT_GE(d, 20.0) << styleName(int(a)) << " " << hues[a] << " vs " << styleName(int(b)) << " " << hues[b];
        }
    // Variance: the tiled terracotta roofs vary far more than the metal sheets.
    EXPECT_GT(*std::max_element(spreads.begin(), spreads.end()), 3.0 * *std::min_element(spreads.begin(), spreads.end()));
    // Facades show windows: a good share of dark pixels.
    for (int s = 0; s < kStyleCount; ++s) {
        const Image& f = tex[std::size_t(facadeTexture(s))].image;
        std::size_t dark = 0;
        for (std::size_t i = 0; i < f.pixels.size(); i += 3)
            dark += (f.pixels[i] + f.pixels[i + 1] + f.pixels[i + 2]) < 3 * 90;
        EXPECT_GT(double(dark) / double(f.pixels.size() / 3), 0.04) << styleName(s);
    }
}
