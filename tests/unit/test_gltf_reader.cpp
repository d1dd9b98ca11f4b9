#include "ImageCompare.h"
#include "citylod/core/FileIo.h"
#include "citylod/core/GltfSceneReader.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace citylod;
namespace fs = std::filesystem;

namespace {
const char* kContent = "gltf/cesium-native-gltf/CesiumGltfContent/";
const char* kReader = "gltf/cesium-native-gltf/CesiumGltfReader/";
} // namespace

TEST(GltfReader, RailwayHasAllPrimitivesAndTextures) {
    CITYLOD_REQUIRE_SHARED_FILE(path, "gltf/railway-textured/railway.glb");
    auto scene = readGltfScene(path);
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    // The file's single mesh has 33 primitives with 80,391 indices (26,797 triangles) and 28 JPEG images.
    EXPECT_EQ(scene->primitives.size(), 33u);
    EXPECT_EQ(scene->triangleCount(), 26797u);
    ASSERT_EQ(scene->textures.size(), 28u);
    for (const auto& t : scene->textures) EXPECT_FALSE(t.image.empty()) << t.name;
    for (const auto& m : scene->materials) EXPECT_GE(m.texture, 0) << m.name;
    EXPECT_TRUE(scene->warnings.empty());
    // The node matrix rotates z-up content into glTF's y-up; our y-up -> z-up undoes it, so the scene
    // is wide in x and y and flat in z.
    const auto size = scene->bounds.size();
    EXPECT_GT(size.x, 5.0 * size.z);
    EXPECT_GT(size.y, 2.0 * size.z);
    for (const auto& p : scene->primitives) {
        ASSERT_EQ(p.normals.size(), p.positions.size());  // generated, since the file has none
        ASSERT_EQ(p.uvs.size(), p.positions.size());
    }
}

TEST(GltfReader, PrimitiveModesGiveTheSameCube) {
    // The same unit cube as a list, an indexed list, strips and fans: every variant covers 6 faces.
    CITYLOD_REQUIRE_SHARED_FILE(dir, kContent);
    auto cube = readGltfScene(dir + "cube.glb");
    ASSERT_TRUE(cube.ok()) << cube.error().message;
    EXPECT_EQ(cube->triangleCount(), 12u);
    const auto reference = cube->bounds;
    for (const char* name : {"cubeIndexed.glb", "cubeFan.glb", "cubeFanIndexed.glb", "cubeStrip.glb",
                             "cubeQuantized.glb"}) {
        auto s = readGltfScene(dir + name);
        ASSERT_TRUE(s.ok()) << name << ": " << s.error().message;
        EXPECT_GE(s->triangleCount(), 12u) << name;
        EXPECT_NEAR(s->bounds.size().x, reference.size().x, 1e-3) << name;
        EXPECT_NEAR(s->bounds.size().z, reference.size().z, 1e-3) << name;
    }
}

TEST(GltfReader, NodeMatrixIsApplied) {
    // cubeTranslated stores its vertices at x = 9.5..10.5 and a node matrix translating by -10, so once
    // the matrix is applied it sits exactly where cubeIndexed does (centred on the origin).
    CITYLOD_REQUIRE_SHARED_FILE(dir, kContent);
    auto a = readGltfScene(dir + "cubeIndexed.glb");
    auto b = readGltfScene(dir + "cubeTranslated.glb");
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_NEAR(glm::length(a->bounds.center() - b->bounds.center()), 0.0, 1e-6);
    EXPECT_NEAR(b->bounds.center().x, 0.0, 1e-6);
}

TEST(GltfReader, OutOfRangeIndicesAreRejectedWithTheAccessor) {
    CITYLOD_REQUIRE_SHARED_FILE(dir, kContent);
    auto r = readGltfScene(dir + "cubeSomeBadIndices.glb");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::InvalidInput);
    EXPECT_NE(r.error().message.find("cubeSomeBadIndices.glb"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("accessor 0"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("out of range"), std::string::npos) << r.error().message;
}

TEST(GltfReader, TwoVerticesMakeNoTriangle) {
    CITYLOD_REQUIRE_SHARED_FILE(dir, kContent);
    auto r = readGltfScene(dir + "cubeInvalidVertCount.glb");
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->triangleCount(), 0u);
    EXPECT_FALSE(r->warnings.empty());
}

TEST(GltfReader, TexturedGltfWithExternalBufferLoadsItsImage) {
    CITYLOD_REQUIRE_SHARED_FILE(dir, kReader);
    auto s = readGltfScene(dir + "BoxTextured/BoxTextured.gltf");
    ASSERT_TRUE(s.ok()) << s.error().message;
    ASSERT_EQ(s->textures.size(), 1u);
    EXPECT_FALSE(s->textures[0].image.empty());
    EXPECT_EQ(s->triangleCount(), 12u);
}

TEST(GltfReader, UndecodableImageDegradesToFlatColourWithWarning) {
    // stb_image cannot decode WebP: the model still loads, the material is flat, a warning names it.
    CITYLOD_REQUIRE_SHARED_FILE(dir, kReader);
    auto s = readGltfScene(dir + "BoxTexturedWebp/BoxTexturedWebp.gltf");
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_EQ(s->triangleCount(), 12u);
    ASSERT_FALSE(s->warnings.empty());
    for (const auto& m : s->materials) EXPECT_EQ(m.texture, -1);
}

#ifdef CITYLOD_HAVE_DRACO
TEST(GltfReader, DracoIsDecodedWithLibdraco) {
    // Khronos' CesiumMilkTruck, Draco-compressed (cesium-native's test data). Its accessors declare the
    // decoded sizes: the body's three primitives have 5232 + 168 + 864 indices, the wheel mesh 2304 and
    // is instanced twice, so 3624 triangles; the body's POSITION min/max span 4.87 m along glTF x.
    CITYLOD_REQUIRE_SHARED_FILE(dir, kReader);
    auto r = readGltfScene(dir + "DracoCompressed/CesiumMilkTruck.gltf");
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->triangleCount(), 3624u);
    const glm::dvec3 size = r->bounds.max - r->bounds.min;
    EXPECT_NEAR(std::max(size.x, size.y), 4.87, 0.05);  // the root node turns the truck about the vertical
}
#else
TEST(GltfReader, DracoIsReportedUnsupported) {
    CITYLOD_REQUIRE_SHARED_FILE(dir, kReader);
    auto r = readGltfScene(dir + "DracoCompressed/CesiumMilkTruck.gltf");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Unsupported);
    EXPECT_NE(r.error().message.find("KHR_draco_mesh_compression"), std::string::npos);
}
#endif

TEST(GltfReader, MissingFileIsNotFound) {
    auto r = readGltfScene("/nonexistent/model.glb");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::NotFound);
}

TEST(GltfReader, NonGltfBytesAreRejected) {
    const std::string text = "solid cube\nfacet normal 0 0 1\n";
    auto r = readGltfSceneFromMemory(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()),
                                     "cube.stl", {});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::InvalidInput);
    EXPECT_NE(r.error().message.find("not a glTF"), std::string::npos);
}

TEST(GltfReader, EveryTruncationOfAGlbFailsCleanly) {
    // Cut a real GLB at many lengths: each read must fail with an error (or, if the cut falls after
    // all data, succeed) and never crash or read out of bounds (run under ASan in CI).
    CITYLOD_REQUIRE_SHARED_FILE(path, "gltf/cesium-native-gltf/CesiumGltfContent/cubeIndexed.glb");
    auto bytes = readFileBytes(path);
    ASSERT_TRUE(bytes.ok());
    int errors = 0;
    for (std::size_t n = 0; n < bytes->size(); n += 7) {
        auto r = readGltfSceneFromMemory(std::span(bytes->data(), n), "cut.glb", {});
        if (!r.ok()) {
            ++errors;
            EXPECT_FALSE(r.error().message.empty());
        }
    }
    EXPECT_GT(errors, 0);
    auto whole = readGltfSceneFromMemory(*bytes, "whole.glb", {});
    EXPECT_TRUE(whole.ok());
}

TEST(GltfReader, CorruptedBytesNeverCrash) {
    // Flip bytes throughout the JSON and binary chunks; any outcome but a crash is acceptable.
    CITYLOD_REQUIRE_SHARED_FILE(path, "gltf/cesium-native-gltf/CesiumGltfContent/cubeIndexed.glb");
    auto bytes = readFileBytes(path);
    ASSERT_TRUE(bytes.ok());
    for (std::size_t i = 0; i < bytes->size(); i += 3) {
        auto copy = *bytes;
        copy[i] ^= 0xA5;
        auto r = readGltfSceneFromMemory(copy, "corrupt.glb", {});
        if (!r.ok()) {
            EXPECT_FALSE(r.error().message.empty());
        }
    }
}
