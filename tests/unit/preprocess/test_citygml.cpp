// CityGML reader: hand-made documents whose expected counts follow from their construction, the real
// citygml4j / FZK-Haus samples, and damaged copies of them.
#include "citylod/preprocess/FormatReaders.h"

#include "ImageCompare.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace citylod;

namespace {

std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::size_t countSemantic(const Building& b, SemanticClass c) {
    std::size_t n = 0;
    for (const auto& s : b.surfaces) n += s.semantic == c;
    return n;
}

// A 10 x 10 x 10 box reduced to four polygons at LoD2: roof R1, ground G1, the south wall W1 with a
// 2 x 2 m hole, and window Win1 filling that hole. The lod2Solid refers to all four by xlink, so a reader
// that does not deduplicate would emit 8 polygons. A separate lod1Solid holds one polygon (for the LoD
// choice). The roof has a red X3DMaterial and a ParameterizedTexture whose image does not exist.
const char* kBox = R"(<?xml version="1.0" encoding="UTF-8"?>
<CityModel xmlns="http://www.opengis.net/citygml/2.0" xmlns:gml="http://www.opengis.net/gml"
  xmlns:bldg="http://www.opengis.net/citygml/building/2.0" xmlns:app="http://www.opengis.net/citygml/appearance/2.0"
  xmlns:xlink="http://www.w3.org/1999/xlink" xmlns:gen="http://www.opengis.net/citygml/generics/2.0">
 <gml:boundedBy><gml:Envelope srsName="urn:ogc:def:crs,crs:EPSG::25832,crs:EPSG::5783" srsDimension="3">
  <gml:lowerCorner>500000 5400000 0</gml:lowerCorner><gml:upperCorner>500010 5400010 10</gml:upperCorner>
 </gml:Envelope></gml:boundedBy>
 <app:appearanceMember><app:Appearance><app:theme>rgb</app:theme>
  <app:surfaceDataMember><app:X3DMaterial><app:diffuseColor>1 0 0</app:diffuseColor>
   <app:transparency>0.25</app:transparency><app:target>#R1</app:target></app:X3DMaterial></app:surfaceDataMember>
  <app:surfaceDataMember><app:ParameterizedTexture><app:imageURI>tex/roof.png</app:imageURI>
   <app:target uri="#R1"><app:TexCoordList>
    <app:textureCoordinates ring="#R1r">0 0 1 0 1 1 0 1 0 0</app:textureCoordinates>
   </app:TexCoordList></app:target></app:ParameterizedTexture></app:surfaceDataMember>
 </app:Appearance></app:appearanceMember>
 <cityObjectMember>
  <bldg:Building gml:id="B1">
   <bldg:measuredHeight uom="m">10</bldg:measuredHeight>
   <gen:stringAttribute name="owner"><gen:value>city</gen:value></gen:stringAttribute>
   <bldg:lod1Solid><gml:Solid><gml:exterior><gml:CompositeSurface><gml:surfaceMember>
    <gml:Polygon gml:id="L1"><gml:exterior><gml:LinearRing><gml:posList>
     500000 5400000 10 500010 5400000 10 500010 5400010 10 500000 5400010 10 500000 5400000 10
    </gml:posList></gml:LinearRing></gml:exterior></gml:Polygon>
   </gml:surfaceMember></gml:CompositeSurface></gml:exterior></gml:Solid></bldg:lod1Solid>
   <bldg:lod2Solid><gml:Solid><gml:exterior><gml:CompositeSurface>
    <gml:surfaceMember xlink:href="#R1"/><gml:surfaceMember xlink:href="#G1"/>
    <gml:surfaceMember xlink:href="#W1"/><gml:surfaceMember xlink:href="#Win1"/>
   </gml:CompositeSurface></gml:exterior></gml:Solid></bldg:lod2Solid>
   <bldg:boundedBy><bldg:RoofSurface><bldg:lod2MultiSurface><gml:MultiSurface><gml:surfaceMember>
    <gml:Polygon gml:id="R1"><gml:exterior><gml:LinearRing gml:id="R1r"><gml:posList srsDimension="3">
     500000 5400000 10 500010 5400000 10 500010 5400010 10 500000 5400010 10 500000 5400000 10
    </gml:posList></gml:LinearRing></gml:exterior></gml:Polygon>
   </gml:surfaceMember></gml:MultiSurface></bldg:lod2MultiSurface></bldg:RoofSurface></bldg:boundedBy>
   <bldg:boundedBy><bldg:GroundSurface><bldg:lod2MultiSurface><gml:MultiSurface><gml:surfaceMember>
    <gml:Polygon gml:id="G1"><gml:exterior><gml:LinearRing>
     <gml:pos>500000 5400000 0</gml:pos><gml:pos>500000 5400010 0</gml:pos><gml:pos>500010 5400010 0</gml:pos>
     <gml:pos>500010 5400000 0</gml:pos><gml:pos>500000 5400000 0</gml:pos>
    </gml:LinearRing></gml:exterior></gml:Polygon>
   </gml:surfaceMember></gml:MultiSurface></bldg:lod2MultiSurface></bldg:GroundSurface></bldg:boundedBy>
   <bldg:boundedBy><bldg:WallSurface><bldg:lod2MultiSurface><gml:MultiSurface><gml:surfaceMember>
    <gml:Polygon gml:id="W1"><gml:exterior><gml:LinearRing><gml:posList>
     500000 5400000 0 500010 5400000 0 500010 5400000 10 500000 5400000 10 500000 5400000 0
    </gml:posList></gml:LinearRing></gml:exterior>
    <gml:interior><gml:LinearRing><gml:posList>
     504 5400000 4 500004 5400000 6 500006 5400000 6 500006 5400000 4 504 5400000 4
    </gml:posList></gml:LinearRing></gml:interior></gml:Polygon>
   </gml:surfaceMember></gml:MultiSurface></bldg:lod2MultiSurface>
    <bldg:opening><bldg:Window><bldg:lod2MultiSurface><gml:MultiSurface><gml:surfaceMember>
     <gml:OrientableSurface orientation="-"><gml:baseSurface>
      <gml:Polygon gml:id="Win1"><gml:exterior><gml:LinearRing><gml:posList>
       500004 5400000 4 500004 5400000 6 500006 5400000 6 500006 5400000 4 500004 5400000 4
      </gml:posList></gml:LinearRing></gml:exterior></gml:Polygon>
     </gml:baseSurface></gml:OrientableSurface>
    </gml:surfaceMember></gml:MultiSurface></bldg:lod2MultiSurface></bldg:Window></bldg:opening>
   </bldg:WallSurface></bldg:boundedBy>
  </bldg:Building>
 </cityObjectMember>
 <cityObjectMember><Road gml:id="R"/></cityObjectMember>
</CityModel>
)";

std::string boxWithFixedHole() {
    // The hole's first vertex above is deliberately written "504" in one place to be replaced here: tests
    // that need a valid file use this, the bad-coordinate test uses the raw text.
    std::string text = kBox;
    for (std::size_t at; (at = text.find(" 504 5400000 4")) != std::string::npos;) text.replace(at, 4, " 500004");
    return text;
}

} // namespace

TEST(CityGml, HandMadeBoxDeduplicatesXlinksAndKeepsSemanticsHolesAndAppearance) {
    const std::string dir = citylod::test::testOutputDir() + "/citygml-box";
    std::filesystem::create_directories(dir);
    auto model = readCityGmlFromString(boxWithFixedHole(), "box.gml", dir);
    ASSERT_TRUE(model) << model.error().message;
    ASSERT_EQ(model->buildings.size(), 1u);
    const Building& b = model->buildings[0];
    EXPECT_EQ(b.id, "B1");
    EXPECT_EQ(b.lod, "2");
    EXPECT_EQ(b.lodsAvailable, (std::vector<std::string>{"1", "2"}));
    ASSERT_EQ(b.surfaces.size(), 4u);  // R1, G1, W1, Win1 once each despite the lod2Solid xlinks
    EXPECT_EQ(countSemantic(b, SemanticClass::Roof), 1u);
    EXPECT_EQ(countSemantic(b, SemanticClass::Ground), 1u);
    EXPECT_EQ(countSemantic(b, SemanticClass::Wall), 1u);
    EXPECT_EQ(countSemantic(b, SemanticClass::Window), 1u);
    EXPECT_EQ(b.attributes.at("owner"), "city");
    EXPECT_DOUBLE_EQ(b.sourceHeight, 10.0);
    EXPECT_EQ(model->skippedObjects.at("Road"), 1);
    EXPECT_EQ(model->epsg, 25832);
    EXPECT_EQ(model->origin, glm::dvec3(500005, 5400005, 0));  // centre of the box, z = 0
    for (const auto& s : b.surfaces) {
        EXPECT_FALSE(s.triangles.empty());
        if (s.semantic == SemanticClass::Wall) {
            ASSERT_EQ(s.rings.size(), 2u);  // the hole
            EXPECT_EQ(s.rings[0].size(), 4u);  // closing vertex removed
            EXPECT_EQ(s.triangles.size(), 8u);  // a square with a square hole: 8 vertices, 1 hole -> 8 triangles
        }
        if (s.semantic == SemanticClass::Window) {
            // The ring is (4,4) (4,6) (6,6) (6,4) in x/z; orientation="-" reverses it to (6,4) (6,6) (4,6)
            // (4,4). Relative to the origin (500005, 5400005, 0): x 6 -> 1, y -> -5.
            EXPECT_EQ(s.rings[0][0], glm::dvec3(1, -5, 4));
            EXPECT_EQ(s.rings[0][1], glm::dvec3(1, -5, 6));
        }
        if (s.semantic == SemanticClass::Roof) {
            ASSERT_GE(s.material, 0);
            EXPECT_EQ(model->materials[std::size_t(s.material)].diffuse, glm::vec3(1, 0, 0));
            EXPECT_FLOAT_EQ(model->materials[std::size_t(s.material)].transparency, 0.25f);
            ASSERT_GE(s.texture, 0);
            ASSERT_EQ(s.uvs.size(), 1u);
            EXPECT_EQ(s.uvs[0], (std::vector<glm::dvec2>{{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
            EXPECT_FALSE(model->textures.entry(s.texture).exists);  // tex/roof.png is not there
        }
    }
    bool warned = false;
    for (const auto& w : model->warnings) warned |= w.find("tex/roof.png") != std::string::npos;
    EXPECT_TRUE(warned);

    FormatReadOptions lod1;
    lod1.lod = "1";
    auto low = readCityGmlFromString(boxWithFixedHole(), "box.gml", dir, lod1);
    ASSERT_TRUE(low) << low.error().message;
    EXPECT_EQ(low->buildings[0].lod, "1");
    EXPECT_EQ(low->buildings[0].surfaces.size(), 1u);
}

TEST(CityGml, BadInputNamesTheLineAndReason) {
    // The raw text has a hole vertex "504 5400000 4" that is fine as a number but makes the hole cross
    // the outer ring: the triangulation drops that wall with a warning instead of failing the file.
    auto crossing = readCityGmlFromString(kBox, "box.gml", "");
    ASSERT_TRUE(crossing) << crossing.error().message;
    EXPECT_EQ(crossing->buildings[0].surfaces.size(), 3u);

    const std::string good = boxWithFixedHole();
    // Truncated in the middle of an element: pugixml's offset becomes a line number.
    auto truncated = readCityGmlFromString(good.substr(0, good.size() / 2), "cut.gml", "");
    ASSERT_FALSE(truncated);
    EXPECT_NE(truncated.error().message.find("cut.gml: line "), std::string::npos) << truncated.error().message;

    // A broken number in the roof's posList (the LoD2 geometry that is read; an unused LoD1 is not parsed).
    std::string notNumber = good;
    const std::size_t posList = notNumber.find("<gml:posList", notNumber.find("gml:id=\"R1r\""));
    notNumber.replace(notNumber.find("500010", posList), 6, "5OOO10");
    const std::size_t line = std::size_t(std::count(notNumber.begin(), notNumber.begin() + std::ptrdiff_t(posList), '\n')) + 1;
    auto bad = readCityGmlFromString(notNumber, "bad.gml", "");
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().message.find("\"5OOO10\" is not a finite number"), std::string::npos) << bad.error().message;
    EXPECT_NE(bad.error().message.find("bad.gml: line " + std::to_string(line) + ":"), std::string::npos)
        << bad.error().message;

    std::string dangling = good;
    dangling.replace(dangling.find("xlink:href=\"#G1\""), 16, "xlink:href=\"#G9\"");
    auto missing = readCityGmlFromString(dangling, "x.gml", "");
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().message.find("\"#G9\" points to no element"), std::string::npos);

    std::string twoPoints = good;
    twoPoints.replace(twoPoints.find("<gml:pos>500010 5400010 0</gml:pos>"), 35, "");
    twoPoints.replace(twoPoints.find("<gml:pos>500010 5400000 0</gml:pos>"), 35, "");
    auto degenerate = readCityGmlFromString(twoPoints, "d.gml", "");
    ASSERT_FALSE(degenerate);
    EXPECT_NE(degenerate.error().message.find("2 distinct vertices"), std::string::npos) << degenerate.error().message;
    FormatReadOptions skip;
    skip.skipInvalid = true;
    auto skipped = readCityGmlFromString(twoPoints, "d.gml", "", skip);
    ASSERT_TRUE(skipped);
    EXPECT_TRUE(skipped->buildings.empty());

    auto v3 = readCityGmlFromString(R"(<CityModel xmlns="http://www.opengis.net/citygml/3.0"/>)", "v3.gml", "");
    ASSERT_FALSE(v3);
    EXPECT_EQ(v3.error().code, ErrorCode::Unsupported);
}

TEST(CityGml, Lod4BuildingHasTheRoomWithInteriorSurfacesAndOpenings) {
    CITYLOD_REQUIRE_SHARED_FILE(path, "citygml/citygml4j/lod4_building_v2.gml");
    auto model = readCityGml(path);
    ASSERT_TRUE(model) << model.error().message;
    ASSERT_EQ(model->buildings.size(), 1u);
    const Building& b = model->buildings[0];
    EXPECT_EQ(b.lod, "4");
    EXPECT_EQ(model->epsg, 25832);
    int room = -1;
    for (std::size_t v = 0; v < b.volumes.size(); ++v)
        if (b.volumes[v].kind == VolumeKind::Room) room = int(v);
    ASSERT_GE(room, 0);
    std::size_t interior = 0;
    for (const auto& s : b.surfaces)
        if (s.semantic == SemanticClass::InteriorWall || s.semantic == SemanticClass::Floor ||
            s.semantic == SemanticClass::Ceiling) {
            EXPECT_EQ(s.volume, room);
            ++interior;
        }
    EXPECT_GE(countSemantic(b, SemanticClass::InteriorWall), 4u);  // four InteriorWallSurfaces in the file
    EXPECT_GE(countSemantic(b, SemanticClass::Floor), 1u);
    EXPECT_GE(countSemantic(b, SemanticClass::Ceiling), 1u);
    // The room's own Door and Window openings refer to the building's opening polygons by xlink, so the
    // file's 4 Window and 2 Door features hold 2 window polygons and 1 door polygon, each emitted once.
    EXPECT_EQ(countSemantic(b, SemanticClass::Window), 2u);
    EXPECT_EQ(countSemantic(b, SemanticClass::Door), 1u);
    EXPECT_GE(countSemantic(b, SemanticClass::Installation), 1u);  // the furniture
    EXPECT_EQ(model->skippedObjects.at("ReliefFeature"), 1);
    EXPECT_GT(interior, 0u);
}

TEST(CityGml, CityGml4jDistrictHas100Lod2BuildingsWithSemantics) {
    CITYLOD_REQUIRE_SHARED_FILE(path, "citygml/citygml4j/LOD2_Buildings_v200.gml");
    auto model = readCityGml(path);
    ASSERT_TRUE(model) << model.error().message;
    ASSERT_EQ(model->buildings.size(), 100u);
    for (const auto& b : model->buildings) {
        EXPECT_EQ(b.lod, "2");
        EXPECT_GE(countSemantic(b, SemanticClass::Roof), 1u) << b.id;
        EXPECT_GE(countSemantic(b, SemanticClass::Wall), 4u) << b.id;
        EXPECT_EQ(countSemantic(b, SemanticClass::Ground), 1u) << b.id;
    }
    EXPECT_EQ(model->surfaceCount(), 700u);  // 700 polygons in the file, each once
}

TEST(CityGml, FzkHouseAtThreeLods) {
    for (int lod = 1; lod <= 3; ++lod) {
        CITYLOD_REQUIRE_SHARED_FILE(path, "citygml/fzk-house-3dcitydb/FZK-House-LoD" + std::to_string(lod) +
                                              "-KIT-IAI-KHH-V2.gml");
        auto model = readCityGml(path);
        ASSERT_TRUE(model) << model.error().message;
        ASSERT_EQ(model->buildings.size(), 1u);
        const Building& b = model->buildings[0];
        EXPECT_EQ(b.lod, std::to_string(lod));
        EXPECT_EQ(model->epsg, 25832);  // urn:adv:crs:ETRS89_UTM32
        EXPECT_GT(model->triangleCount(), 0u);
        const Box3 box = model->bounds();
        // The house is about 12 x 10 m and 6.5 m tall at every LoD.
        EXPECT_NEAR(box.size().x, 12.0, 1.5) << lod;
        EXPECT_NEAR(box.size().y, 10.0, 1.5) << lod;
        if (lod >= 2) {
            EXPECT_GE(countSemantic(b, SemanticClass::Roof), 2u);
        }
        if (lod == 3) {
            EXPECT_GE(countSemantic(b, SemanticClass::Window), 11u);
        }
    }
}

TEST(CityGml, DamagedCopiesOfTheSamplesFailCleanly) {
    const char* samples[] = {"citygml/citygml4j/lod4_building_v2.gml", "citygml/citygml4j/LOD2_Buildings_v200.gml",
                             "citygml/fzk-house-3dcitydb/FZK-House-LoD3-KIT-IAI-KHH-V2.gml"};
    for (const char* sample : samples) {
        CITYLOD_REQUIRE_SHARED_FILE(path, sample);
        const std::string text = readText(path);
        for (double share : {0.1, 0.5, 0.93}) {
            auto cut = readCityGmlFromString(text.substr(0, std::size_t(double(text.size()) * share)), "cut.gml", "");
            ASSERT_FALSE(cut) << sample << " cut at " << share;
            EXPECT_NE(cut.error().message.find("cut.gml: line "), std::string::npos) << cut.error().message;
        }
        // Corrupt every 997th byte of coordinates: the reader may accept or refuse, but never crash.
        std::string corrupt = text;
        for (std::size_t i = 500; i < corrupt.size(); i += 997)
            if (corrupt[i] >= '0' && corrupt[i] <= '9') corrupt[i] = 'x';
        auto r = readCityGmlFromString(corrupt, "corrupt.gml", "");
        if (!r) {
            EXPECT_NE(r.error().message.find("corrupt.gml"), std::string::npos) << r.error().message;
        }
    }
}
