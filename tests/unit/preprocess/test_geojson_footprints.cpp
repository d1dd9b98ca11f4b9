// GeoJSON footprints extruded to LoD1 blocks.
#include "citylod/preprocess/FormatReaders.h"

#include <gtest/gtest.h>

using namespace citylod;

namespace {

std::size_t count(const Building& b, SemanticClass c) {
    std::size_t n = 0;
    for (const auto& s : b.surfaces) n += s.semantic == c;
    return n;
}

// Signed volume of a closed triangulated shell (divergence theorem); positive when faces point out.
double volume(const Building& b) {
    double v = 0.0;
    for (const auto& s : b.surfaces) {
        std::vector<glm::dvec3> all;
        for (const auto& r : s.rings) all.insert(all.end(), r.begin(), r.end());
        for (const auto& t : s.triangles) v += glm::dot(all[t[0]], glm::cross(all[t[1]], all[t[2]])) / 6.0;
    }
    return v;
}

} // namespace

TEST(GeoJsonFootprints, ExtrudesPolygonsWithHolesToClosedOutwardBlocks) {
    // Metric coordinates in EPSG:28992 (legacy crs member). Feature 0: a 20 x 10 m rectangle written
    // clockwise (the reader reorients), 4 levels x 3 m = 12 m tall: volume 2400 m^3. Feature 1: a 10 x 10 m
    // square with a 4 x 4 m courtyard, height "6 m": (100 - 16) x 6 = 504 m^3, 8 walls.
    const char* text = R"({"type":"FeatureCollection",
      "crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::28992"}},
      "features":[
      {"type":"Feature","id":"a","geometry":{"type":"Polygon","coordinates":[[[0,0],[0,10],[20,10],[20,0],[0,0]]]},
       "properties":{"building:levels":4,"name":"Block"}},
      {"type":"Feature","geometry":{"type":"MultiPolygon","coordinates":[[[[100,0],[110,0],[110,10],[100,10],[100,0]],
         [[103,3],[103,7],[107,7],[107,3],[103,3]]]]},"properties":{"height":"6 m"}},
      {"type":"Feature","geometry":{"type":"Point","coordinates":[1,2]},"properties":{}},
      {"type":"Feature","geometry":{"type":"Polygon","coordinates":[[[50,0],[60,0],[60,5],[50,0]]]},"properties":{}}
    ]})";
    auto model = readGeoJsonFootprintsFromString(text, "fp.geojson");
    ASSERT_TRUE(model) << model.error().message;
    EXPECT_EQ(model->epsg, 28992);
    ASSERT_EQ(model->buildings.size(), 3u);
    const Building& a = model->buildings[0];
    EXPECT_EQ(a.id, "a");
    EXPECT_EQ(a.lod, "1");
    EXPECT_EQ(count(a, SemanticClass::Wall), 4u);
    EXPECT_EQ(count(a, SemanticClass::Roof), 1u);
    EXPECT_EQ(count(a, SemanticClass::Ground), 1u);
    EXPECT_NEAR(volume(a), 2400.0, 1e-6);
    EXPECT_DOUBLE_EQ(a.sourceHeight, 12.0);
    EXPECT_EQ(a.attributes.at("name"), "Block");
    const Building& court = model->buildings[1];
    EXPECT_EQ(count(court, SemanticClass::Wall), 8u);
    EXPECT_NEAR(volume(court), 504.0, 1e-6);
    // Feature 3 has no height: the default 9 m, and one warning counting it.
    EXPECT_NEAR(volume(model->buildings[2]), 25.0 * 9.0, 1e-6);
    EXPECT_EQ(model->skippedObjects.at("Point"), 1);
    ASSERT_EQ(model->warnings.size(), 1u);
    EXPECT_NE(model->warnings[0].find("1 footprints have neither"), std::string::npos);
}

TEST(GeoJsonFootprints, LonLatIsProjectedAndBadRingsAreNamed) {
    // 0.001 degrees square at the equator on UTM 31's central meridian (3 E): a degree is 111.32 km of
    // longitude and 110.57 km of latitude there, times UTM's scale factor 0.9996: 111.28 x 110.53 m.
    const char* lonlat = R"({"type":"Feature","geometry":{"type":"Polygon","coordinates":[[[3,0],[3.001,0],[3.001,0.001],[3,0.001],[3,0]]]},
      "properties":{"height":10}})";
    auto model = readGeoJsonFootprintsFromString(lonlat, "ll.geojson");
    ASSERT_TRUE(model) << model.error().message;
    EXPECT_EQ(model->epsg, 32631);
    const Box3 box = model->bounds();
    EXPECT_NEAR(box.size().x, 111.28, 0.05);
    EXPECT_NEAR(box.size().y, 110.53, 0.05);
    EXPECT_DOUBLE_EQ(box.size().z, 10.0);

    auto bad = readGeoJsonFootprintsFromString(
        R"({"type":"Feature","geometry":{"type":"Polygon","coordinates":[[[3,0],[3.001,0],[3,0]]]},"properties":{}})",
        "bad.geojson");
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().message.find("bad.geojson: features[0]: coordinates[0]: ring has 2 distinct"),
              std::string::npos)
        << bad.error().message;
    auto truncated = readGeoJsonFootprintsFromString(std::string_view(lonlat).substr(0, 60), "cut.geojson");
    ASSERT_FALSE(truncated);
    EXPECT_NE(truncated.error().message.find("cut.geojson: line 1"), std::string::npos);
}
