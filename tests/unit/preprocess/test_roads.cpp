// Road readers: the highway table, hand-made GeoJSON and OSM XML whose projected lengths are known, and
// the real Vienna network.
#include "citylod/preprocess/RoadNetwork.h"

#include "ImageCompare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

using namespace citylod;

namespace {

double length(const Road& r) {
    double l = 0.0;
    for (std::size_t i = 1; i < r.points.size(); ++i) l += glm::length(r.points[i] - r.points[i - 1]);
    return l;
}

} // namespace

TEST(Roads, HighwayTableOrdersClassesAndRefusesNonRoads) {
    const auto motorway = roadClassFromHighway("motorway");
    const auto residential = roadClassFromHighway("residential");
    const auto footway = roadClassFromHighway("footway");
    ASSERT_TRUE(motorway && residential && footway);
    EXPECT_EQ(motorway->roadClass, RoadClass::Motorway);
    EXPECT_LT(motorway->hierarchy, residential->hierarchy);
    EXPECT_LT(residential->hierarchy, footway->hierarchy);
    EXPECT_GT(motorway->width, residential->width);
    EXPECT_EQ(roadClassFromHighway("living_street")->roadClass, RoadClass::Residential);
    EXPECT_FALSE(roadClassFromHighway("proposed"));
    EXPECT_EQ(toString(RoadClass::Tertiary), "tertiary");
}

TEST(Roads, GeoJsonLinesAreProjectedToMetres) {
    // Two points 0.01 degrees of latitude apart at 48.2 N are about 1112 m apart on the ground (1 degree of
    // latitude is 111.2 km there); UTM's scale factor near its central meridian stays within 0.1 %.
    const char* text = R"({"type":"FeatureCollection","features":[
      {"type":"Feature","id":"a","geometry":{"type":"LineString","coordinates":[[15.0,48.20],[15.0,48.21]]},
       "properties":{"highway":"primary","name":"North","width":"20"}},
      {"type":"Feature","geometry":{"type":"MultiLineString","coordinates":[[[15.0,48.2],[15.001,48.2]],[[15.0,48.2],[15.0,48.2001],[15.0,48.2001]]]},
       "properties":{"highway":"residential","lanes":"2"}},
      {"type":"Feature","geometry":{"type":"LineString","coordinates":[[15.0,48.2],[15.1,48.2]]},"properties":{"highway":"proposed"}},
      {"type":"Feature","geometry":{"type":"Point","coordinates":[15.0,48.2]},"properties":{"highway":"bus_stop"}},
      {"type":"Feature","geometry":{"type":"LineString","coordinates":[[15.0,48.2],[15.1,48.2]]},"properties":{"building":"yes"}}
    ]})";
    auto model = readRoadsGeoJsonFromString(text, "roads.geojson");
    ASSERT_TRUE(model) << model.error().message;
    EXPECT_EQ(model->epsg, 32633);  // 15 E is the central meridian of UTM zone 33
    ASSERT_EQ(model->roads.size(), 3u);
    EXPECT_NEAR(length(model->roads[0]), 1112.0, 3.0);
    EXPECT_EQ(model->roads[0].roadClass, RoadClass::Primary);
    EXPECT_DOUBLE_EQ(model->roads[0].width, 20.0);  // the width tag wins over the table
    EXPECT_EQ(model->roads[0].name, "North");
    EXPECT_DOUBLE_EQ(model->roads[1].width, 6.5);   // 2 lanes x 3.25 m
    EXPECT_EQ(model->roads[2].points.size(), 2u);   // the repeated point is dropped
    EXPECT_EQ(model->skippedObjects.at("highway=proposed"), 1);
    EXPECT_EQ(model->skippedObjects.at("Point"), 1);
    EXPECT_EQ(model->skippedObjects.at("feature without highway"), 1);

    RoadReadOptions into;
    into.targetEpsg = 31256;  // MGI / Austria GK East, as a city model of Vienna might use
    into.origin = glm::dvec3(0.0);
    auto gk = readRoadsGeoJsonFromString(text, "roads.geojson", into);
    ASSERT_TRUE(gk) << gk.error().message;
    EXPECT_EQ(gk->epsg, 31256);
    EXPECT_NEAR(length(gk->roads[0]), 1112.0, 3.0);
}

TEST(Roads, GeoJsonErrorsNameTheFeatureAndPosition) {
    auto bad = readRoadsGeoJsonFromString(
        R"({"type":"FeatureCollection","features":[{"type":"Feature","id":7,"geometry":{"type":"LineString",
        "coordinates":[[15,48],["x",48]]},"properties":{"highway":"service"}}]})", "r.geojson");
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().message.find("r.geojson: features[0] (id 7): coordinates[1]"), std::string::npos)
        << bad.error().message;
    auto syntax = readRoadsGeoJsonFromString("{\"type\":\n\"FeatureCollection\",\n\"features\":[", "s.geojson");
    ASSERT_FALSE(syntax);
    EXPECT_NE(syntax.error().message.find("s.geojson: line 3"), std::string::npos) << syntax.error().message;
    auto single = readRoadsGeoJsonFromString(
        R"({"type":"Feature","geometry":{"type":"LineString","coordinates":[[15,48]]},"properties":{"highway":"service"}})",
        "one.geojson");
    ASSERT_FALSE(single);
    EXPECT_NE(single.error().message.find("at least 2 distinct points"), std::string::npos);
    RoadReadOptions skip;
    skip.skipInvalid = true;
    auto skipped = readRoadsGeoJsonFromString(
        R"({"type":"Feature","geometry":{"type":"LineString","coordinates":[[15,48]]},"properties":{"highway":"service"}})",
        "one.geojson", skip);
    ASSERT_TRUE(skipped);
    EXPECT_TRUE(skipped->roads.empty());
    EXPECT_EQ(skipped->warnings.size(), 1u);
}

TEST(Roads, OsmWaysWithHighwayTags) {
    // Nodes 1-2 are 0.001 degrees of longitude apart at 48.2 N: 111.32 km x cos(48.2) / 1000 = 74.2 m.
    const char* osm = R"(<?xml version="1.0"?>
<osm version="0.6">
  <node id="1" lat="48.2" lon="16.37"/>
  <node id="2" lat="48.2" lon="16.371"/>
  <node id="3" lat="48.201" lon="16.371"/>
  <way id="10"><nd ref="1"/><nd ref="2"/><nd ref="3"/><tag k="highway" v="tertiary"/><tag k="name" v="Gasse"/></way>
  <way id="11"><nd ref="1"/><nd ref="3"/><tag k="building" v="yes"/></way>
  <way id="12"><nd ref="2"/><nd ref="99"/><tag k="highway" v="service"/></way>
</osm>)";
    auto broken = readRoadsOsmFromString(osm, "v.osm");
    ASSERT_FALSE(broken);
    EXPECT_NE(broken.error().message.find("v.osm: line 8: way 12 refers to node \"99\""), std::string::npos)
        << broken.error().message;
    RoadReadOptions skip;
    skip.skipInvalid = true;
    auto model = readRoadsOsmFromString(osm, "v.osm", skip);
    ASSERT_TRUE(model) << model.error().message;
    ASSERT_EQ(model->roads.size(), 1u);  // way 12 keeps 1 point only and is dropped
    const Road& r = model->roads[0];
    EXPECT_EQ(r.roadClass, RoadClass::Tertiary);
    EXPECT_EQ(r.name, "Gasse");
    EXPECT_NEAR(glm::length(r.points[1] - r.points[0]), 74.2, 0.3);
    EXPECT_EQ(model->skippedObjects.at("way without highway"), 1);
    auto cut = readRoadsOsmFromString(std::string_view(osm).substr(0, 120), "cut.osm");
    ASSERT_FALSE(cut);
    EXPECT_NE(cut.error().message.find("cut.osm: line "), std::string::npos);
}

TEST(Roads, ViennaStreetsAreMetricWithPlausibleExtentAndClasses) {
    CITYLOD_REQUIRE_SHARED_FILE(path, "roads/vienna/vienna-streets.geojson");
    auto model = readRoadsGeoJson(path);
    ASSERT_TRUE(model) << model.error().message;
    EXPECT_EQ(model->epsg, 32633);  // Vienna, 16.4 E: UTM zone 33 north
    std::size_t proposed = 0;
    for (const auto& [k, n] : model->skippedObjects) proposed += std::size_t(n);
    EXPECT_EQ(model->roads.size() + proposed, 3356u);  // every LineString is a road or counted as skipped
    EXPECT_EQ(model->skippedObjects.at("highway=proposed"), 2);
    EXPECT_EQ(model->skippedObjects.at("highway=raceway"), 2);
    Box3 box;
    std::map<RoadClass, int> classes;
    for (const auto& r : model->roads) {
        ++classes[r.roadClass];
        for (const auto& p : r.points) box.extend(glm::dvec3(p, 0.0));
    }
    EXPECT_EQ(classes[RoadClass::Residential], 1687 + 16 + 74);  // residential + unclassified + living_street
    EXPECT_EQ(classes[RoadClass::Secondary], 373 + 11);
    EXPECT_EQ(classes[RoadClass::Motorway], 3 + 5);
    // Central Vienna: a few kilometres across, centred on the local origin.
    EXPECT_GT(box.size().x, 1000.0);
    EXPECT_LT(box.size().x, 20000.0);
    EXPECT_GT(box.size().y, 1000.0);
    EXPECT_LT(box.size().y, 20000.0);
    EXPECT_LT(std::abs(box.center().x), 1.0);
    // UTM 33N easting of 16.4 E is about 600 km, northing of 48.2 N about 5340 km.
    EXPECT_NEAR(model->origin.x, 600000.0, 20000.0);
    EXPECT_NEAR(model->origin.y, 5340000.0, 20000.0);
}
