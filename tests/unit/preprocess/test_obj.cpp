// OBJ + MTL reader on files written by the test into its own folder.
#include "citylod/preprocess/FormatReaders.h"

#include "ImageCompare.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace citylod;

namespace {

std::filesystem::path writeFile(const std::filesystem::path& path, const std::string& text) {
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

} // namespace

TEST(Obj, ObjectsBecomeBuildingsWithMaterialsTexturesAndNegativeIndices) {
    const std::filesystem::path dir = citylod::test::testOutputDir() + "/obj-two-houses";
    std::filesystem::remove_all(dir);
    writeFile(dir / "city.mtl", "newmtl brick\nKd 0.8 0.2 0.1\nmap_Kd -s 1 1 1 tex/brick.png\n"
                                "newmtl glass\nKd 0.1 0.1 0.3\nd 0.4\nnewmtl far\nmap_Kd ../../outside.png\n");
    // A 1 x 1 PNG so the texture exists.
    Image pixel = makeImage(1, 1, 3, 200);
    ASSERT_TRUE(writePng(dir / "tex" / "brick.png", pixel));
    // House A: one quad (4 vertices, one polygon) with UVs, and a pentagon without. House B: a triangle
    // written with negative indices (-3 -2 -1 = the last three vertices) using the glass material.
    const auto obj = writeFile(dir / "city.obj", R"(# two houses
mtllib city.mtl
v 0 0 0
v 4 0 0
v 4 0 3
v 0 0 3
vt 0 0
vt 1 0
vt 1 1
vt 0 1
o houseA
usemtl brick
f 1/1 2/2 3/3 4/4
v 0 5 0
v 4 5 0
v 5 5 2
v 2 5 4
v -1 5 2
f 5 6 7 8 9
o houseB
usemtl glass
v 10 0 0
v 12 0 0
v 11 0 2
f -3 -2 -1
usemtl far
usemtl nothing
)");
    auto model = readObj(obj);
    ASSERT_TRUE(model) << model.error().message;
    ASSERT_EQ(model->buildings.size(), 2u);
    const Building& a = model->buildings[0];
    EXPECT_EQ(a.id, "houseA");
    ASSERT_EQ(a.surfaces.size(), 2u);
    EXPECT_EQ(a.surfaces[0].rings[0].size(), 4u);
    EXPECT_EQ(a.surfaces[0].triangles.size(), 2u);  // quad -> 2 triangles
    EXPECT_EQ(a.surfaces[1].triangles.size(), 3u);  // pentagon -> 3 triangles
    ASSERT_GE(a.surfaces[0].texture, 0);
    EXPECT_TRUE(model->textures.entry(a.surfaces[0].texture).exists);
    EXPECT_EQ(a.surfaces[0].uvs[0][2], glm::dvec2(1, 1));
    EXPECT_EQ(model->materials[std::size_t(a.surfaces[0].material)].diffuse, glm::vec3(0.8f, 0.2f, 0.1f));
    const Building& b = model->buildings[1];
    ASSERT_EQ(b.surfaces.size(), 1u);
    // Local frame: origin at the centre of x 0..12 -> 6, y 0..5 -> 2.5 rounded to 3 (half away from zero).
    EXPECT_EQ(model->origin, glm::dvec3(6, 3, 0));
    EXPECT_EQ(b.surfaces[0].rings[0][0], glm::dvec3(4, -3, 0));
    EXPECT_NEAR(model->materials[std::size_t(b.surfaces[0].material)].transparency, 0.6f, 1e-6);
    EXPECT_EQ(b.surfaces[0].texture, -1);
    int escapes = 0, unknown = 0;
    for (const auto& w : model->warnings) {
        escapes += w.find("escapes the input folder") != std::string::npos;
        unknown += w.find("\"nothing\"") != std::string::npos;
    }
    EXPECT_EQ(escapes, 1);
    EXPECT_EQ(unknown, 1);

    FormatReadOptions yUp;
    yUp.objYUp = true;
    auto turned = readObj(obj, yUp);
    ASSERT_TRUE(turned);
    EXPECT_NEAR(turned->bounds().size().z, 5.0, 1e-9);  // OBJ y (0..5) is up
}

TEST(Obj, BadFilesNameLineAndReason) {
    const std::filesystem::path dir = citylod::test::testOutputDir() + "/obj-bad";
    auto check = [&](const std::string& text, const std::string& expected) {
        const auto path = writeFile(dir / "bad.obj", text);
        auto model = readObj(path);
        ASSERT_FALSE(model) << text;
        EXPECT_NE(model.error().message.find(expected), std::string::npos) << model.error().message;
    };
    check("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 4\n", "bad.obj: line 4: vertex index \"4\" out of range (3 vertices");
    check("v 0 0 0\nv 1 0 0\nf 1 2\n", "line 3: a face needs at least 3 vertices");
    check("v 0 0 nan\n", "line 1: v needs 3 finite numbers");
    check("v 0 0 0\nv 1 0 0\nv 1 1 0\nf -4 1 2\n", "vertex index \"-4\" out of range");
    check("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1/2 2/1 3/1\n", "texture coordinate index \"2\" out of range");
    check("v 0 0 0\nv 1 0 0\nf 1 2 2 1\n", "fewer than 3 distinct vertices");
    auto missing = readObj(dir / "nope.obj");
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.error().code, ErrorCode::NotFound);
}
