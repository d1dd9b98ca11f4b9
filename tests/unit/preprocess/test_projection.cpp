// CRS name parsing and lon/lat projection helpers.
#include "io/Projection.h"

#include <gtest/gtest.h>

using namespace citylod::io;

TEST(Projection, EpsgFromCrsNames) {
    EXPECT_EQ(epsgFromCrsName("EPSG:25832"), 25832);
    EXPECT_EQ(epsgFromCrsName("urn:ogc:def:crs:EPSG::28992"), 28992);
    EXPECT_EQ(epsgFromCrsName("urn:ogc:def:crs:EPSG:6.6:25832"), 25832);
    EXPECT_EQ(epsgFromCrsName("urn:ogc:def:crs,crs:EPSG::25832,crs:EPSG::5783"), 25832);
    EXPECT_EQ(epsgFromCrsName("https://www.opengis.net/def/crs/EPSG/0/7415"), 7415);
    EXPECT_EQ(epsgFromCrsName("urn:ogc:def:crs:OGC:1.3:CRS84"), 4326);
    EXPECT_EQ(epsgFromCrsName("urn:adv:crs:ETRS89_UTM32"), 25832);
    EXPECT_EQ(epsgFromCrsName("urn:adv:crs:DE_DHDN_3GK3"), 31467);
    EXPECT_FALSE(epsgFromCrsName("local"));
}

TEST(Projection, UtmZonesAndKnownCoordinates) {
    EXPECT_EQ(utmEpsgFor(16.4, 48.2), 32633);
    EXPECT_EQ(utmEpsgFor(-0.1, 51.5), 32630);
    EXPECT_EQ(utmEpsgFor(151.2, -33.9), 32756);
    auto utm = LonLatProjector::create(std::nullopt, 15.0, 0.0);
    ASSERT_TRUE(utm) << utm.error().message;
    // On the central meridian at the equator UTM gives the false easting, 500 km, and northing 0.
    auto p = utm->project(15.0, 0.0);
    ASSERT_TRUE(p);
    EXPECT_NEAR(p->x, 500000.0, 1e-6);
    EXPECT_NEAR(p->y, 0.0, 1e-6);
    EXPECT_FALSE(utm->project(200.0, 0.0));
    EXPECT_FALSE(LonLatProjector::create(4326, 15.0, 0.0));  // geographic, not metric
    EXPECT_FALSE(LonLatProjector::create(999999, 15.0, 0.0));
}

TEST(Projection, LineNumbersOfOffsets) {
    EXPECT_EQ(lineOfOffset("a\nb\nc", 0), 1u);
    EXPECT_EQ(lineOfOffset("a\nb\nc", 2), 2u);
    EXPECT_EQ(lineOfOffset("a\nb\nc", 100), 3u);
}
