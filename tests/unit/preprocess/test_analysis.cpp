// Building analysis on tiny hand-made buildings whose footprint, volume and roof colour are known.

#include "HandMadeBuildings.h"
#include "ImageCompare.h"
#include "citylod/preprocess/BuildingFacts.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace citylod;
using citylod::test::addBox;
using citylod::test::quad;

namespace {

CityModel modelWith(Building b) {
    CityModel m;
    m.buildings.push_back(std::move(b));
    return m;
}

// Writes a w x h PNG whose top half is `top` and bottom half `bottom` (RGB).
std::filesystem::path twoToneTexture(const std::string& name, glm::ivec3 top, glm::ivec3 bottom) {
    Image img = makeImage(16, 16, 4, 255);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            const glm::ivec3 c = y < 8 ? top : bottom;
            img.at(x, y)[0] = std::uint8_t(c.x);
            img.at(x, y)[1] = std::uint8_t(c.y);
            img.at(x, y)[2] = std::uint8_t(c.z);
        }
    const auto path = std::filesystem::path(test::testOutputDir()) / name;
    EXPECT_TRUE(writePng(path, img).ok());
    return path;
}

} // namespace

TEST(Analysis, BoxFactsAreExact) {
    // A 10 x 8 x 6 m closed box: footprint 80 m², centroid (5, 4), volume 480 m³, two roof triangles.
    Building b;
    addBox(b, 0, 0, 10, 8, 0, 6);
    const CityModel m = modelWith(b);
    const BuildingFacts f = analyzeBuilding(m, 0);
    ASSERT_EQ(f.footprint.size(), 1u);
    EXPECT_NEAR(f.footprintArea, 80.0, 1e-6);
    EXPECT_NEAR(f.centroid.x, 5.0, 1e-6);
    EXPECT_NEAR(f.centroid.y, 4.0, 1e-6);
    EXPECT_NEAR(f.volume, 480.0, 1e-6);
    EXPECT_DOUBLE_EQ(f.height, 6.0);
    EXPECT_DOUBLE_EQ(f.groundZ, 0.0);
    EXPECT_EQ(f.triangleCount, 12u);
    EXPECT_EQ(f.roofTriangleCount, 2u);
    EXPECT_NEAR(f.roofArea, 80.0, 1e-9);
}

TEST(Analysis, OverlappingPartsAreUnitedNotAdded) {
    // Two 10 x 10 parts overlapping by 5 x 10: the footprint is 150 m², not 200.
    Building b;
    addBox(b, 0, 0, 10, 10, 0, 5);
    addBox(b, 5, 0, 15, 10, 0, 8);
    const BuildingFacts f = analyzeBuilding(modelWith(b), 0);
    ASSERT_EQ(f.footprint.size(), 1u);
    EXPECT_NEAR(f.footprintArea, 150.0, 1e-6);
    EXPECT_DOUBLE_EQ(f.height, 8.0);
}

TEST(Analysis, CourtyardBecomesAHole) {
    // Four wings around a 10 x 10 courtyard inside a 20 x 20 square: 400 - 100 = 300 m², one hole.
    Building b;
    addBox(b, 0, 0, 20, 5, 0, 10);
    addBox(b, 0, 15, 20, 20, 0, 10);
    addBox(b, 0, 5, 5, 15, 0, 10);
    addBox(b, 15, 5, 20, 15, 0, 10);
    const BuildingFacts f = analyzeBuilding(modelWith(b), 0);
    ASSERT_EQ(f.footprint.size(), 1u);
    EXPECT_EQ(f.footprint[0].holes.size(), 1u);
    EXPECT_NEAR(f.footprintArea, 300.0, 1e-6);
    EXPECT_NEAR(f.centroid.x, 10.0, 1e-6);
}

TEST(Analysis, SeparatePartsGiveSeveralPolygons) {
    Building b;
    addBox(b, 0, 0, 4, 4, 0, 3);
    addBox(b, 10, 0, 14, 4, 0, 3);
    const BuildingFacts f = analyzeBuilding(modelWith(b), 0);
    EXPECT_EQ(f.footprint.size(), 2u);
    EXPECT_NEAR(f.footprintArea, 32.0, 1e-6);
    EXPECT_NEAR(f.centroid.x, 7.0, 1e-6);
}

TEST(Analysis, PitchedRoofNeedsSemanticsOrSlopeBelowTenDegrees) {
    // A gable with 30° slopes: by eq. 1 (zenith < 10°) it is not roof; with Roof semantics it is.
    Building b;
    const double h = std::tan(glm::radians(30.0)) * 5.0;
    b.surfaces.push_back(quad({0, 0, 3}, {5, 0, 3 + h}, {5, 10, 3 + h}, {0, 10, 3}, SemanticClass::Other));
    b.surfaces.push_back(quad({5, 0, 3 + h}, {10, 0, 3}, {10, 10, 3}, {5, 10, 3 + h}, SemanticClass::Other));
    CityModel m = modelWith(b);
    EXPECT_EQ(analyzeBuilding(m, 0).roofTriangleCount, 0u);
    for (auto& s : m.buildings[0].surfaces) s.semantic = SemanticClass::Roof;
    EXPECT_EQ(analyzeBuilding(m, 0).roofTriangleCount, 4u);
}

TEST(Analysis, RoofHueComesFromTheTexelsUnderTheRoof) {
    // Texture: top half pure green (hue 120), bottom half pure blue (hue 240). City UVs have v up, so a
    // roof mapped to v in [0, 0.5] covers the image's bottom rows: blue. Mapped to [0.5, 1]: green.
    const auto path = twoToneTexture("roof-two-tone.png", {0, 255, 0}, {0, 0, 255});
    for (const auto& [v0, v1, hue] : {std::tuple{0.0, 0.5, 240.0}, std::tuple{0.5, 1.0, 120.0}}) {
        Building b;
        addBox(b, 0, 0, 10, 10, 0, 5);
        Surface& roof = b.surfaces[1];
        roof.texture = 0;
        roof.uvs = {{{0, v0}, {1, v0}, {1, v1}, {0, v1}}};
        CityModel m = modelWith(b);
        m.textures.add({"roof-two-tone.png", path, true});
        const BuildingFacts f = analyzeBuilding(m, 0);
        EXPECT_TRUE(f.roof.fromTexture);
        EXPECT_GT(f.roof.samples, 10u);
        EXPECT_NEAR(f.roof.hueMean, hue, 1.0);
        EXPECT_LT(f.roof.hueDeviation, 1.0);  // one colour: no spread
        EXPECT_NEAR(f.roof.saturationMean, 1.0, 1e-9);
    }
}

TEST(Analysis, MixedRoofTexelsHaveSpreadAndCircularMean) {
    // Whole image: half hue 350 (red-magenta), half hue 10 (orange-red). The arithmetic mean would be
    // 180 (cyan); the circular mean is 0, with a spread of about 10 degrees.
    const auto path = twoToneTexture("roof-wrap.png", {255, 0, 43}, {255, 43, 0});
    Building b;
    addBox(b, 0, 0, 10, 10, 0, 5);
    b.surfaces[1].texture = 0;
    b.surfaces[1].uvs = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
    CityModel m = modelWith(b);
    m.textures.add({"roof-wrap.png", path, true});
    const BuildingFacts f = analyzeBuilding(m, 0);
    const double d = std::min(f.roof.hueMean, 360.0 - f.roof.hueMean);
    EXPECT_LT(d, 1.0) << f.roof.hueMean;
    EXPECT_NEAR(f.roof.hueDeviation, 10.1, 1.0);
}

TEST(Analysis, UntexturedRoofUsesMaterialColour) {
    Building b;
    addBox(b, 0, 0, 10, 10, 0, 5);
    b.surfaces[1].material = 0;
    CityModel m = modelWith(b);
    m.materials.push_back({"tiles", glm::vec3(0.0f, 0.0f, 1.0f), 0.0f});
    const BuildingFacts f = analyzeBuilding(m, 0);
    EXPECT_FALSE(f.roof.fromTexture);
    EXPECT_NEAR(f.roof.hueMean, 240.0, 1e-6);
    EXPECT_NEAR(f.roof.valueMean, 1.0, 1e-9);
}

TEST(Analysis, MissingRoofTextureFallsBackToMaterial) {
    Building b;
    addBox(b, 0, 0, 10, 10, 0, 5);
    b.surfaces[1].texture = 0;
    b.surfaces[1].material = 0;
    b.surfaces[1].uvs = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
    CityModel m = modelWith(b);
    m.textures.add({"gone.png", "/nonexistent/gone.png", false});
    m.materials.push_back({"green", glm::vec3(0.0f, 1.0f, 0.0f), 0.0f});
    const BuildingFacts f = analyzeBuilding(m, 0);
    EXPECT_FALSE(f.roof.fromTexture);
    EXPECT_NEAR(f.roof.hueMean, 120.0, 1e-6);
}

TEST(Analysis, RgbToHsvKnownValues) {
    EXPECT_EQ(rgbToHsv(255, 0, 0), glm::dvec3(0, 1, 1));
    EXPECT_EQ(rgbToHsv(0, 255, 0), glm::dvec3(120, 1, 1));
    EXPECT_EQ(rgbToHsv(0, 0, 255), glm::dvec3(240, 1, 1));
    EXPECT_EQ(rgbToHsv(128, 128, 128).y, 0.0);  // grey: no saturation
    EXPECT_NEAR(rgbToHsv(255, 0, 255).x, 300.0, 1e-9);
}

TEST(Analysis, ModelIsAnalysedInParallelInOrder) {
    CityModel m;
    for (int i = 0; i < 50; ++i) {
        Building b;
        addBox(b, i * 20.0, 0, i * 20.0 + 10, 10, 0, 3 + i);
        m.buildings.push_back(b);
    }
    const auto facts = analyzeModel(m);
    ASSERT_EQ(facts.size(), 50u);
    for (int i = 0; i < 50; ++i) {
        EXPECT_EQ(facts[std::size_t(i)].building, i);
        EXPECT_DOUBLE_EQ(facts[std::size_t(i)].height, 3.0 + i);
    }
}
