// Georeferencing builds (Georeference.h): the root transform from a projected CRS to ECEF with PROJ,
// checked against hand-computable cases (UTM on its central meridian at the equator) and against PROJ
// itself across a district-sized area in the Swiss grid.
#include "citylod/core/Geodesy.h"
#include "citylod/preprocess/Georeference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace citylod;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
glm::dvec3 apply(const glm::dmat4& m, const glm::dvec3& p) { return glm::dvec3(m * glm::dvec4(p, 1.0)); }
} // namespace

TEST(Georeference, UtmAtTheEquatorOnTheCentralMeridian) {
    // EPSG:32631 (UTM 31N) has its central meridian at 3 deg E, false easting 500000 and northing 0 at the
    // equator, and scale k0 = 0.9996 there (grid distance = k0 x ellipsoid distance). So (500000, 0, 0)
    // is lon 3, lat 0, height 0: ECEF a (cos 3, sin 3, 0); a grid metre is 1/k0 metres on the ground, so
    // the x column is east / k0 = (-sin 3, cos 3, 0) / 0.9996, y is north / k0 = (0, 0, 1) / 0.9996, z is
    // up = (cos 3, sin 3, 0) (heights are not scaled). No convergence on the central meridian.
    auto g = georeference(32631, glm::dvec3(500000.0, 0.0, 0.0), TilesetFrame::Ecef);
    ASSERT_TRUE(g.ok()) << g.error().message;
    ASSERT_TRUE(g->geocentric);
    const double a = 6378137.0, c = std::cos(3 * kDeg), s = std::sin(3 * kDeg);
    const glm::dmat4& m = g->rootTransform;
    const glm::dvec3 o(m[3]);
    EXPECT_NEAR(o.x, a * c, 1e-3);
    EXPECT_NEAR(o.y, a * s, 1e-3);
    EXPECT_NEAR(o.z, 0.0, 1e-3);
    const glm::dvec3 x(m[0]), y(m[1]), z(m[2]);
    const double k = 1.0 / 0.9996;
    EXPECT_NEAR(x.x, -k * s, 1e-7);
    EXPECT_NEAR(x.y, k * c, 1e-7);
    EXPECT_NEAR(x.z, 0.0, 1e-7);
    EXPECT_NEAR(glm::length(y - glm::dvec3(0, 0, k)), 0.0, 1e-7);
    EXPECT_NEAR(glm::length(z - glm::dvec3(c, s, 0)), 0.0, 1e-9);
    EXPECT_NEAR(g->longitude, 3.0, 1e-9);
    EXPECT_NEAR(g->latitude, 0.0, 1e-9);
    EXPECT_NEAR(g->convergenceDegrees, 0.0, 1e-6);
    EXPECT_NEAR(g->scaleFactor, k, 1e-7);
    // The last row stays 0 0 0 1 (3D Tiles requires an affine transform).
    EXPECT_EQ(m[0][3], 0.0);
    EXPECT_EQ(m[3][3], 1.0);
}

TEST(Georeference, SwissGridDistrictLandsWherePROJPutsIt) {
    // A 10 km x 10 km district in EPSG:2056 (Zurich). The Swiss grid's x axis is turned about 0.8 deg from
    // true east there, so a pure east-north-up frame would misplace the corners by ~70 m; the Jacobian at
    // the anchor must keep every point within centimetres of PROJ's own lon/lat.
    const glm::dvec3 origin(2680000.0, 1242000.0, 400.0), anchor(5000.0, 5000.0, 0.0);
    auto g = georeference(2056, origin, TilesetFrame::Ecef, anchor);
    ASSERT_TRUE(g.ok()) << g.error().message;
    EXPECT_GT(std::abs(g->convergenceDegrees), 0.5);
    for (double x : {0.0, 5000.0, 10000.0})
        for (double y : {0.0, 5000.0, 10000.0}) {
            const glm::dvec3 local(x, y, 20.0);
            const Geodetic ours = ecefToGeodetic(apply(g->rootTransform, local));
            auto proj = projectToLonLat(2056, origin + local);
            ASSERT_TRUE(proj.ok()) << proj.error().message;
            // Metres on the ground: latitude by the meridian radius, longitude by the parallel's.
            const double north = (ours.latitude / kDeg - proj->y) * kDeg * 6.37e6;
            const double east = (ours.longitude / kDeg - proj->x) * kDeg * 6.37e6 * std::cos(proj->y * kDeg);
            EXPECT_LT(std::hypot(east, north), 0.05) << "at local " << x << ", " << y;
            // Heights: the tangent plane rises by d^2 / 2R away from the anchor (~3.9 m at 7 km).
            const double d = std::hypot(x - anchor.x, y - anchor.y);
            EXPECT_NEAR(ours.height - (origin.z + 20.0), d * d / (2 * 6.37e6), 0.05) << "at local " << x << ", " << y;
        }
}

TEST(Georeference, LocalFramesAndMissingCrs) {
    auto local = georeference(2056, glm::dvec3(2680000.0, 1242000.0, 0.0), TilesetFrame::Local);
    ASSERT_TRUE(local.ok());
    EXPECT_FALSE(local->geocentric);
    EXPECT_EQ(local->rootTransform, glm::dmat4(1.0));
    // Auto without a CRS: local, with a note saying why.
    auto unknown = georeference(std::nullopt, glm::dvec3(0.0), TilesetFrame::Auto);
    ASSERT_TRUE(unknown.ok());
    EXPECT_FALSE(unknown->geocentric);
    EXPECT_NE(unknown->note.find("no coordinate reference system"), std::string::npos);
    // Ecef without a CRS is an error that says what to do.
    auto ecef = georeference(std::nullopt, glm::dvec3(0.0), TilesetFrame::Ecef);
    ASSERT_FALSE(ecef.ok());
    EXPECT_EQ(ecef.error().code, ErrorCode::InvalidInput);
    EXPECT_NE(ecef.error().message.find("--frame local"), std::string::npos);
    // A geographic CRS cannot be a metric local frame.
    auto geographic = georeference(4326, glm::dvec3(8.5, 47.4, 0.0), TilesetFrame::Ecef);
    ASSERT_FALSE(geographic.ok());
    EXPECT_NE(geographic.error().message.find("not a projected"), std::string::npos) << geographic.error().message;
    EXPECT_EQ(tilesetFrameFromName("ecef"), TilesetFrame::Ecef);
    EXPECT_FALSE(tilesetFrameFromName("ECEF").has_value());
}
