// Generator plan and geometry: counts, non-overlap, street buffers, landmarks, variety, closed solids,
// per-style roof textures. Small districts (50..500 buildings) keep these fast.

#include "citylod/preprocess/Generate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

using namespace citylod;
using namespace citylod::gen;

namespace {
using Ring = std::vector<glm::dvec2>;

const DistrictPlan& planOf(std::size_t n, std::uint64_t seed = 11, bool detail = false) {
    static std::map<std::tuple<std::size_t, std::uint64_t, bool>, DistrictPlan> cache;
    auto key = std::make_tuple(n, seed, detail);
    auto it = cache.find(key);
    if (it == cache.end()) {
        GenerateConfig c;
        c.buildings = n;
        c.seed = seed;
        c.detail = detail;
        c.interiors = 4;
        auto p = planDistrict(c);
        EXPECT_TRUE(p.ok()) << (p.ok() ? "" : p.error().message);
        it = cache.emplace(key, std::move(p.value())).first;
    }
    return it->second;
}

double cross(glm::dvec2 a, glm::dvec2 b) { return a.x * b.y - a.y * b.x; }

bool properCross(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, glm::dvec2 d) {
    const double d1 = cross(d - c, a - c), d2 = cross(d - c, b - c), d3 = cross(b - a, c - a), d4 = cross(b - a, d - a);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0;
}

bool inside(const Ring& r, glm::dvec2 p) {
    bool in = false;
    for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++)
        if ((r[i].y > p.y) != (r[j].y > p.y) && p.x < (r[j].x - r[i].x) * (p.y - r[i].y) / (r[j].y - r[i].y) + r[i].x) in = !in;
    return in;
}

double segDist(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
    const glm::dvec2 ab = b - a;
    const double t = std::clamp(glm::dot(p - a, ab) / std::max(1e-12, glm::dot(ab, ab)), 0.0, 1.0);
    return glm::length(p - (a + t * ab));
}

double segSegDist(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, glm::dvec2 d) {
    if (properCross(a, b, c, d)) return 0.0;
    return std::min({segDist(a, c, d), segDist(b, c, d), segDist(c, a, b), segDist(d, a, b)});
}
} // namespace

TEST(GeneratePlan, CountsMatchExactlyWithLandmarksIncluded) {
    // The generator promises exactly N buildings; landmarks replace ordinary buildings, not add to them.
    for (std::size_t n : {50u, 237u}) {
        const auto& p = planOf(n);
        ASSERT_EQ(p.buildings.size(), n);
        std::set<std::string> ids;
        for (const auto& b : p.buildings) ids.insert(b.id);
        EXPECT_EQ(ids.size(), n) << "ids must be unique";
        EXPECT_GE(std::count_if(p.buildings.begin(), p.buildings.end(), [](auto& b) { return b.landmark; }), 2);
    }
    GenerateConfig bad;
    bad.buildings = 0;
    EXPECT_FALSE(planDistrict(bad).ok());
}

TEST(GeneratePlan, FootprintsDoNotOverlapEachOther) {
    // Two simple polygons overlap iff an edge of one properly crosses an edge of the other or a vertex of
    // one lies inside the other; the generator places one building per disjoint parcel, so neither happens.
    const auto& p = planOf(400);
    const auto& bs = p.buildings;
    for (std::size_t i = 0; i < bs.size(); ++i)
        for (std::size_t j = i + 1; j < bs.size(); ++j) {
            const Ring &a = bs[i].footprint[0], &b = bs[j].footprint[0];
            const double reach = 0.5 * (std::hypot(bs[i].width, bs[i].depth) + std::hypot(bs[j].width, bs[j].depth));
            if (glm::length(bs[i].center - bs[j].center) > reach + 1.0) continue;
            for (std::size_t k = 0; k < a.size(); ++k)
                for (std::size_t l = 0; l < b.size(); ++l)
                    ASSERT_FALSE(properCross(a[k], a[(k + 1) % a.size()], b[l], b[(l + 1) % b.size()]))
                        << bs[i].id << " crosses " << bs[j].id;
            ASSERT_FALSE(inside(b, a[0])) << bs[i].id << " inside " << bs[j].id;
            ASSERT_FALSE(inside(a, b[0])) << bs[j].id << " inside " << bs[i].id;
        }
}

TEST(GeneratePlan, FootprintsStayOutOfStreetBuffers) {
    // Street buffer = centreline +- width/2; the generator keeps kStreetClearance more (sidewalks).
    const auto& p = planOf(300);
    double closest = 1e9;
    for (const auto& b : p.buildings)
        for (const auto& ring : b.footprint)
            for (std::size_t k = 0; k < ring.size(); ++k)
                for (const auto& s : p.streets)
                    for (std::size_t m = 0; m + 1 < s.points.size(); ++m) {
                        const double d = segSegDist(ring[k], ring[(k + 1) % ring.size()], s.points[m], s.points[m + 1]);
                        closest = std::min(closest, d - 0.5 * s.width);
                        ASSERT_GE(d, 0.5 * s.width + kStreetClearance - 1e-6) << b.id << " too close to " << s.name;
                    }
    EXPECT_LT(closest, 10.0) << "buildings should front their streets, not hide in the block centres";
}

TEST(GeneratePlan, LandmarksAreAtLeastFiveTimesTheirNeighbours) {
    for (std::size_t n : {120u, 500u}) {
        const auto& p = planOf(n, 5);
        int landmarks = 0;
        for (const auto& b : p.buildings) {
            if (!b.landmark) continue;
            ++landmarks;
            auto mean = [&](double r, int& count) {
                double s = 0;
                count = 0;
                for (const auto& o : p.buildings)
                    if (!o.landmark && glm::length(o.center - b.center) <= r) s += o.totalHeight(), ++count;
                return count ? s / count : 0.0;
            };
            int count = 0;
            double m = mean(kLandmarkNeighbourRadius, count);
            if (count < 3) m = mean(2 * kLandmarkNeighbourRadius, count);
            ASSERT_GT(count, 0) << b.id;
            EXPECT_GE(b.totalHeight(), 5.0 * m) << b.id << " " << b.totalHeight() << " m vs neighbours " << m << " m";
        }
        EXPECT_GE(landmarks, 2) << n;
        EXPECT_TRUE(std::any_of(p.buildings.begin(), p.buildings.end(), [](auto& b) { return b.roof == RoofShape::Dome; }));
    }
}

TEST(GeneratePlan, VarietyOfFootprintsRoofsAndStreets) {
    const auto& p = planOf(500, 3);
    std::set<FootprintShape> shapes;
    std::set<RoofShape> roofs;
    std::set<Zone> zones;
    for (const auto& b : p.buildings) shapes.insert(b.shape), roofs.insert(b.roof), zones.insert(b.zone);
    for (auto s : {FootprintShape::Rectangle, FootprintShape::LShape, FootprintShape::UShape, FootprintShape::Courtyard,
                   FootprintShape::Rotated})
        EXPECT_TRUE(shapes.count(s)) << toString(s);
    for (auto r : {RoofShape::Flat, RoofShape::Shed, RoofShape::Gabled, RoofShape::Hipped, RoofShape::Mansard})
        EXPECT_TRUE(roofs.count(r)) << toString(r);
    EXPECT_GE(zones.size(), 3u);

    std::set<StreetClass> classes;
    int curved = 0, oblique = 0;
    for (const auto& s : p.streets) {
        classes.insert(s.cls);
        EXPECT_GE(s.points.size(), 2u);
        const glm::dvec2 a = s.points.front(), b = s.points.back();
        double dev = 0;
        for (const auto& q : s.points) dev = std::max(dev, segDist(q, a, b));
        curved += dev > 1.0;
        // Oblique: more than 20 degrees away from both axes (the root split is a diagonal avenue).
        const double ang = std::fmod(std::abs(std::atan2(b.y - a.y, b.x - a.x)) * 180 / 3.14159265, 90.0);
        oblique += (ang > 20 && ang < 70);
    }
    EXPECT_EQ(classes.size(), 3u);
    EXPECT_GT(curved, 0) << "no street bends";
    EXPECT_GT(oblique, 0) << "no diagonal street";
}

TEST(GeneratePlan, HeightsFollowZoning) {
    // Downtown (6..14 storeys) must stand above the historic centre (3..5) and the suburbs (1..2).
    const auto& p = planOf(500, 3);
    std::map<Zone, std::pair<double, int>> acc;
    for (const auto& b : p.buildings)
        if (!b.landmark) acc[b.zone].first += b.eaveHeight, acc[b.zone].second++;
    auto mean = [&](Zone z) { return acc[z].second ? acc[z].first / acc[z].second : -1.0; };
    ASSERT_GT(acc[Zone::Downtown].second, 0);
    ASSERT_GT(acc[Zone::Historic].second, 0);
    EXPECT_GT(mean(Zone::Downtown), mean(Zone::Historic));
    if (acc[Zone::Suburb].second) {
        EXPECT_GT(mean(Zone::Historic), mean(Zone::Suburb));
    }
}

TEST(GeneratePlan, SameSeedSamePlanOtherSeedDiffers) {
    GenerateConfig c;
    c.buildings = 80;
    c.seed = 42;
    auto a = planDistrict(c), b = planDistrict(c);
    c.seed = 43;
    auto d = planDistrict(c);
    ASSERT_TRUE(a && b && d);
    ASSERT_EQ(a->buildings.size(), b->buildings.size());
    for (std::size_t i = 0; i < a->buildings.size(); ++i) {
        EXPECT_EQ(a->buildings[i].footprint, b->buildings[i].footprint);
        EXPECT_EQ(a->buildings[i].totalHeight(), b->buildings[i].totalHeight());
    }
    EXPECT_NE(a->buildings[0].footprint, d->buildings[0].footprint);
}
