// CityJSON reader on tiny hand-written documents (each test says why its expectation is right).
#include "citylod/preprocess/Readers.h"

#include <gtest/gtest.h>

#include <string>

using namespace citylod;

namespace {

// A unit cube as a Solid, vertices in millimetres (scale 0.001) far from the origin.
const char* kCube = R"({
  "type": "CityJSON", "version": "2.0",
  "transform": {"scale": [0.001, 0.001, 0.001], "translate": [85000.5, 446000.25, 0.0]},
  "metadata": {"referenceSystem": "https://www.opengis.net/def/crs/EPSG/0/7415"},
  "CityObjects": {
    "b1": {"type": "Building", "attributes": {"measuredHeight": 1.0, "name": "cube", "tags": [1, 2]},
           "children": ["b1-part"]},
    "b1-part": {"type": "BuildingPart", "parents": ["b1"], "geometry": [{
      "type": "Solid", "lod": "2.2",
      "boundaries": [[ [[0,3,2,1]], [[4,5,6,7]], [[0,1,5,4]], [[1,2,6,5]], [[2,3,7,6]], [[3,0,4,7]] ]],
      "semantics": {"surfaces": [{"type": "GroundSurface"}, {"type": "RoofSurface"}, {"type": "WallSurface"}],
                    "values": [[0, 1, 2, 2, 2, 2]]}
    }, {
      "type": "MultiSurface", "lod": "1", "boundaries": [[[0,3,2,1]]]
    }]},
    "tree": {"type": "SolitaryVegetationObject"}
  },
  "vertices": [[0,0,0],[1000,0,0],[1000,1000,0],[0,1000,0],[0,0,1000],[1000,0,1000],[1000,1000,1000],[0,1000,1000]]
})";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

} // namespace

TEST(CityJson, CubeWithPartMergedSemanticsAndLocalFrame) {
    auto m = readCityJsonText(kCube, "cube.json", {});
    ASSERT_TRUE(m) << m.error().message;
    ASSERT_EQ(m->buildings.size(), 1u);  // the part is merged into its parent
    const Building& b = m->buildings[0];
    EXPECT_EQ(b.id, "b1");
    EXPECT_EQ(b.partIds, std::vector<std::string>{"b1-part"});
    ASSERT_EQ(b.volumes.size(), 1u);
    EXPECT_EQ(b.volumes[0].kind, VolumeKind::BuildingPart);
    EXPECT_EQ(b.lod, "2.2");  // highest of {1, 2.2}
    EXPECT_EQ(b.lodsAvailable, (std::vector<std::string>{"1", "2.2"}));
    ASSERT_EQ(b.surfaces.size(), 6u);
    EXPECT_EQ(b.surfaces[0].semantic, SemanticClass::Ground);
    EXPECT_EQ(b.surfaces[1].semantic, SemanticClass::Roof);
    EXPECT_EQ(b.surfaces[2].semantic, SemanticClass::Wall);
    EXPECT_EQ(b.surfaces[0].volume, 0);
    EXPECT_EQ(m->triangleCount(), 12u);  // 6 quads
    EXPECT_DOUBLE_EQ(b.sourceHeight, 1.0);
    EXPECT_EQ(b.attributes.at("name"), "cube");
    EXPECT_EQ(b.attributes.at("tags"), "[1,2]");
    EXPECT_EQ(m->epsg, 7415);
    // Origin = floor of the smallest coordinate: (85000, 446000, 0); the cube's corner is (0.5, 0.25, 0).
    EXPECT_EQ(m->origin, glm::dvec3(85000, 446000, 0));
    const Box3 box = m->bounds();
    EXPECT_NEAR(box.min.x, 0.5, 1e-9);
    EXPECT_NEAR(box.min.y, 0.25, 1e-9);
    EXPECT_NEAR(box.max.z, 1.0, 1e-9);
    EXPECT_EQ(m->skippedObjects.at("SolitaryVegetationObject"), 1);
}

TEST(CityJson, ExactLodAndLowest) {
    ReadOptions options;
    options.lod = "1";
    auto m = readCityJsonText(kCube, "cube.json", {}, options);
    ASSERT_TRUE(m);
    EXPECT_EQ(m->buildings[0].lod, "1");
    EXPECT_EQ(m->buildings[0].surfaces.size(), 1u);
    options.lod = "3";  // absent: falls back to the highest, with one warning
    m = readCityJsonText(kCube, "cube.json", {}, options);
    ASSERT_TRUE(m);
    EXPECT_EQ(m->buildings[0].lod, "2.2");
    ASSERT_EQ(m->warnings.size(), 1u);
    EXPECT_NE(m->warnings[0].find("no LoD 3"), std::string::npos);
}

TEST(CityJson, ViolationsNameFilePointerAndReason) {
    struct Case {
        const char* from;
        const char* to;
        const char* expected;  // substring of the message
    };
    const Case cases[] = {
        {"[[0,3,2,1]], [[4,5,6,7]]", "[[0,3,2,99]], [[4,5,6,7]]",
         "/CityObjects/b1-part/geometry/0/boundaries/0/0/0/3: vertex index 99 out of range"},
        // One level too shallow: the shell level sees 6 entries for 1 shell.
        {"\"values\": [[0, 1, 2, 2, 2, 2]]", "\"values\": [0, 1, 2, 2, 2, 2]",
         "/geometry/0/semantics/values: values have 6 entries where boundaries have 1"},
        // One level too deep: the leaf is an array.
        {"\"values\": [[0, 1, 2, 2, 2, 2]]", "\"values\": [[[0], 1, 2, 2, 2, 2]]",
         "/semantics/values/0/0: semantic surface index is not an integer"},
        {"\"values\": [[0, 1, 2, 2, 2, 2]]", "\"values\": [[0, 1, 2, 2, 2]]", "values have 5 entries where boundaries have 6"},
        {"\"values\": [[0, 1, 2, 2, 2, 2]]", "\"values\": [[0, 1, 7, 2, 2, 2]]", "semantic surface index 7 out of range"},
        {"\"scale\": [0.001, 0.001, 0.001]", "\"scale\": [0.001, 0, 0.001]", "/transform/scale: scale has a zero component"},
        {"[1000,0,0]", "[1e400,0,0]", "not valid JSON"},
        {"\"parents\": [\"b1\"]", "\"parents\": [\"nobody\"]", "/CityObjects/b1-part/parents/0: does not name"},
        {"\"type\": \"CityJSON\",", "", "/type: missing"},
        {"\"version\": \"2.0\"", "\"version\": \"0.9\"", "version 0.9 is not supported"},
    };
    for (const Case& c : cases) {
        auto m = readCityJsonText(replaced(kCube, c.from, c.to), "bad.json", {});
        ASSERT_FALSE(m) << c.to;
        EXPECT_EQ(m.error().message.rfind("bad.json: ", 0), 0u) << m.error().message;
        EXPECT_NE(m.error().message.find(c.expected), std::string::npos) << m.error().message;
    }
}

TEST(CityJson, SkipInvalidDropsOnlyTheBadBuilding) {
    std::string two = replaced(kCube, "\"tree\": {\"type\": \"SolitaryVegetationObject\"}",
                               R"("b2": {"type": "Building", "geometry": [{"type": "MultiSurface", "lod": "1",
                                  "boundaries": [[[0, 1, 42]]]}]})");
    EXPECT_FALSE(readCityJsonText(two, "two.json", {}));
    ReadOptions options;
    options.skipInvalid = true;
    auto m = readCityJsonText(two, "two.json", {}, options);
    ASSERT_TRUE(m);
    ASSERT_EQ(m->buildings.size(), 1u);
    EXPECT_EQ(m->buildings[0].id, "b1");
    ASSERT_EQ(m->warnings.size(), 1u);
    EXPECT_NE(m->warnings[0].find("/CityObjects/b2/geometry/0"), std::string::npos) << m->warnings[0];
}

TEST(CityJson, GeometryInstanceIsPlacedByMatrixAndReferencePoint) {
    // Template: a 1x1 square at z = 0. Instance: scaled by 2, moved to reference vertex (10, 20, 5). So
    // the square spans x 10..12, y 20..22 at z 5 (origin 0 because vertex (0,0,0) is the smallest).
    const char* doc = R"({"type": "CityJSON", "version": "2.0",
      "transform": {"scale": [1, 1, 1], "translate": [0, 0, 0]},
      "CityObjects": {"b": {"type": "Building", "geometry": [{"type": "GeometryInstance", "template": 0,
         "boundaries": [1], "transformationMatrix": [2,0,0,0, 0,2,0,0, 0,0,2,0, 0,0,0,1]}]}},
      "geometry-templates": {"templates": [{"type": "MultiSurface", "lod": "2",
         "boundaries": [[[0, 1, 2, 3]]]}], "vertices-templates": [[0,0,0],[1,0,0],[1,1,0],[0,1,0]]},
      "vertices": [[0, 0, 0], [10, 20, 5]]})";
    auto m = readCityJsonText(doc, "inst.json", {});
    ASSERT_TRUE(m) << m.error().message;
    ASSERT_EQ(m->buildings.size(), 1u);
    EXPECT_EQ(m->buildings[0].lod, "2");
    const Box3 box = m->bounds();
    EXPECT_EQ(box.min, glm::dvec3(10, 20, 5));
    EXPECT_EQ(box.max, glm::dvec3(12, 22, 5));
}

TEST(CityJson, TexturesAndMaterialsResolveAndRefuseUnsafePaths) {
    // Four textures: a missing relative file, a URL, an absolute path and a ".." escape. None may be
    // opened; each gives one warning; the surface still loads with its uvs.
    const char* doc = R"({"type": "CityJSON", "version": "2.0",
      "transform": {"scale": [1, 1, 1], "translate": [0, 0, 0]},
      "appearance": {
        "materials": [{"name": "red", "diffuseColor": [1, 0, 0]}],
        "textures": [{"image": "tex/missing.png"}, {"image": "https://example.com/a.png"},
                     {"image": "/etc/passwd"}, {"image": "../../secret.png"}],
        "vertices-texture": [[0, 0], [1, 0], [1, 1], [0, 1]]},
      "CityObjects": {"b": {"type": "Building", "geometry": [{"type": "MultiSurface", "lod": "2",
         "boundaries": [[[0, 1, 2, 3]]],
         "material": {"look": {"values": [0]}},
         "texture": {"photo": {"values": [[[0, 0, 1, 2, 3]]]}}}]}},
      "vertices": [[0,0,0],[1,0,0],[1,1,0],[0,1,0]]})";
    auto m = readCityJsonText(doc, "tex.json", "/nonexistent-dir");
    ASSERT_TRUE(m) << m.error().message;
    ASSERT_EQ(m->textures.size(), 4u);
    EXPECT_EQ(m->textures.missingCount(), 4u);
    EXPECT_TRUE(m->textures.entry(1).path.empty());  // URL refused, never resolved
    EXPECT_TRUE(m->textures.entry(2).path.empty());
    EXPECT_TRUE(m->textures.entry(3).path.empty());
    EXPECT_EQ(m->warnings.size(), 4u);
    const Surface& s = m->buildings.at(0).surfaces.at(0);
    EXPECT_EQ(s.texture, 0);
    EXPECT_EQ(s.material, 0);
    EXPECT_EQ(m->materials[0].diffuse, glm::vec3(1, 0, 0));
    ASSERT_EQ(s.uvs.size(), 1u);
    EXPECT_EQ(s.uvs[0][2], glm::dvec2(1, 1));
}

TEST(CityJson, DegeneratePolygonIsDroppedWithAWarningNotFatal) {
    // Ground ring 0,3,3,0 has 2 distinct vertices: no area, so dropping it changes no geometry (real
    // files such as Rotterdam's contain these); the other 5 faces stay.
    auto m = readCityJsonText(replaced(kCube, "[[0,3,2,1]], [[4,5,6,7]]", "[[0,3,3,0]], [[4,5,6,7]]"), "sliver.json", {});
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m->buildings[0].surfaces.size(), 5u);
    ASSERT_EQ(m->warnings.size(), 1u);
    EXPECT_NE(m->warnings[0].find("sliver.json: /CityObjects/b1-part/geometry/0/boundaries/0/0/0: ring has 2 distinct"),
              std::string::npos) << m->warnings[0];
}
