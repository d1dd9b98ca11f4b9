#pragma once
// CRS helpers shared by the readers in this folder: EPSG codes from the CRS names found in files, and
// lon/lat -> metric projection through PROJ. Internal to citylod::preprocess.

#include "citylod/core/Result.h"

#include <glm/glm.hpp>

#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace citylod::io {

// EPSG code of a CRS name as written by CityGML, CityJSON and GeoJSON: "EPSG:25832",
// "urn:ogc:def:crs:EPSG::25832", "urn:ogc:def:crs,crs:EPSG::25832,crs:EPSG::5783" (compound: the first,
// horizontal code), "http://www.opengis.net/def/crs/EPSG/0/7415", "urn:ogc:def:crs:OGC:1.3:CRS84" (4326)
// and the AdV names "urn:adv:crs:ETRS89_UTM32" (25832, 25833) and "DE_DHDN_3GK2..4" (31466..31468).
// nullopt when none of these forms matches.
std::optional<int> epsgFromCrsName(std::string_view name);

// EPSG code of the WGS 84 UTM zone containing (lon, lat) in degrees: 326zz north, 327zz south.
int utmEpsgFor(double lonDegrees, double latDegrees);

// Projects WGS 84 lon/lat (degrees) to a metric CRS. Owns its PROJ context, so each instance may be used
// by one thread at a time, and different instances by different threads.
class LonLatProjector {
public:
    // targetEpsg nullopt: the UTM zone of (lon0, lat0). Fails (Unsupported) when PROJ does not know the
    // code or cannot build the transformation, and (InvalidInput) when the target is not metric.
    static Result<LonLatProjector> create(std::optional<int> targetEpsg, double lon0, double lat0);

    // Easting/northing in metres; InvalidInput for coordinates out of range or not finite.
    Result<glm::dvec2> project(double lonDegrees, double latDegrees) const;
    int epsg() const { return epsg_; }

    LonLatProjector(LonLatProjector&&) noexcept;
    LonLatProjector& operator=(LonLatProjector&&) noexcept;
    ~LonLatProjector();

private:
    struct State;
    explicit LonLatProjector(std::unique_ptr<State> state, int epsg);
    std::unique_ptr<State> state_;
    int epsg_ = 0;
};

// 1-based line number of byte `offset` in `text` (offsets past the end give the last line).
std::size_t lineOfOffset(std::string_view text, std::size_t offset);

} // namespace citylod::io
