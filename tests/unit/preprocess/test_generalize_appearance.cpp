// Textures on generalized meshes (issue 6 item 6): projectAppearance gives a generalized mesh the source's
// texture coordinates at its closest points, one patch per triangle, flat mean colour where a triangle
// spans differently textured source faces; the named operators apply it to their output by default.

#include "GeneralizeShapes.h"

#include "citylod/preprocess/Generalize.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace citylod;
using namespace citylod::test;

namespace {

// Which face of the axis-aligned box [lo, hi] a unit normal points out of: 0..5 = -x, +x, -y, +y, -z, +z.
int faceOf(glm::dvec3 n) {
    const glm::dvec3 a = glm::abs(n);
    const int axis = a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
    return 2 * axis + (n[axis] > 0 ? 1 : 0);
}

// The texture coordinates of point p on face f of the box: the two other axes, in metres / 10, offset per
// face so no two faces share a UV (a planar mapping per face, linear over the face, as a CityGML texture
// of a rectangular wall is).
glm::vec2 faceUv(int f, glm::dvec3 p) {
    const int axis = f / 2;
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    return glm::vec2(float(p[u] / 10.0 + f), float(p[v] / 10.0));
}

// The 4 x 3 x 2 m box with one texture per face (texture index = face) and per-face planar UVs. boxMesh
// welds the cap corners, splits the walls: both kinds of sharing are in the source.
NodeMesh texturedBox() {
    NodeMesh box = boxMesh({0, 0, 0}, {4, 3, 2}, 5);
    box.patchTable.clear();
    for (int f = 0; f < 6; ++f) box.patchTable.push_back(MeshPatch{f, glm::vec3(0.5f)});
    for (std::size_t v = 0; v < box.positions.size(); ++v) {
        const int f = faceOf(glm::dvec3(box.normals[v]));
        box.patches[v] = std::uint32_t(f);
        box.uvs[v] = faceUv(f, box.positions[v]);
    }
    return box;
}

glm::dvec3 triangleNormal(const NodeMesh& m, std::size_t t) {
    const glm::dvec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
    return glm::normalize(glm::cross(b - a, c - a));
}

} // namespace

TEST(ProjectAppearance, HullOfATexturedBoxGetsTheBoxUVs) {
    // The convex hull of a box is the box, so every hull triangle lies in one box face and each of its
    // corners is a box corner: projected UVs must equal the source's UVs of that face at that corner, with
    // that face's texture. A hull corner is shared by three faces with three different UVs, so this also
    // checks that vertices are split per patch. Through the named operator, i.e. the build's path.
    const NodeMesh box = texturedBox();
    HlodOptions ho;
    auto hull = makeNamedOperator("hull", 2, ho);
    ASSERT_TRUE(hull.ok()) << hull.error().message;
    const NodeMesh* children[] = {&box};
    OperatorInput in;
    in.level = 2;
    in.children = children;
    auto mesh = hull->apply(in);
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    ASSERT_EQ(mesh->triangleCount(), 12u);
    ASSERT_EQ(mesh->patches.size(), mesh->positions.size());
    for (std::size_t t = 0; t < mesh->indices.size(); t += 3) {
        const int f = faceOf(triangleNormal(*mesh, t));
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = mesh->indices[t + std::size_t(k)];
            const MeshPatch& p = mesh->patchTable[mesh->patches[v]];
            EXPECT_EQ(p.texture, f) << "triangle " << t / 3;
            EXPECT_FALSE(p.flatMean);
            const glm::vec2 want = faceUv(f, mesh->positions[v]);
            EXPECT_NEAR(mesh->uvs[v].x, want.x, 1e-6);
            EXPECT_NEAR(mesh->uvs[v].y, want.y, 1e-6);
        }
        // Semantics still come from the nearest source face (transferAttributes): the top is roof.
        if (f == 5) {
            EXPECT_EQ(mesh->semantics[mesh->indices[t]], SemanticClass::Roof);
        }
    }

    // With projection off, the same operator keeps the flat class colours: no texture anywhere.
    GeneralizeContext flat;
    flat.projectTextures = false;
    auto plain = makeNamedOperator("hull", 2, ho, flat);
    ASSERT_TRUE(plain.ok());
    auto classMesh = plain->apply(in);
    ASSERT_TRUE(classMesh.ok());
    for (auto p : classMesh->patches) EXPECT_EQ(classMesh->patchTable[p].texture, -1);
}

TEST(ProjectAppearance, TriangleAcrossTwoTexturedFacesGoesFlatMean) {
    // Triangle A has two corners on the roof (z = 2) and one on the front wall (y = 0): its corners' nearest
    // source triangles lie on two patches, so no one UV parametrisation covers it; it must take the flat
    // mean variant of the patch nearest its centroid (1.5, 0.67, 1.67): 0.33 m below the roof, 0.67 m from
    // the wall, so the roof's texture (5). Triangle B lies inside the roof, away from its vertices: one
    // patch, textured, and its UVs are the roof's planar mapping at its corners (barycentric interpolation
    // of a linear map reproduces it).
    const NodeMesh box = texturedBox();
    NodeMesh target;
    target.positions = {{0.5, 1, 2}, {1.5, 0, 1}, {2.5, 1, 2},          // A, outward (+z, -y)
                        {1, 1, 2.3}, {3, 1, 2.3}, {2, 2.5, 2.3}};       // B, 0.3 m above the roof, facing up
    target.indices = {0, 1, 2, 3, 4, 5};
    target.semantics.assign(6, SemanticClass::Roof);
    target.features.assign(6, 5);
    target.normals.assign(6, glm::vec3(0, 0, 1));
    applyClassColours(target);
    projectAppearance(box, target);
    ASSERT_EQ(target.triangleCount(), 2u);
    int flatTriangles = 0, texturedTriangles = 0;
    for (std::size_t t = 0; t < target.indices.size(); t += 3) {
        const std::uint32_t v0 = target.indices[t];
        const MeshPatch& p = target.patchTable[target.patches[v0]];
        for (int k = 1; k < 3; ++k) EXPECT_EQ(target.patches[target.indices[t + std::size_t(k)]], target.patches[v0]);  // one per triangle
        EXPECT_EQ(p.texture, 5);
        if (target.positions[v0].z > 2.1) {  // B
            ++texturedTriangles;
            EXPECT_FALSE(p.flatMean);
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t v = target.indices[t + std::size_t(k)];
                const glm::dvec3 onRoof(target.positions[v].x, target.positions[v].y, 2.0);
                EXPECT_NEAR(target.uvs[v].x, faceUv(5, onRoof).x, 1e-6);
                EXPECT_NEAR(target.uvs[v].y, faceUv(5, onRoof).y, 1e-6);
            }
        } else {
            ++flatTriangles;
            EXPECT_TRUE(p.flatMean);
        }
    }
    EXPECT_EQ(flatTriangles, 1);
    EXPECT_EQ(texturedTriangles, 1);
}

TEST(ProjectAppearance, UntexturedSourceGivesItsColoursAndTexturedTrianglesStay) {
    // A flat-coloured source (prismMesh: one grey patch) gives its own colour, not a class colour; a target
    // triangle that already carries a texture (kept input) is left as it was; an empty source changes nothing.
    const NodeMesh grey = boxMesh({0, 0, 0}, {4, 3, 2});
    NodeMesh target;
    target.positions = {{1, 1, 2.1}, {3, 1, 2.1}, {2, 2, 2.1}, {1, 1, 5}, {3, 1, 5}, {2, 2, 5}};
    target.indices = {0, 1, 2, 3, 4, 5};
    target.normals.assign(6, glm::vec3(0, 0, 1));
    target.uvs = {{0, 0}, {0, 0}, {0, 0}, {0.1f, 0.2f}, {0.3f, 0.2f}, {0.2f, 0.4f}};
    target.features.assign(6, 0);
    target.semantics.assign(6, SemanticClass::Roof);
    target.patchTable = {MeshPatch{-1, glm::vec3(1, 0, 0)}, MeshPatch{3, glm::vec3(0.5f)}};
    target.patches = {0, 0, 0, 1, 1, 1};
    NodeMesh unchanged = target;
    projectAppearance(NodeMesh{}, unchanged);
    EXPECT_EQ(unchanged.patches, target.patches);
    projectAppearance(grey, target);
    for (std::size_t t = 0; t < target.indices.size(); t += 3) {
        const std::uint32_t v = target.indices[t];
        const MeshPatch& p = target.patchTable[target.patches[v]];
        if (target.positions[v].z < 3) {
            EXPECT_EQ(p.texture, -1);
            EXPECT_FLOAT_EQ(p.color.x, 0.7f);  // the source's grey, not the red class patch
        } else {
            EXPECT_EQ(p.texture, 3);
            EXPECT_FLOAT_EQ(target.uvs[target.indices[t + 1]].x, 0.3f);
        }
    }
}
