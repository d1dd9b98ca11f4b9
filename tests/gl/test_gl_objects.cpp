#include "GlTestContext.h"
#include "citylod/core/TestScenes.h"
#include "citylod/engine/Renderer.h"
#include "gl/Buffer.h"
#include "gl/Framebuffer.h"
#include "gl/Program.h"
#include "gl/Texture.h"
#include "gl/TimerQuery.h"
#include "render/GpuModelImpl.h"

#include <gtest/gtest.h>

#include <array>

using namespace citylod;

TEST(GlObjects, BufferHoldsWhatWasUploaded) {
    CITYLOD_REQUIRE_GL();
    const std::array<float, 4> data{1.0f, 2.0f, 3.0f, 4.0f};
    auto b = gl::Buffer::fromSpan(std::span<const float>(data));
    ASSERT_NE(b.id(), 0u);
    EXPECT_EQ(b.size(), sizeof data);
    std::array<float, 4> back{};
    glGetNamedBufferSubData(b.id(), 0, sizeof back, back.data());
    EXPECT_EQ(back, data);
    const std::array<float, 1> patch{9.0f};
    b.update(sizeof(float), std::as_bytes(std::span(patch)));
    glGetNamedBufferSubData(b.id(), 0, sizeof back, back.data());
    EXPECT_EQ(back[1], 9.0f);
}

TEST(GlObjects, MovedFromObjectsOwnNothing) {
    // Move-only ownership: after a move exactly one owner deletes the name.
    CITYLOD_REQUIRE_GL();
    auto a = gl::Buffer::create({}, 16);
    const GLuint id = a.id();
    gl::Buffer b = std::move(a);
    EXPECT_EQ(a.id(), 0u);  // NOLINT(bugprone-use-after-move): checking the moved-from state is the point
    EXPECT_EQ(b.id(), id);
    EXPECT_TRUE(glIsBuffer(id));
    { gl::Buffer c = std::move(b); }
    EXPECT_FALSE(glIsBuffer(id));  // deleted once, by the last owner
}

TEST(GlObjects, TextureHasAFullMipChain) {
    CITYLOD_REQUIRE_GL();
    const Image img = makeImage(64, 16, 3, 128);
    auto t = gl::Texture::fromImage(img);
    ASSERT_NE(t.id(), 0u);
    EXPECT_EQ(t.levels(), 7);  // 64, 32, 16, 8, 4, 2, 1
    GLint w = 0;
    glGetTextureLevelParameteriv(t.id(), 6, GL_TEXTURE_WIDTH, &w);
    EXPECT_EQ(w, 1);
}

TEST(GlObjects, CpuMipChainAveragesInLinearLight) {
    // No GL needed: the chain a streaming worker builds. A 4x2 RGB image with black and white columns
    // alternating: level 1 (2x1) averages one black and one white texel per 2x2 block. In linear light
    // that is 0.5, which sRGB-encodes to 188 (a gamma-naive average would give 128, too dark), and
    // alpha (255 everywhere) stays 255. Level 2 is 1x1 (max(1, floor(size / 2))), and the chain ends there.
    Image img = makeImage(4, 2, 3, 0);
    for (int y = 0; y < 2; ++y)
        for (int x = 1; x < 4; x += 2) img.at(x, y)[0] = img.at(x, y)[1] = img.at(x, y)[2] = 255;
    const std::vector<Image> chain = srgbMipChain(img);
    ASSERT_EQ(chain.size(), 3u);
    EXPECT_EQ(chain[0].channels, 4);
    EXPECT_EQ(chain[0].at(1, 0)[0], 255);
    EXPECT_EQ(chain[0].at(1, 0)[3], 255);
    EXPECT_EQ(chain[1].width, 2);
    EXPECT_EQ(chain[1].height, 1);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(chain[1].at(0, 0)[c], 188, 1);
    EXPECT_EQ(chain[1].at(1, 0)[3], 255);
    EXPECT_EQ(chain[2].width, 1);
    EXPECT_EQ(chain[2].height, 1);
    EXPECT_NEAR(chain[2].at(0, 0)[0], 188, 1);
    EXPECT_TRUE(srgbMipChain(Image{}).empty());
}

// The renderer's atlases hold linear^(1/2.2) instead of sRGB (GpuModelImpl.h). The expected bytes are
// round(255 * srgbToLinear(v / 255)^(1/2.2)): black and white stay, mid-grey barely moves (sRGB 128 is
// linear 0.2159, and 0.2159^(1/2.2) = 0.4981), and the darkest steps spread out, because a pure power
// curve has no linear toe (sRGB 1 is linear 0.000304, 0.000304^(1/2.2) = 0.0252, i.e. 6.4).
TEST(GlObjects, DisplayEncodingReencodesSrgbBytesAndKeepsAlpha) {
    Image img = makeImage(6, 1, 4, 0);
    const std::uint8_t srgbBytes[6] = {0, 1, 10, 128, 188, 255};
    const std::uint8_t displayBytes[6] = {0, 6, 18, 127, 187, 255};
    for (int x = 0; x < 6; ++x) {
        img.at(x, 0)[0] = img.at(x, 0)[1] = img.at(x, 0)[2] = srgbBytes[x];
        img.at(x, 0)[3] = std::uint8_t(40 * x);
    }
    encodeSrgbForDisplay(img);
    for (int x = 0; x < 6; ++x) {
        for (int c = 0; c < 3; ++c) EXPECT_EQ(img.at(x, 0)[c], displayBytes[x]) << "sRGB " << int(srgbBytes[x]);
        EXPECT_EQ(img.at(x, 0)[3], 40 * x) << "alpha is not colour and stays";
    }
}

// Renderer::prepare hands the uploader display-encoded levels: every texel of the boxes scene's atlas is
// its sRGB mip chain's texel passed through the table above (the flat colours were sampled before that).
TEST(GlObjects, PreparedAtlasesAreDisplayEncoded) {
    const Scene scene = makeBoxesScene();
    PreparedModel prepared = Renderer::prepare(scene);
    const auto& textures = prepared.impl().textures;
    ASSERT_FALSE(textures.empty());
    std::size_t source = 0;
    while (source < scene.textures.size() && scene.textures[source].image.empty()) ++source;
    ASSERT_LT(source, scene.textures.size());
    std::vector<Image> expected = srgbMipChain(scene.textures[source].image);
    ASSERT_EQ(textures[0].size(), expected.size());
    std::size_t changed = 0;
    for (std::size_t l = 0; l < expected.size(); ++l) {
        const Image srgbLevel = expected[l];
        encodeSrgbForDisplay(expected[l]);
        EXPECT_EQ(textures[0][l].pixels, expected[l].pixels) << "level " << l;
        for (std::size_t i = 0; i < srgbLevel.pixels.size(); ++i) changed += srgbLevel.pixels[i] != expected[l].pixels[i];
    }
    EXPECT_GT(changed, 0u) << "the atlas has no byte the encoding moves, so this test shows nothing";
}

TEST(GlObjects, TextureFromCpuLevelsHoldsThem) {
    CITYLOD_REQUIRE_GL();
    Image img = makeImage(8, 4, 4, 200);
    const std::vector<Image> chain = srgbMipChain(img);
    auto t = gl::Texture::fromLevels(chain);
    ASSERT_NE(t.id(), 0u);
    EXPECT_EQ(t.levels(), 4);  // 8x4, 4x2, 2x1, 1x1
    std::array<std::uint8_t, 4> texel{};
    glGetTextureImage(t.id(), 3, GL_RGBA, GL_UNSIGNED_BYTE, sizeof texel, texel.data());
    EXPECT_NEAR(texel[0], 200, 1);  // a constant image stays constant down the chain
}

TEST(GlObjects, ShaderCompileErrorNamesFileAndLine) {
    CITYLOD_REQUIRE_GL();
    auto p = gl::Program::fromSources({{GL_FRAGMENT_SHADER, "shaders/broken.frag",
                                        "#version 450 core\nout vec4 c;\nvoid main() {\n  c = undefinedThing;\n}\n"}});
    ASSERT_FALSE(p.ok());
    EXPECT_EQ(p.error().code, ErrorCode::Gl);
    EXPECT_NE(p.error().message.find("shaders/broken.frag:4:"), std::string::npos) << p.error().message;
}

// Defines go in after #version with a #line directive, so an error still names the file's own line (4),
// not that line plus the defines.
TEST(GlObjects, ShaderDefinesKeepErrorLineNumbers) {
    CITYLOD_REQUIRE_GL();
    const std::string broken = "#version 450 core\nout vec4 c;\nvoid main() {\n  c = UNDEFINED_WITHOUT_DEFINE;\n}\n";
    auto defined = gl::insertDefines(broken, "#define UNDEFINED_WITHOUT_DEFINE vec4(1.0)\n#define B 2", "b.frag");
    ASSERT_TRUE(defined.ok());
    EXPECT_TRUE(gl::Program::fromSources({{GL_FRAGMENT_SHADER, "b.frag", *defined}}).ok());
    auto other = gl::insertDefines(broken, "#define A 1\n#define B 2\n#define C 3", "b.frag");
    ASSERT_TRUE(other.ok());
    auto p = gl::Program::fromSources({{GL_FRAGMENT_SHADER, "shaders/b.frag", *other}});
    ASSERT_FALSE(p.ok());
    EXPECT_NE(p.error().message.find("shaders/b.frag:4:"), std::string::npos) << p.error().message;
    EXPECT_FALSE(gl::insertDefines("void main() {}\n", "#define A 1", "x.frag").ok());
    EXPECT_EQ(*gl::insertDefines(broken, "", "b.frag"), broken);
}

TEST(GlObjects, EmbeddedShadersCompile) {
    CITYLOD_REQUIRE_GL();
    auto mesh = gl::Program::fromEmbedded({"mesh.vert", "mesh.frag"});
    EXPECT_TRUE(mesh.ok()) << (mesh.ok() ? "" : mesh.error().message);
    // Every variant the renderer uses compiles (sections, fog and the cross-fade's screen door, in every
    // combination); each one's uniforms are live only in the variants that have it.
    for (int v = 1; v < 8; ++v) {
        std::string defines;
        if (v & 1) defines += "#define CITYLOD_SECTION_PLANES 1\n";
        if (v & 2) defines += "#define CITYLOD_FOG 1\n";
        if (v & 4) defines += "#define CITYLOD_SCREEN_DOOR 1\n";
        auto variant = gl::Program::fromEmbedded({"mesh.vert", "mesh.frag"}, defines);
        ASSERT_TRUE(variant.ok()) << defines << ": " << (variant.ok() ? "" : variant.error().message);
        EXPECT_EQ(variant->uniform("uClipCount") >= 0, (v & 1) != 0) << defines;
        EXPECT_EQ(variant->uniform("uFogDensity") >= 0, (v & 2) != 0) << defines;
        EXPECT_EQ(variant->uniform("uScreenDoor") >= 0, (v & 4) != 0) << defines;
    }
    ASSERT_TRUE(mesh.ok());
    EXPECT_LT(mesh->uniform("uFogDensity"), 0);
    EXPECT_LT(mesh->uniform("uScreenDoor"), 0);
    auto missing = gl::Program::fromEmbedded({"nope.vert"});
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.error().message.find("nope.vert"), std::string::npos);
}

TEST(GlObjects, FramebufferRejectsAbsurdSizes) {
    CITYLOD_REQUIRE_GL();
    EXPECT_FALSE(gl::Framebuffer::create(0, 10).ok());
    EXPECT_FALSE(gl::Framebuffer::create(100000, 10).ok());
    auto fb = gl::Framebuffer::create(32, 16, 4);
    ASSERT_TRUE(fb.ok()) << fb.error().message;
    glBindFramebuffer(GL_FRAMEBUFFER, fb->id());
    glViewport(0, 0, 32, 16);
    glClearColor(0.0f, 0.0f, 1.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    const Image img = fb->readPixels();  // resolves the multisampled colour first
    EXPECT_EQ(img.width, 32);
    EXPECT_EQ(img.at(5, 5)[2], 255);
}

TEST(GlObjects, TimerQueryMeasuresSomething) {
    CITYLOD_REQUIRE_GL();
    auto timer = gl::GpuTimer::create();
    for (int i = 0; i < 3; ++i) {
        timer.begin();
        glClear(GL_COLOR_BUFFER_BIT);
        timer.end();
    }
    glFinish();
    auto t = timer.collect(true);
    ASSERT_TRUE(t.has_value());
    EXPECT_GE(*t, 0.0);
    EXPECT_LT(*t, 10000.0);
}

// No GL needed: Renderer::prepare on a 64x64 texture, black but for texels (10..11, 20..21) in red. Triangle
// A (vertices 0, 1, 2) is textured; triangle B (2, 3, 4) has point UVs at the red texels' shared corner
// (11, 21) / 64, which GL would magnify from level 0 as pure red. B gets the red as a vertex colour
// (r·65536 + g·256 + b); vertex 2 is shared with A, so B gets its own copy (vertex 5) and A's keeps -1
// ("sample the texture"). A maps 64 texels over 2 m along x and (11, 21) texels over 2 m along y:
// A = [[32, 5.5], [0, 10.5]] texels per metre, RMS sqrt((1024 + 30.25 + 110.25) / 2) = 24.1. Seen at
// no more than 0.5 px/m, levels 0..2 could go (level 3: 3 texels per metre, over twice 0.5), but the
// trimmed base keeps a 32-texel side, so only level 0 goes.
TEST(PreparedModel, PointUvTrianglesGetAVertexColourAndUnneededLevelsGo) {
    Scene s;
    Image img = makeImage(64, 64, 3, 0);
    for (int y = 20; y < 22; ++y)
        for (int x = 10; x < 12; ++x) img.at(x, y)[0] = 255;
    s.textures.push_back(Texture{"t", img});
    s.materials.push_back(SceneMaterial{"m", glm::vec4(1.0f), 0, false});
    MeshPrimitive p;
    const glm::vec2 red(11.0f / 64, 21.0f / 64);
    p.positions = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {2, 2, 0}, {-2, 2, 0}};
    p.normals.assign(5, glm::vec3(0, 0, 1));
    p.uvs = {{0, 0}, {1, 0}, red, red, red};
    p.indices = {0, 1, 2, 2, 3, 4};
    p.material = 0;
    s.primitives.push_back(p);
    const PreparedModel untrimmed = Renderer::prepare(s);
    const PreparedPrimitive& g = untrimmed.impl().primitives.at(0);
    ASSERT_EQ(g.interleaved.size(), 6 * kPreparedVertexFloats) << "vertex 2 is copied for triangle B";
    // prepare() sorts triangles and renumbers vertices by first use, so find A and B by their corners.
    const auto flat = [&](std::size_t v) { return g.interleaved[v * kPreparedVertexFloats + 10]; };
    const auto x = [&](std::size_t v) { return g.interleaved[v * kPreparedVertexFloats + 0]; };
    const float kRed = float(255 << 16);
    ASSERT_EQ(g.indices.size(), 6u);
    const std::size_t a = x(g.indices[0]) + x(g.indices[1]) + x(g.indices[2]) == 2.0f ? 0 : 3, b = 3 - a;  // A: x 0+2+0
    for (int k = 0; k < 3; ++k) EXPECT_EQ(flat(g.indices[b + k]), kRed) << "triangle B's corner " << k;
    for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = g.indices[a + k];
        if (x(v) == 0.0f && g.interleaved[v * kPreparedVertexFloats + 1] == 2.0f)
            EXPECT_EQ(flat(v), -1.0f) << "triangle A's copy of vertex 2 samples the texture";
        else
            EXPECT_EQ(flat(v), -1.0f);
        for (int j = 0; j < 3; ++j) EXPECT_NE(v, g.indices[b + j]) << "triangle B uses the copy";
    }
    EXPECT_EQ(untrimmed.trimmedTextureLevels(), 0u);
    EXPECT_EQ(untrimmed.impl().textures.at(0).size(), 7u);  // 64 .. 1
    const PreparedModel trimmed = Renderer::prepare(s, 0.5);
    EXPECT_EQ(trimmed.trimmedTextureLevels(), 1u);
    EXPECT_EQ(trimmed.impl().textures.at(0).front().width, 32);
    EXPECT_EQ(trimmed.impl().textures.at(0).size(), 6u);
    EXPECT_LT(trimmed.gpuBytes(), untrimmed.gpuBytes());
}
