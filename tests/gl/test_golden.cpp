// Golden-image tests: fixed cameras, tolerances (never exact pixels), plus colour statistics so that a
// broken texture path or depth test fails even if someone refreshed the golden images carelessly.

#include "GlTestContext.h"
#include "ImageCompare.h"
#include "citylod/core/GltfSceneReader.h"
#include "citylod/core/TestScenes.h"
#include "citylod/engine/Renderer.h"
#include "gl/Framebuffer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <optional>
#include <vector>

using namespace citylod;

namespace {

Image render(const Scene& scene, const Camera& camera, int width, int height, const RenderSettings& settings = {}) {
    auto fb = gl::Framebuffer::create(width, height);
    EXPECT_TRUE(fb.ok());
    auto renderer = Renderer::create();
    EXPECT_TRUE(renderer.ok()) << (renderer.ok() ? "" : renderer.error().message);
    if (!fb || !renderer) return {};
    GpuModel model = renderer->upload(scene);
    renderer->beginFrame(fb->id(), {width, height}, camera, settings);
    renderer->draw(model);
    renderer->endFrame();
    return fb->readPixels();
}

glm::ivec2 project(const Camera& c, int w, int h, const glm::dvec3& p) {
    const glm::dvec4 clip = c.projection(double(w) / h) * c.view() * glm::dvec4(p, 1.0);
    const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
    return {int((ndc.x * 0.5 + 0.5) * w), int((1.0 - (ndc.y * 0.5 + 0.5)) * h)};
}

struct PatchStats {
    glm::dvec3 mean{0.0};
    double lumaStdDev = 0.0;
};

PatchStats patch(const Image& img, glm::ivec2 centre, int radius) {
    PatchStats s;
    double sum = 0, sum2 = 0, n = 0;
    for (int y = centre.y - radius; y <= centre.y + radius; ++y)
        for (int x = centre.x - radius; x <= centre.x + radius; ++x) {
            if (x < 0 || y < 0 || x >= img.width || y >= img.height) continue;
            const std::uint8_t* p = img.at(x, y);
            s.mean += glm::dvec3(p[0], p[1], p[2]);
            const double l = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
            sum += l;
            sum2 += l * l;
            ++n;
        }
    if (n > 0) {
        s.mean /= n;
        s.lumaStdDev = std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
    }
    return s;
}

// Looks along the line from the white tower through the brick box, so the tower (drawn last) stands
// right behind the brick box: without a depth test the tower would paint over it.
Camera boxesCamera() {
    Camera c;
    c.eye = {-30.5, -22.5, 7.0};
    c.target = {-0.5, -0.5, 5.0};
    c.nearPlane = 1.0;
    c.farPlane = 200.0;
    return c;
}

constexpr int kW = 320, kH = 240;

// One renderer drawing one model frame after frame from boxesCamera() into one framebuffer, each frame
// read back: for tests of what changes between frames of the same renderer.
struct BoxesFrames {
    gl::Framebuffer fb;
    Renderer renderer;
    GpuModel model;
    static std::optional<BoxesFrames> create(const Scene& scene) {
        auto fb = gl::Framebuffer::create(kW, kH);
        auto renderer = Renderer::create();
        if (!fb || !renderer) return std::nullopt;
        GpuModel model = renderer->upload(scene);
        return BoxesFrames{std::move(*fb), std::move(*renderer), std::move(model)};
    }
    // The model drawn once per entry of `draws` (none: the sky alone).
    Image frame(const RenderSettings& settings, std::initializer_list<DrawOptions> draws) {
        renderer.beginFrame(fb.id(), {kW, kH}, boxesCamera(), settings);
        for (const DrawOptions& d : draws) renderer.draw(model, d);
        renderer.endFrame();
        return fb.readPixels();
    }
};

} // namespace

TEST(Golden, BoxesSceneMatchesGolden) {
    CITYLOD_REQUIRE_GL();
    const Image img = render(makeBoxesScene(), boxesCamera(), kW, kH);
    ASSERT_FALSE(img.empty());
    EXPECT_TRUE(test::matchesGolden(img, "boxes", test::ImageTolerance{24, 0.01, 1.5}));
}

TEST(Golden, BoxesShowTexturesAndDepthOrder) {
    CITYLOD_REQUIRE_GL();
    const Scene scene = makeBoxesScene();
    const Camera cam = boxesCamera();
    const Image textured = render(scene, cam, kW, kH);
    RenderSettings flat;
    flat.textures = false;
    const Image untextured = render(scene, cam, kW, kH, flat);
    ASSERT_FALSE(textured.empty());
    (void)writePng(test::testOutputDir() + "/boxes-textured.png", textured);
    (void)writePng(test::testOutputDir() + "/boxes-untextured.png", untextured);

    // A point on the brick box's sunlit south face, with the white tower right behind it along the
    // view ray: brick red (the material is white, so red can only come from the texture), and the tower
    // must not show through (depth test).
    const glm::ivec2 brickPixel = project(cam, kW, kH, {-6.0, -10.0, 4.5});
    const PatchStats brick = patch(textured, brickPixel, 2);
    EXPECT_GT(brick.mean.x, brick.mean.y + 30.0) << "brick face is not brick-red: texture or depth broken";
    const PatchStats brickFlat = patch(untextured, brickPixel, 2);
    EXPECT_LT(std::abs(brickFlat.mean.x - brickFlat.mean.y), 15.0) << "flat brick material should be grey";

    // Ground in front of the boxes: the checker texture gives strong local contrast; flat ground none.
    const glm::ivec2 groundPixel = project(cam, kW, kH, {-16.0, -17.0, 0.0});
    EXPECT_GT(patch(textured, groundPixel, 6).lumaStdDev, 8.0) << "ground checker texture missing";
    EXPECT_LT(patch(untextured, groundPixel, 6).lumaStdDev, 3.0);

    // The sky fills the top corners.
    const PatchStats sky = patch(textured, {5, 5}, 3);
    EXPECT_GT(sky.mean.z, sky.mean.x);
}

TEST(Golden, RailwayMatchesGoldenAndShowsTextures) {
    CITYLOD_REQUIRE_GL();
    CITYLOD_REQUIRE_SHARED_FILE(path, "gltf/railway-textured/railway.glb");
    auto scene = readGltfScene(path);
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    const int w = 480, h = 270;
    Camera cam = frameBox(scene->bounds, double(w) / h);
    const Image textured = render(*scene, cam, w, h);
    ASSERT_FALSE(textured.empty());
    EXPECT_TRUE(test::matchesGolden(textured, "railway", test::ImageTolerance{24, 0.015, 1.5}));

    RenderSettings flat;
    flat.textures = false;
    const Image untextured = render(*scene, cam, w, h, flat);
    // Every railway material is textured with a white base colour: without textures the model turns
    // uniformly grey, so the images must differ clearly and the textured one must be more colourful.
    const auto c = test::compareImages(textured, untextured, test::ImageTolerance{});
    EXPECT_GT(c.differingShare, 0.05) << c.summary();
    // Saturation where the model is (pixels that differ from a sky-only frame), not over the sky.
    const Image skyOnly = render(Scene{}, cam, w, h);
    const auto sat = [&](const Image& img) {
        double sum = 0.0, n = 0.0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const std::uint8_t* p = img.at(x, y);
                const std::uint8_t* q = skyOnly.at(x, y);
                if (std::abs(int(untextured.at(x, y)[0]) - int(q[0])) + std::abs(int(untextured.at(x, y)[2]) - int(q[2])) < 12)
                    continue;
                sum += std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]});
                n += 1.0;
            }
        return n > 0 ? sum / n : 0.0;
    };
    EXPECT_GT(sat(textured), sat(untextured) + 10.0);
}

// Mid-frame flushes (Renderer: every 10,000 triangles or 128 draws on software rasterizers, set by
// CITYLOD_FLUSH_TRIANGLES) only hand queued work to the raster threads early: a frame flushed after every
// model must look like one flushed only at the end. The boxes scene is drawn one model per primitive so
// that there is something between flushes.
TEST(Golden, FlushingMidFrameKeepsTheImage) {
    CITYLOD_REQUIRE_GL();
    const Scene scene = makeBoxesScene();
    ASSERT_GT(scene.primitives.size(), 2u);
    const auto renderWithFlushEvery = [&](const char* triangles) {
        setenv("CITYLOD_FLUSH_TRIANGLES", triangles, 1);
        auto fb = gl::Framebuffer::create(kW, kH);
        auto renderer = Renderer::create();
        unsetenv("CITYLOD_FLUSH_TRIANGLES");
        EXPECT_TRUE(fb.ok() && renderer.ok());
        if (!fb || !renderer) return Image{};
        std::vector<GpuModel> models;
        for (std::size_t i = 0; i < scene.primitives.size(); ++i) {
            Scene one = scene;
            one.primitives = {scene.primitives[i]};
            models.push_back(renderer->upload(one));
        }
        renderer->beginFrame(fb->id(), {kW, kH}, boxesCamera(), RenderSettings{});
        for (const GpuModel& m : models) renderer->draw(m);
        renderer->endFrame();
        return fb->readPixels();
    };
    const Image everyModel = renderWithFlushEvery("1");
    const Image atTheEnd = renderWithFlushEvery("0");
    ASSERT_FALSE(everyModel.empty());
    ASSERT_FALSE(atTheEnd.empty());
    const test::ImageComparison c = test::compareImages(everyModel, atTheEnd, test::ImageTolerance{8, 0.0005, 0.1});
    EXPECT_TRUE(c.passed) << c.summary();
}

// The renderer draws each frame with the mesh program variant its settings need (clip distances only with
// section planes, the fog's view position only with fog). One renderer switching between them frame by
// frame must give each frame the image a renderer made for it alone would: a plane that keeps the whole
// scene clips nothing, one through the middle removes half, fog tints the far ground, and a plain frame
// after all of them matches the first.
TEST(Golden, EachFrameDrawsWithTheVariantItsSettingsNeed) {
    CITYLOD_REQUIRE_GL();
    const Scene scene = makeBoxesScene();
    auto rig = BoxesFrames::create(scene);
    ASSERT_TRUE(rig);
    const auto frame = [&](const RenderSettings& settings) { return rig->frame(settings, {DrawOptions{}}); };
    RenderSettings keepAll;  // z + 100 >= 0: the whole scene (40 m across, below 30 m) is on the kept side
    keepAll.section.planes = {Plane{{0.0, 0.0, 1.0}, 100.0}};
    keepAll.section.caps = false;
    RenderSettings cutWest = keepAll;  // x >= 0: the west half goes
    cutWest.section.planes = {Plane{{1.0, 0.0, 0.0}, 0.0}};
    RenderSettings fog;
    fog.fogDensity = 0.02f;  // at 50 m: 1 - exp(-1) = 63 % horizon colour

    const Image plain = frame(RenderSettings{});
    const Image kept = frame(keepAll);
    const Image cut = frame(cutWest);
    const Image fogged = frame(fog);
    const Image plainAgain = frame(RenderSettings{});
    ASSERT_FALSE(plain.empty());

    const test::ImageTolerance same{2, 0.0, 0.01};
    const test::ImageComparison keptVsPlain = test::compareImages(kept, plain, same);
    EXPECT_TRUE(keptVsPlain.passed) << "a plane keeping everything changed the image: " << keptVsPlain.summary();
    const test::ImageComparison again = test::compareImages(plainAgain, plain, same);
    EXPECT_TRUE(again.passed) << "the plain frame after section and fog frames differs: " << again.summary();
    const test::ImageComparison cutVsPlain = test::compareImages(cut, plain, same);
    EXPECT_GT(cutVsPlain.differingShare, 0.05) << "the plane through the middle clipped nothing";
    const test::ImageComparison fogVsPlain = test::compareImages(fogged, plain, same);
    EXPECT_GT(fogVsPlain.differingShare, 0.2) << "fog did not change the image";

    // A fresh renderer drawing only the fog frame agrees with the one that switched into it.
    const Image fogAlone = render(scene, boxesCamera(), kW, kH, fog);
    const test::ImageComparison fogSame = test::compareImages(fogged, fogAlone, same);
    EXPECT_TRUE(fogSame.passed) << fogSame.summary();
}

// The plain variant lights each vertex and multiplies the light, encoded for display, by the raw texel
// (mesh.vert, GpuModelImpl.h); double-sided surfaces are drawn by the fog variant at fog 0, which decodes
// the texel and lights each fragment in linear light. The boxes are closed and flat-faced, so their back
// faces stay hidden and each face has one normal: both paths must give the same picture, up to rounding
// (the light is rounded to 8 bits in neither, the texel once in both). A wrong encoding or a lost base
// colour moves whole faces by tens of levels.
TEST(Golden, VertexLitPlainVariantMatchesPerFragmentLighting) {
    CITYLOD_REQUIRE_GL();
    const Scene scene = makeBoxesScene();
    Scene doubleSided = scene;
    for (SceneMaterial& m : doubleSided.materials) m.doubleSided = true;
    ASSERT_FALSE(doubleSided.materials.empty());
    const Image vertexLit = render(scene, boxesCamera(), kW, kH);
    const Image fragmentLit = render(doubleSided, boxesCamera(), kW, kH);
    ASSERT_FALSE(vertexLit.empty());
    const test::ImageComparison c = test::compareImages(vertexLit, fragmentLit, test::ImageTolerance{3, 0.002, 0.2});
    EXPECT_TRUE(c.passed) << c.summary();
    // And the model is there to compare: more than a tenth of the picture is boxes, not sky.
    RenderSettings noTextures;
    noTextures.textures = false;
    const Image flat = render(scene, boxesCamera(), kW, kH, noTextures);
    EXPECT_GT(test::compareImages(flat, vertexLit, test::ImageTolerance{8, 0.0, 100.0}).differingShare, 0.02)
        << "the textures did not show";
}

// The same with the brick boxes' UVs all on one point, so every brick triangle is point-UV and drawn with
// its vertex colour (TextureLevels.h): the plain variant multiplies that colour by the vertex light before
// interpolating (mesh.vert vColor), the fog variant lights it per fragment. A colour left unlit, or lit
// twice, moves the brick faces by tens of levels; the ground keeps sampling its checker.
TEST(Golden, VertexLitFlatColoursMatchPerFragmentLighting) {
    CITYLOD_REQUIRE_GL();
    Scene scene = makeBoxesScene();
    std::size_t pointUv = 0;
    for (MeshPrimitive& p : scene.primitives) {
        if (p.material < 0 || scene.materials[std::size_t(p.material)].name != "brick") continue;
        for (glm::vec2& uv : p.uvs) uv = glm::vec2(0.3f, 0.6f);
        pointUv += p.triangleCount();
    }
    ASSERT_GT(pointUv, 0u) << "no brick primitive in the boxes scene";
    Scene doubleSided = scene;
    for (SceneMaterial& m : doubleSided.materials) m.doubleSided = true;
    const Image vertexLit = render(scene, boxesCamera(), kW, kH);
    const Image fragmentLit = render(doubleSided, boxesCamera(), kW, kH);
    ASSERT_FALSE(vertexLit.empty());
    const test::ImageComparison c = test::compareImages(vertexLit, fragmentLit, test::ImageTolerance{3, 0.002, 0.2});
    EXPECT_TRUE(c.passed) << c.summary();
    // The flat colour shows: the brick faces are no longer the textured picture.
    const Image textured = render(makeBoxesScene(), boxesCamera(), kW, kH);
    EXPECT_GT(test::compareImages(textured, vertexLit, test::ImageTolerance{8, 0.0, 100.0}).differingShare, 0.01)
        << "the point UVs did not change the bricks";
}

// The cross-fade's screen door (DrawOptions::coverage, mesh.frag CITYLOD_SCREEN_DOOR): two draws of
// one model whose coverages sum to 1, one of them the complement, keep disjoint pixel sets that
// together are every pixel, so they compose the opaque image; one draw alone at coverage 1/4 keeps
// about a quarter of the model's pixels and shows the sky through the rest.
TEST(Golden, ComplementaryScreenDoorsComposeTheOpaqueImage) {
    CITYLOD_REQUIRE_GL();
    auto rig = BoxesFrames::create(makeBoxesScene());
    ASSERT_TRUE(rig);
    const auto frame = [&](std::initializer_list<DrawOptions> draws) { return rig->frame(RenderSettings{}, draws); };
    DrawOptions in, out;
    in.coverage = 0.25f;
    out.coverage = 0.75f;
    out.complement = true;
    const Image opaque = frame({DrawOptions{}});
    const Image composed = frame({in, out});
    const Image composedOtherOrder = frame({out, in});
    const Image quarter = frame({in});
    const Image sky = frame({});
    const Image opaqueAgain = frame({DrawOptions{}});
    ASSERT_FALSE(opaque.empty());

    const test::ImageTolerance same{2, 0.0, 0.001};
    EXPECT_TRUE(test::compareImages(composed, opaque, same).passed) << test::compareImages(composed, opaque, same).summary();
    EXPECT_TRUE(test::compareImages(composedOtherOrder, opaque, same).passed);
    EXPECT_TRUE(test::compareImages(opaqueAgain, opaque, same).passed) << "an opaque draw after screen doors differs";
    // Pixels the model covers (they differ from the empty frame), and of those the ones the quarter kept.
    std::size_t covered = 0, kept = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            const auto differs = [&](const Image& a, const Image& b) {
                for (int c = 0; c < 3; ++c)
                    if (std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c])) > 8) return true;
                return false;
            };
            if (!differs(opaque, sky)) continue;
            ++covered;
            if (!differs(quarter, sky)) continue;
            ++kept;
            EXPECT_FALSE(differs(quarter, opaque)) << "a kept pixel is not the opaque one at " << x << "," << y;
        }
    ASSERT_GT(covered, std::size_t(kW * kH / 10));
    // Pixels behind others keep the farther box where the nearer one was discarded, so a bit over 1/4.
    EXPECT_NEAR(double(kept) / double(covered), 0.25, 0.05);
}
