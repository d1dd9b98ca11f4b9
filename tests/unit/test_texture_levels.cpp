// TextureLevels on hand-built triangles: texel densities worked out by hand, the level count a bound
// leaves out, and point-UV triangles.
#include "citylod/engine/TextureLevels.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace citylod;

namespace {

// A scene with one width x height texture and one primitive: the square 0..side (x, y) in metres as two
// triangles, UVs (0..us, 0..vs).
Scene square(double side, float us, float vs, int width = 256, int height = 256) {
    Scene s;
    s.textures.push_back(Texture{"t", makeImage(width, height, 3)});
    s.materials.push_back(SceneMaterial{"m", glm::vec4(1.0f), 0, false});
    MeshPrimitive p;
    const float a = float(side);
    p.positions = {{0, 0, 0}, {a, 0, 0}, {a, a, 0}, {0, a, 0}};
    p.normals.assign(4, glm::vec3(0, 0, 1));
    p.uvs = {{0, 0}, {us, 0}, {us, vs}, {0, vs}};
    p.indices = {0, 1, 2, 0, 2, 3};
    p.material = 0;
    s.primitives.push_back(p);
    return s;
}

} // namespace

// 256 texels over 10 m both ways: 25.6 texels per metre, isotropic, so the RMS of the singular values is
// 25.6 itself.
TEST(TextureLevels, UniformMapHasItsTexelsPerMetre) {
    EXPECT_NEAR(sparsestTexelsPerMetre(square(10.0, 1.0f, 1.0f), 0), 25.6, 1e-4);
}

// 256 texels across and 128 up over 10 m: singular values 25.6 and 12.8, RMS sqrt((655.36 + 163.84) / 2)
// = 20.239 (between them: GL's longer derivative is at least this for some screen axis).
TEST(TextureLevels, StretchedMapGivesTheRmsOfItsScales) {
    EXPECT_NEAR(sparsestTexelsPerMetre(square(10.0, 1.0f, 0.5f), 0), 20.239, 1e-3);
}

// UVs on a line (v constant): one singular value 25.6, the other 0, RMS 25.6 / sqrt 2. Not a point: GL's
// derivatives along u are not zero, so this is no flat colour.
TEST(TextureLevels, LineUvsAreNotAPoint) {
    Scene s = square(10.0, 1.0f, 0.0f);
    EXPECT_FALSE(isPointUvTriangle(s.primitives[0], 0, 256, 256));
    EXPECT_NEAR(sparsestTexelsPerMetre(s, 0), 25.6 / std::sqrt(2.0), 1e-3);
}

// The sparser of two triangles decides: the second one maps the same texels over twice the size.
TEST(TextureLevels, TheSparsestTriangleDecides) {
    Scene s = square(10.0, 1.0f, 1.0f);
    MeshPrimitive big = s.primitives[0];
    for (glm::vec3& p : big.positions) p *= 2.0f;
    s.primitives.push_back(big);
    EXPECT_NEAR(sparsestTexelsPerMetre(s, 0), 12.8, 1e-4);
}

// Point UVs: all three within 1/16 texel (here 0.01 texel) sample one point; 1/8 texel apart they do not.
// Point-UV triangles are skipped (a texture sampled by nothing else has no density: infinity).
TEST(TextureLevels, PointUvTrianglesAreRecognisedAndSkipped) {
    Scene s = square(10.0, 1.0f, 1.0f);
    MeshPrimitive& p = s.primitives[0];
    p.uvs = {{0.5f, 0.5f}, {0.5f + 0.01f / 256, 0.5f}, {0.5f, 0.5f + 0.01f / 256}, {0.5f, 0.5f}};
    EXPECT_TRUE(isPointUvTriangle(p, 0, 256, 256));
    EXPECT_TRUE(isPointUvTriangle(p, 3, 256, 256));
    EXPECT_TRUE(std::isinf(sparsestTexelsPerMetre(s, 0)));
    p.uvs[1].x = 0.5f + 0.125f / 256;
    EXPECT_FALSE(isPointUvTriangle(p, 0, 256, 256));
    EXPECT_FALSE(isPointUvTriangle(p, 6, 256, 256)) << "past the end";
}

// 256 texels per metre seen at no more than 16 px/m: level L + 1 holds 256 / 2^(L+1) texels per metre and
// goes while that is >= 32, so levels 0, 1, 2 go (level 3: 32 texels per metre, twice the screen's 16).
TEST(TextureLevels, UnneededLevelsKeepOneLevelOfMargin) {
    EXPECT_EQ(unneededMipLevels(256.0, 16.0, 9), 3);
    EXPECT_EQ(unneededMipLevels(256.0, 16.0, 3), 2) << "one level always stays";
    EXPECT_EQ(unneededMipLevels(256.0, 200.0, 9), 0);
    EXPECT_EQ(unneededMipLevels(256.0, INFINITY, 9), 0) << "unbounded: everything is needed";
    EXPECT_EQ(unneededMipLevels(256.0, NAN, 9), 0);
    EXPECT_EQ(unneededMipLevels(0.0, 16.0, 9), 0);
    EXPECT_EQ(unneededMipLevels(INFINITY, 16.0, 9), 8) << "sampled by nothing: only the last level stays";
}
