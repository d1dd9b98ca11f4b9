// GLB content of a node, read back by core's glTF reader: y-up written, z-up read, positions relative to
// the node centre put back by the node translation, the atlas texture decodes.

#include "citylod/preprocess/Atlas.h"
#include "citylod/preprocess/TileWriter.h"

#include "citylod/core/GltfSceneReader.h"

#include <gtest/gtest.h>

using namespace citylod;

TEST(TileWriter, GlbRoundTripThroughCoreReader) {
    NodeMesh m;
    // One triangle standing on the ground, far from the origin (as in a city's local frame).
    m.positions = {{1000, 2000, 0}, {1010, 2000, 0}, {1000, 2000, 30}};
    m.normals.assign(3, glm::vec3(0, -1, 0));
    m.uvs.assign(3, glm::vec2(0));
    m.features = {7, 7, 7};
    m.semantics.assign(3, SemanticClass::Wall);
    m.patches.assign(3, 0);
    m.patchTable.push_back({-1, glm::vec3(0.5f)});
    m.indices = {0, 1, 2};
    TexturePool pool;
    const AtlasResult atlas = buildAtlas(m, pool);
    auto jpeg = encodeJpeg(atlas.image);
    ASSERT_TRUE(jpeg.ok());
    GlbContent c;
    c.mesh = &m;
    c.atlasUvs = atlas.uvs;
    c.atlasJpeg = *jpeg;
    c.center = m.bounds().center();
    c.featureIds = {0, 0, 0};
    c.featureCount = 1;
    c.name = "test";
    auto glb = encodeGlb(c);
    ASSERT_TRUE(glb.ok()) << glb.error().message;
    auto scene = readGltfSceneFromMemory(*glb, "test.glb", {});
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    ASSERT_EQ(scene->primitives.size(), 1u);
    EXPECT_EQ(scene->triangleCount(), 1u);
    // Same place in the z-up world: (1000..1010, 2000, 0..30).
    EXPECT_NEAR(scene->bounds.min.x, 1000.0, 1e-3);
    EXPECT_NEAR(scene->bounds.max.x, 1010.0, 1e-3);
    EXPECT_NEAR(scene->bounds.min.y, 2000.0, 1e-3);
    EXPECT_NEAR(scene->bounds.max.z, 30.0, 1e-3);
    ASSERT_EQ(scene->textures.size(), 1u);
    EXPECT_FALSE(scene->textures[0].image.empty());
    // The normal (0, -1, 0) survives the y-up round trip.
    EXPECT_NEAR(scene->primitives[0].normals[0].y, -1.0f, 1e-5f);
}

TEST(TileWriter, RejectsFeatureIdsOutsideTheCount) {
    NodeMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.normals.assign(3, glm::vec3(0, 0, 1));
    m.uvs.assign(3, glm::vec2(0));
    m.features = {0, 0, 0};
    m.semantics.assign(3, SemanticClass::Roof);
    m.patches.assign(3, 0);
    m.patchTable.push_back({});
    m.indices = {0, 1, 2};
    GlbContent c;
    c.mesh = &m;
    c.atlasUvs.assign(3, glm::vec2(0));
    c.featureIds = {0, 1, 0};
    c.featureCount = 1;
    EXPECT_FALSE(encodeGlb(c).ok());
}
