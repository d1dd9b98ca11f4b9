// Conflation by small-triangle removal (seed 002 §3.6) on a hand-built closed box whose top face has one
// sliver: both modes remove it, only the collapse mode keeps the box closed.

#include "citylod/preprocess/Conflate.h"
#include "citylod/preprocess/Simplify.h"

#include <gtest/gtest.h>

using namespace citylod;

namespace {
// A closed 10 m cube. The top face (z = 10) is a fan around P = (5, 0.2, 10), so its triangle A-B-P has
// area 0.5 * 10 * 0.2 = 1 m^2, the others 25, 49 and 25; the five other faces are two 50 m^2 triangles.
// Total 600 m^2 over 14 triangles: mean 42.857, Δs = 0.2 * mean = 8.571, so exactly A-B-P is small.
NodeMesh slivered_cube() {
    NodeMesh m;
    auto quad = [&](glm::dvec3 a, glm::dvec3 b, glm::dvec3 c, glm::dvec3 d) {  // CCW from outside
        const auto base = std::uint32_t(m.positions.size());
        for (auto p : {a, b, c, d}) m.positions.push_back(p);
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    };
    const double s = 10.0;
    quad({0, 0, 0}, {0, s, 0}, {s, s, 0}, {s, 0, 0});  // bottom (normal -z)
    quad({0, 0, 0}, {s, 0, 0}, {s, 0, s}, {0, 0, s});  // front y=0
    quad({s, 0, 0}, {s, s, 0}, {s, s, s}, {s, 0, s});  // right x=s
    quad({s, s, 0}, {0, s, 0}, {0, s, s}, {s, s, s});  // back y=s
    quad({0, s, 0}, {0, 0, 0}, {0, 0, s}, {0, s, s});  // left x=0
    const auto base = std::uint32_t(m.positions.size());
    for (glm::dvec3 p : {glm::dvec3{0, 0, s}, {s, 0, s}, {s, s, s}, {0, s, s}, {5, 0.2, s}}) m.positions.push_back(p);
    const std::uint32_t A = base, B = base + 1, C = base + 2, D = base + 3, P = base + 4;
    m.indices.insert(m.indices.end(), {A, B, P, B, C, P, C, D, P, D, A, P});
    const std::size_t n = m.positions.size();
    m.normals.assign(n, glm::vec3(0, 0, 1));
    m.uvs.assign(n, glm::vec2(0));
    m.features.assign(n, 0);
    m.semantics.assign(n, SemanticClass::Wall);
    m.patches.assign(n, 0);
    m.patchTable.push_back({});
    return m;
}
} // namespace

TEST(Conflate, InputBoxIsClosed) {
    EXPECT_EQ(boundaryEdgeCount(slivered_cube()), 0u);
}

TEST(Conflate, RemoveModeDeletesTheSliverAndOpensThreeEdges) {
    const ConflateResult r = conflate(slivered_cube(), {0.2, ConflateMode::Remove});
    EXPECT_NEAR(r.threshold, 0.2 * 600.0 / 14.0, 1e-9);
    EXPECT_EQ(r.smallTriangles, 1u);
    EXPECT_EQ(r.mesh.triangleCount(), 13u);
    // A-B (shared with the front wall), B-P and P-A lose their partner triangle.
    EXPECT_EQ(boundaryEdgeCount(r.mesh), 3u);
}

TEST(Conflate, CollapseModeKeepsTheBoxClosed) {
    const ConflateResult r = conflate(slivered_cube(), {0.2, ConflateMode::Collapse});
    EXPECT_EQ(r.smallTriangles, 1u);
    // P collapses onto A or B (the two shortest edges are equal): A-B-P and the fan triangle sharing the
    // collapsed edge degenerate, 14 - 2 = 12 triangles remain, the cube's minimum, and it stays closed.
    EXPECT_EQ(r.mesh.triangleCount(), 12u);
    EXPECT_EQ(boundaryEdgeCount(r.mesh), 0u);
    for (const auto& p : r.mesh.positions) {
        EXPECT_TRUE(p.x == 0.0 || p.x == 10.0) << p.x;
        EXPECT_TRUE(p.y == 0.0 || p.y == 10.0) << p.y;
    }
}

TEST(Conflate, NothingBelowThresholdKeepsTheMesh) {
    // delta 0: Δs = 0, no triangle is smaller.
    const ConflateResult r = conflate(slivered_cube(), {0.0, ConflateMode::Collapse});
    EXPECT_EQ(r.removedTriangles, 0u);
    EXPECT_EQ(r.mesh.triangleCount(), 14u);
}

TEST(Simplify, KeepsAtLeastTheMinimumPerBuildingAndNormalsSharp) {
    // Target 1 triangle, but per-feature simplification keeps at least 12 (the box itself is 14).
    SimplifyOptions so;
    so.targetTriangles = 1;
    so.maxRelativeError = 1.0;
    const SimplifyResult r = simplifyMesh(slivered_cube(), so);
    EXPECT_GE(r.mesh.triangleCount(), 12u);
    EXPECT_LE(r.mesh.triangleCount(), 14u);
    // Flat normals: every normal is an axis direction of the cube.
    for (const auto& n : r.mesh.normals) EXPECT_NEAR(std::max({std::abs(n.x), std::abs(n.y), std::abs(n.z)}), 1.0f, 1e-5f);
}

TEST(Hausdorff, IdenticalIsZeroAndShiftedIsTheShift) {
    const NodeMesh a = slivered_cube();
    EXPECT_NEAR(sampledHausdorff(a, a), 0.0, 1e-9);
    NodeMesh b = a;
    for (auto& p : b.positions) p.z += 3.0;  // every point of b is 3 m above a's nearest... except inside overlap
    // The farthest point of b from a is on b's top face (z = 13): 3 m above a's top.
    EXPECT_NEAR(sampledHausdorff(a, b), 3.0, 1e-6);
}

TEST(Simplify, TrianglesJoiningTwoSurfacesGoFlatInsteadOfMixingUvs) {
    // A 10 m square at z = 0 of 4x4 quads: the left half is surface (patch) 0 with texture 0, the right half
    // patch 1 with texture 1, UVs = position / 10. Simplified to 2 triangles, each remaining triangle has a
    // corner at x = 0 (only patch 0 has vertices there) and one at x = 10 (only patch 1): no single UV
    // parametrisation covers it, so it must be drawn flat (flatMean) rather than textured with mixed UVs.
    NodeMesh m;
    auto vertex = [&](double x, double y, std::uint32_t patch) {
        m.positions.push_back({x, y, 0.0});
        m.normals.push_back({0, 0, 1});
        m.uvs.push_back({float(x / 10), float(y / 10)});
        m.features.push_back(0);
        m.semantics.push_back(SemanticClass::Roof);
        m.patches.push_back(patch);
        return std::uint32_t(m.positions.size() - 1);
    };
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            const std::uint32_t patch = i < 2 ? 0 : 1;
            const double x0 = 2.5 * i, y0 = 2.5 * j, x1 = x0 + 2.5, y1 = y0 + 2.5;
            const auto a = vertex(x0, y0, patch), b = vertex(x1, y0, patch), c = vertex(x1, y1, patch), d = vertex(x0, y1, patch);
            m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
        }
    m.patchTable = {MeshPatch{0, glm::vec3(1.0f)}, MeshPatch{1, glm::vec3(1.0f)}};
    SimplifyOptions so;
    so.targetTriangles = 2;
    so.maxRelativeError = 1.0;
    so.lockBorders = false;
    so.perFeature = false;
    const SimplifyResult r = simplifyMesh(m, so);
    ASSERT_GE(r.mesh.triangleCount(), 1u);
    ASSERT_LE(r.mesh.triangleCount(), 4u);
    std::size_t flat = 0;
    for (std::size_t t = 0; t < r.mesh.indices.size(); t += 3) {
        const MeshPatch& p = r.mesh.patchTable[r.mesh.patches[r.mesh.indices[t]]];
        double minX = 1e9, maxX = -1e9;
        for (int k = 0; k < 3; ++k) {
            const auto v = r.mesh.indices[t + std::size_t(k)];
            EXPECT_EQ(r.mesh.patches[v], r.mesh.patches[r.mesh.indices[t]]) << "one appearance per triangle";
            minX = std::min(minX, r.mesh.positions[v].x), maxX = std::max(maxX, r.mesh.positions[v].x);
        }
        if (minX < 5.0 && maxX > 5.0) {  // spans both surfaces
            EXPECT_TRUE(p.flatMean) << "triangle " << t / 3;
            EXPECT_GE(p.texture, 0) << "keeps its texture for the mean colour";
        }
        if (p.flatMean) ++flat;
    }
    EXPECT_GT(flat, 0u);
}

TEST(Simplify, SplitByFeatureKeepsEachFeaturesTrianglesAndPatches) {
    // Two cubes: feature 0 on patch 0, feature 5 moved 20 m east on patch 1 of a 3-entry table. Each part
    // holds exactly its cube (14 triangles, 14 distinct corners used) and maps its one local patch back.
    NodeMesh a = slivered_cube();
    NodeMesh b = slivered_cube();
    for (auto& p : b.positions) p.x += 20.0;
    b.features.assign(b.positions.size(), 5);
    a.patchTable = {MeshPatch{}, MeshPatch{}, MeshPatch{}};
    b.patchTable.clear();
    b.patches.assign(b.positions.size(), 1);  // refers to a's table once appended (append renumbers by 3)
    a.append(b);
    for (std::size_t v = 0; v < a.vertexCount(); ++v)
        if (a.features[v] == 5) a.patches[v] = 1;
    const std::vector<FeaturePart> parts = splitByFeature(a);
    ASSERT_EQ(parts.size(), 2u);
    EXPECT_EQ(parts[0].feature, 0u);
    EXPECT_EQ(parts[1].feature, 5u);
    for (const auto& p : parts) {
        EXPECT_EQ(p.mesh.triangleCount(), 14u);
        EXPECT_EQ(boundaryEdgeCount(p.mesh), 0u);  // each part is its closed cube
        ASSERT_EQ(p.globalPatch.size(), 1u);
        ASSERT_EQ(p.mesh.patchTable.size(), 1u);
    }
    EXPECT_EQ(parts[0].globalPatch[0], 0u);
    EXPECT_EQ(parts[1].globalPatch[0], 1u);
    for (const auto& pos : parts[1].mesh.positions) EXPECT_GE(pos.x, 20.0);
}
