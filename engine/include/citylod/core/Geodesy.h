#pragma once
// WGS84 geodesy for placing tilesets on the globe: geodetic <-> ECEF (EPSG:4979 <-> EPSG:4978) and local
// east-north-up frames. Angles are radians, lengths metres. The preprocess computes the transforms it
// writes with PROJ (preprocess/src/tiles/Georeference.cpp); these closed forms serve the runtime and the
// CLI, which must read any tileset without a CRS database, and match PROJ to well below a millimetre.

#include <glm/glm.hpp>

namespace citylod {

struct Geodetic {
    double longitude = 0.0;  // radians, east positive, in [-pi, pi]
    double latitude = 0.0;   // radians, north positive, in [-pi/2, pi/2]
    double height = 0.0;     // metres above the WGS84 ellipsoid
};

constexpr double kWgs84SemiMajorAxis = 6378137.0;
constexpr double kWgs84Flattening = 1.0 / 298.257223563;

// ECEF -> geodetic, by Bowring's start and Newton refinement of the latitude (converges to 1e-12 rad in a
// few steps anywhere except within 1 km of the earth's centre, where the result is still finite).
Geodetic ecefToGeodetic(const glm::dvec3& ecef);

// The east-north-up frame at a geodetic point as a column-major matrix: columns 0..2 are the unit east,
// north and up vectors in ECEF, column 3 the point's ECEF position. It maps local ENU metres to ECEF;
// at longitude 0, latitude 0, height 0 it maps (0, 0, 0) to (6378137, 0, 0) and east to +y.
glm::dmat4 eastNorthUpToEcef(const Geodetic& at);

// True when `ecef` lies within `tolerance` metres of the WGS84 ellipsoid's surface in height, i.e. is a
// plausible position of something on Earth in ECEF (used to recognise geocentric tilesets).
bool nearEllipsoidSurface(const glm::dvec3& ecef, double tolerance = 100'000.0);

} // namespace citylod
