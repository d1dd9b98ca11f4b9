// CityJSON / CityJSONSeq readers on the real third-party samples in ../shared/data (counts from its
// README.md, which were taken from the files themselves).
#include "citylod/preprocess/Readers.h"

#include "ImageCompare.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

using namespace citylod;

namespace {

std::size_t warningsContaining(const CityModel& m, const std::string& text) {
    std::size_t n = 0;
    for (const auto& w : m.warnings) n += w.find(text) != std::string::npos;
    return n;
}

} // namespace

TEST(CityJsonData, ZurichMergesPartsIntoTheirBuildings) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cjio-testdata/zurich/zurich_subset_lod2.json");
    auto m = readCityJson(file);
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m->buildings.size(), 49u);
    std::size_t parts = 0;
    for (const auto& b : m->buildings) parts += b.partIds.size();
    EXPECT_EQ(parts, 161u);
    EXPECT_EQ(m->epsg, 2056);
    EXPECT_TRUE(m->skippedObjects.empty());
    std::set<SemanticClass> classes;
    for (const auto& b : m->buildings)
        for (const auto& s : b.surfaces) classes.insert(s.semantic);
    EXPECT_TRUE(classes.count(SemanticClass::Roof) && classes.count(SemanticClass::Wall) &&
                classes.count(SemanticClass::Ground));
    EXPECT_GT(m->triangleCount(), m->surfaceCount());
    // Local frame: EPSG:2056 coordinates are ~2.68e6 / 1.25e6; local ones must be small.
    const Box3 box = m->bounds();
    EXPECT_GE(box.min.x, 0.0);
    EXPECT_LT(box.max.x, 20000.0);  // the subset spans ~9 km
    EXPECT_GT(m->origin.x, 2.0e6);
}

TEST(CityJsonData, DelftCountsNonBuildingsAsSkipped) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cjio-testdata/delft.json");
    auto m = readCityJson(file);
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m->buildings.size(), 160u);
    int skipped = 0;
    for (const auto& [type, n] : m->skippedObjects) skipped += n;
    EXPECT_EQ(skipped, 570 - 160);
    EXPECT_EQ(m->skippedObjects.at("Road"), 143);
    EXPECT_EQ(m->skippedObjects.at("PlantCover"), 126);
    EXPECT_EQ(m->epsg, 7415);
}

TEST(CityJsonData, FzkHausFindsAllFiveTextures) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/fzk-haus-lod2-textured/01-FZK-Haus-LoD2-Tex-no-Storey-CG30-V01_formatted.json");
    auto m = readCityJson(file);
    ASSERT_TRUE(m) << m.error().message;
    ASSERT_EQ(m->buildings.size(), 1u);
    EXPECT_EQ(m->textures.size(), 5u);
    EXPECT_EQ(m->textures.missingCount(), 0u);
    EXPECT_EQ(m->epsg, 25832);
    std::size_t textured = 0;
    for (const auto& s : m->buildings[0].surfaces) {
        if (s.texture < 0) continue;
        ++textured;
        ASSERT_EQ(s.uvs.size(), s.rings.size());
        for (std::size_t r = 0; r < s.rings.size(); ++r) EXPECT_EQ(s.uvs[r].size(), s.rings[r].size());
    }
    EXPECT_GT(textured, 0u);
    EXPECT_FALSE(m->textures.image(0).empty());  // decodes on demand
}

TEST(CityJsonData, RotterdamWarnsMissingTexturesAndStillLoads) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cjio-testdata/rotterdam/rotterdam_subset.json");
    auto m = readCityJson(file);
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m->buildings.size(), 16u);
    const std::size_t missing = m->textures.missingCount();
    EXPECT_GT(missing, 0u);
    EXPECT_LT(missing, m->textures.size());  // some images are present
    EXPECT_EQ(warningsContaining(*m, "not found"), missing);  // one warning per missing image
    EXPECT_GT(m->triangleCount(), 0u);
}

TEST(CityJsonData, MultiLodChoosesPerBuilding) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cjio-testdata/multi_lod.json");
    auto highest = readCityJson(file);
    ASSERT_TRUE(highest) << highest.error().message;
    EXPECT_EQ(highest->buildings.size(), 10u);
    ReadOptions lowest;
    lowest.lod = "lowest";
    auto low = readCityJson(file, lowest);
    ASSERT_TRUE(low);
    for (std::size_t i = 0; i < highest->buildings.size(); ++i) {
        const Building& b = highest->buildings[i];
        ASSERT_FALSE(b.lodsAvailable.empty());
        EXPECT_EQ(b.lod, b.lodsAvailable.back()) << b.id;
        EXPECT_EQ(low->buildings[i].lod, b.lodsAvailable.front()) << b.id;
    }
    ReadOptions exact;
    exact.lod = "1.2";
    auto one = readCityJson(file, exact);
    ASSERT_TRUE(one);
    for (const auto& b : one->buildings)
        if (std::find(b.lodsAvailable.begin(), b.lodsAvailable.end(), "1.2") != b.lodsAvailable.end()) {
            EXPECT_EQ(b.lod, "1.2") << b.id;
        }
}

TEST(CityJsonData, EdgeCaseSamplesLoad) {
    struct Sample {
        const char* path;
        std::size_t buildings;
    };
    const Sample samples[] = {
        {"cityjson/cjio-testdata/DH_01_subs.city.json", 4},
        {"cityjson/cjio-testdata/cube.json", 1},
        {"cityjson/cjio-testdata/minimal.json", 0},
        {"cityjson/cjio-testdata/dummy/dummy.json", 1},
        {"cityjson/cjio-testdata/dummy/dummy_noappearance.json", 1},
        {"cityjson/cjio-testdata/dummy/rectangle.json", 1},
        {"cityjson/cjio-testdata/material/mt-1.json", 1},
        {"cityjson/cjio-testdata/material/mt-2.json", 1},
        {"cityjson/cjio-testdata/material/mt-1-triangulated.json", 1},
        {"cityjson/cjio-testdata/material/mt-2-triangulated.json", 1},
        {"cityjson/cjio-testdata/rotterdam/rotterdam_one.json", 1},
        {"cityjson/cjio-testdata/rotterdam/rotterdam_subset_cjio_test.json", 16},  // 1.1 without transform
        {"cityjson/cjio-testdata/delft_1b.json", 1},
    };
    for (const Sample& s : samples) {
        CITYLOD_REQUIRE_SHARED_FILE(file, s.path);
        auto m = readCityModel(file);
        ASSERT_TRUE(m) << m.error().message;
        EXPECT_EQ(m->buildings.size(), s.buildings) << s.path;
    }
}

TEST(CityJsonData, MaterialIndexOverflowInARealFileIsRejectedOrSkipped) {
    // cjio's dummy uses material index 5 of 5 materials in theme "vv". cjval calls the same defect INVALID
    // (conformance/cjval material*.city.json), so it is rejected by default, naming theme and index; with
    // skipInvalid only that object goes (it is a CityFurniture, so no building is lost).
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cjio-testdata/dummy/multisurface_with_material.json");
    auto strict = readCityJson(file);
    ASSERT_FALSE(strict);
    EXPECT_NE(strict.error().message.find("/material/vv/value: material index 5 out of range"), std::string::npos)
        << strict.error().message;
    ReadOptions lenient;
    lenient.skipInvalid = true;
    auto m = readCityJson(file, lenient);
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m->warnings.size(), 1u);
    // The CompositeSolid sample assigns materials without any appearance.materials: same treatment.
    CITYLOD_REQUIRE_SHARED_FILE(composite, "cityjson/cjio-testdata/dummy/composite_solid_with_material.json");
    auto c = readCityJson(composite);
    ASSERT_FALSE(c);
    EXPECT_NE(c.error().message.find("/material/irradiation/values/0/0/0: material index 0 out of range (0..0)"),
              std::string::npos) << c.error().message;
    EXPECT_TRUE(readCityJson(composite, lenient));
}

TEST(CityJsonData, MaterialsAreAssigned) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cjio-testdata/material/mt-1.json");
    auto m = readCityJson(file);
    ASSERT_TRUE(m) << m.error().message;
    ASSERT_FALSE(m->materials.empty());
    std::size_t withMaterial = 0;
    for (const auto& b : m->buildings)
        for (const auto& s : b.surfaces) withMaterial += s.material >= 0;
    EXPECT_GT(withMaterial, 0u);
}

TEST(CityJsonData, CityJsonSeq3dbagStreamsFeatures) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cityjsonseq-3dbag/small.city.jsonl");
    std::size_t calls = 0;
    auto context = readCityJsonSeq(file, {}, [&](Building&& b, const CityModel& ctx) -> Result<void> {
        ++calls;
        EXPECT_EQ(ctx.epsg, 7415);
        EXPECT_EQ(b.lod, "2.2");  // 3DBAG offers 0, 1.2, 1.3, 2.2 (parts carry the 1.x/2.2 solids)
        EXPECT_FALSE(b.partIds.empty());
        EXPECT_GT(b.surfaces.size(), 0u);
        return {};
    });
    ASSERT_TRUE(context) << context.error().message;
    EXPECT_EQ(calls, 3u);  // 3 features after the header line
    EXPECT_EQ(context->origin, glm::dvec3(85088, 446394, 45));  // floor of the header's translate
    auto collected = readCityModel(file);
    ASSERT_TRUE(collected);
    EXPECT_EQ(collected->buildings.size(), 3u);
}

TEST(CityJsonData, CityJsonSeqCallbackErrorStopsTheRead) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cityjsonseq-3dbag/small.city.jsonl");
    std::size_t calls = 0;
    auto r = readCityJsonSeq(file, {}, [&](Building&&, const CityModel&) -> Result<void> {
        ++calls;
        return makeError(ErrorCode::Io, "disk full");
    });
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message, "disk full");
    EXPECT_EQ(calls, 1u);
}

TEST(CityJsonData, CityJsonSeqWithTemplatesAndTextures) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cityjsonseq-3dbag/geom_temp.city.jsonl");
    // Template 1 says {"value": 2} with 2 header materials: invalid (see the material test above), so a
    // strict read fails on the first object that instances it, naming the template and the instance.
    auto strict = readCityJsonSeq(file);
    ASSERT_FALSE(strict);
    EXPECT_NE(strict.error().message.find("line 4: /geometry-templates/templates/1/material/visual"),
              std::string::npos) << strict.error().message;
    EXPECT_NE(strict.error().message.find("instanced at /CityObjects/"), std::string::npos);
    ReadOptions lenient;
    lenient.skipInvalid = true;
    auto m = readCityJsonSeq(file, lenient);
    ASSERT_TRUE(m) << m.error().message;
    // Its objects are a GenericCityObject, a Bridge and vegetation: validated, counted, not buildings.
    EXPECT_TRUE(m->buildings.empty());
    EXPECT_EQ(m->skippedObjects.at("Bridge"), 1);
    EXPECT_GT(m->skippedObjects.at("SolitaryVegetationObject"), 0);
    EXPECT_GT(m->warnings.size(), 0u);
}
