// LodSelector on fake trees (no GL, no files): the pixel math, the no-holes invariant, τ monotonicity,
// hysteresis, culling, the SSE metric and load ordering. Rule numbers refer to LodSelector.h.
#include "test_lod_fakes.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

using namespace citylod;

namespace {

std::vector<TileState> allResident(const LodTree& t) { return std::vector<TileState>(t.nodes.size(), TileState::Resident); }

ViewState lookFrom(glm::dvec3 eye, glm::dvec3 forward, double fovyDeg = 60.0, int w = 1280, int h = 720) {
    ViewState v;
    v.eye = eye;
    v.forward = forward;
    v.up = {0, 0, 1};
    v.fovyRadians = glm::radians(fovyDeg);
    v.viewportWidth = w;
    v.viewportHeight = h;
    v.nearPlane = 0.5;
    return v;
}

// Root (radius 10 at the origin) with four children of radius 5, all with content.
LodTree smallTree(double rootError = 4.0) {
    LodTree t;
    t.nodes.resize(5);
    t.nodes[0].radius = 10.0;
    t.nodes[0].geometricError = rootError;
    t.nodes[0].firstChild = 0;
    t.nodes[0].childCount = 4;
    const double off[4][2] = {{-5, -5}, {-5, 5}, {5, -5}, {5, 5}};
    for (int i = 1; i <= 4; ++i) {
        t.nodes[i].center = {off[i - 1][0] * 0.5, off[i - 1][1] * 0.5, 0.0};
        t.nodes[i].radius = 5.0;
        t.nodes[i].parent = 0;
        t.children.push_back(static_cast<std::uint32_t>(i));
    }
    return t;
}

bool visibleBySelectorRule(const Frustum& f, const LodNode& n) {
    return f.intersects(Sphere{n.center, n.radius}) && (!n.hasBox || f.intersects(n.box));
}

} // namespace

TEST(LodMetric, ProjectedDiameterMatchesHandComputation) {
    // r = 10 m at d = 100 m, fovy 60°, H = 720: tan 30° = 0.5773503, so px = 10 / 57.73503 * 720 = 124.7077.
    EXPECT_NEAR(projectedDiameterPixels(10.0, 100.0, glm::radians(60.0), 720.0), 124.7077, 1e-3);
    // The same through a GL projection: the points c ± r·up at depth d land at NDC y = ±(r/d)/tan, i.e. a
    // span of (2r/(d tan)) * H/2 pixels.
    const glm::dmat4 proj = glm::perspective(glm::radians(60.0), 16.0 / 9.0, 0.5, 1000.0);
    const glm::dvec4 top = proj * glm::dvec4(0, 10, -100, 1), bottom = proj * glm::dvec4(0, -10, -100, 1);
    const double pixels = (top.y / top.w - bottom.y / bottom.w) * 0.5 * 720.0;
    EXPECT_NEAR(projectedDiameterPixels(10.0, 100.0, glm::radians(60.0), 720.0), pixels, 1e-9);
    // SSE of e = 2 m there: 2 * 720 / (2 * 100 * 0.5773503) = 12.4708.
    EXPECT_NEAR(screenSpaceError(2.0, 100.0, glm::radians(60.0), 720.0), 12.4708, 1e-3);

    // The selector uses the same number: a sphere of radius 10 at depth 100 straight ahead.
    LodTree t = smallTree();
    t.nodes[0].center = {0, 100, 0};
    LodSelector sel(t);
    EXPECT_NEAR(sel.nodeMetric(lookFrom({0, 0, 0}, {0, 1, 0}), 0), 124.7077, 1e-3);
    // d is clamped to the near plane: a sphere around the eye is huge, not negative or infinite.
    t.nodes[0].center = {0, 0, 0};
    EXPECT_NEAR(sel.nodeMetric(lookFrom({0, 0, 0}, {0, 1, 0}), 0), 10.0 / (0.5 * std::tan(glm::radians(30.0))) * 720, 1e-6);
}

TEST(LodMetric, DepthChangesWithRotationDistanceDoesNot) {
    LodTree t = smallTree();
    t.nodes[0].center = {30, 100, 0};
    LodOptions depth, dist;
    dist.distance = DistanceMode::SphereDistance;
    LodSelector a(t, depth), b(t, dist);
    const ViewState ahead = lookFrom({0, 0, 0}, {0, 1, 0});
    const ViewState turned = lookFrom({0, 0, 0}, {0.3, 1, 0});
    // Depth: 100 looking ahead, (30*0.3 + 100)/|(0.3,1)| = 104.41 after turning; distance: |c| - r = 94.40 both.
    EXPECT_NEAR(viewDistance(ahead, t.nodes[0].center, 10.0, DistanceMode::ViewDepth), 100.0, 1e-9);
    EXPECT_NEAR(viewDistance(turned, t.nodes[0].center, 10.0, DistanceMode::ViewDepth), 109.0 / std::sqrt(1.09), 1e-9);
    EXPECT_NEAR(viewDistance(ahead, t.nodes[0].center, 10.0, DistanceMode::SphereDistance), std::sqrt(10900.0) - 10, 1e-9);
    EXPECT_NE(a.nodeMetric(ahead, 0), a.nodeMetric(turned, 0));
    EXPECT_DOUBLE_EQ(b.nodeMetric(ahead, 0), b.nodeMetric(turned, 0));
}

TEST(LodSelector, NoHolesOverRandomCameraMovesWithRandomResidency) {
    const LodTree t = test::makeFakeCity({});
    ASSERT_TRUE(validateLodTree(t).ok());
    const double side = 3 * 256.0;
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    LodSelector sel(t);
    LodSelection out;
    std::vector<TileState> res(t.nodes.size());
    std::vector<std::uint8_t> drawn(t.nodes.size());
    std::vector<std::uint32_t> leaves;
    for (std::uint32_t i = 0; i < t.nodes.size(); ++i)
        if (t.nodes[i].childCount == 0) leaves.push_back(i);
    const double taus[] = {30, 60, 120, 400};
    int moves = 0, coveredChecks = 0, movesWithDraws = 0;
    for (; moves < 10000; ++moves) {
        const glm::dvec3 eye(-100 + u(rng) * (side + 200), -100 + u(rng) * (side + 200), 2 + u(rng) * 400);
        const double az = u(rng) * 6.283185, el = -1.2 + u(rng) * 1.5;
        ViewState v = lookFrom(eye, {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)}, 30 + u(rng) * 60);
        for (auto& s : res) {
            const double p = u(rng);
            s = p < 0.6 ? TileState::Resident : p < 0.85 ? TileState::Unloaded : p < 0.95 ? TileState::Loading : TileState::Failed;
        }
        const bool rootResident = moves % 2 == 0;
        res[t.root] = rootResident ? TileState::Resident : TileState::Unloaded;
        LodOptions o;
        o.pixelThreshold = taus[moves % 4];
        o.maxLoadsInFlight = 6;
        sel.setOptions(o);
        const std::uint32_t inFlight = static_cast<std::uint32_t>(moves % 8);
        sel.select(v, res, inFlight, out);

        const Frustum f = makeFrustum(v);
        std::fill(drawn.begin(), drawn.end(), 0);
        for (std::uint32_t d : out.draw) {
            ASSERT_EQ(res[d], TileState::Resident) << "drew a non-resident node " << d;
            ASSERT_TRUE(visibleBySelectorRule(f, t.nodes[d])) << "drew an invisible node";
            ASSERT_EQ(drawn[d], 0) << "drew node " << d << " twice";
            drawn[d] = 1;
        }
        if (!out.draw.empty()) ++movesWithDraws;
        // Invariant: on the root path of every visible leaf exactly one node is drawn when the root is
        // resident (the root is the fallback of last resort), and at most one otherwise. Two drawn nodes on
        // one path would overlap (z-fighting, double triangles); none would be a hole.
        for (std::uint32_t leaf : leaves) {
            if (!visibleBySelectorRule(f, t.nodes[leaf])) continue;
            int count = 0;
            for (std::int32_t i = static_cast<std::int32_t>(leaf); i >= 0; i = t.nodes[static_cast<std::size_t>(i)].parent)
                count += drawn[static_cast<std::size_t>(i)];
            if (rootResident) {
                ASSERT_EQ(count, 1) << "move " << moves << ": leaf " << leaf << " covered " << count << " times";
            } else {
                ASSERT_LE(count, 1) << "move " << moves << ": leaf " << leaf << " covered twice";
            }
            ++coveredChecks;
        }
        // Loads: only Unloaded nodes, within the in-flight bound, best first (rule 6).
        ASSERT_LE(out.loads.size(), inFlight < 6 ? 6u - inFlight : 0u);
        for (std::size_t k = 0; k < out.loads.size(); ++k) {
            ASSERT_EQ(res[out.loads[k].node], TileState::Unloaded);
            if (k > 0 && out.loads[k - 1].reason != LoadReason::Ancestor && out.loads[k].reason != LoadReason::Ancestor) {
                ASSERT_GE(out.loads[k - 1].pixels, out.loads[k].pixels);
            }
            if (k > 0 && out.loads[k - 1].reason == LoadReason::Ancestor) {
                ASSERT_EQ(out.loads[k].reason, LoadReason::Ancestor) << "a needed load after a preload";
            }
        }
    }
    // The moves exercised the invariant (views of the city, not only of the sky).
    EXPECT_GT(coveredChecks, 100000);
    EXPECT_GT(movesWithDraws, 3000);
}

TEST(LodSelector, LargerTauNeverDrawsMoreTriangles) {
    // A refined set at a larger τ is a subset of the one at a smaller τ (px > τ2 implies px > τ1), so its
    // cut lies above, and a parent never has more triangles than any cut below it (the fake tree's
    // parents have a quarter of their children's sum). Residency is the same for both; fallbacks only move
    // a cut up, so the claim holds with random residency too.
    // With culling on, the triangle claim is false by design and the test shows it: a coarse node is drawn
    // whole while a finer cut drops its children outside the view. What holds then is the cut order: every
    // node drawn at the smaller τ has an ancestor-or-self drawn at the larger τ.
    const LodTree t = test::makeFakeCity({});
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<TileState> res(t.nodes.size());
    int strictlyFewer = 0, cullingExceptions = 0;
    for (int move = 0; move < 500; ++move) {
        const ViewState v = lookFrom({u(rng) * 768, -50 - u(rng) * 300, 20 + u(rng) * 200}, {u(rng) - 0.5, 1, -0.3 - u(rng) * 0.5});
        const bool random = move % 2 == 1;
        for (auto& s : res) s = !random || u(rng) < 0.7 ? TileState::Resident : TileState::Unloaded;
        res[t.root] = TileState::Resident;
        for (bool cull : {false, true}) {
            std::uint64_t previous = UINT64_MAX;
            std::vector<std::uint32_t> finer;
            for (double tau : {15.0, 30.0, 60.0, 120.0, 240.0, 480.0, 960.0}) {
                LodOptions o;
                o.pixelThreshold = tau;
                o.cull = cull;
                LodSelector sel(t, o);  // fresh: no hysteresis memory from another τ
                LodSelection out;
                sel.select(v, res, 0, out);
                if (!cull) {
                    ASSERT_LE(out.triangles, previous) << "τ " << tau << " drew more triangles than a smaller τ";
                    if (out.triangles < previous && previous != UINT64_MAX) ++strictlyFewer;
                } else {
                    if (out.triangles > previous) ++cullingExceptions;
                    std::vector<std::uint8_t> drawn(t.nodes.size(), 0);
                    for (std::uint32_t c : out.draw) drawn[c] = 1;
                    for (std::uint32_t x : finer) {
                        bool covered = false;
                        for (std::int32_t i = static_cast<std::int32_t>(x); i >= 0 && !covered; i = t.nodes[static_cast<std::size_t>(i)].parent)
                            covered = drawn[static_cast<std::size_t>(i)] != 0;
                        ASSERT_TRUE(covered) << "τ " << tau << ": node " << x << " drawn at a smaller τ has no coarser cover";
                    }
                }
                previous = out.triangles;
                finer = out.draw;
            }
        }
    }
    EXPECT_GT(strictlyFewer, 500);  // τ really changes the cut in these views
    std::cout << "[ lod ] with culling, a larger τ drew more triangles in " << cullingExceptions << " of 3000 τ steps\n";
}

TEST(LodSelector, HysteresisStopsFlickerAroundTheSwitchDistance) {
    const LodTree t = smallTree();
    // Root: r = 10, fovy 60°, H = 720: px = 120 at D = 10 * 720 / (120 * tan 30°) = 103.92 m.
    const double switchD = 10.0 * 720.0 / (120.0 * std::tan(glm::radians(30.0)));
    const auto res = allResident(t);
    const auto run = [&](double hysteresis) {
        LodOptions o;
        o.hysteresis = hysteresis;
        o.cull = false;
        LodSelector sel(t, o);
        LodSelection out;
        int changes = 0;
        std::vector<std::uint32_t> last;
        for (int frame = 0; frame < 100; ++frame) {
            const double d = switchD * (frame % 2 == 0 ? 1.02 : 0.98);  // ±2% around the switch
            sel.select(lookFrom({0, -d, 0}, {0, 1, 0}), res, 0, out);
            if (frame > 0 && out.draw != last) ++changes;
            last = out.draw;
        }
        return changes;
    };
    EXPECT_EQ(run(0.0), 99) << "without hysteresis the camera flips the root every frame (the test can fail)";
    EXPECT_EQ(run(0.1), 0) << "with 10% hysteresis a ±2% oscillation never switches";
    // And the band is real: moving 15% closer does refine, 15% farther coarsens again.
    LodSelector sel(t);
    LodSelection out;
    sel.select(lookFrom({0, -switchD * 0.85, 0}, {0, 1, 0}), res, 0, out);
    EXPECT_EQ(out.draw.size(), 4u);
    sel.select(lookFrom({0, -switchD * 1.15, 0}, {0, 1, 0}), res, 0, out);
    EXPECT_EQ(out.draw, std::vector<std::uint32_t>{0});
}

TEST(LodSelector, CullingDropsNodesBehindTheCamera) {
    // Eye in the middle of the city at street level looking north (+y): every node whose sphere lies
    // wholly south of the eye is behind the near plane and must be neither drawn nor requested.
    const LodTree t = test::makeFakeCity({});
    const glm::dvec3 eye(384, 384, 1.7);
    const ViewState v = lookFrom(eye, {0, 1, 0});
    LodSelector sel(t);
    LodSelection out;
    std::vector<TileState> res(t.nodes.size(), TileState::Resident);
    for (std::uint32_t i = 0; i < res.size(); i += 3) res[i] = TileState::Unloaded;
    res[t.root] = TileState::Resident;
    sel.select(v, res, 0, out);
    ASSERT_FALSE(out.draw.empty());
    EXPECT_GT(out.culled, 0u);
    for (std::uint32_t d : out.draw) EXPECT_GT(t.nodes[d].center.y + t.nodes[d].radius, eye.y) << d;
    for (const auto& l : out.loads) EXPECT_GT(t.nodes[l.node].center.y + t.nodes[l.node].radius, eye.y) << l.node;
    // Looking straight up into the sky sees nothing of a city of boxes below 60 m from 200 m up.
    sel.select(lookFrom({384, 384, 200}, {0, 0.01, 1}), res, 0, out);
    EXPECT_TRUE(out.draw.empty());
    EXPECT_TRUE(out.loads.empty());
}

TEST(LodSelector, SseMetricRefinesByGeometricError) {
    // Root error e at depth 100, fovy 60°, H = 720: sse = e * 720 / (2 * 100 * 0.57735) = 6.2354 e.
    // e = 4 gives 24.9 > 16 * 1.1 (refine); e = 2 gives 12.5 < 17.6 (keep). The pixel metric keeps the
    // same node either way (124.7 px < 120 * 1.1), so only the error decides.
    const auto res = allResident(smallTree());
    for (double e : {4.0, 2.0}) {
        LodTree t = smallTree(e);
        for (auto& n : t.nodes) n.center.y += 100.0;
        LodOptions o;
        o.metric = LodMetric::ScreenSpaceError;
        LodSelector sel(t, o);
        LodSelection out;
        sel.select(lookFrom({0, 0, 0}, {0, 1, 0}), res, 0, out);
        EXPECT_NEAR(sel.nodeMetric(lookFrom({0, 0, 0}, {0, 1, 0}), 0), 6.2354 * e, 1e-3);
        EXPECT_EQ(out.draw.size(), e == 4.0 ? 4u : 1u) << "e = " << e;
        LodSelector px(t);
        px.select(lookFrom({0, 0, 0}, {0, 1, 0}), res, 0, out);
        EXPECT_EQ(out.draw.size(), 1u);
    }
}

TEST(LodSelector, ParentStaysUntilAllVisibleChildrenAreResidentAndLoadsAreOrdered) {
    LodTree t = smallTree();
    for (auto& n : t.nodes) n.center.y += 40.0;  // 40 m ahead: the root is 311 px, refined
    const ViewState v = lookFrom({0, 0, 0}, {0, 1, 0});
    std::vector<TileState> res = allResident(t);
    res[3] = TileState::Unloaded;
    res[4] = TileState::Failed;  // a failed tile keeps its parent drawn and is never requested again
    LodOptions o;
    o.maxLoadsInFlight = 4;
    LodSelector sel(t, o);
    LodSelection out;
    sel.select(v, res, 0, out);
    EXPECT_EQ(out.draw, std::vector<std::uint32_t>{0});
    EXPECT_EQ(out.fallbacks, 1u);
    ASSERT_EQ(out.loads.size(), 1u);
    EXPECT_EQ(out.loads[0].node, 3u);
    EXPECT_EQ(out.loads[0].reason, LoadReason::Wanted);

    // Children ready, root not: children drawn, the root preloaded as an ancestor (behind wanted loads).
    res.assign(5, TileState::Resident);
    res[0] = TileState::Unloaded;
    res[2] = TileState::Unloaded;
    sel.select(v, res, 0, out);
    // No fallback exists (the root is not resident), so the ready children stay drawn: better than nothing.
    EXPECT_EQ(out.draw, (std::vector<std::uint32_t>{1, 3, 4}));
    ASSERT_EQ(out.loads.size(), 2u);
    // Child 2 is wanted; the root cannot be drawn yet, so it is requested as a fallback: both are needed
    // now, ordered by size on screen (the root is larger).
    EXPECT_EQ(out.loads[0].node, 0u);
    EXPECT_EQ(out.loads[0].reason, LoadReason::Fallback);
    EXPECT_EQ(out.loads[1].node, 2u);
    // The in-flight bound: 3 of 4 slots busy leaves one request, the best one.
    sel.select(v, res, 3, out);
    ASSERT_EQ(out.loads.size(), 1u);
    EXPECT_EQ(out.loads[0].node, 0u);
    EXPECT_EQ(out.loadCandidates, 2u);

    res.assign(5, TileState::Resident);
    res[0] = TileState::Unloaded;
    sel.select(v, res, 0, out);
    EXPECT_EQ(out.draw.size(), 4u);
    ASSERT_EQ(out.loads.size(), 1u);
    EXPECT_EQ(out.loads[0].reason, LoadReason::Ancestor);
    o.preloadAncestors = false;
    sel.setOptions(o);
    sel.select(v, res, 0, out);
    EXPECT_TRUE(out.loads.empty());
}

TEST(LodSelector, InvalidViewGivesAnEmptySelection) {
    const LodTree t = smallTree();
    LodSelector sel(t);
    LodSelection out;
    ViewState v = lookFrom({0, 0, 0}, {0, 0, 1});  // forward parallel to up
    sel.select(v, allResident(t), 0, out);
    EXPECT_TRUE(out.draw.empty());
    v = lookFrom({0, 0, 0}, {0, 1, 0});
    v.viewportHeight = 0;
    sel.select(v, allResident(t), 0, out);
    EXPECT_TRUE(out.draw.empty());
}

// maxPixelsPerMetre by hand: radius 10, tau 120, h 0.1 in a 720-pixel view of 60°: focal f = 360 / tan 30°
// = 623.54 px; the switch diameter is 132 px, so the centre shows 132 / 20 = 6.6 px/m and the sphere's near
// side (d - r = d (1 - 132 / (2 f))) 6.6 / 0.89415 = 7.3814 px/m. SSE (error 2, T 16): 17.6 / 2 = 8.8 px/m
// at the centre, D = 176 px, 8.8 / (1 - 176 / 1247.08) = 10.246 px/m.
TEST(LodMetric, MaxPixelsPerMetreMatchesHandComputation) {
    LodTree t = smallTree(2.0);
    const double f = 360.0 / std::tan(glm::radians(30.0));
    LodOptions o;
    EXPECT_NEAR(maxPixelsPerMetre(t.nodes[0], o, f), 7.3814, 1e-3);
    o.metric = LodMetric::ScreenSpaceError;
    EXPECT_NEAR(maxPixelsPerMetre(t.nodes[0], o, f), 10.246, 1e-3);
    EXPECT_TRUE(std::isinf(maxPixelsPerMetre(t.nodes[1], o, f))) << "a leaf can come arbitrarily near";
    t.nodes[0].refine = Refine::Add;
    EXPECT_TRUE(std::isinf(maxPixelsPerMetre(t.nodes[0], o, f))) << "an additive node stays drawn when near";
    t.nodes[0].refine = Refine::Replace;
    o.metric = LodMetric::ScreenPixels;
    o.pixelThreshold = 1200.0;  // D = 1320 px > 2 f * 0.75: the sphere may fill the view
    EXPECT_TRUE(std::isinf(maxPixelsPerMetre(t.nodes[0], o, f)));
    EXPECT_TRUE(std::isinf(maxPixelsPerMetre(t.nodes[0], o, 0.0)));
}

// The bound holds for what the selector really draws: over random views of the fake city with everything
// resident (no fallbacks), every drawn inner node's nearest surface point lies at a depth of at least
// d - r, so it is seen at no more than f / (d - r) pixels per metre, and that never exceeds the bound.
TEST(LodSelector, DrawnInnerNodesStayWithinMaxPixelsPerMetre) {
    const LodTree t = test::makeFakeCity({});
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    LodSelector sel(t);
    LodSelection out;
    const std::vector<TileState> res = allResident(t);
    int checked = 0;
    for (int move = 0; move < 2000; ++move) {
        const glm::dvec3 eye(u(rng) * 768, u(rng) * 768, 2 + u(rng) * 300);
        const double az = u(rng) * 6.283185, el = -1.2 + u(rng) * 1.4;
        const ViewState v = lookFrom(eye, {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)}, 30 + u(rng) * 60);
        LodOptions o;
        o.pixelThreshold = move % 2 ? 120.0 : 60.0 + 200.0 * u(rng);
        o.metric = move % 3 == 0 ? LodMetric::ScreenSpaceError : LodMetric::ScreenPixels;
        sel.setOptions(o);
        sel.select(v, res, 0, out);
        const double f = 0.5 * v.viewportHeight / std::tan(0.5 * v.fovyRadians);
        for (std::uint32_t n : out.draw) {
            const LodNode& node = t.nodes[n];
            if (node.childCount == 0) continue;
            const double bound = maxPixelsPerMetre(node, o, f);
            if (std::isinf(bound)) continue;
            const double nearDepth = viewDistance(v, node.center, node.radius, o.distance) - node.radius;
            ASSERT_GT(nearDepth, 0.0) << "a bounded node reaches behind the eye";
            EXPECT_LE(f / nearDepth, bound * (1.0 + 1e-9)) << "node " << n << " move " << move;
            ++checked;
        }
    }
    EXPECT_GT(checked, 1000);
}
