// CRS names -> EPSG codes, lon/lat -> metric projection (PROJ), and the local frame shared by readers.
#include "io/Projection.h"

#include "citylod/preprocess/FormatReaders.h"

#include <proj.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <vector>

namespace citylod::io {
namespace {

std::string lower(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return out;
}

// Leading decimal integer of s, nullopt when s does not start with a digit.
std::optional<int> leadingInt(std::string_view s) {
    int value = 0;
    auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || ptr == s.data()) return std::nullopt;
    return value;
}

} // namespace

std::optional<int> epsgFromCrsName(std::string_view name) {
    const std::string s = lower(name);
    if (s.find("crs84") != std::string::npos || s.find("ogc:1.3:crs84") != std::string::npos) return 4326;
    // "epsg::25832", "epsg:25832", "epsg/0/7415": the code follows the last separator after "epsg".
    if (const auto at = s.find("epsg"); at != std::string::npos) {
        std::string_view rest = std::string_view(s).substr(at + 4);
        // Tokens after "epsg" are separated by ':' or '/'; a token followed by another separator is a
        // version ("0" in ".../EPSG/0/7415", "6.6" in "EPSG:6.6:25832"), the last one is the code.
        while (!rest.empty()) {
            while (!rest.empty() && (rest.front() == ':' || rest.front() == '/')) rest.remove_prefix(1);
            std::size_t end = 0;
            while (end < rest.size() && ((rest[end] >= '0' && rest[end] <= '9') || rest[end] == '.')) ++end;
            if (end == 0) break;
            if (end < rest.size() && (rest[end] == ':' || rest[end] == '/')) {
                rest.remove_prefix(end);
                continue;
            }
            return leadingInt(rest.substr(0, end));
        }
    }
    // AdV (German survey) names used by older CityGML files.
    if (const auto at = s.find("etrs89_utm"); at != std::string::npos) {
        if (auto zone = leadingInt(std::string_view(s).substr(at + 10)); zone && *zone >= 28 && *zone <= 38)
            return 25800 + *zone;
    }
    if (const auto at = s.find("dhdn_3gk"); at != std::string::npos) {
        if (auto zone = leadingInt(std::string_view(s).substr(at + 8)); zone && *zone >= 2 && *zone <= 5)
            return 31464 + *zone;
    }
    return std::nullopt;
}

int utmEpsgFor(double lonDegrees, double latDegrees) {
    int zone = int(std::floor((lonDegrees + 180.0) / 6.0)) + 1;
    zone = std::clamp(zone, 1, 60);
    return (latDegrees >= 0.0 ? 32600 : 32700) + zone;
}

struct LonLatProjector::State {
    PJ_CONTEXT* context = nullptr;
    PJ* transform = nullptr;
    ~State() {
        if (transform) proj_destroy(transform);
        if (context) proj_context_destroy(context);
    }
};

LonLatProjector::LonLatProjector(std::unique_ptr<State> state, int epsg) : state_(std::move(state)), epsg_(epsg) {}
LonLatProjector::~LonLatProjector() = default;
LonLatProjector::LonLatProjector(LonLatProjector&&) noexcept = default;
LonLatProjector& LonLatProjector::operator=(LonLatProjector&&) noexcept = default;

Result<LonLatProjector> LonLatProjector::create(std::optional<int> targetEpsg, double lon0, double lat0) {
    if (!std::isfinite(lon0) || !std::isfinite(lat0) || std::abs(lon0) > 180.0 || std::abs(lat0) > 90.0)
        return makeError(ErrorCode::InvalidInput, "lon/lat (" + std::to_string(lon0) + ", " +
                                                      std::to_string(lat0) + ") is out of range");
    const int epsg = targetEpsg.value_or(utmEpsgFor(lon0, lat0));
    auto state = std::make_unique<State>();
    state->context = proj_context_create();
    if (!state->context) return makeError(ErrorCode::Internal, "PROJ: cannot create a context");
    proj_log_level(state->context, PJ_LOG_NONE);
    const std::string target = "EPSG:" + std::to_string(epsg);
    PJ* raw = proj_create_crs_to_crs(state->context, "EPSG:4326", target.c_str(), nullptr);
    if (!raw)
        return makeError(ErrorCode::Unsupported, "PROJ cannot transform EPSG:4326 to " + target + ": " +
                                                     proj_context_errno_string(state->context,
                                                                               proj_context_errno(state->context)));
    // Normalise axis order to lon, lat in and easting, northing out, whatever the CRS definitions say.
    state->transform = proj_normalize_for_visualization(state->context, raw);
    proj_destroy(raw);
    if (!state->transform) return makeError(ErrorCode::Unsupported, "PROJ cannot normalise axes for " + target);
    PJ* targetCrs = proj_create(state->context, target.c_str());
    bool metric = false;
    if (targetCrs) {
        const PJ_TYPE type = proj_get_type(targetCrs);
        metric = type == PJ_TYPE_PROJECTED_CRS || type == PJ_TYPE_COMPOUND_CRS;
        proj_destroy(targetCrs);
    }
    if (!metric) return makeError(ErrorCode::InvalidInput, target + " is not a projected (metric) CRS");
    return LonLatProjector(std::move(state), epsg);
}

Result<glm::dvec2> LonLatProjector::project(double lonDegrees, double latDegrees) const {
    if (!std::isfinite(lonDegrees) || !std::isfinite(latDegrees) || std::abs(lonDegrees) > 180.0 ||
        std::abs(latDegrees) > 90.0)
        return makeError(ErrorCode::InvalidInput, "(" + std::to_string(lonDegrees) + ", " +
                                                      std::to_string(latDegrees) + ") is not a lon/lat position");
    PJ_COORD in = proj_coord(lonDegrees, latDegrees, 0.0, 0.0);
    PJ_COORD out = proj_trans(state_->transform, PJ_FWD, in);
    if (!std::isfinite(out.xy.x) || !std::isfinite(out.xy.y) || out.xy.x == HUGE_VAL)
        return makeError(ErrorCode::InvalidInput, "(" + std::to_string(lonDegrees) + ", " +
                                                      std::to_string(latDegrees) + ") cannot be projected to EPSG:" +
                                                      std::to_string(epsg_));
    return glm::dvec2(out.xy.x, out.xy.y);
}

std::size_t lineOfOffset(std::string_view text, std::size_t offset) {
    offset = std::min(offset, text.size());
    return std::size_t(std::count(text.begin(), text.begin() + std::ptrdiff_t(offset), '\n')) + 1;
}

} // namespace citylod::io

namespace citylod {

void moveToLocalOrigin(CityModel& model) {
    Box3 box;
    for (const auto& b : model.buildings)
        for (const auto& s : b.surfaces)
            for (const auto& ring : s.rings)
                for (const auto& p : ring) box.extend(p);
    for (const auto& road : model.roads)
        for (const auto& p : road.points) box.extend(glm::dvec3(p, 0.0));
    if (box.empty()) return;
    const glm::dvec3 centre = (box.min + box.max) * 0.5;
    const glm::dvec3 origin(std::round(centre.x), std::round(centre.y), 0.0);
    for (auto& b : model.buildings)
        for (auto& s : b.surfaces)
            for (auto& ring : s.rings)
                for (auto& p : ring) p -= origin;
    for (auto& road : model.roads)
        for (auto& p : road.points) p -= glm::dvec2(origin);
    model.origin += origin;
}

} // namespace citylod
