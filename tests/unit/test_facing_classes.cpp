// Facing classes (FacingClasses.h) and their use in the occludee tree's draw runs (OccludeeTree.h):
// hand-made normals and boxes whose expected class or verdict follows from the definitions, a random
// search for a front-facing triangle the proof would leave out, and a box whose back faces are counted by
// hand.
#include "citylod/engine/FacingClasses.h"
#include "citylod/engine/OccludeeTree.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

using namespace citylod;

namespace {
constexpr double kPi = 3.14159265358979323846;

FacingBounds boundsOf(const std::vector<std::array<glm::dvec3, 3>>& triangles) {
    FacingBoundsBuilder b;
    for (const auto& t : triangles) b.addAxis(t[0], t[1], t[2]);
    for (const auto& t : triangles) b.addSpread(t[0], t[1], t[2]);
    return b.bounds();
}

bool backFacing(const std::array<glm::dvec3, 3>& t, const glm::dvec3& eye) {
    return glm::dot(glm::cross(t[1] - t[0], t[2] - t[0]), eye - t[0]) < 0.0;
}

// A 1 m square wall in the plane through `at` with unit normal n (two triangles, counter-clockwise seen
// from the side n points to).
std::vector<std::array<glm::dvec3, 3>> wall(const glm::dvec3& at, const glm::dvec3& n) {
    const glm::dvec3 side = glm::cross(glm::dvec3(0, 0, 1), n);
    const glm::dvec3 u = glm::length(side) > 0.1 ? glm::normalize(side) : glm::normalize(glm::cross(glm::dvec3(1, 0, 0), n));
    const glm::dvec3 v = glm::cross(n, u);
    return {{at, at + u, at + u + v}, {at, at + u + v, at + v}};
}
} // namespace

TEST(FacingClasses, ClassOfANormalFollowsItsBandAndSector) {
    // Bands by n.z / |n|: >= 0.98 up, (0.2, 0.98) sloping up, [-0.2, 0.2] upright, (-0.98, -0.2) sloping
    // down, <= -0.98 down. Upright sectors of 22.5 degrees from +x counter-clockwise start at class 9, the
    // sloping ones (45 degrees) at 1 and 25. Length does not matter.
    EXPECT_EQ(facingClassOf({0, 0, 3}), 0u);
    EXPECT_EQ(facingClassOf({0, 0, -0.5}), 33u);
    EXPECT_EQ(facingClassOf({0.1, 0, 1}), 0u) << "5.7 degrees off vertical is still flat";
    EXPECT_EQ(facingClassOf({2, 0, 0}), 9u);
    EXPECT_EQ(facingClassOf({1, 1, 0}), 11u);
    EXPECT_EQ(facingClassOf({0, 1, 0}), 13u);
    EXPECT_EQ(facingClassOf({-1, 0, 0}), 17u);
    EXPECT_EQ(facingClassOf({0, -1, 0}), 21u);
    EXPECT_EQ(facingClassOf({1, -1, 0}), 23u);
    EXPECT_EQ(facingClassOf({std::cos(10 * kPi / 180), std::sin(10 * kPi / 180), 0}), 9u) << "10 degrees: sector 0";
    EXPECT_EQ(facingClassOf({std::cos(15 * kPi / 180), std::sin(15 * kPi / 180), 0}), 10u) << "15 degrees: sector 1";
    EXPECT_EQ(facingClassOf({std::cos(-10 * kPi / 180), std::sin(-10 * kPi / 180), 0}), 9u) << "-10 degrees: sector 0";
    EXPECT_EQ(facingClassOf({1, 0, 1}), 1u);
    EXPECT_EQ(facingClassOf({0, 1, 1}), 3u);
    EXPECT_EQ(facingClassOf({0, -1, -1}), 31u);
    EXPECT_EQ(facingClassOf({-1, 0, -1}), 29u);
    EXPECT_EQ(facingClassOf({0, 0, 0}), 0u) << "a degenerate triangle";
}

TEST(FacingClasses, AFloorFacesAwayFromEveryEyeAboveItsPlane) {
    // Floor triangles at z = 0 facing down (clockwise seen from above): a cone of spread 0 about -z.
    // Any eye above the plane (beyond the centimetre of padding) is behind every one of them, however
    // far to the side; an eye below or in the padding is not.
    const std::vector<std::array<glm::dvec3, 3>> floor{{glm::dvec3(0, 0, 0), glm::dvec3(0, 10, 0), glm::dvec3(10, 0, 0)},
                                                       {glm::dvec3(10, 0, 0), glm::dvec3(0, 10, 0), glm::dvec3(10, 10, 0)}};
    const FacingBounds f = boundsOf(floor);
    EXPECT_NEAR(f.axis.z, -1.0, 1e-12);
    EXPECT_LT(f.sinSpread, 0.01);
    EXPECT_TRUE(facesAwayFrom(f, {5, 5, 1}));
    EXPECT_TRUE(facesAwayFrom(f, {5000, -3000, 1}));
    EXPECT_FALSE(facesAwayFrom(f, {5, 5, 0.005})) << "inside the padding";
    EXPECT_FALSE(facesAwayFrom(f, {5, 5, -1}));
    EXPECT_FALSE(facesAwayFrom(FacingBounds{}, {5, 5, 1})) << "an empty class proves nothing";
}

TEST(FacingClasses, AWallConeFacesAwayOnlyWithinNinetyDegreesLessItsSpread) {
    // Two small walls facing +y turned 10 degrees either way: spread 10 degrees, so from far away (the
    // 1 m box does not matter at 1 km) the class faces away exactly when the direction from the eye to
    // the walls is within 80 degrees of +y: at 75 degrees yes, at 85 no.
    const double a = 10 * kPi / 180;
    auto walls = wall({0, 0, 0}, {std::sin(a), std::cos(a), 0});
    const auto other = wall({0, 0, 0}, {-std::sin(a), std::cos(a), 0});
    walls.insert(walls.end(), other.begin(), other.end());
    const FacingBounds f = boundsOf(walls);
    EXPECT_NEAR(f.axis.y, 1.0, 1e-9);
    EXPECT_NEAR(f.sinSpread, std::sin(a), 1e-4);
    const auto eyeAt = [](double degreesFromY) {  // the eye 1 km from the walls, in the xy plane
        const double t = degreesFromY * kPi / 180;
        return -1000.0 * glm::dvec3(std::sin(t), std::cos(t), 0);
    };
    EXPECT_TRUE(facesAwayFrom(f, eyeAt(0)));
    EXPECT_TRUE(facesAwayFrom(f, eyeAt(75)));
    EXPECT_FALSE(facesAwayFrom(f, eyeAt(85)));
    EXPECT_FALSE(facesAwayFrom(f, -eyeAt(0))) << "in front of the walls";
    // Faces more than 90 degrees apart can never be proven away together.
    auto opposite = wall({0, 0, 0}, {0, 1, 0});
    const auto back = wall({0, 0, 0}, {0, -1, 0});
    opposite.insert(opposite.end(), back.begin(), back.end());
    EXPECT_GE(boundsOf(opposite).sinSpread, 1.0);
    EXPECT_FALSE(facesAwayFrom(boundsOf(opposite), eyeAt(0)));
}

TEST(FacingClasses, NeverProvesAFrontFacingTriangleAway) {
    // Random groups of triangles of one class (random positions within 50 m, random normals) and random
    // eyes, some close, some far: whenever the class is said to face away, each of its triangles must be
    // back-facing from that eye. The search also has to find such verdicts, or it would prove nothing.
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> pos(-50.0, 50.0), unit(-1.0, 1.0), far(-2000.0, 2000.0);
    int proofs = 0;
    for (int trial = 0; trial < 4000; ++trial) {
        const glm::dvec3 base(pos(rng), pos(rng), pos(rng));
        const glm::dvec3 n0 = glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)));
        const std::uint32_t cls = facingClassOf(n0);
        std::vector<std::array<glm::dvec3, 3>> group;
        for (int k = 0; k < 6; ++k) {
            glm::dvec3 n = glm::normalize(n0 + 0.3 * glm::dvec3(unit(rng), unit(rng), unit(rng)));
            if (facingClassOf(n) != cls) n = n0;
            const glm::dvec3 at = base + glm::dvec3(pos(rng), pos(rng), pos(rng)) * 0.2;
            const auto w = wall(at, n);
            group.push_back(w[0]);
        }
        const FacingBounds f = boundsOf(group);
        for (int e = 0; e < 20; ++e) {
            const glm::dvec3 eye = e % 2 ? glm::dvec3(far(rng), far(rng), far(rng)) : base + glm::dvec3(pos(rng), pos(rng), pos(rng));
            if (!facesAwayFrom(f, eye)) continue;
            ++proofs;
            for (const auto& t : group) ASSERT_TRUE(backFacing(t, eye)) << "trial " << trial << " eye " << e;
        }
    }
    EXPECT_GT(proofs, 1000);
}

TEST(FacingClasses, SortedBoxLeavesOutExactlyItsFacesTurnedAway) {
    // A 10 m box (12 triangles, outward winding) seen from (5, -20, 30): above it and south of it, with x
    // between its sides. Back-facing by hand: the floor (eye above z = 0), the north wall (eye south of
    // y = 10), and both side walls (x = 5 is behind x = 10 facing +x and behind x = 0 facing -x): 8
    // triangles. The roof and the south wall remain, and each class is a single plane, so the proof finds
    // all eight.
    std::vector<glm::vec3> positions;
    std::vector<std::uint32_t> indices;
    const auto quad = [&](glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {  // counter-clockwise from outside
        const auto base = std::uint32_t(positions.size());
        positions.insert(positions.end(), {a, b, c, d});
        indices.insert(indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    };
    quad({0, 0, 10}, {10, 0, 10}, {10, 10, 10}, {0, 10, 10});  // roof
    quad({0, 0, 0}, {0, 10, 0}, {10, 10, 0}, {10, 0, 0});      // floor
    quad({0, 0, 0}, {10, 0, 0}, {10, 0, 10}, {0, 0, 10});      // south (-y)
    quad({10, 10, 0}, {0, 10, 0}, {0, 10, 10}, {10, 10, 10});  // north (+y)
    quad({10, 0, 0}, {10, 10, 0}, {10, 10, 10}, {10, 0, 10});  // east (+x)
    quad({0, 10, 0}, {0, 0, 0}, {0, 0, 10}, {0, 10, 10});      // west (-x)
    Box3 bounds;
    for (const glm::vec3& v : positions) bounds.extend(glm::dvec3(v));
    const OccludeeMesh mesh{glm::dvec3(0.0), positions, &indices};
    const OccludeeTree tree = occludeeTreeSortingIndices(std::span<const OccludeeMesh>(&mesh, 1), bounds, 32, 8.0, 0);
    ASSERT_EQ(tree.classes, kFacingClasses);
    // Class blocks follow class order: roof (0), then walls by sector, then the floor (33) last.
    const auto rootRuns = tree.primitiveRuns(0, 0);
    ASSERT_EQ(rootRuns.size(), 6u);
    for (std::size_t k = 0; k + 1 < rootRuns.size(); ++k) EXPECT_EQ(rootRuns[k].first + rootRuns[k].count, rootRuns[k + 1].first);
    EXPECT_EQ(tree.classRun(0, 0, 0).count, 6u);
    EXPECT_EQ(tree.classRun(0, 0, kFacingClasses - 1).first, 30u);
    std::vector<IndexRun> all;
    appendLeafRuns(tree, tree.leafOrder, 0, all);
    ASSERT_EQ(all.size(), 1u);
    EXPECT_EQ(all[0].count, 36u);

    const glm::dvec3 eye(5, -20, 30);
    std::vector<IndexRun> kept;
    EXPECT_EQ(cutBackFacingClasses(tree, 0, eye, all, kept), 24u);
    std::size_t keptTriangles = 0;
    for (const IndexRun& r : kept)
        for (std::uint32_t i = r.first; i < r.first + r.count; i += 3) {
            const std::array<glm::dvec3, 3> t{glm::dvec3(positions[indices[i]]), glm::dvec3(positions[indices[i + 1]]),
                                              glm::dvec3(positions[indices[i + 2]])};
            EXPECT_FALSE(backFacing(t, eye)) << "index " << i;
            ++keptTriangles;
        }
    EXPECT_EQ(keptTriangles, 4u) << "roof and south wall";
    // Part of the buffer only (the first 18 indices: roof and two wall blocks): the cut is the part's.
    std::vector<IndexRun> part{{0, 18}}, partKept;
    const std::size_t removed = cutBackFacingClasses(tree, 0, eye, part, partKept);
    std::size_t partCount = 0;
    for (const IndexRun& r : partKept) {
        EXPECT_LE(r.first + r.count, 18u);
        partCount += r.count;
    }
    EXPECT_EQ(partCount + removed, 18u);
    // From inside the box every face is turned away (outward normals): nothing is drawn.
    EXPECT_EQ(cutBackFacingClasses(tree, 0, {5, 5, 5}, all, kept), 36u);
    EXPECT_TRUE(kept.empty());
    // An eye in the padding of the south wall's plane proves nothing about that wall: it stays.
    EXPECT_EQ(cutBackFacingClasses(tree, 0, {5, 0.005, 30}, all, kept), 24u) << "floor, north, east, west";
}
