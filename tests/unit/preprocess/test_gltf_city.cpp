// glTF as a city input: the railway sample per node and per mesh, and damaged copies.
#include "citylod/preprocess/FormatReaders.h"

#include "ImageCompare.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace citylod;

TEST(GltfCity, RailwayPerNodeAndPerMeshWithItsTextures) {
    CITYLOD_REQUIRE_SHARED_FILE(path, "gltf/railway-textured/railway.glb");
    auto byNode = readGltfCity(path);
    ASSERT_TRUE(byNode) << byNode.error().message;
    EXPECT_EQ(byNode->textures.size(), 28u);  // 28 embedded JPEGs
    EXPECT_EQ(byNode->textures.missingCount(), 0u);
    // The railway scene is one node instancing one mesh of 33 primitives, so both units give one building.
    EXPECT_EQ(byNode->buildings.size(), 1u);
    std::size_t textured = 0;
    for (const auto& b : byNode->buildings)
        for (const auto& s : b.surfaces) {
            ASSERT_EQ(s.triangles.size(), 1u);
            if (s.texture >= 0) {
                ++textured;
                ASSERT_EQ(s.uvs.size(), 1u);
                ASSERT_EQ(s.uvs[0].size(), 3u);
            }
        }
    EXPECT_GT(textured, 0u);
    // An embedded image decodes on demand.
    const Image& first = byNode->textures.image(0);
    EXPECT_FALSE(first.empty());

    FormatReadOptions perMesh;
    perMesh.gltfUnit = GltfBuildingUnit::Mesh;
    auto byMesh = readGltfCity(path, perMesh);
    ASSERT_TRUE(byMesh) << byMesh.error().message;
    EXPECT_EQ(byMesh->triangleCount(), byNode->triangleCount());
    EXPECT_EQ(byMesh->buildings.size(), 1u);
    EXPECT_EQ(byMesh->buildings[0].type, "glTF mesh");
    // The scene spans tens of metres, not kilometres, and sits around the local origin.
    const Box3 box = byNode->bounds();
    EXPECT_LT(glm::length(box.center()), glm::length(box.size()));
}

TEST(GltfCity, TruncatedCopiesFailWithTheFileName) {
    CITYLOD_REQUIRE_SHARED_FILE(path, "gltf/railway-textured/railway.glb");
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    const std::string bytes = s.str();
    const std::filesystem::path dir = citylod::test::testOutputDir() + "/gltf-city-cut";
    std::filesystem::create_directories(dir);
    for (double share : {0.0005, 0.3, 0.97}) {
        const auto cut = dir / "cut.glb";
        std::ofstream(cut, std::ios::binary) << bytes.substr(0, std::size_t(double(bytes.size()) * share));
        auto model = readGltfCity(cut);
        ASSERT_FALSE(model) << share;
        EXPECT_NE(model.error().message.find("cut.glb"), std::string::npos) << model.error().message;
    }
}
