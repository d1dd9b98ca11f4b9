// planDistrict: zoning, parcels, one building per chosen parcel (footprint, heights, roof), landmarks and
// interiors. Cheap and sequential (about a second for 60k buildings), so determinism is trivial here.

#include "generate/Layout.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <unordered_map>

namespace citylod::gen {

std::string_view toString(StreetClass c) {
    switch (c) {
    case StreetClass::Arterial: return "arterial";
    case StreetClass::Collector: return "collector";
    case StreetClass::Local: return "local";
    }
    return "local";
}
std::string_view highwayTag(StreetClass c) {
    switch (c) {
    case StreetClass::Arterial: return "primary";
    case StreetClass::Collector: return "secondary";
    case StreetClass::Local: return "residential";
    }
    return "residential";
}
std::string_view toString(Zone z) {
    static constexpr std::array<std::string_view, kZoneCount> n = {"downtown", "historic", "garden", "suburb",
                                                                  "industrial"};
    return n[std::size_t(z)];
}
std::string_view styleName(int style) {
    return style == kLandmarkStyle ? std::string_view("landmark") : toString(Zone(std::clamp(style, 0, kZoneCount - 1)));
}
std::string_view toString(FootprintShape s) {
    static constexpr std::array<std::string_view, 6> n = {"rectangle", "L", "U", "courtyard", "rotated", "circle"};
    return n[std::size_t(s)];
}
std::string_view toString(RoofShape r) {
    static constexpr std::array<std::string_view, 7> n = {"flat", "shed", "gabled", "hipped", "mansard", "pyramid", "dome"};
    return n[std::size_t(r)];
}

namespace {
using namespace detail;

struct ZoneStyle {
    int storeysMin, storeysMax;
    double storeyHeight;
    std::array<double, 5> shapeWeights;  // Rectangle, L, U, Courtyard, Rotated
    std::array<double, 5> roofWeights;   // Flat, Shed, Gabled, Hipped, Mansard
    double pitchMinDeg, pitchMaxDeg;
};
const ZoneStyle& zoneStyle(Zone z) {
    static const std::array<ZoneStyle, kZoneCount> t = {{
        {6, 14, 3.4, {20, 20, 20, 40, 0}, {80, 0, 0, 0, 20}, 30, 40},
        {3, 5, 3.3, {45, 25, 15, 15, 0}, {10, 0, 35, 30, 25}, 32, 45},
        {3, 6, 3.0, {40, 15, 20, 0, 25}, {60, 40, 0, 0, 0}, 20, 30},
        {1, 2, 2.9, {50, 25, 0, 0, 25}, {10, 10, 45, 35, 0}, 30, 42},
        {1, 2, 5.0, {80, 20, 0, 0, 0}, {50, 30, 20, 0, 0}, 12, 18},
    }};
    return t[std::size_t(z)];
}

Ring2 rectRing(double w, double d) { return {{-w / 2, -d / 2}, {w / 2, -d / 2}, {w / 2, d / 2}, {-w / 2, d / 2}}; }

struct Candidate {
    int parcel = -1;
    Zone zone = Zone::Suburb;
    FrameRect rect;
};

// Street segments bucketed on a grid for clearance checks.
struct StreetGrid {
    double cell = 64.0;
    std::unordered_map<std::int64_t, std::vector<std::pair<int, int>>> buckets;  // (street, segment)
    const std::vector<Street>* streets = nullptr;
    static std::int64_t key(int x, int y) { return (std::int64_t(x) << 32) ^ std::int64_t(std::uint32_t(y)); }
    void build(const std::vector<Street>& s) {
        streets = &s;
        for (int i = 0; i < int(s.size()); ++i)
            for (int k = 0; k + 1 < int(s[std::size_t(i)].points.size()); ++k) {
                const auto a = s[std::size_t(i)].points[std::size_t(k)], b = s[std::size_t(i)].points[std::size_t(k + 1)];
                for (int x = int(std::floor(std::min(a.x, b.x) / cell)); x <= int(std::floor(std::max(a.x, b.x) / cell)); ++x)
                    for (int y = int(std::floor(std::min(a.y, b.y) / cell)); y <= int(std::floor(std::max(a.y, b.y) / cell)); ++y)
                        buckets[key(x, y)].push_back({i, k});
            }
    }
    // True when every edge of the rings keeps width/2 + kStreetClearance from every street.
    bool clear(const std::vector<Ring2>& rings) const {
        const double reach = 12.0 + kStreetClearance;
        for (const auto& r : rings)
            for (std::size_t i = 0; i < r.size(); ++i) {
                const glm::dvec2 a = r[i], b = r[(i + 1) % r.size()];
                for (int x = int(std::floor((std::min(a.x, b.x) - reach) / cell)); x <= int(std::floor((std::max(a.x, b.x) + reach) / cell)); ++x)
                    for (int y = int(std::floor((std::min(a.y, b.y) - reach) / cell)); y <= int(std::floor((std::max(a.y, b.y) + reach) / cell)); ++y) {
                        auto it = buckets.find(key(x, y));
                        if (it == buckets.end()) continue;
                        for (auto [si, k] : it->second) {
                            const Street& s = (*streets)[std::size_t(si)];
                            if (segmentSegmentDistance(a, b, s.points[std::size_t(k)], s.points[std::size_t(k + 1)]) <
                                0.5 * s.width + kStreetClearance)
                                return false;
                        }
                    }
            }
        return true;
    }
};

std::vector<Ring2> toWorld(const std::vector<Ring2>& local, glm::dvec2 c, glm::dvec2 u) {
    const glm::dvec2 v = perpLeft(u);
    std::vector<Ring2> out;
    for (const auto& r : local) {
        Ring2 w;
        for (const auto& p : r) w.push_back(c + p.x * u + p.y * v);
        out.push_back(std::move(w));
    }
    return out;
}

// Footprint inside the candidate's rectangle, heights and roof.
PlannedBuilding shapeBuilding(const Candidate& cand, Rng& rng) {
    PlannedBuilding b;
    b.zone = cand.zone;
    b.style = int(cand.zone);
    const ZoneStyle& zs = zoneStyle(cand.zone);
    glm::dvec2 u = cand.rect.u;
    double w = 2 * cand.rect.halfU, d = 2 * cand.rect.halfV;
    if (d > w) {
        u = perpLeft(u);
        std::swap(w, d);
    }
    b.center = cand.rect.centre;
    int shape = rng.weighted(zs.shapeWeights);
    if (shape == 3 && (w < 24 || d < 20)) shape = 0;       // courtyard needs room for a yard
    if ((shape == 1 || shape == 2) && (w < 14 || d < 12)) shape = 0;
    std::vector<Ring2> local;
    switch (shape) {
    case 1: {  // L: cut the back-right quadrant
        const double a = w * rng.uniform(0.4, 0.6), c = d * rng.uniform(0.4, 0.6);
        local = {{{-w / 2, -d / 2}, {w / 2, -d / 2}, {w / 2, d / 2 - c}, {w / 2 - a, d / 2 - c}, {w / 2 - a, d / 2}, {-w / 2, d / 2}}};
        b.shape = FootprintShape::LShape;
        break;
    }
    case 2: {  // U: notch in the middle of the back
        const double a = w * rng.uniform(0.3, 0.45), c = d * rng.uniform(0.35, 0.55);
        local = {{{-w / 2, -d / 2}, {w / 2, -d / 2}, {w / 2, d / 2}, {a / 2, d / 2}, {a / 2, d / 2 - c}, {-a / 2, d / 2 - c},
                  {-a / 2, d / 2}, {-w / 2, d / 2}}};
        b.shape = FootprintShape::UShape;
        break;
    }
    case 3: {  // courtyard: a ring of 9..12 m
        const double t = std::min(rng.uniform(7.0, 11.0), 0.3 * d);
        local = {rectRing(w, d), {{-w / 2 + t, -d / 2 + t}, {-w / 2 + t, d / 2 - t}, {w / 2 - t, d / 2 - t}, {w / 2 - t, -d / 2 + t}}};
        b.shape = FootprintShape::Courtyard;
        break;
    }
    case 4: {  // rotated rectangle that still fits the frame rectangle
        const double th = rng.uniform(0.2, 0.6) * (rng.chance(0.5) ? 1 : -1);
        const double ratio = rng.uniform(0.5, 0.85), cs = std::cos(th), sn = std::abs(std::sin(th));
        const double rw = std::min(w / (cs + ratio * sn), d / (sn + ratio * cs));
        if (rw * ratio >= 6.0) {
            u = glm::dvec2{u.x * std::cos(th) - u.y * std::sin(th), u.x * std::sin(th) + u.y * std::cos(th)};
            w = rw;
            d = rw * ratio;
            local = {rectRing(w, d)};
            b.shape = FootprintShape::Rotated;
            break;
        }
        [[fallthrough]];
    }
    default:
        local = {rectRing(w, d)};
        b.shape = FootprintShape::Rectangle;
    }
    b.axis = u;
    b.width = w;
    b.depth = d;
    b.footprint = toWorld(local, b.center, u);

    b.storeyHeight = zs.storeyHeight;
    b.storeys = rng.range(zs.storeysMin, zs.storeysMax);
    b.eaveHeight = b.storeys * b.storeyHeight;
    int roof = rng.weighted(zs.roofWeights);
    const bool rectangular = b.shape == FootprintShape::Rectangle || b.shape == FootprintShape::Rotated;
    if (!rectangular && roof >= 1 && roof <= 3) roof = (roof == 1) ? 0 : 4;  // no pitched roofs on L/U/yards
    const double pitch = rng.uniform(zs.pitchMinDeg, zs.pitchMaxDeg) * kPi / 180.0;
    switch (roof) {
    case 1: b.roof = RoofShape::Shed; b.roofHeight = d * std::tan(rng.uniform(6.0, 12.0) * kPi / 180.0); break;
    case 2: b.roof = RoofShape::Gabled; b.roofHeight = 0.5 * d * std::tan(pitch); break;
    case 3: b.roof = RoofShape::Hipped; b.roofHeight = 0.5 * d * std::tan(pitch); break;
    case 4: {
        b.roof = RoofShape::Mansard;
        b.roofHeight = rng.uniform(2.6, 3.4);
        for (const auto& r : b.footprint)
            if (!offsetIsValid(r, offsetLeft(r, mansardInset(b.roofHeight)))) b.roof = RoofShape::Flat;
        if (b.roof == RoofShape::Flat) b.roofHeight = 0.0;
        break;
    }
    default: b.roof = RoofShape::Flat; b.roofHeight = 0.0;
    }
    b.roofVariant = rng.range(0, 1);
    return b;
}

// Turns building i into a landmark of the given kind, `factor` times the neighbours' mean height.
void makeLandmark(PlannedBuilding& b, int kind, double neighbourMean, Rng& rng) {
    b.landmark = true;
    b.style = kLandmarkStyle;
    const double total = rng.uniform(5.8, 8.5) * neighbourMean;
    const double side = std::min({b.width, b.depth, 32.0});
    if (kind == 0) {  // dome on a drum
        const double r = 0.5 * side - 0.3;
        Ring2 circle;
        for (int k = 0; k < 32; ++k) circle.push_back(b.center + r * glm::dvec2(std::cos(k * kPi / 16), std::sin(k * kPi / 16)));
        b.footprint = {circle};
        b.shape = FootprintShape::Circle;
        b.roof = RoofShape::Dome;
        b.width = b.depth = 2 * r;
        b.roofHeight = r;
        b.eaveHeight = std::max(4.0, total - r);
    } else {
        const double w = side, d = side * rng.uniform(0.8, 1.0);
        glm::dvec2 u = b.axis;
        if (kind == 3) u = glm::normalize(u + perpLeft(u));  // turned 45 degrees
        const double s = kind == 3 ? 1.0 / std::sqrt(2.0) : 1.0;  // the rotated square still fits
        b.axis = u;
        b.width = w * s;
        b.depth = d * s;
        b.footprint = toWorld({rectRing(b.width, b.depth)}, b.center, u);
        b.shape = kind == 3 ? FootprintShape::Rotated : FootprintShape::Rectangle;
        b.roof = kind == 2 ? RoofShape::Pyramid : RoofShape::Flat;
        b.roofHeight = kind == 2 ? 0.3 * total : 0.0;
        b.eaveHeight = total - b.roofHeight;
    }
    b.storeyHeight = 3.6;
    b.storeys = std::max(1, int(b.eaveHeight / b.storeyHeight));
}

} // namespace

Result<DistrictPlan> planDistrict(const GenerateConfig& cfg) {
    const std::size_t n = cfg.buildings;
    if (n == 0 || n > 5000000)
        return makeError(ErrorCode::InvalidInput, "generate: --buildings must be 1..5000000, got " + std::to_string(n));
    DistrictPlan plan;
    plan.config = cfg;
    double extent = std::max(160.0, std::sqrt(double(n) * 1450.0));
    StreetLayout layout;
    std::vector<Candidate> cands;
    std::vector<Ring2> parcels, blocks;
    StreetGrid grid;
    std::vector<PlannedBuilding> shaped;
    for (int attempt = 0;; ++attempt) {
        layout = layoutStreets(extent, cfg.seed);
        cands.clear();
        parcels.clear();
        blocks.clear();
        Rng zr(mixSeed(cfg.seed, 0x2020));
        std::vector<Zone> hoodZone;
        for (const auto& c : layout.hoodCentres) {
            const double r = glm::length(c) / (0.5 * extent) + zr.uniform(-0.08, 0.08);
            hoodZone.push_back(r < 0.3 ? Zone::Downtown : r < 0.5 ? Zone::Historic : r < 0.68 ? Zone::Garden
                               : zr.chance(0.7) ? Zone::Suburb : Zone::Industrial);
        }
        Rng pr(mixSeed(cfg.seed, 0x7a7a));
        for (const auto& block : layout.blocks) {
            const Ring2 area = buildableArea(block.poly, 2.5, 4.0);
            if (area.empty()) continue;
            Ring2 warped;
            for (const auto& p : densify(area, 8.0, true)) warped.push_back(layout.warp(p));
            blocks.push_back(std::move(warped));
            const Zone zone = hoodZone[std::size_t(block.hood)];
            const ZoneParams& zp = zoneParams(zone);
            const glm::dvec2 blockAxis = orientedBox(area).u;
            for (const auto& parcel : splitIntoParcels(area, zp, pr)) {
                Ring2 real;
                for (const auto& p : densify(parcel, 6.0, true)) real.push_back(layout.warp(p));
                const glm::dvec2 axis = layout.warp.direction(centroid(parcel), blockAxis);
                FrameRect rect = inscribedRect(real, axis);
                rect.halfU -= zp.sideSetback;
                rect.halfV -= zp.frontSetback;
                parcels.push_back(std::move(real));
                if (rect.halfU >= 3.0 && rect.halfV >= 3.0) cands.push_back({int(parcels.size()) - 1, zone, rect});
            }
        }
        // Shape every candidate and keep those clear of the streets.
        grid = StreetGrid{};
        grid.build(layout.streets);
        shaped.clear();
        for (std::size_t i = 0; i < cands.size(); ++i) {
            Rng rng(mixSeed(cfg.seed, 0x100000000ull + i));
            PlannedBuilding b = shapeBuilding(cands[i], rng);
            if (grid.clear(b.footprint)) shaped.push_back(std::move(b));
        }
        // Aim at 1.05..1.4 buildable lots per building: enough to choose from, few empty lots.
        const double ratio = double(shaped.size()) / double(n);
        if ((ratio >= 1.05 && ratio <= 1.4) || (ratio >= 1.0 && attempt >= 4) || attempt >= 12) break;
        const double grow = std::sqrt(1.2 / std::max(ratio, 0.05)) * (ratio < 1.05 ? 1.02 : 1.0);
        spdlog::debug("generate: {} usable lots for {} buildings at {:.0f} m, resizing", shaped.size(), n, extent);
        extent *= grow;
    }
    plan.extent = extent;

    // Choose n of the lots at random (the rest stay empty: gardens, car parks).
    if (shaped.size() < n)
        return makeError(ErrorCode::Internal, "generate: only " + std::to_string(shaped.size()) + " parcels for " +
                                                  std::to_string(n) + " buildings");
    {
        Rng sel(mixSeed(cfg.seed, 0x5e1e));
        std::vector<std::pair<std::uint64_t, std::size_t>> keys;
        for (std::size_t i = 0; i < shaped.size(); ++i) keys.push_back({sel.next(), i});
        std::nth_element(keys.begin(), keys.begin() + std::ptrdiff_t(n - 1), keys.end());
        std::vector<std::size_t> chosen;
        for (std::size_t k = 0; k < n; ++k) chosen.push_back(keys[k].second);
        std::sort(chosen.begin(), chosen.end());
        for (std::size_t k = 0; k < n; ++k) plan.buildings.push_back(std::move(shaped[chosen[k]]));
    }
    for (std::size_t i = 0; i < n; ++i) {
        char id[32];
        std::snprintf(id, sizeof id, "B%06zu", i + 1);
        plan.buildings[i].id = id;
        plan.buildings[i].seed = mixSeed(cfg.seed, i);
    }

    // Landmarks: spread out, never downtown (already tall), on lots with room for a tower.
    Rng lr(mixSeed(cfg.seed, 0x1a1a));
    const std::size_t wanted = std::min<std::size_t>(std::clamp<std::size_t>(3 + n / 2000, 2, 30), std::max<std::size_t>(1, n / 10));
    const double spacing = std::min(2.0 * kLandmarkNeighbourRadius, extent / 3.0);
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[std::size_t(lr.next() % i)]);
    std::vector<std::size_t> landmarks;
    for (std::size_t i : order) {
        if (landmarks.size() >= wanted) break;
        const auto& b = plan.buildings[i];
        if (b.zone == Zone::Downtown || std::min(b.width, b.depth) < 14.0) continue;
        bool farEnough = true;
        for (std::size_t j : landmarks) farEnough &= glm::length(plan.buildings[j].center - b.center) >= spacing;
        if (farEnough) landmarks.push_back(i);
    }
    for (std::size_t i : landmarks) plan.buildings[i].landmark = true;  // neighbours never include landmarks
    std::vector<double> means;
    for (std::size_t i : landmarks) {
        const auto& b = plan.buildings[i];
        auto meanWithin = [&](double radius, int& count) {
            double sum = 0.0;
            count = 0;
            for (const auto& o : plan.buildings)
                if (!o.landmark && glm::length(o.center - b.center) <= radius) sum += o.totalHeight(), ++count;
            return count ? sum / count : 0.0;
        };
        int count = 0;
        double mean = meanWithin(kLandmarkNeighbourRadius, count);
        if (count < 3) mean = meanWithin(2 * kLandmarkNeighbourRadius, count);
        means.push_back(count ? mean : b.totalHeight());
    }
    for (std::size_t li = 0; li < landmarks.size(); ++li) {
        auto& b = plan.buildings[landmarks[li]];
        PlannedBuilding before = b;
        makeLandmark(b, li == 0 ? 0 : 1 + int(li % 3), means[li], lr);
        if (!grid.clear(b.footprint)) b = before;  // keep the ordinary building; its flag is reset below
        b.landmark = b.style == kLandmarkStyle;
    }

    // Interiors: rectangular, several storeys, big enough for a row of rooms.
    std::size_t withInteriors = 0;
    const std::size_t wantInteriors = std::size_t(std::max(0, cfg.interiors));
    for (std::size_t i : order) {
        if (withInteriors >= wantInteriors) break;
        auto& b = plan.buildings[i];
        const bool rect = b.shape == FootprintShape::Rectangle || b.shape == FootprintShape::Rotated;
        if (b.landmark || !rect || b.storeys < 2 || b.depth < 8.0 || b.width < 10.0) continue;
        b.interiors = true;
        ++withInteriors;
    }
    plan.streets = std::move(layout.streets);
    plan.parcels = std::move(parcels);
    plan.blocks = std::move(blocks);
    return plan;
}

} // namespace citylod::gen
