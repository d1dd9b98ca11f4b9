// Streamed tileset rendering (TilesetView) headless: colour-by-level golden images of the generated
// quadtree at tau = 60, 120 and 400 from one camera, backed by counting level colours in the image
// (coarser with larger tau), a corrupted tile that keeps its parent drawn, and conformance tilesets.
#include "GlTestContext.h"
#include "ImageCompare.h"
#include "TestTileset.h"
#include "citylod/engine/Renderer.h"
#include "citylod/engine/TilesetView.h"
#include "gl/Framebuffer.h"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

using namespace citylod;
using namespace citylod::test;

namespace {

constexpr int kW = 320, kH = 240;

std::filesystem::path tilesetDir(const std::string& name, const TestTilesetOptions& o = {}) {
    const auto dir = std::filesystem::path(testOutputDir()) / name;
    std::filesystem::remove_all(dir);
    auto ts = writeTestTileset(dir, o);
    EXPECT_TRUE(ts.ok()) << (ts.ok() ? "" : ts.error().message);
    return dir;
}

// The block (world centre about (532, -268, 15)) seen from the south, high enough to see every roof.
Camera blockCamera() {
    Camera c;
    c.eye = {553.6, -377.4, 82.6};
    c.target = {532.0, -268.0, 12.0};
    c.nearPlane = 1.0;
    c.farPlane = 1000.0;
    return c;
}

RenderSettings greySky() {
    RenderSettings s;  // neutral sky, so only tiles carry saturated colour
    s.horizonColor = s.zenithColor = glm::vec3(0.5f);
    return s;
}

struct Rendered {
    Image image;
    TilesetFrameStats stats;
    std::vector<std::string> failures;
    bool settled = false;
};

// Frames until the view's selection is complete (at most 60 s); false if it never was.
bool frameUntilSettled(TilesetView& view, unsigned framebuffer, const Camera& camera, const RenderSettings& settings) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < end) {
        view.frame(framebuffer, {kW, kH}, camera, settings);
        if (view.settled()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
}

// Frames until the selection is complete (every wanted node resident, nothing in flight), then
// `extraFrames` more (the last one is returned).
Rendered renderSettled(const std::filesystem::path& tileset, const TilesetViewOptions& options, const Camera& camera,
                       const RenderSettings& settings = greySky(), int extraFrames = 1) {
    Rendered r;
    auto fb = gl::Framebuffer::create(kW, kH);
    auto renderer = Renderer::create();
    EXPECT_TRUE(fb.ok() && renderer.ok());
    if (!fb || !renderer) return r;
    auto view = TilesetView::open(tileset, *renderer, options);
    EXPECT_TRUE(view.ok()) << (view.ok() ? "" : view.error().message);
    if (!view) return r;
    r.settled = frameUntilSettled(**view, fb->id(), camera, settings);
    for (int i = 0; i < extraFrames; ++i) r.stats = (*view)->frame(fb->id(), {kW, kH}, camera, settings);
    r.image = fb->readPixels();
    r.failures = (*view)->streamer().failures();
    return r;
}

// Pixels per level colour: hue within 25 degrees of a palette entry and clearly saturated.
std::array<std::size_t, kLevelPaletteSize> levelPixels(const Image& img) {
    std::array<double, kLevelPaletteSize> hues{};
    for (int l = 0; l < kLevelPaletteSize; ++l) {
        const glm::vec3 c = levelColor(l);
        const float mx = std::max({c.x, c.y, c.z}), mn = std::min({c.x, c.y, c.z});
        float h = mx == c.x ? std::fmod((c.y - c.z) / (mx - mn), 6.0f) : mx == c.y ? (c.z - c.x) / (mx - mn) + 2 : (c.x - c.y) / (mx - mn) + 4;
        hues[std::size_t(l)] = std::fmod(double(h) * 60.0 + 360.0, 360.0);
    }
    std::array<std::size_t, kLevelPaletteSize> count{};
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const std::uint8_t* p = img.at(x, y);
            const double r = p[0] / 255.0, g = p[1] / 255.0, b = p[2] / 255.0;
            const double mx = std::max({r, g, b}), mn = std::min({r, g, b});
            if (mx <= 0.05 || (mx - mn) / mx < 0.35) continue;
            double h = mx == r ? std::fmod((g - b) / (mx - mn), 6.0) : mx == g ? (b - r) / (mx - mn) + 2 : (r - g) / (mx - mn) + 4;
            h = std::fmod(h * 60.0 + 360.0, 360.0);
            int best = -1;
            double bestD = 25.0;
            for (int l = 0; l < kLevelPaletteSize; ++l) {
                double d = std::abs(h - hues[std::size_t(l)]);
                d = std::min(d, 360.0 - d);
                if (d < bestD) {
                    bestD = d;
                    best = l;
                }
            }
            if (best >= 0) ++count[std::size_t(best)];
        }
    return count;
}

double meanLevel(const std::array<std::size_t, kLevelPaletteSize>& c) {
    double sum = 0, n = 0;
    for (int l = 0; l < 3; ++l) {
        sum += double(l) * double(c[std::size_t(l)]);
        n += double(c[std::size_t(l)]);
    }
    return n > 0 ? sum / n : -1.0;
}

TilesetViewOptions levelView(double tau) {
    TilesetViewOptions o;
    o.lod.pixelThreshold = tau;
    o.debug = DebugView::Level;
    return o;
}

} // namespace

TEST(TilesetRender, ColourByLevelIsCoarserWithLargerTau) {
    CITYLOD_REQUIRE_GL();
    const auto dir = tilesetDir("tileset-levels");
    const ImageTolerance tol{24, 0.02, 3.0, 256};
    double previousMean = -1.0;
    std::size_t previousTriangles = ~std::size_t(0);
    for (const double tau : {60.0, 120.0, 400.0}) {
        SCOPED_TRACE("tau " + std::to_string(tau));
        const Rendered r = renderSettled(dir, levelView(tau), blockCamera());
        ASSERT_TRUE(r.settled);
        ASSERT_FALSE(r.image.empty());
        EXPECT_TRUE(r.failures.empty());
        EXPECT_TRUE(matchesGolden(r.image, "tileset_level_tau" + std::to_string(int(tau)), tol));
        const auto px = levelPixels(r.image);
        const std::size_t coloured = px[0] + px[1] + px[2];
        ASSERT_GT(coloured, std::size_t(kW * kH / 10)) << "the block should fill a good part of the image";
        // The level the selector drew dominates the image; levels it did not draw are absent.
        const auto& perLevel = r.stats.nodesPerLevel;
        for (int l = 0; l < 3; ++l) {
            if (perLevel[std::size_t(l)] == 0) {
                EXPECT_LT(px[std::size_t(l)], coloured / 100) << "level " << l << " colour without a drawn node";
            } else {
                EXPECT_GT(px[std::size_t(l)], coloured / 50) << "level " << l << " drawn but not visible";
            }
        }
        const double mean = meanLevel(px);
        EXPECT_GT(mean, previousMean) << "larger tau must render coarser";
        EXPECT_LE(r.stats.render.triangles, previousTriangles);
        previousMean = mean;
        previousTriangles = r.stats.render.triangles;
        if (tau == 60.0) {
            EXPECT_EQ(perLevel[0], 16u);
        }
        if (tau == 400.0) {
            EXPECT_EQ(perLevel[2], 1u);
            EXPECT_EQ(r.stats.drawnNodes, 1u);
        }
    }
}

TEST(TilesetRender, CorruptTileKeepsItsParentDrawn) {
    CITYLOD_REQUIRE_GL();
    const auto dir = tilesetDir("tileset-corrupt", {.corruptLeaf = 5});
    const Rendered r = renderSettled(dir, levelView(60.0), blockCamera());
    ASSERT_TRUE(r.settled) << "a failed tile must not keep the selection waiting";
    ASSERT_EQ(r.failures.size(), 1u);
    EXPECT_NE(r.failures[0].find("L0_5.glb"), std::string::npos) << r.failures[0];
    // Leaf 5 lives in quadrant 0 (with leaves 0, 1, 4): that quadrant's level-1 node is drawn instead of
    // its four leaves, the other twelve leaves are drawn as usual. No holes: no sky where the block is.
    EXPECT_EQ(r.stats.nodesPerLevel[1], 1u);
    EXPECT_EQ(r.stats.nodesPerLevel[0], 12u);
    const auto px = levelPixels(r.image);
    EXPECT_GT(px[1], std::size_t(200));
    EXPECT_GT(px[0], px[1]);
}

TEST(TilesetRender, DebugViewsDrawBoundsAndWireframe) {
    CITYLOD_REQUIRE_GL();
    const auto dir = tilesetDir("tileset-debug");
    TilesetViewOptions o = levelView(120.0);
    const Rendered shaded = renderSettled(dir, o, blockCamera());
    o.debug = DebugView::Bounds;
    const Rendered bounds = renderSettled(dir, o, blockCamera());
    o.debug = DebugView::Wireframe;
    const Rendered wire = renderSettled(dir, o, blockCamera());
    ASSERT_FALSE(shaded.image.empty() || bounds.image.empty() || wire.image.empty());
    // Bounds: same nodes, plus one line batch; level-1 boxes are drawn in green over untinted geometry.
    EXPECT_EQ(bounds.stats.drawnNodes, shaded.stats.drawnNodes);
    EXPECT_GT(bounds.stats.render.draws, shaded.stats.render.draws);
    EXPECT_GT(levelPixels(bounds.image)[1], std::size_t(100)) << "level-1 box edges";
    // Wireframe: edges only, so most of the block area shows the (grey) sky through it.
    const auto shadedPx = levelPixels(shaded.image);
    std::size_t grey = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) grey += wire.image.at(x, y)[0] == shaded.image.at(0, 0)[0];
    EXPECT_GT(grey, std::size_t(kW * kH) - (shadedPx[0] + shadedPx[1] + shadedPx[2]) / 2);
    EXPECT_TRUE(matchesGolden(bounds.image, "tileset_bounds_tau120", {24, 0.03, 3.0, 256}));
}

TEST(TilesetRender, ConformanceTilesetWithGltfContent) {
    CITYLOD_REQUIRE_GL();
    CITYLOD_REQUIRE_SHARED_FILE(file, "conformance/3dtiles-validator/tilesets/validTilesetWithValidGltf.json");
    // A single triangle in a unit box: seen from +x/-y/+z after the y-up -> z-up turn of glTF content.
    Camera c;
    c.eye = {2.5, -2.0, 2.0};
    c.target = {0.5, 0.0, 0.5};
    c.nearPlane = 0.05;
    c.farPlane = 50.0;
    RenderSettings s = greySky();
    s.cullBackFaces = false;
    const Rendered r = renderSettled(file, TilesetViewOptions{}, c, s);
    ASSERT_TRUE(r.settled);
    EXPECT_TRUE(r.failures.empty()) << r.failures.front();
    EXPECT_EQ(r.stats.drawnNodes, 1u);
    EXPECT_EQ(r.stats.render.triangles, 1u);
    std::size_t lit = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) lit += std::abs(int(r.image.at(x, y)[0]) - int(r.image.at(0, 0)[0])) > 20;
    EXPECT_GT(lit, std::size_t(500)) << "the triangle covers part of the image";
}

TEST(TilesetRender, ConformanceTilesetWithGlbContent) {
    CITYLOD_REQUIRE_GL();
    // The validator's only valid* tileset with GLB content; its GLB's header length field is wrong (a
    // validator error), but the content itself is intact, and core's reader accepts it.
    CITYLOD_REQUIRE_SHARED_FILE(file, "conformance/3dtiles-validator/tilesets/validTilesetWithGlbWithErrors.json");
    Camera c;
    c.eye = {2.5, -2.0, 2.0};
    c.target = {0.5, 0.0, 0.5};
    c.nearPlane = 0.05;
    c.farPlane = 50.0;
    RenderSettings s = greySky();
    s.cullBackFaces = false;
    const Rendered r = renderSettled(file, TilesetViewOptions{}, c, s);
    ASSERT_TRUE(r.settled) << "frames go on";
    EXPECT_TRUE(r.failures.empty()) << r.failures.front();
    EXPECT_EQ(r.stats.drawnNodes, 1u);
    EXPECT_EQ(r.stats.render.triangles, 1u);
    std::size_t lit = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) lit += std::abs(int(r.image.at(x, y)[0]) - int(r.image.at(0, 0)[0])) > 20;
    EXPECT_GT(lit, std::size_t(500)) << "the triangle covers part of the image";
}

// Occlusion culling (TilesetView.h, OcclusionBuffer.h) must only leave out what cannot be seen. The eye
// stands 3 m south of the south face of building 1 (row 0, 10 m wide, at least 8 m tall) at 4 m height,
// looking north: with a 45-degree field of view that face fills the whole image, so every other tile in
// the frustum is behind it. So: the same image as without culling, fewer triangles, and hidden nodes.
TEST(TilesetRender, OcclusionCullingHidesTilesBehindAWallAndKeepsTheImage) {
    CITYLOD_REQUIRE_GL();
    const auto dir = std::filesystem::path(testOutputDir()) / "tileset-occlusion";
    std::filesystem::remove_all(dir);
    auto ts = writeTestTileset(dir);
    ASSERT_TRUE(ts.ok()) << ts.error().message;
    const Box3& front = ts->leafWorldBoxes.at(1);
    Camera c;
    c.eye = {front.center().x, front.min.y - 3.0, front.min.z + 4.0};
    c.target = {front.center().x, front.min.y + 200.0, front.min.z + 4.0};
    c.nearPlane = 0.5;
    c.farPlane = 1000.0;
    TilesetViewOptions on, off;
    on.lod.pixelThreshold = off.lod.pixelThreshold = 60.0;
    off.occlusionCulling = false;
    // 20 frames after settling: a frame that hid under a tenth of the triangles (while coarse tiles were
    // all there was) rests culling for 15 frames; the probe after that finds the wall and culls again.
    const Rendered culled = renderSettled(dir, on, c, greySky(), 20), plain = renderSettled(dir, off, c);
    ASSERT_TRUE(culled.settled && plain.settled);
    ASSERT_FALSE(culled.image.empty());
    const ImageComparison cmp = compareImages(culled.image, plain.image, ImageTolerance{8, 0.0005, 0.2, 256});
    EXPECT_TRUE(cmp.passed) << cmp.summary();
    EXPECT_EQ(plain.stats.occludedNodes, 0u);
    EXPECT_GT(culled.stats.occludedNodes, 0u);
    EXPECT_LT(culled.stats.render.triangles, plain.stats.render.triangles);
    EXPECT_EQ(culled.stats.drawnNodes, plain.stats.drawnNodes) << "culling must not change the selection";

    // Every triangle of the selection is either drawn once, left out as facing away, or counted as
    // hidden (a leaf drawn in both passes, or one dropped without being counted, would break this).
    EXPECT_EQ(culled.stats.render.triangles + culled.stats.render.backFacingTriangles + culled.stats.occludedTriangles,
              plain.stats.render.triangles + plain.stats.render.backFacingTriangles);

    // From above (the level test's camera) nothing is hidden: every drawn node keeps pixels.
    const Rendered high = renderSettled(dir, on, blockCamera());
    EXPECT_EQ(high.stats.occludedNodes, 0u);
}

TEST(TilesetRender, OcclusionCullingDrawsOnlyTheSeenPartsOfATile) {
    // One tile drawn (a threshold so large that the root is never refined), seen from the street in front
    // of its nearest building: that building keeps pixels, so the tile is not hidden, but the buildings
    // behind it are, and only the occludee-tree leaves (OccludeeTree.h) that can be seen are drawn.
    CITYLOD_REQUIRE_GL();
    const auto dir = std::filesystem::path(testOutputDir()) / "tileset-occlusion-parts";
    std::filesystem::remove_all(dir);
    TestTilesetOptions rootBuildings;
    rootBuildings.rootHoldsBuildings = true;  // 16 buildings in one tile: 192 triangles, 8 x 8 columns at most
    auto ts = writeTestTileset(dir, rootBuildings);
    ASSERT_TRUE(ts.ok()) << ts.error().message;
    const Box3& front = ts->leafWorldBoxes.at(1);
    Camera c;
    c.eye = {front.center().x, front.min.y - 3.0, front.min.z + 4.0};
    c.target = {front.center().x, front.min.y + 200.0, front.min.z + 4.0};
    c.nearPlane = 0.5;
    c.farPlane = 1000.0;
    TilesetViewOptions on, off;
    on.lod.pixelThreshold = off.lod.pixelThreshold = 1e9;
    off.occlusionCulling = false;
    const Rendered culled = renderSettled(dir, on, c, greySky(), 20), plain = renderSettled(dir, off, c);
    ASSERT_TRUE(culled.settled && plain.settled);
    ASSERT_EQ(plain.stats.drawnNodes, 1u);
    ASSERT_EQ(culled.stats.drawnNodes, 1u);
    EXPECT_EQ(culled.stats.occludedNodes, 0u) << "the front building is seen";
    EXPECT_LT(culled.stats.render.triangles, plain.stats.render.triangles);
    EXPECT_GT(culled.stats.occludedTriangles, 0u);
    EXPECT_EQ(culled.stats.render.triangles + culled.stats.render.backFacingTriangles + culled.stats.occludedTriangles,
              plain.stats.render.triangles + plain.stats.render.backFacingTriangles);
    const ImageComparison cmp = compareImages(culled.image, plain.image, ImageTolerance{8, 0.0005, 0.2, 256});
    EXPECT_TRUE(cmp.passed) << cmp.summary();
}

TEST(TilesetRender, OcclusionProbesThinOutWhileTheyFindNothing) {
    // From above nothing is hidden, so every probe (a frame with a depth read-back) finds under a tenth
    // of the triangles hidden and culling rests: 15 frames, then 30, 60 and 120 at most. Over 400 frames
    // that is about 6 probes (1, 17, 48, 109, 230, 351); with a fixed 15-frame rest it would be 25.
    CITYLOD_REQUIRE_GL();
    const auto dir = std::filesystem::path(testOutputDir()) / "tileset-probes";
    std::filesystem::remove_all(dir);
    auto ts = writeTestTileset(dir);
    ASSERT_TRUE(ts.ok()) << ts.error().message;
    auto fb = gl::Framebuffer::create(kW, kH);
    auto renderer = Renderer::create();
    ASSERT_TRUE(fb.ok() && renderer.ok());
    TilesetViewOptions options;
    options.lod.pixelThreshold = 60.0;
    auto view = TilesetView::open(dir, *renderer, options);
    ASSERT_TRUE(view.ok()) << view.error().message;
    ASSERT_TRUE(frameUntilSettled(**view, fb->id(), blockCamera(), greySky()));
    int probes = 0;
    for (int i = 0; i < 400; ++i) {
        const TilesetFrameStats& st = (*view)->frame(fb->id(), {kW, kH}, blockCamera(), greySky());
        EXPECT_EQ(st.occludedNodes, 0u);
        probes += st.occlusionMs > 0.0;
    }
    EXPECT_GE(probes, 2);
    EXPECT_LE(probes, 9);
}

TEST(TilesetRender, BackFacingClassesLeftOutKeepTheImage) {
    // The sixteen buildings in one tile (192 triangles: boxes with floors), seen obliquely from above:
    // every floor and the walls turned away face away from the eye. Leaving out the facing classes that
    // provably face away (FacingClasses.h) must leave the image as back-face culling alone draws it, hand
    // GL fewer triangles, and account for every triangle of the tile (drawn or left out).
    CITYLOD_REQUIRE_GL();
    const auto dir = std::filesystem::path(testOutputDir()) / "tileset-facing";
    std::filesystem::remove_all(dir);
    TestTilesetOptions rootBuildings;
    rootBuildings.rootHoldsBuildings = true;
    auto ts = writeTestTileset(dir, rootBuildings);
    ASSERT_TRUE(ts.ok()) << ts.error().message;
    TilesetViewOptions view;
    view.lod.pixelThreshold = 1e9;  // the root only
    view.occlusionCulling = false;
    RenderSettings skip = greySky(), keep = greySky();
    keep.skipBackFacingClasses = false;
    const Rendered cut = renderSettled(dir, view, blockCamera(), skip), whole = renderSettled(dir, view, blockCamera(), keep);
    ASSERT_TRUE(cut.settled && whole.settled);
    ASSERT_EQ(cut.stats.drawnNodes, 1u);
    EXPECT_EQ(whole.stats.render.backFacingTriangles, 0u);
    EXPECT_EQ(whole.stats.render.triangles, 192u);
    // At least the sixteen floors (two triangles each) go; at most the half of the faces turned away.
    EXPECT_GE(cut.stats.render.backFacingTriangles, 32u);
    EXPECT_LE(cut.stats.render.backFacingTriangles, 96u);
    EXPECT_EQ(cut.stats.render.triangles + cut.stats.render.backFacingTriangles, whole.stats.render.triangles);
    const ImageComparison cmp = compareImages(cut.image, whole.image, ImageTolerance{8, 0.0005, 0.2, 256});
    EXPECT_TRUE(cmp.passed) << cmp.summary();
    // Without back-face culling nothing may be left out (the back faces are drawn).
    RenderSettings twoSided = greySky();
    twoSided.cullBackFaces = false;
    const Rendered all = renderSettled(dir, view, blockCamera(), twoSided);
    EXPECT_EQ(all.stats.render.backFacingTriangles, 0u);
    EXPECT_EQ(all.stats.render.triangles, 192u);
}

namespace {

// Red roofs: the textured tileset's roofs sample the red texels at one point (TestTilesetOptions::textured).
std::size_t redPixels(const Image& img) {
    std::size_t n = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const std::uint8_t* p = img.at(x, y);
            n += p[0] > 120 && p[0] > 2 * p[1] && p[0] > 2 * p[2];
        }
    return n;
}

TilesetViewOptions texturedView(double tau, bool trim) {
    TilesetViewOptions o;
    o.lod.pixelThreshold = tau;
    o.trimTextures = trim;
    return o;
}

bool settle(TilesetView& view, const gl::Framebuffer& fb, const Camera& camera) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < end) {
        view.frame(fb.id(), {kW, kH}, camera, greySky());
        if (view.settled()) {
            view.frame(fb.id(), {kW, kH}, camera, greySky());
            return true;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
}

} // namespace

// Inner tiles are never drawn larger than tau allows, so their textures' finest levels can be left out
// (TextureLevels.h) without changing the image: the tileset's side faces repeat a 512-texel 2-texel
// checker 16 times (141-296 texels per metre on the inner tiles, which tau = 120 draws at no more than
// 2.2-4.1 pixels per metre), so four levels go and the resident bytes drop. The roofs sample two red
// texels at one point: GL magnifies level 0 there whatever the distance, and level 1 already mixes in
// the checker, so the red survives only because such triangles are drawn with a vertex colour.
TEST(TilesetRender, TextureLevelsLeftOutByScreenNeedKeepTheImage) {
    CITYLOD_REQUIRE_GL();
    TestTilesetOptions o;
    o.textured = true;
    const auto dir = tilesetDir("tileset-textured", o);
    const Rendered full = renderSettled(dir, texturedView(120.0, false), blockCamera());
    const Rendered trimmed = renderSettled(dir, texturedView(120.0, true), blockCamera());
    ASSERT_TRUE(full.settled && trimmed.settled);
    EXPECT_TRUE(full.failures.empty() && trimmed.failures.empty());
    ASSERT_GT(full.stats.drawnNodes - full.stats.nodesPerLevel[0], 0u) << "no inner tile drawn: nothing to trim";
    EXPECT_LT(double(trimmed.stats.residentBytes), 0.8 * double(full.stats.residentBytes));
    const std::size_t red = redPixels(full.image);
    EXPECT_GT(red, std::size_t(kW * kH / 50)) << "the roofs should show red";
    EXPECT_GT(double(redPixels(trimmed.image)), 0.98 * double(red)) << "trimmed roofs lost their colour";
    const ImageComparison cmp = compareImages(trimmed.image, full.image, ImageTolerance{16, 0.002, 0.5, 256});
    EXPECT_TRUE(cmp.passed) << cmp.summary();
}

// A larger tau lets inner tiles grow on screen past the bound they were trimmed for: they are refreshed
// in place (TileStreamer::refresh) and end up with the bytes of an untrimmed copy, and the image is that
// of a view opened at the new tau. At tau = 400 in this 240-pixel view the bound is unbounded (a tile may
// come near the whole view), so every refreshed tile gets its full chain.
TEST(TilesetRender, RaisingTauRefreshesTrimmedTiles) {
    CITYLOD_REQUIRE_GL();
    TestTilesetOptions o;
    o.textured = true;
    const auto dir = tilesetDir("tileset-textured-refresh", o);
    auto fb = gl::Framebuffer::create(kW, kH);
    auto renderer = Renderer::create();
    ASSERT_TRUE(fb.ok() && renderer.ok());
    auto untrimmed = TilesetView::open(dir, *renderer, texturedView(120.0, false));
    auto view = TilesetView::open(dir, *renderer, texturedView(120.0, true));
    ASSERT_TRUE(untrimmed.ok() && view.ok());
    ASSERT_TRUE(settle(**untrimmed, *fb, blockCamera()));
    ASSERT_TRUE(settle(**view, *fb, blockCamera()));
    const std::size_t trimmedBytes = (*view)->streamer().stats().residentBytes;
    (*view)->setOptions(texturedView(400.0, true));
    ASSERT_TRUE(settle(**view, *fb, blockCamera()));
    const Image refreshedImage = fb->readPixels();
    const StreamStats& ss = (*view)->streamer().stats();
    EXPECT_GT(ss.refreshedTotal, 0u);
    EXPECT_EQ(ss.refreshing, 0u);
    EXPECT_GT(ss.residentBytes, trimmedBytes);
    std::size_t compared = 0;
    for (std::uint32_t n = 0; n < (*view)->lodTree().nodes.size(); ++n) {
        if ((*view)->streamer().residency()[n] != TileState::Resident ||
            (*untrimmed)->streamer().residency()[n] != TileState::Resident)
            continue;
        EXPECT_EQ((*view)->streamer().nodeBytes(n), (*untrimmed)->streamer().nodeBytes(n)) << "node " << n;
        ++compared;
    }
    EXPECT_GT(compared, 4u);
    const Rendered fresh = renderSettled(dir, texturedView(400.0, true), blockCamera());
    ASSERT_TRUE(fresh.settled);
    const ImageComparison cmp = compareImages(refreshedImage, fresh.image, ImageTolerance{16, 0.002, 0.5, 256});
    EXPECT_TRUE(cmp.passed) << cmp.summary();
}

// Cross-fade (TilesetViewOptions::crossFadeFrames, CrossFade.h): raising tau from 60 to 400 coarsens the
// 16 leaves into the root in one frame. With a 4-frame fade the leaves stay drawn for three frames with
// the complementary screen door, so those frames show both level colours (level 0 and 2) dithered
// together and no more sky than the frames before and after; then the image is the plain tau = 400 one.
TEST(TilesetRender, CrossFadeDissolvesACoarseningWithoutHoles) {
    CITYLOD_REQUIRE_GL();
    const auto dir = tilesetDir("tileset-crossfade");
    TilesetViewOptions fine = levelView(60.0);
    fine.crossFadeFrames = 4;
    auto fb = gl::Framebuffer::create(kW, kH);
    auto renderer = Renderer::create();
    ASSERT_TRUE(fb.ok() && renderer.ok());
    auto view = TilesetView::open(dir, *renderer, fine);
    ASSERT_TRUE(view.ok()) << view.error().message;
    ASSERT_TRUE(frameUntilSettled(**view, fb->id(), blockCamera(), greySky()));
    // Streaming refined the view while it loaded; those switches fade too, for 4 frames at most.
    for (int i = 0; i < 4; ++i) (*view)->frame(fb->id(), {kW, kH}, blockCamera(), greySky());
    const TilesetFrameStats before = (*view)->frame(fb->id(), {kW, kH}, blockCamera(), greySky());
    ASSERT_EQ(before.fadingOut, 0u);
    const auto beforePx = levelPixels(fb->readPixels());
    const std::size_t colouredBefore = beforePx[0] + beforePx[1] + beforePx[2];

    TilesetViewOptions coarse = fine;
    coarse.lod.pixelThreshold = 400.0;
    (*view)->setOptions(coarse);
    std::vector<TilesetFrameStats> fade;
    std::vector<std::array<std::size_t, kLevelPaletteSize>> px;
    for (int i = 0; i < 200 && fade.size() < 3; ++i) {  // the root is resident (ancestors are preloaded)
        const TilesetFrameStats s = (*view)->frame(fb->id(), {kW, kH}, blockCamera(), greySky());
        if (s.fadingOut == 0) continue;
        fade.push_back(s);
        px.push_back(levelPixels(fb->readPixels()));
    }
    ASSERT_EQ(fade.size(), 3u) << "the coarsening did not fade";
    const TilesetFrameStats after = (*view)->frame(fb->id(), {kW, kH}, blockCamera(), greySky());
    const Image afterImage = fb->readPixels();
    EXPECT_EQ(after.fadingOut, 0u);
    EXPECT_EQ(after.fadingIn, 0u);
    EXPECT_EQ(after.drawnNodes, 1u);
    const auto afterPx = levelPixels(afterImage);
    const std::size_t colouredAfter = afterPx[0] + afterPx[1] + afterPx[2];
    for (std::size_t k = 0; k < fade.size(); ++k) {
        SCOPED_TRACE("fade frame " + std::to_string(k + 1));
        EXPECT_EQ(fade[k].fadingOut, 16u);
        EXPECT_EQ(fade[k].fadingIn, 1u);
        const std::size_t coloured = px[k][0] + px[k][1] + px[k][2];
        EXPECT_GT(px[k][0], coloured / 10) << "the leaves (level 0) should still show";
        EXPECT_GT(px[k][2], coloured / 10) << "the root (level 2) should already show";
        EXPECT_GE(double(coloured), 0.98 * double(std::min(colouredBefore, colouredAfter))) << "a hole let the sky through";
    }
    // The leaves' share falls frame by frame (3/4, 1/2, 1/4 of the thresholds).
    EXPECT_GT(px[0][0], px[1][0]);
    EXPECT_GT(px[1][0], px[2][0]);
    const Rendered plain = renderSettled(dir, levelView(400.0), blockCamera());
    ASSERT_TRUE(plain.settled);
    const ImageComparison same = compareImages(afterImage, plain.image, ImageTolerance{8, 0.0, 0.005});
    EXPECT_TRUE(same.passed) << "after the fade the image should be the plain tau = 400 one: " << same.summary();
}

// Frame budget (TilesetViewOptions::frameBudget, FrameBudget.h): frames 100 ms apart against a 1 ms budget
// are each far over it, so ln s grows by raisePerSecond (3) times the 0.1 s a frame counts for: 0.3 a frame,
// ln 8 = 2.08 after seven. At tau = 60 * 8 = 480 this view draws only the root (as tau = 400 does in
// ColourByLevelIsCoarserWithLargerTau). The root is resident (ancestors are preloaded), so it is drawn at
// once; and because texture trimming keeps reading the configured tau, nothing is re-prepared, where
// setting tau = 400 itself refreshes tiles (RaisingTauRefreshesTrimmedTiles). Turning the budget off brings
// the configured tau back on the next frame.
TEST(TilesetRender, FrameBudgetCoarsensSlowFramesWithoutRefreshingTextures) {
    CITYLOD_REQUIRE_GL();
    TestTilesetOptions o;
    o.textured = true;
    const auto dir = tilesetDir("tileset-frame-budget", o);
    auto fb = gl::Framebuffer::create(kW, kH);
    auto renderer = Renderer::create();
    ASSERT_TRUE(fb.ok() && renderer.ok());
    TilesetViewOptions fine = texturedView(60.0, true);
    auto view = TilesetView::open(dir, *renderer, fine);
    ASSERT_TRUE(view.ok()) << view.error().message;
    ASSERT_TRUE(settle(**view, *fb, blockCamera()));
    const TilesetFrameStats settled = (*view)->stats();
    ASSERT_EQ(settled.nodesPerLevel[0], 16u);
    EXPECT_EQ(settled.thresholdScale, 1.0);

    TilesetViewOptions budgeted = fine;
    budgeted.frameBudget.budgetMs = 1.0;
    budgeted.frameBudget.maxScale = 8.0;
    (*view)->setOptions(budgeted);
    TilesetFrameStats s;
    for (int i = 0; i < 12; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        s = (*view)->frame(fb->id(), {kW, kH}, blockCamera(), greySky());
    }
    EXPECT_NEAR(s.thresholdScale, 8.0, 1e-9);
    EXPECT_EQ(s.drawnNodes, 1u);
    EXPECT_EQ(s.nodesPerLevel[2], 1u);
    EXPECT_EQ((*view)->streamer().stats().refreshedTotal, 0u);
    EXPECT_EQ(s.refreshing, 0u);

    (*view)->setOptions(fine);
    ASSERT_TRUE(settle(**view, *fb, blockCamera()));
    EXPECT_EQ((*view)->stats().thresholdScale, 1.0);
    EXPECT_EQ((*view)->stats().nodesPerLevel[0], 16u);
}
