// Section state without GL: plane and box parsing, box planes, plane/volume classification, the cap
// class rule, closedness per feature, and the selector's section-plane culling.
#include "../section/SectionScenes.h"
#include "citylod/engine/LodSelector.h"
#include "citylod/engine/Section.h"
#include "test_lod_fakes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace citylod;

TEST(SectionParse, PlaneIsNormalisedWithItsOffset) {
    // 0,0,2,-6 is the plane 2z - 6 = 0, i.e. z = 3; normalised: (0,0,1), d = -3.
    auto p = parseSectionPlane("plane:0,0,2,-6");
    ASSERT_TRUE(p.ok()) << p.error().message;
    EXPECT_DOUBLE_EQ(p->normal.z, 1.0);
    EXPECT_DOUBLE_EQ(p->d, -3.0);
    EXPECT_DOUBLE_EQ(p->signedDistance({0, 0, 5}), 2.0);  // z = 5 is kept, 2 m in front of the plane
    auto q = parseSectionPlane("1, 1, 0, 0");
    ASSERT_TRUE(q.ok());
    EXPECT_NEAR(q->normal.x, std::sqrt(0.5), 1e-15);
}

TEST(SectionParse, BadTextIsRefusedWithTheReason) {
    auto a = parseSectionPlane("plane:1,0,0");
    ASSERT_FALSE(a.ok());
    EXPECT_NE(a.error().message.find("expected 4"), std::string::npos) << a.error().message;
    auto b = parseSectionPlane("0,0,0,1");
    ASSERT_FALSE(b.ok());
    EXPECT_NE(b.error().message.find("normal is zero"), std::string::npos);
    auto c = parseSectionPlane("1,x,0,1");
    ASSERT_FALSE(c.ok());
    EXPECT_NE(c.error().message.find("'x'"), std::string::npos);
    EXPECT_FALSE(parseSectionPlane("1,0,0,nan").ok());
    auto d = parseSectionBox("0,0,0,1,-1,1");
    ASSERT_FALSE(d.ok());
    EXPECT_NE(d.error().message.find("min y"), std::string::npos) << d.error().message;
}

TEST(SectionOrigin, PlanesRelativeToTheModelCentreMoveIntoWorldTerms) {
    // A model from (100, 200, 10) to (140, 260, 40): "center" is (120, 230) at its bottom z = 10.
    Box3 bounds;
    bounds.extend({100, 200, 10});
    bounds.extend({140, 260, 40});
    auto c = parseSectionOrigin("center", bounds);
    ASSERT_TRUE(c.ok()) << c.error().message;
    EXPECT_EQ(*c, glm::dvec3(120, 230, 10));
    // x >= 0 relative to the centre is x >= 120 in the world: the point (120, *, *) lies on it.
    const Plane p = planeFromOrigin(Plane{{1, 0, 0}, 0.0}, *c);
    EXPECT_DOUBLE_EQ(p.signedDistance({120, 0, 0}), 0.0);
    EXPECT_DOUBLE_EQ(p.signedDistance({125, 0, 0}), 5.0);
    // Keep the lowest 4 m: -z + 4 >= 0 relative to the base is z <= 14 in the world.
    const Plane h = planeFromOrigin(Plane{{0, 0, -1}, 4.0}, *c);
    EXPECT_DOUBLE_EQ(h.signedDistance({0, 0, 14}), 0.0);
    EXPECT_GT(h.signedDistance({0, 0, 12}), 0.0);
    EXPECT_EQ(classify(h, bounds), PlaneSide::Crossing);
    // The world origin is the identity, and a point is read as x,y,z.
    auto w = parseSectionOrigin("world", bounds);
    ASSERT_TRUE(w.ok());
    EXPECT_EQ(*w, glm::dvec3(0.0));
    auto q = parseSectionOrigin("1.5,-2,3", bounds);
    ASSERT_TRUE(q.ok());
    EXPECT_EQ(*q, glm::dvec3(1.5, -2, 3));
    EXPECT_EQ(classify(Plane{{1, 0, 0}, 0.0}, bounds), PlaneSide::Kept) << "x >= 0 in world terms keeps all of it";
}

TEST(SectionOrigin, BadTextAndEmptyBoundsAreRefused) {
    auto a = parseSectionOrigin("middle", Box3{});
    ASSERT_FALSE(a.ok());
    EXPECT_NE(a.error().message.find("'middle'"), std::string::npos) << a.error().message;
    EXPECT_FALSE(parseSectionOrigin("1,2", Box3{}).ok());
    auto e = parseSectionOrigin("center", Box3{});
    ASSERT_FALSE(e.ok());
    EXPECT_NE(e.error().message.find("no bounds"), std::string::npos) << e.error().message;
}

TEST(SectionBox, SixInwardPlanesKeepExactlyTheInside) {
    auto box = parseSectionBox("box:-1,-2,-3,4,5,6");
    ASSERT_TRUE(box.ok());
    const auto planes = sectionBoxPlanes(*box);
    ASSERT_EQ(planes.size(), 6u);
    const auto inside = [&](glm::dvec3 p) {
        for (const Plane& pl : planes)
            if (pl.signedDistance(p) < 0) return false;
        return true;
    };
    EXPECT_TRUE(inside({0, 0, 0}));
    EXPECT_TRUE(inside({4, 5, 6}));  // corners are on the planes: kept
    EXPECT_FALSE(inside({4.01, 0, 0}));
    EXPECT_FALSE(inside({0, -2.01, 0}));
    EXPECT_FALSE(inside({0, 0, 6.01}));
    SectionState s;
    for (const Plane& p : planes) ASSERT_TRUE(addSectionPlane(s, p).ok());
    EXPECT_FALSE(addSectionPlane(s, planes[0]).ok()) << "a seventh plane must be refused";
}

TEST(SectionClassify, SpheresAndBoxesAgainstAPlane) {
    const Plane x5{{1, 0, 0}, -5.0};  // keeps x >= 5
    EXPECT_EQ(classify(x5, Sphere{{10, 0, 0}, 4.9}), PlaneSide::Kept);
    EXPECT_EQ(classify(x5, Sphere{{10, 0, 0}, 5.1}), PlaneSide::Crossing);
    EXPECT_EQ(classify(x5, Sphere{{0, 0, 0}, 4.9}), PlaneSide::Cut);
    OrientedBox b;  // a box rotated 45 degrees about z, half diagonal sqrt(2) along x
    b.center = {5 - 1.3, 0, 0};
    b.halfAxes = glm::dmat3(glm::dvec3(1, 1, 0), glm::dvec3(-1, 1, 0), glm::dvec3(0, 0, 1));
    EXPECT_EQ(classify(x5, b), PlaneSide::Crossing);  // reaches x = 3.7 + 2 = 5.7
    b.center.x = 5 - 2.1;
    EXPECT_EQ(classify(x5, b), PlaneSide::Cut);  // reaches only 4.9
    Box3 a;
    a.extend({5.5, 0, 0});
    a.extend({6, 1, 1});
    EXPECT_EQ(classify(x5, a), PlaneSide::Kept);
    EXPECT_TRUE(entirelyCut({x5, Plane{{0, 0, 1}, 0}}, Sphere{{10, 0, -3}, 1}));  // cut by the second plane
    EXPECT_FALSE(entirelyCut({x5, Plane{{0, 0, 1}, 0}}, Sphere{{10, 0, -0.5}, 1}));
}

TEST(SectionBasis, IsOrthonormalAndIndependentOfTheCamera) {
    for (const glm::dvec3 n : {glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1), glm::normalize(glm::dvec3(1, 2, 3))}) {
        glm::dvec3 u, v;
        planeBasis(Plane{n, 0.0}, u, v);
        EXPECT_NEAR(glm::dot(u, n), 0.0, 1e-12);
        EXPECT_NEAR(glm::dot(v, n), 0.0, 1e-12);
        EXPECT_NEAR(glm::dot(u, v), 0.0, 1e-12);
        EXPECT_NEAR(glm::length(u), 1.0, 1e-12);
        EXPECT_NEAR(glm::length(v), 1.0, 1e-12);
    }
    glm::dvec3 u, v;
    planeBasis(Plane{{1, 0, 0}, 0.0}, u, v);
    EXPECT_NEAR(u.z, 0.0, 1e-12) << "u is horizontal on a vertical plane";
}

TEST(SectionCapClass, BackFacesNameTheirVolumeFrontFacesTheEnclosingOne) {
    EXPECT_EQ(capClass(SemanticClass::InteriorWall, true), SemanticClass::Room);
    EXPECT_EQ(capClass(SemanticClass::Floor, true), SemanticClass::Room);
    EXPECT_EQ(capClass(SemanticClass::InteriorWall, false), SemanticClass::Wall);  // outside the room: body
    EXPECT_EQ(capClass(SemanticClass::Wall, true), SemanticClass::Wall);
    EXPECT_EQ(capClass(SemanticClass::Roof, true), SemanticClass::Wall);
    EXPECT_EQ(capClass(SemanticClass::Installation, true), SemanticClass::Installation);
    EXPECT_EQ(capClass(SemanticClass::Installation, false), SemanticClass::Room);  // furniture stands in rooms
    EXPECT_NE(capColor(SemanticClass::Room), capColor(SemanticClass::Wall));
}

TEST(SectionClosedness, OpenAndClosedFeaturesAreToldApart) {
    Scene s;
    test::addSectionBox(s, {0, 0, 0}, {1, 1, 1}, SemanticClass::Wall, 0);      // closed
    test::addSectionBox(s, {2, 0, 0}, {3, 1, 1}, SemanticClass::Wall, 1, 5);   // top missing: open
    // Feature 2 spans two primitives, each half of a box: closed only when welded across primitives.
    Scene halves;
    test::addSectionBox(halves, {0, 0, 0}, {1, 1, 1}, SemanticClass::Wall, 2);
    MeshPrimitive& whole = halves.primitives[0];
    MeshPrimitive second = whole;
    second.origin += glm::dvec3(1e-9, 0, 0);  // another origin: float positions differ, world ones do not
    for (auto& p : second.positions) p -= glm::vec3(1e-9f, 0, 0);
    whole.indices.resize(18);                             // faces 0..2
    second.indices.erase(second.indices.begin(), second.indices.begin() + 18);  // faces 3..5
    s.primitives.push_back(whole);
    s.primitives.push_back(second);
    const CapabilityReport r = closedFeatureVertices(s);
    EXPECT_EQ(r.closedFeatures, 2u);
    EXPECT_EQ(r.openFeatures, 1u);
    ASSERT_EQ(r.capable.size(), 4u);
    EXPECT_EQ(r.capable[0][0], 1);
    EXPECT_EQ(r.capable[1][0], 0);
    EXPECT_EQ(r.capable[2][0], 1);
    EXPECT_EQ(r.capable[3][23], 1);
}

TEST(LodSelectorSection, NodesEntirelyOnTheCutSideAreCulled) {
    const LodTree city = test::makeFakeCity({});
    const std::vector<TileState> resident(city.nodes.size(), TileState::Resident);
    ViewState v;
    v.eye = {-200, 384, 300};
    v.forward = {1, 0, -0.6};
    v.up = {0, 0, 1};
    LodOptions o;
    o.pixelThreshold = 1e9;  // never refine: only the root would be drawn...
    o.maxDrawLevel = 0;      // ...unless levels above 0 are always refined: every leaf is a candidate
    LodSelector plain(city, o);
    LodSelection all;
    plain.select(v, resident, 0, all);
    ASSERT_GT(all.draw.size(), 10u);
    o.sectionPlanes = {Plane{{1, 0, 0}, -384.0}};  // keep x >= 384: the western half goes
    LodSelector cut(city, o);
    LodSelection half;
    cut.select(v, resident, 0, half);
    EXPECT_GT(half.sectionCulled, 0u);
    EXPECT_LT(half.draw.size(), all.draw.size());
    for (std::uint32_t n : half.draw) {
        const LodNode& node = city.nodes[n];
        EXPECT_NE(classify(o.sectionPlanes[0], node.box), PlaneSide::Cut) << "node " << n << " is entirely cut";
    }
    // Every leaf the plain selection drew that is not entirely cut is still drawn.
    std::size_t keptLeaves = 0;
    for (std::uint32_t n : all.draw)
        if (classify(o.sectionPlanes[0], city.nodes[n].box) != PlaneSide::Cut) ++keptLeaves;
    EXPECT_EQ(half.draw.size(), keptLeaves);
}
