// GPU section caps on hand-built boxes: a building body (wall class) with a room inside, cut by axis and
// oblique planes; colours under known pixels, open meshes, several planes and a box (golden images).
#include "GlTestContext.h"
#include "ImageCompare.h"
#include "SectionScenes.h"
#include "citylod/engine/Renderer.h"
#include "citylod/engine/Section.h"
#include "citylod/engine/SectionGizmo.h"
#include "gl/Framebuffer.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace citylod;
using citylod::test::addSectionBox;

namespace {

constexpr int kW = 320, kH = 240;

struct Shot {
    Image image;
    FrameStats stats;
};

Shot render(const Scene& scene, const Camera& camera, const SectionState& section) {
    Shot shot;
    auto fb = gl::Framebuffer::create(kW, kH);
    auto renderer = Renderer::create();
    EXPECT_TRUE(fb.ok() && renderer.ok()) << (renderer.ok() ? "" : renderer.error().message);
    if (!fb || !renderer) return shot;
    GpuModel model = renderer->upload(scene);
    RenderSettings settings;
    settings.section = section;
    renderer->beginFrame(fb->id(), {kW, kH}, camera, settings);
    renderer->draw(model);
    const GpuModel* const models[] = {&model};
    EXPECT_TRUE(renderer->drawSectionCaps(models).ok());
    if (section.handles) {  // as TilesetView::frame and citylod render draw them, over the model's bounds
        Box3 bounds = scene.bounds;
        for (const MeshPrimitive& p : scene.primitives) bounds.extend(p.bounds);
        for (const HandleLines& h : sectionHandleLines(section, bounds)) renderer->drawLines(h.segments, h.color, true);
    }
    shot.stats = renderer->endFrame();
    shot.image = fb->readPixels();
    return shot;
}

// Building body 20 x 12 x 8 m (wall class) with a room 16 x 8 x 6 m inside (interior-wall surfaces).
Scene buildingWithRoom() {
    Scene s;
    addSectionBox(s, {-10, -6, 0}, {10, 6, 8}, SemanticClass::Wall, 0);
    addSectionBox(s, {-8, -4, 1}, {8, 4, 7}, SemanticClass::InteriorWall, 0);
    return s;
}

// Looks along +x at the plane x = 0 from x = -40, so the cut face fills the middle of the image.
Camera frontCamera() {
    Camera c;
    c.eye = {-40, 0, 4};
    c.target = {0, 0, 4};
    c.nearPlane = 1.0;
    c.farPlane = 200.0;
    return c;
}

glm::ivec2 project(const Camera& c, const glm::dvec3& p) {
    const glm::dvec4 clip = c.projection(double(kW) / kH) * c.view() * glm::dvec4(p, 1.0);
    const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
    return {int((ndc.x * 0.5 + 0.5) * kW), int((1.0 - (ndc.y * 0.5 + 0.5)) * kH)};
}

glm::ivec3 srgb(const glm::vec3& linear) {
    return glm::ivec3(glm::round(glm::pow(linear, glm::vec3(1.0f / 2.2f)) * 255.0f));
}

::testing::AssertionResult colourNear(const Image& img, glm::ivec2 px, const glm::ivec3& want, int tol = 6) {
    const std::uint8_t* p = img.at(px.x, px.y);
    const glm::ivec3 got(p[0], p[1], p[2]);
    if (glm::all(glm::lessThanEqual(glm::abs(got - want), glm::ivec3(tol)))) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "pixel (" << px.x << "," << px.y << ") is " << got.x << "," << got.y << ","
                                         << got.z << ", expected " << want.x << "," << want.y << "," << want.z;
}

// True when a pixel within one of `px` has the colour (a 1-pixel line may round to the next pixel).
bool colourAround(const Image& img, glm::ivec2 px, const glm::ivec3& want, int tol = 6) {
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            const glm::ivec2 q = glm::clamp(px + glm::ivec2(dx, dy), glm::ivec2(0), glm::ivec2(kW - 1, kH - 1));
            if (colourNear(img, q, want, tol)) return true;
        }
    return false;
}

SectionState plainSection(std::vector<Plane> planes) {
    SectionState s;
    s.planes = std::move(planes);
    s.hatching = false;
    return s;
}

} // namespace

// Keeping x >= 0 opens the building at x = 0: the room's cut (|y| < 4, 1 < z < 7) is room-coloured and
// the ring around it (the body between room and outer wall) wall-coloured; the stencil count there is 1
// (body only) and inside the room 2 (body and room), which parity would leave uncapped.
TEST(SectionCaps, AxisPlaneCapsRoomAndBodyByClass) {
    CITYLOD_REQUIRE_GL();
    const Camera cam = frontCamera();
    const Shot shot = render(buildingWithRoom(), cam, plainSection({Plane{{1, 0, 0}, 0.0}}));
    ASSERT_FALSE(shot.image.empty());
    EXPECT_EQ(shot.stats.sectionCaps, 1u);
    EXPECT_EQ(shot.stats.sectionOpenFeatures, 0u);
    EXPECT_TRUE(colourNear(shot.image, project(cam, {0, 0, 4}), srgb(capColor(SemanticClass::Room))));
    EXPECT_TRUE(colourNear(shot.image, project(cam, {0, 2.5, 2.5}), srgb(capColor(SemanticClass::Room))));
    EXPECT_TRUE(colourNear(shot.image, project(cam, {0, 5, 4}), srgb(capColor(SemanticClass::Wall))));
    EXPECT_TRUE(colourNear(shot.image, project(cam, {0, 0, 7.5}), srgb(capColor(SemanticClass::Wall))));
    EXPECT_TRUE(colourNear(shot.image, project(cam, {0, 0, 0.5}), srgb(capColor(SemanticClass::Wall))));
    // Outside the building there is no cap: the sky shows (not a cap colour).
    for (SemanticClass c : {SemanticClass::Wall, SemanticClass::Room, SemanticClass::Other})
        EXPECT_FALSE(colourNear(shot.image, project(cam, {0, 8, 4}), srgb(capColor(c)), 30));
}

// Without caps the cut shows the inside of the room: no pixel of the cut has a cap colour.
TEST(SectionCaps, NoCapsClipsOnly) {
    CITYLOD_REQUIRE_GL();
    const Camera cam = frontCamera();
    SectionState s = plainSection({Plane{{1, 0, 0}, 0.0}});
    s.caps = false;
    const Shot shot = render(buildingWithRoom(), cam, s);
    EXPECT_EQ(shot.stats.sectionCaps, 0u);
    EXPECT_FALSE(colourNear(shot.image, project(cam, {0, 0, 4}), srgb(capColor(SemanticClass::Room)), 30));
}

// A box with its +y face missing is open: it is counted and gets no cap (a wrong count would fill or
// leave holes), while the closed room next to it is capped.
TEST(SectionCaps, OpenMeshGetsNoCapAndIsCounted) {
    CITYLOD_REQUIRE_GL();
    Scene s;
    addSectionBox(s, {-10, -9, 0}, {10, -1, 8}, SemanticClass::Wall, 0, 3);  // open
    addSectionBox(s, {-10, 1, 0}, {10, 9, 8}, SemanticClass::Wall, 1);      // closed
    const Camera cam = frontCamera();
    const Shot shot = render(s, cam, plainSection({Plane{{1, 0, 0}, 0.0}}));
    EXPECT_EQ(shot.stats.sectionOpenFeatures, 1u);
    EXPECT_TRUE(colourNear(shot.image, project(cam, {0, 5, 4}), srgb(capColor(SemanticClass::Wall))));
    EXPECT_FALSE(colourNear(shot.image, project(cam, {0, -5, 4}), srgb(capColor(SemanticClass::Wall)), 30));

    // Closing the same box (all six faces) brings its cap back.
    Scene closed;
    addSectionBox(closed, {-10, -9, 0}, {10, -1, 8}, SemanticClass::Wall, 0);
    const Shot again = render(closed, cam, plainSection({Plane{{1, 0, 0}, 0.0}}));
    EXPECT_EQ(again.stats.sectionOpenFeatures, 0u);
    EXPECT_TRUE(colourNear(again.image, project(cam, {0, -5, 4}), srgb(capColor(SemanticClass::Wall))));
}

// Two planes: x >= 0 and y <= 2. The cap on x = 0 is clipped by y <= 2 (no cap beyond y = 2), and the
// second plane's cap (on y = 2, seen edge-on here) does not leak into it.
TEST(SectionCaps, CapsAreClippedByTheOtherPlanes) {
    CITYLOD_REQUIRE_GL();
    const Camera cam = frontCamera();
    const Shot shot = render(buildingWithRoom(), cam, plainSection({Plane{{1, 0, 0}, 0.0}, Plane{{0, -1, 0}, 2.0}}));
    EXPECT_EQ(shot.stats.sectionCaps, 2u);
    EXPECT_TRUE(colourNear(shot.image, project(cam, {0, 0, 4}), srgb(capColor(SemanticClass::Room))));
    EXPECT_TRUE(colourNear(shot.image, project(cam, {0, -5, 4}), srgb(capColor(SemanticClass::Wall))));
    EXPECT_FALSE(colourNear(shot.image, project(cam, {0, 3, 4}), srgb(capColor(SemanticClass::Room)), 30));
    EXPECT_FALSE(colourNear(shot.image, project(cam, {0, 5, 4}), srgb(capColor(SemanticClass::Wall)), 30));
}

// Oblique view of two planes and of a section box, hatched: golden images (the hatch lies in plane space).
TEST(SectionCaps, TwoPlanesAndBoxMatchGolden) {
    CITYLOD_REQUIRE_GL();
    Camera cam;
    cam.eye = {-20, -17, 15};
    cam.target = {0, 0, 3};
    cam.nearPlane = 1.0;
    cam.farPlane = 200.0;
    SectionState two;
    two.hatchSpacing = 1.0f;
    two.planes = {Plane{glm::normalize(glm::dvec3(1, 0.3, 0)), 1.0}, Plane{{0, 0, -1}, 5.0}};
    const Shot a = render(buildingWithRoom(), cam, two);
    EXPECT_EQ(a.stats.sectionCaps, 2u);
    const citylod::test::ImageTolerance tol{24, 0.02, 3.0};
    EXPECT_TRUE(citylod::test::matchesGolden(a.image, "section_two_planes", tol));

    Box3 box;
    box.min = {-4, -3, -1};
    box.max = {12, 8, 5};
    SectionState b;
    b.hatchSpacing = 1.0f;
    b.planes = sectionBoxPlanes(box);
    const Shot c = render(buildingWithRoom(), cam, b);
    EXPECT_GE(c.stats.sectionCaps, 3u);  // the planes that cross the building
    EXPECT_TRUE(citylod::test::matchesGolden(c.image, "section_box", tol));
}

// Drawn handles (SectionGizmo.h) land where their geometry projects: the plane x = 0 cut through the
// building's bounds (|y| <= 6, 0 <= z <= 8) is outlined in cyan along the cap's rim (checked at the
// projected midpoints of its top, left and right edges), drawn over the cap although the outline lies
// exactly on the clipping plane (overlay lines are not clipped), and on the sky side of the silhouette too
// (the sky, drawn last at the far plane, must not paint over them); highlighted it is amber; without
// handles neither colour is there. The cap inside the rim keeps its room colour.
TEST(SectionCaps, HandlesAreDrawnWhereTheOutlineProjects) {
    CITYLOD_REQUIRE_GL();
    const Camera cam = frontCamera();
    SectionState section = plainSection({Plane{{1, 0, 0}, 0.0}});
    const Shot plain = render(buildingWithRoom(), cam, section);
    section.handles = true;
    const Shot handles = render(buildingWithRoom(), cam, section);
    section.activeHandle = 0;
    const Shot active = render(buildingWithRoom(), cam, section);
    ASSERT_FALSE(plain.image.empty() || handles.image.empty() || active.image.empty());
    for (const glm::dvec3 p : {glm::dvec3(0, 0, 8), glm::dvec3(0, -6, 4), glm::dvec3(0, 6, 4)}) {
        const glm::ivec2 px = project(cam, p);
        EXPECT_TRUE(colourAround(handles.image, px, srgb(kHandleColor))) << "outline at " << px.x << "," << px.y;
        EXPECT_TRUE(colourAround(active.image, px, srgb(kActiveHandleColor))) << "highlighted at " << px.x << "," << px.y;
        EXPECT_FALSE(colourAround(plain.image, px, srgb(kHandleColor)));
    }
    EXPECT_TRUE(colourNear(handles.image, project(cam, {0, 2.5, 2.5}), srgb(capColor(SemanticClass::Room))));
}
