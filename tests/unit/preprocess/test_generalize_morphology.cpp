// Morphology by the cube E(t) (seed 000 §4.1), fast voxel backend against the exact CGAL Nef reference,
// on hand-made solids whose results are known in closed form.

#include "GeneralizeShapes.h"

#include "citylod/preprocess/Generalize.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace citylod;
using citylod::test::boxMesh;
using citylod::test::componentCount;
using citylod::test::notchedBlock;

namespace {

NodeMesh run(const NodeMesh& m, MorphologyOp op, double t, MorphologyBackend backend) {
    MorphologyOptions o;
    o.t = t;
    o.backend = backend;
    auto r = morphology(m, op, o);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    return r.ok() ? *r : NodeMesh{};
}

void expectClosed(const NodeMesh& m) {
    const MeshCheck c = checkMesh(m);
    EXPECT_TRUE(c.closedAndOriented()) << "boundary " << c.boundaryEdges << " non-manifold " << c.nonManifoldEdges
                                       << " inconsistent " << c.inconsistentEdges << " degenerate " << c.degenerateTriangles;
    EXPECT_EQ(m.normals.size(), m.positions.size());
    EXPECT_EQ(m.patches.size(), m.positions.size());
    EXPECT_EQ(m.semantics.size(), m.positions.size());
    EXPECT_EQ(m.features.size(), m.positions.size());
    for (const auto& p : m.patchTable) EXPECT_EQ(p.texture, -1);
}

} // namespace

TEST(Morphology, InputShapesAreClosed) {
    // The test solids themselves must be closed, or the checks below would prove nothing.
    expectClosed(notchedBlock(0.5));
    EXPECT_NEAR(signedVolume(notchedBlock(0.5)), 192.0 - 0.5 * 3 * 4, 1e-9);
}

TEST(Morphology, CheckMeshFindsHolesAndFlips) {
    NodeMesh open = boxMesh({0, 0, 0}, {1, 1, 1});
    open.indices.resize(open.indices.size() - 3);  // drop one wall triangle: 3 edges lose their partner
    EXPECT_EQ(checkMesh(open).boundaryEdges, 3u);
    NodeMesh flipped = boxMesh({0, 0, 0}, {1, 1, 1});
    std::swap(flipped.indices[1], flipped.indices[2]);  // one roof triangle reversed: its 3 edges disagree
    EXPECT_EQ(checkMesh(flipped).inconsistentEdges, 3u);
}

TEST(Morphology, FastClosingFillsGrooveNarrowerThanT) {
    // A 0.5 m notch and t = 1 m: no cube of edge 1 m fits into the notch, so the closing (the complement of
    // all cubes in the complement) fills it completely, giving the full 8 x 6 x 4 block: 192 m³, which a
    // face-merging extractor writes as 6 rectangles = 12 triangles.
    const NodeMesh closed = run(notchedBlock(0.5), MorphologyOp::Close, 1.0, MorphologyBackend::Fast);
    expectClosed(closed);
    EXPECT_NEAR(signedVolume(closed), 192.0, 1e-6);
    EXPECT_EQ(closed.triangleCount(), 12u);
    EXPECT_EQ(componentCount(closed), 1u);
}

TEST(Morphology, FastClosingKeepsGrooveWiderThanT) {
    // A 1.5 m notch with square corners: a 1 m cube fits anywhere in it, so the closing changes nothing:
    // 192 - 1.5 * 3 * 4 = 174 m³.
    const NodeMesh closed = run(notchedBlock(1.5), MorphologyOp::Close, 1.0, MorphologyBackend::Fast);
    expectClosed(closed);
    EXPECT_NEAR(signedVolume(closed), 174.0, 1e-6);
}

TEST(Morphology, FastClosingMergesBoxesCloserThanT) {
    // Two 4 x 4 x 3 boxes 0.5 m apart, t = 1: the gap is filled, one solid 8.5 x 4 x 3 = 102 m³.
    NodeMesh two = boxMesh({0, 0, 0}, {4, 4, 3});
    two.append(boxMesh({4.5, 0, 0}, {8.5, 4, 3}, 1));
    const NodeMesh closed = run(two, MorphologyOp::Close, 1.0, MorphologyBackend::Fast);
    expectClosed(closed);
    EXPECT_EQ(componentCount(closed), 1u);
    EXPECT_NEAR(signedVolume(closed), 102.0, 1e-6);
    // Both buildings' feature ids survive on the merged mesh (nearest-triangle transfer).
    bool saw0 = false, saw1 = false;
    for (auto f : closed.features) (f == 0 ? saw0 : saw1) = true;
    EXPECT_TRUE(saw0 && saw1);
}

TEST(Morphology, FastClosingKeepsBoxesFartherThanT) {
    // 1.5 m apart: a 1 m cube fits between them, so they stay two solids of 48 m³ each.
    NodeMesh two = boxMesh({0, 0, 0}, {4, 4, 3});
    two.append(boxMesh({5.5, 0, 0}, {9.5, 4, 3}, 1));
    const NodeMesh closed = run(two, MorphologyOp::Close, 1.0, MorphologyBackend::Fast);
    expectClosed(closed);
    EXPECT_EQ(componentCount(closed), 2u);
    EXPECT_NEAR(signedVolume(closed), 96.0, 1e-6);
}

TEST(Morphology, FastDilationErosionOpeningOfABox) {
    // A box ⊕ E(t) is the box grown by t/2 on every side; ⊖ shrinks it by t/2; a 0.5 m plate opened by
    // t = 1 disappears (no cube fits inside it).
    const NodeMesh box = boxMesh({0, 0, 0}, {4, 3, 2});
    const NodeMesh d = run(box, MorphologyOp::Dilate, 1.0, MorphologyBackend::Fast);
    expectClosed(d);
    EXPECT_NEAR(signedVolume(d), 5.0 * 4.0 * 3.0, 1e-6);
    EXPECT_EQ(d.triangleCount(), 12u);
    const NodeMesh e = run(box, MorphologyOp::Erode, 1.0, MorphologyBackend::Fast);
    expectClosed(e);
    EXPECT_NEAR(signedVolume(e), 3.0 * 2.0 * 1.0, 1e-6);
    const NodeMesh plate = run(boxMesh({0, 0, 0}, {4, 4, 0.5}), MorphologyOp::Open, 1.0, MorphologyBackend::Fast);
    EXPECT_TRUE(plate.empty());
}

TEST(Morphology, FastGridFollowsTheBuildingsMainAxes) {
    // The notched block turned by 30°: the wall normals' azimuth peak gives 30°, the grid is rotated with
    // it, so the narrow notch still closes into an exact 192 m³ box of 12 triangles.
    NodeMesh m = notchedBlock(0.5);
    const double a = std::numbers::pi / 6.0;
    for (auto& p : m.positions) p = {std::cos(a) * p.x - std::sin(a) * p.y, std::sin(a) * p.x + std::cos(a) * p.y, p.z};
    EXPECT_NEAR(mainAxisAngle(m), a, 1e-9);
    const NodeMesh closed = run(m, MorphologyOp::Close, 1.0, MorphologyBackend::Fast);
    expectClosed(closed);
    EXPECT_NEAR(signedVolume(closed), 192.0, 1e-6);
    EXPECT_EQ(closed.triangleCount(), 12u);
}

TEST(Morphology, ExactReferenceAgreesWithFast) {
    // The CGAL Nef reference gives the same closed-form volumes, and the two backends' solids overlap with
    // IoU >= 0.95 on a t/16 grid (the agreement bound).
    for (double w : {0.5, 1.5}) {
        const NodeMesh in = notchedBlock(w);
        const NodeMesh exact = run(in, MorphologyOp::Close, 1.0, MorphologyBackend::Exact);
        const NodeMesh fast = run(in, MorphologyOp::Close, 1.0, MorphologyBackend::Fast);
        expectClosed(exact);
        EXPECT_NEAR(signedVolume(exact), w < 1.0 ? 192.0 : 174.0, 1e-6) << "w " << w;
        auto iou = volumeIoU(exact, fast, 1.0 / 16.0);
        ASSERT_TRUE(iou.ok());
        EXPECT_GE(*iou, 0.95) << "w " << w;
    }
}

TEST(Morphology, ExactGapMergesOrNot) {
    for (double gap : {0.5, 1.5}) {
        NodeMesh two = boxMesh({0, 0, 0}, {4, 4, 3});
        two.append(boxMesh({4 + gap, 0, 0}, {8 + gap, 4, 3}, 1));
        const NodeMesh closed = run(two, MorphologyOp::Close, 1.0, MorphologyBackend::Exact);
        expectClosed(closed);
        EXPECT_EQ(componentCount(closed), gap < 1.0 ? 1u : 2u) << "gap " << gap;
    }
}

TEST(Morphology, ExactRejectsOpenMeshes) {
    NodeMesh open = boxMesh({0, 0, 0}, {1, 1, 1});
    open.indices.resize(open.indices.size() - 3);
    MorphologyOptions o;
    o.backend = MorphologyBackend::Exact;
    auto r = morphology(open, MorphologyOp::Close, o);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::InvalidInput);
    EXPECT_NE(r.error().message.find("boundary"), std::string::npos);
}

TEST(Morphology, BadParametersAreErrors) {
    MorphologyOptions o;
    o.t = 0.0;
    EXPECT_FALSE(morphology(boxMesh({0, 0, 0}, {1, 1, 1}), MorphologyOp::Close, o).ok());
    EXPECT_FALSE(parseMorphologyOp("smooth").ok());
    EXPECT_EQ(*parseMorphologyOp("open"), MorphologyOp::Open);
}

TEST(ConvexHull, ContainsEveryInputVertexAndIsClosed) {
    // The hull of the notched block is the full 8 x 6 x 4 box (the notch is a concavity): 192 m³, and every
    // input vertex lies inside or on it (no hull plane has a vertex strictly in front of it).
    NodeMesh two = notchedBlock(0.5);
    two.append(boxMesh({20, 0, 0}, {24, 4, 3}, 7));
    auto hulls = convexHulls(two);
    ASSERT_TRUE(hulls.ok()) << hulls.error().message;
    expectClosed(*hulls);
    EXPECT_EQ(componentCount(*hulls), 2u);  // one hull per building (feature)
    EXPECT_NEAR(signedVolume(*hulls), 192.0 + 48.0, 1e-6);
    for (std::size_t t = 0; t < hulls->indices.size(); t += 3) {
        const glm::dvec3 a = hulls->positions[hulls->indices[t]];
        const glm::dvec3 n = glm::cross(hulls->positions[hulls->indices[t + 1]] - a, hulls->positions[hulls->indices[t + 2]] - a);
        const std::uint32_t f = hulls->features[hulls->indices[t]];
        for (std::size_t v = 0; v < two.positions.size(); ++v)
            if (two.features[v] == f) EXPECT_LE(glm::dot(n, two.positions[v] - a), 1e-9);
    }
}

TEST(ConvexHull, FlatInputIsAnError) {
    NodeMesh flat;
    flat.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    flat.indices = {0, 1, 2};
    flat.features = {3, 3, 3};
    auto r = convexHulls(flat);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("feature 3"), std::string::npos);
}

TEST(NamedOperators, PolicyParsesAndRejects) {
    HlodOptions ho;
    auto ok = parseOperatorPolicy("level2=morphology,3=hull,level4=morphology:6,level5=conflate+qem", ho);
    ASSERT_TRUE(ok.ok()) << ok.error().message;
    EXPECT_EQ(ok->size(), 4u);
    EXPECT_EQ(ok->at(2).name, "morphology:2");  // default t = 2^(level-1) m
    EXPECT_EQ(ok->at(3).name, "hull");
    EXPECT_EQ(ok->at(4).name, "morphology:6");
    EXPECT_EQ(ok->at(5).name, "conflate+qem");
    // cellblock needs the road cells: without a clustering context it is refused, not silently skipped.
    auto noCells = parseOperatorPolicy("level2=cellblock", ho);
    ASSERT_FALSE(noCells.ok());
    EXPECT_NE(noCells.error().message.find("clustering"), std::string::npos);
    for (const char* bad : {"level2=blur", "level0=hull", "levelx=hull", "level2=morphology:-1", "level2", "2=hull,2=hull"}) {
        auto r = parseOperatorPolicy(bad, ho);
        EXPECT_FALSE(r.ok()) << bad;
        if (!r) EXPECT_NE(r.error().message.find("--operator"), std::string::npos) << r.error().message;
    }
}

TEST(NamedOperators, UpwardEntryCoversEveryLevelFromItsOwnExceptNamedOnes) {
    // "level3+=hull" without a clustering reaches level 64; level 5 named alone keeps its own operator
    // whichever comes first in the text.
    HlodOptions ho;
    auto ok = parseOperatorPolicy("level5=morphology,level3+=hull", ho);
    ASSERT_TRUE(ok.ok()) << ok.error().message;
    EXPECT_EQ(ok->count(2), 0u);
    EXPECT_EQ(ok->at(3).name, "hull");
    EXPECT_EQ(ok->at(4).name, "hull");
    EXPECT_EQ(ok->at(5).name, "morphology:16");
    EXPECT_EQ(ok->at(64).name, "hull");
    EXPECT_EQ(ok->size(), 62u);
    // With a clustering the range ends at its top level.
    ClusteringResult clustering;
    clustering.tree.levels = 5;  // levels 0..4
    GeneralizeContext context;
    context.clustering = &clustering;
    auto capped = parseOperatorPolicy("3+=hull", ho, context);
    ASSERT_TRUE(capped.ok());
    EXPECT_EQ(capped->size(), 2u);
    EXPECT_EQ(capped->rbegin()->first, 4);
    for (const char* bad : {"level3+=blur", "level2+=hull,level4+=hull", "level+=hull", "level3++=hull", "level3+=aggregate"}) {
        auto r = parseOperatorPolicy(bad, ho);
        EXPECT_FALSE(r.ok()) << bad;
    }
    // aggregate names what it lacks without the clustering, and its parameter is pixels.
    auto noFacts = parseOperatorPolicy("level3=aggregate", ho);
    ASSERT_FALSE(noFacts.ok());
    EXPECT_NE(noFacts.error().message.find("clustering"), std::string::npos);
    auto badPixels = parseOperatorPolicy("level3=aggregate:0", ho, context);
    ASSERT_FALSE(badPixels.ok());
    EXPECT_NE(badPixels.error().message.find("pixels"), std::string::npos);
}

TEST(NamedOperators, MorphologyOperatorMergesNearBuildingsIntoOneClosedMesh) {
    // Two boxes 0.5 m apart under a level-2 node: the level's t = 2 m closes the gap; the operator's output
    // is one closed solid that fits the budget (0.5 x 24 children triangles = 12, the box's 12).
    const NodeMesh a = boxMesh({0, 0, 0}, {4, 4, 3}, 0), b = boxMesh({4.5, 0, 0}, {8.5, 4, 3}, 1);
    const NodeMesh* children[] = {&a, &b};
    auto op = makeNamedOperator("morphology", 2, HlodOptions{});
    ASSERT_TRUE(op.ok());
    OperatorInput in;
    in.level = 2;
    in.children = children;
    auto m = op->apply(in);
    ASSERT_TRUE(m.ok()) << m.error().message;
    expectClosed(*m);
    EXPECT_EQ(componentCount(*m), 1u);
    EXPECT_LE(m->triangleCount(), 12u);
}

TEST(Morphology, FarApartBuildingsGetTheirOwnGrids) {
    // Two boxes 5 km apart: one grid at t/8 over both would need ~10^10 cells and coarsen far beyond t;
    // grouped by feature boxes (grown by t/2, which no operation can bridge), each keeps the t/8 grid and
    // the dilation stays exact: 2 · (4+1)(4+1)(3+1) = 200 m³.
    NodeMesh two = boxMesh({0, 0, 0}, {4, 4, 3});
    two.append(boxMesh({5000, 3000, 0}, {5004, 3004, 3}, 1));
    const NodeMesh d = run(two, MorphologyOp::Dilate, 1.0, MorphologyBackend::Fast);
    expectClosed(d);
    EXPECT_EQ(componentCount(d), 2u);
    EXPECT_NEAR(signedVolume(d), 200.0, 1e-6);
}

TEST(VoxelGeneralize, OutputIsClosedAndNearTheInputVolume) {
    // A 6 x 6 x 4 m box, t = 1 m, step 0.25 m, σ = 1 cell: closing and opening keep a box (no groove, nothing
    // thinner than t), the blur rounds edges and corners only, so the 0.5 iso-surface encloses nearly the
    // box's 144 m³ (a rounded box loses a little at its edges: within 5 %). Marching tetrahedra must give a
    // closed, consistently oriented surface.
    VoxelGeneralizeOptions o;
    o.t = 1.0;
    auto r = voxelGeneralize(boxMesh({0, 0, 0}, {6, 6, 4}), o);
    ASSERT_TRUE(r.ok()) << r.error().message;
    expectClosed(*r);
    EXPECT_NEAR(signedVolume(*r), 144.0, 0.05 * 144.0);
    EXPECT_EQ(componentCount(*r), 1u);
}

TEST(VoxelGeneralize, ClosingMergesAndOpeningDropsThinParts) {
    // Two boxes 0.5 m apart merge (t = 1), and a 0.25 m thin plate standing apart is opened away.
    NodeMesh m = boxMesh({0, 0, 0}, {4, 4, 3});
    m.append(boxMesh({4.5, 0, 0}, {8.5, 4, 3}, 1));
    m.append(boxMesh({20, 0, 0}, {24, 0.25, 3}, 2));
    VoxelGeneralizeOptions o;
    o.t = 1.0;
    auto r = voxelGeneralize(m, o);
    ASSERT_TRUE(r.ok());
    expectClosed(*r);
    EXPECT_EQ(componentCount(*r), 1u);
    EXPECT_LT(r->bounds().max.x, 10.0);
}
