// georeference: the tileset root transform (model local frame -> ECEF) from the source CRS with PROJ.
// The transform is the Jacobian of CRS -> ECEF at the model origin (central differences over 100 m),
// which is the east-north-up frame (3D Tiles spec, "Coordinate reference system") composed with the
// grid's convergence and scale, so the root transform alone places the model as PROJ would.
#include "citylod/preprocess/Georeference.h"

#include "citylod/core/Geodesy.h"

#include <proj.h>

#include <cmath>
#include <memory>
#include <numbers>

namespace citylod {
namespace {

struct ProjContext {
    PJ_CONTEXT* ctx = proj_context_create();
    ~ProjContext() {
        if (ctx) proj_context_destroy(ctx);
    }
};
struct PjDeleter {
    void operator()(PJ* p) const { proj_destroy(p); }
};
using PjPtr = std::unique_ptr<PJ, PjDeleter>;

std::string projError(PJ_CONTEXT* ctx) { return proj_context_errno_string(ctx, proj_context_errno(ctx)); }

// A transformation with axis order normalised to x = easting/longitude, y = northing/latitude.
Result<PjPtr> transformation(PJ_CONTEXT* ctx, const std::string& from, const std::string& to) {
    PjPtr raw(proj_create_crs_to_crs(ctx, from.c_str(), to.c_str(), nullptr));
    if (!raw) return makeError(ErrorCode::Unsupported, "PROJ cannot transform " + from + " to " + to + ": " + projError(ctx));
    PjPtr norm(proj_normalize_for_visualization(ctx, raw.get()));
    if (!norm) return makeError(ErrorCode::Unsupported, "PROJ cannot normalise the axes of " + from + " -> " + to);
    return norm;
}

// Source CRS must be projected (metres); a geographic CRS would make the local frame degrees.
Result<void> requireProjected(PJ_CONTEXT* ctx, int epsg) {
    const std::string code = "EPSG:" + std::to_string(epsg);
    PjPtr crs(proj_create(ctx, code.c_str()));
    if (!crs) return makeError(ErrorCode::Unsupported, "PROJ does not know " + code + ": " + projError(ctx));
    PJ_TYPE type = proj_get_type(crs.get());
    if (type == PJ_TYPE_COMPOUND_CRS) {
        PjPtr horizontal(proj_crs_get_sub_crs(ctx, crs.get(), 0));
        if (horizontal) type = proj_get_type(horizontal.get());
    }
    if (type != PJ_TYPE_PROJECTED_CRS)
        return makeError(ErrorCode::InvalidInput, code + " is not a projected (metric) CRS, so it cannot be a local frame");
    return {};
}

class CrsToEcef {
public:
    static Result<CrsToEcef> create(int epsg) {
        CrsToEcef t;
        t.context_ = std::make_unique<ProjContext>();
        PJ_CONTEXT* ctx = t.context_->ctx;
        if (!ctx) return makeError(ErrorCode::Internal, "PROJ: cannot create a context");
        proj_log_level(ctx, PJ_LOG_NONE);
        if (auto r = requireProjected(ctx, epsg); !r) return r.error();
        auto toLonLat = transformation(ctx, "EPSG:" + std::to_string(epsg), "EPSG:4326");
        if (!toLonLat) return toLonLat.error();
        auto toEcef = transformation(ctx, "EPSG:4979", "EPSG:4978");
        if (!toEcef) return toEcef.error();
        t.toLonLat_ = std::move(*toLonLat);
        t.toEcef_ = std::move(*toEcef);
        t.epsg_ = epsg;
        return t;
    }

    Result<glm::dvec3> lonLatHeight(const glm::dvec3& p) const {
        const PJ_COORD out = proj_trans(toLonLat_.get(), PJ_FWD, proj_coord(p.x, p.y, 0.0, 0.0));
        if (!std::isfinite(out.xy.x) || !std::isfinite(out.xy.y) || out.xy.x == HUGE_VAL)
            return makeError(ErrorCode::InvalidInput, "(" + std::to_string(p.x) + ", " + std::to_string(p.y) +
                                                          ") cannot be transformed from EPSG:" + std::to_string(epsg_) +
                                                          " to lon/lat");
        return glm::dvec3(out.xy.x, out.xy.y, p.z);
    }

    Result<glm::dvec3> ecef(const glm::dvec3& p) const {
        auto g = lonLatHeight(p);
        if (!g) return g.error();
        const PJ_COORD out = proj_trans(toEcef_.get(), PJ_FWD, proj_coord(g->x, g->y, g->z, 0.0));
        if (!std::isfinite(out.xyz.x) || !std::isfinite(out.xyz.y) || !std::isfinite(out.xyz.z) || out.xyz.x == HUGE_VAL)
            return makeError(ErrorCode::InvalidInput, "lon/lat (" + std::to_string(g->x) + ", " + std::to_string(g->y) +
                                                          ") cannot be converted to ECEF");
        return glm::dvec3(out.xyz.x, out.xyz.y, out.xyz.z);
    }

private:
    std::unique_ptr<ProjContext> context_;  // declared first: destroyed after the PJ objects below
    PjPtr toLonLat_, toEcef_;
    int epsg_ = 0;
};

} // namespace

std::optional<TilesetFrame> tilesetFrameFromName(const std::string& name) {
    if (name == "auto") return TilesetFrame::Auto;
    if (name == "ecef") return TilesetFrame::Ecef;
    if (name == "local") return TilesetFrame::Local;
    return std::nullopt;
}

Result<glm::dvec3> projectToLonLat(int epsg, const glm::dvec3& p) {
    auto t = CrsToEcef::create(epsg);
    if (!t) return t.error();
    return t->lonLatHeight(p);
}

Result<Georeference> georeference(const CityModel& model, TilesetFrame frame) {
    Box3 box;
    for (const auto& b : model.buildings)
        for (const auto& s : b.surfaces)
            for (const auto& ring : s.rings)
                for (const auto& p : ring) box.extend(p);
    const glm::dvec3 anchor = box.empty() ? glm::dvec3(0.0) : glm::dvec3(box.center().x, box.center().y, 0.0);
    return georeference(model.epsg, model.origin, frame, anchor);
}

Result<Georeference> georeference(std::optional<int> epsg, const glm::dvec3& origin, TilesetFrame frame,
                                  const glm::dvec3& anchor) {
    Georeference g;
    if (frame == TilesetFrame::Local) {
        g.note = "--frame local: no root transform (the tileset frame is the model's local frame)";
        return g;
    }
    if (!epsg) {
        if (frame == TilesetFrame::Ecef)
            return makeError(ErrorCode::InvalidInput,
                             "the input names no coordinate reference system, so the tileset cannot be placed on the "
                             "globe; pass --frame local");
        g.note = "the input names no coordinate reference system: local tileset (no root transform)";
        return g;
    }
    auto t = CrsToEcef::create(*epsg);
    if (!t) return t.error();
    constexpr double d = 100.0;  // metres: central differences, exact to second order
    glm::dvec3 plus[3], minus[3];
    for (int k = 0; k < 3; ++k) {
        glm::dvec3 step(0.0);
        step[k] = d;
        auto p = t->ecef(origin + anchor + step);
        if (!p) return p.error();
        auto m = t->ecef(origin + anchor - step);
        if (!m) return m.error();
        plus[k] = *p;
        minus[k] = *m;
    }
    auto a = t->ecef(origin + anchor);
    if (!a) return a.error();
    glm::dmat4 m(1.0);
    for (int k = 0; k < 3; ++k) m[k] = glm::dvec4((plus[k] - minus[k]) / (2.0 * d), 0.0);
    m[3] = glm::dvec4(*a - glm::dmat3(m) * anchor, 1.0);  // T(anchor) = PROJ's ECEF of the anchor
    g.rootTransform = m;
    g.geocentric = true;
    const Geodetic o = ecefToGeodetic(glm::dvec3(m[3]));
    constexpr double deg = 180.0 / std::numbers::pi;
    g.longitude = o.longitude * deg;
    g.latitude = o.latitude * deg;
    g.height = o.height;
    auto ll = t->lonLatHeight(origin + anchor);
    if (!ll) return ll.error();
    // The grid x axis in the anchor's east-north-up frame gives convergence and scale.
    const glm::dmat4 enu = eastNorthUpToEcef({ll->x / deg, ll->y / deg, ll->z});
    const glm::dvec3 xAxis(m[0]);
    const double e = glm::dot(xAxis, glm::dvec3(enu[0])), n = glm::dot(xAxis, glm::dvec3(enu[1]));
    g.convergenceDegrees = std::atan2(n, e) * deg;
    g.scaleFactor = std::hypot(e, n);
    return g;
}

} // namespace citylod
