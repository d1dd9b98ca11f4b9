// Per-node texture atlas on a hand-made quad with a 4x4 two-colour image: repeated UVs are baked, the
// budget and the cap shrink the atlas, missing images become flat colour cells.

#include "citylod/preprocess/Atlas.h"

#include "citylod/core/Image.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace citylod;

namespace {
// 4x4 image: left half red, right half blue (top row first).
std::filesystem::path writeHalfImage() {
    Image img = makeImage(4, 4, 3, 0);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
            std::uint8_t* p = img.at(x, y);
            p[0] = x < 2 ? 255 : 0;
            p[2] = x < 2 ? 0 : 255;
        }
    const auto path = std::filesystem::temp_directory_path() / "citylod_atlas_half.png";
    EXPECT_TRUE(writePng(path, img).ok());
    return path;
}

// A unit quad whose U runs 0..2 (the image repeats twice across) and V 0..1.
NodeMesh quad(int texture) {
    NodeMesh m;
    m.positions = {{0, 0, 0}, {2, 0, 0}, {2, 0, 1}, {0, 0, 1}};
    m.uvs = {{0, 0}, {2, 0}, {2, 1}, {0, 1}};
    m.normals.assign(4, glm::vec3(0, -1, 0));
    m.features.assign(4, 0);
    m.semantics.assign(4, SemanticClass::Wall);
    m.patches.assign(4, 0);
    m.patchTable.push_back({texture, glm::vec3(0.0f, 1.0f, 0.0f)});
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

const std::uint8_t* texelAt(const Image& img, glm::vec2 uv) {
    return img.at(std::clamp(int(uv.x * float(img.width)), 0, img.width - 1), std::clamp(int(uv.y * float(img.height)), 0, img.height - 1));
}
} // namespace

TEST(Atlas, BakesRepeatedUvs) {
    TexturePool pool;
    TextureEntry e;
    e.name = "half.png";
    e.path = writeHalfImage();
    e.exists = true;
    const int t = pool.add(e);
    const NodeMesh m = quad(t);
    AtlasOptions o;
    o.padding = 2;
    const AtlasResult a = buildAtlas(m, pool, o);
    ASSERT_FALSE(a.image.empty());
    EXPECT_EQ(a.texturedRegions, 1u);
    // The region is 8x4 texels (two repeats of 4x4) plus 2 padding on each side: 12x8.
    const glm::vec2 u0 = a.uvs[0], u1 = a.uvs[1];  // (u=0, v=0) and (u=2, v=0)
    EXPECT_NEAR((u1.x - u0.x) * float(a.image.width), 8.0f, 1e-3f);
    // Along the bottom edge at source u = 0.25, 0.75, 1.25, 1.75: red, blue, red, blue (the repeat is baked).
    for (int k = 0; k < 4; ++k) {
        const float s = (0.25f + 0.5f * float(k)) / 2.0f;
        glm::vec2 uv = glm::mix(a.uvs[3], a.uvs[2], s);  // top edge v = 1 (the image's top row)
        uv.y += 0.5f / float(a.image.height);
        const std::uint8_t* p = texelAt(a.image, uv);
        if (k % 2 == 0) {
            EXPECT_GT(p[0], 200) << k;
        } else {
            EXPECT_GT(p[2], 200) << k;
        }
    }
}

TEST(Atlas, BudgetAndCapShrinkTheAtlas) {
    TexturePool pool;
    TextureEntry e;
    e.name = "half.png";
    e.path = writeHalfImage();
    e.exists = true;
    const int t = pool.add(e);
    NodeMesh m = quad(t);
    for (auto& uv : m.uvs) uv *= 500.0f;  // 4000 x 2000 texels when baked at full size
    AtlasOptions o;
    o.maxRegionSide = 100000;
    o.maxSide = 256;
    const AtlasResult capped = buildAtlas(m, pool, o);
    EXPECT_LE(capped.image.width, 256);
    EXPECT_LE(capped.image.height, 256);
    EXPECT_LT(capped.scale, 1.0);
    o.maxSide = 4096;
    o.texelBudget = texelBudgetForPixels(120, 1);  // 14400 texels
    const AtlasResult budget = buildAtlas(m, pool, o);
    EXPECT_LE(double(budget.image.width) * budget.image.height, 4.0 * 14400);  // packing slack and padding
}

TEST(Atlas, MissingImageBecomesFlatMaterialColour) {
    TexturePool pool;
    TextureEntry e;
    e.name = "nowhere.png";
    e.path = "/nonexistent/citylod/nowhere.png";
    e.exists = false;
    const int t = pool.add(e);
    const AtlasResult a = buildAtlas(quad(t), pool);
    ASSERT_EQ(a.missingTextures.size(), 1u);
    EXPECT_EQ(a.flatCells, 1u);
    // The material colour (0, 1, 0) linear is sRGB (0, 255, 0).
    const std::uint8_t* p = texelAt(a.image, a.uvs[0]);
    EXPECT_EQ(p[1], 255);
    EXPECT_EQ(p[0], 0);
}

TEST(Atlas, PatchesRepeatingOneImageShareOneRectangle) {
    // Two walls of the same facade texture, one at u 0..2 and one at u 5..7: shifting the second by 5 whole
    // periods shows the same texels, so both map into one baked 8x4 rectangle instead of two.
    TexturePool pool;
    TextureEntry e;
    e.name = "half.png";
    e.path = writeHalfImage();
    e.exists = true;
    const int t = pool.add(e);
    NodeMesh m = quad(t);
    NodeMesh second = quad(t);
    for (auto& uv : second.uvs) uv.x += 5.0f;
    for (auto& p : second.positions) p.y += 3.0;
    m.append(second);
    const AtlasResult a = buildAtlas(m, pool);
    EXPECT_EQ(a.texturedRegions, 1u);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(glm::distance(a.uvs[std::size_t(k)], a.uvs[std::size_t(k) + 4]), 0.0f, 1e-6f) << k;
}

TEST(Atlas, MipChainHalvesWithBoxFilter) {
    // 4x4 left red / right blue: level 1 is 2x2 with the same halves, level 2 (1x1) averages to purple.
    Image img = makeImage(4, 4, 3, 0);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
            img.at(x, y)[0] = x < 2 ? 255 : 0;
            img.at(x, y)[2] = x < 2 ? 0 : 255;
        }
    const std::vector<Image> levels = buildMipChain(img);
    ASSERT_EQ(levels.size(), 3u);
    EXPECT_EQ(levels[1].width, 2);
    EXPECT_EQ(levels[1].at(0, 0)[0], 255);
    EXPECT_EQ(levels[1].at(1, 1)[2], 255);
    EXPECT_EQ(levels[2].width, 1);
    EXPECT_NEAR(levels[2].at(0, 0)[0], 128, 1);
    EXPECT_NEAR(levels[2].at(0, 0)[2], 128, 1);
}

TEST(Atlas, DownscaledBakeAveragesInsteadOfAliasing) {
    // A quad repeating the red/blue image 64 times across, baked into a budget of ~16 texels across: each
    // atlas texel covers 4 repeats, so it must be the average (purple), not whichever colour a point hits.
    TexturePool pool;
    TextureEntry e;
    e.name = "half.png";
    e.path = writeHalfImage();
    e.exists = true;
    const int t = pool.add(e);
    NodeMesh m = quad(t);
    for (auto& uv : m.uvs) uv.x *= 32.0f;  // u 0..64: 256 source texels across
    AtlasOptions o;
    o.texelBudget = 16 * 4;                // 256x4 source texels -> about 16x0.25
    o.minRegionSide = 1;
    const AtlasResult a = buildAtlas(m, pool, o);
    ASSERT_EQ(a.texturedRegions, 1u);
    const glm::vec2 mid = 0.5f * (a.uvs[0] + a.uvs[2]);
    const std::uint8_t* p = texelAt(a.image, mid);
    EXPECT_NEAR(p[0], 128, 40);
    EXPECT_NEAR(p[2], 128, 40);
}
