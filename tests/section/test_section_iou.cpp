// GPU caps against the exact CPU profile rasterized into the same view: on the CityGML LoD4 building of
// citygml4j and on a generated building with interiors, for axis and oblique planes, the capped pixels
// of the GPU and the CPU polygons agree (IoU >= 0.98) and so do their classes under each pixel.
#include "GlTestContext.h"
#include "ImageCompare.h"
#include "citylod/engine/Renderer.h"
#include "citylod/engine/Section.h"
#include "citylod/preprocess/CloseVolumes.h"
#include "citylod/preprocess/Generate.h"
#include "citylod/preprocess/Readers.h"
#include "citylod/preprocess/SectionProfile.h"
#include "citylod/preprocess/Simplify.h"
#include "citylod/preprocess/TileWriter.h"
#include "citylod/core/GltfSceneReader.h"
#include "gl/Framebuffer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <map>

using namespace citylod;
namespace fs = std::filesystem;

namespace {

constexpr int kW = 480, kH = 360;

// The scene the runtime would draw for the model: one feature per volumetric feature (the grouping of
// sectionSolids, in its order), surface classes per vertex, constructive elements as structure (Wall),
// as the tiles carry them (NodeMesh).
Scene sceneOf(const CityModel& model) {
    Scene scene;
    std::uint32_t feature = 0;
    for (const Building& b : model.buildings) {
        std::map<int, std::uint32_t> featureOf;  // sectionSolids order: body, then volumes by index
        bool hasBody = false;
        for (const Surface& s : b.surfaces) hasBody = hasBody || (!s.triangles.empty() && sectionFeatureOf(b, s) < 0);
        if (hasBody) featureOf[-1] = feature++;
        for (std::size_t v = 0; v < b.volumes.size(); ++v)
            for (const Surface& s : b.surfaces)
                if (!s.triangles.empty() && sectionFeatureOf(b, s) == int(v)) {
                    featureOf[int(v)] = feature++;
                    break;
                }
        for (const Surface& s : b.surfaces) {
            if (s.triangles.empty()) continue;
            MeshPrimitive p;
            const int f = sectionFeatureOf(b, s);
            const bool structure = f >= 0 && b.volumes[std::size_t(f)].kind == VolumeKind::Wall;
            const SemanticClass cls = structure ? SemanticClass::Wall : s.semantic;
            p.origin = s.rings[0][0];
            for (const auto& ring : s.rings)
                for (const auto& q : ring) {
                    p.positions.push_back(glm::vec3(q - p.origin));
                    p.semantics.push_back(std::uint8_t(cls));
                    p.featureIds.push_back(featureOf.at(f));
                }
            for (const auto& t : s.triangles) p.indices.insert(p.indices.end(), {t[0], t[1], t[2]});
            computeFlatNormals(p);
            scene.primitives.push_back(std::move(p));
        }
    }
    scene.recomputeBounds();
    return scene;
}

// Looks at the plane from the cut side, straight on, framing the model's cut.
Camera cameraFacing(const ProfilePlane& plane, const Box3& bounds) {
    const glm::dvec3 c = bounds.center() - plane.normal * plane.signedDistance(bounds.center());
    Camera cam;
    const double r = bounds.radius();
    cam.eye = c - plane.normal * (r * 2.2);
    cam.target = c;
    cam.up = std::abs(plane.normal.z) > 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
    cam.fovyDegrees = 45.0;
    cam.nearPlane = r * 0.2;
    cam.farPlane = r * 6.0;
    return cam;
}

glm::dvec2 toPixel(const Camera& c, const glm::dvec3& p) {
    const glm::dvec4 clip = c.projection(double(kW) / kH) * c.view() * glm::dvec4(p, 1.0);
    const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
    return {(ndc.x * 0.5 + 0.5) * kW, (1.0 - (ndc.y * 0.5 + 0.5)) * kH};  // top row first, like readPixels
}

// Even-odd scanline fill of a polygon with holes, sampling pixel centres.
void fill(const std::vector<std::vector<glm::dvec2>>& rings, std::vector<int>& out, int value) {
    for (int y = 0; y < kH; ++y) {
        const double py = y + 0.5;
        std::vector<double> xs;
        for (const auto& r : rings)
            for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++)
                if ((r[i].y > py) != (r[j].y > py)) xs.push_back(r[j].x + (py - r[j].y) * (r[i].x - r[j].x) / (r[i].y - r[j].y));
        std::sort(xs.begin(), xs.end());
        for (std::size_t k = 0; k + 1 < xs.size(); k += 2)
            for (int x = std::max(0, int(std::ceil(xs[k] - 0.5))); x < kW && x + 0.5 < xs[k + 1]; ++x) out[std::size_t(y * kW + x)] = value;
    }
}

struct Agreement {
    double iou = 0.0;
    double classMatch = 0.0;
    std::size_t cpuPixels = 0;
};

// `drawn`: the scene the GPU draws (default: sceneOf(model)); its feature ids must number the volumes in
// sectionSolids(model) order, as a leaf tile's do (assignTileFeatures).
Agreement compare(const CityModel& model, const ProfilePlane& plane, const std::string& name,
                  const Scene* drawn = nullptr) {
    Agreement a;
    const Scene scene = drawn ? *drawn : sceneOf(model);
    const std::vector<SectionSolid> solids = sectionSolids(model);
    const SectionProfile profile = sectionProfile(solids, plane);

    const CapabilityReport closed = closedFeatureVertices(scene);
    // Features the GPU can cap: closed ones. Their CPU polygons are the reference.
    std::vector<char> capable(solids.size(), 0);
    for (std::size_t p = 0; p < scene.primitives.size(); ++p)
        for (std::size_t v = 0; v < closed.capable[p].size() && v < scene.primitives[p].featureIds.size(); ++v)
            if (closed.capable[p][v] && scene.primitives[p].featureIds[v] < capable.size())
                capable[scene.primitives[p].featureIds[v]] = 1;

    const Camera cam = cameraFacing(plane, scene.bounds);
    std::vector<int> cpu(std::size_t(kW * kH), -1);
    std::vector<const ProfilePolygon*> order;
    for (const auto& p : profile.polygons)
        if (capable[p.solid]) order.push_back(&p);
    std::stable_sort(order.begin(), order.end(), [](auto* x, auto* y) { return x->depth < y->depth; });
    for (const ProfilePolygon* p : order) {
        std::vector<std::vector<glm::dvec2>> rings(1);
        for (const auto& q : p->outer) rings[0].push_back(toPixel(cam, q));
        for (const auto& h : p->holes) {
            rings.emplace_back();
            for (const auto& q : h) rings.back().push_back(toPixel(cam, q));
        }
        fill(rings, cpu, int(p->cls));
    }

    auto fb = gl::Framebuffer::create(kW, kH);
    auto renderer = Renderer::create();
    EXPECT_TRUE(fb.ok() && renderer.ok());
    if (!fb || !renderer) return a;
    GpuModel model3d = renderer->upload(scene);
    const GpuModel* const models[] = {&model3d};
    const auto shoot = [&](bool caps) {
        RenderSettings rs;
        rs.textures = false;
        rs.section.planes = {Plane{plane.normal, plane.d}};
        rs.section.caps = caps;
        rs.section.hatching = false;
        renderer->beginFrame(fb->id(), {kW, kH}, cam, rs);
        renderer->draw(model3d);
        EXPECT_TRUE(renderer->drawSectionCaps(models).ok());
        renderer->endFrame();
        return fb->readPixels();
    };
    const Image with = shoot(true), without = shoot(false);
    const SemanticClass palette[] = {SemanticClass::Wall, SemanticClass::Room, SemanticClass::Installation,
                                     SemanticClass::Terrain, SemanticClass::Other};
    std::size_t inter = 0, uni = 0, same = 0;
    Image diff = makeImage(kW, kH, 4);
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            const std::uint8_t* p = with.at(x, y);
            const std::uint8_t* q = without.at(x, y);
            const bool gpu = std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 6;
            const int c = cpu[std::size_t(y * kW + x)];
            if (c >= 0) ++a.cpuPixels;
            inter += (gpu && c >= 0);
            uni += (gpu || c >= 0);
            std::uint8_t* d = diff.at(x, y);
            d[0] = gpu && c < 0 ? 255 : 0, d[1] = gpu && c >= 0 ? 255 : 0, d[2] = !gpu && c >= 0 ? 255 : 0, d[3] = 255;
            if (gpu && c >= 0) {
                int best = 0, bestD = 1 << 30;
                for (int k = 0; k < 5; ++k) {
                    const glm::vec3 lin = capColor(palette[k]);
                    const glm::ivec3 s(glm::round(glm::pow(lin, glm::vec3(1.0f / 2.2f)) * 255.0f));
                    const int dd = std::abs(s.x - p[0]) + std::abs(s.y - p[1]) + std::abs(s.z - p[2]);
                    if (dd < bestD) bestD = dd, best = k;
                }
                same += int(palette[best]) == c;
            }
        }
    a.iou = uni ? double(inter) / double(uni) : 1.0;
    a.classMatch = inter ? double(same) / double(inter) : 1.0;
    // On failure (or with CITYLOD_SECTION_DUMP set) the GPU image and the agreement map are written.
    if (a.iou < 0.98 || a.classMatch < 0.98 || std::getenv("CITYLOD_SECTION_DUMP")) {
        const std::string dir = citylod::test::testOutputDir();
        (void)writePng(fs::path(dir) / (name + ".gpu.png"), with);
        (void)writePng(fs::path(dir) / (name + ".iou.png"), diff);  // red GPU only, green both, blue CPU only
    }
    return a;
}

ProfilePlane unitPlane(glm::dvec3 n, const glm::dvec3& through) {
    n = glm::normalize(n);
    return ProfilePlane{n, -glm::dot(n, through)};
}

} // namespace

TEST(SectionIou, CityGmlLod4BuildingAxisAndObliquePlanes) {
    CITYLOD_REQUIRE_GL();
    CITYLOD_REQUIRE_SHARED_FILE(path, "citygml/citygml4j/lod4_building_v2.gml");
    auto model = readCityModel(path);
    ASSERT_TRUE(model.ok()) << model.error().message;
    const CloseReport closing = closeOpenVolumes(*model);
    EXPECT_GT(closing.virtualSurfaces, 0u) << "the room's openings are closed by virtual surfaces";
    const glm::dvec3 c = model->bounds().center();
    const ProfilePlane planes[] = {unitPlane({1, 0, 0}, c + glm::dvec3(0.4, 0, 0)), unitPlane({0, 1, 0}, c),
                                   unitPlane({0, 0, -1}, c), unitPlane({1, 0.7, 0}, c), unitPlane({0.6, -0.3, 0.75}, c)};
    int k = 0;
    for (const ProfilePlane& p : planes) {
        const Agreement a = compare(*model, p, "iou_lod4_" + std::to_string(k++));
        std::printf("lod4 plane %d: IoU %.4f, class agreement %.4f over %zu CPU pixels\n", k, a.iou, a.classMatch, a.cpuPixels);
        ASSERT_GT(a.cpuPixels, 2000u) << "plane " << k << " must cut something visible";
        EXPECT_GE(a.iou, 0.98) << "plane " << k;
        EXPECT_GE(a.classMatch, 0.98) << "plane " << k;
    }
}

TEST(SectionIou, GeneratedInteriorsAxisAndObliquePlanes) {
    CITYLOD_REQUIRE_GL();
    const fs::path dir = citylod::test::processScratchDir("section_iou_generated");
    fs::remove_all(dir);
    gen::GenerateConfig g;
    g.buildings = 12;
    g.interiors = 12;
    g.textureSize = 16;
    g.seed = 4;
    ASSERT_TRUE(gen::generateDistrict(g, dir).ok());
    auto all = readCityModel(dir / "city.json");
    ASSERT_TRUE(all.ok()) << all.error().message;
    // The building with the most rooms, alone.
    std::size_t best = 0, rooms = 0;
    for (std::size_t i = 0; i < all->buildings.size(); ++i) {
        std::size_t r = 0;
        for (const Volume& v : all->buildings[i].volumes) r += v.kind == VolumeKind::Room;
        if (r > rooms) rooms = r, best = i;
    }
    ASSERT_GT(rooms, 0u);
    CityModel one;
    one.buildings = {all->buildings[best]};
    const glm::dvec3 c = one.bounds().center();
    const ProfilePlane planes[] = {unitPlane({1, 0, 0}, c), unitPlane({0, 1, 0}, c + glm::dvec3(0, 0.7, 0)),
                                   unitPlane({0, 0, -1}, c + glm::dvec3(0, 0, 1.3)), unitPlane({1, 0.4, 0.2}, c)};
    int k = 0;
    for (const ProfilePlane& p : planes) {
        const Agreement a = compare(one, p, "iou_generated_" + std::to_string(k++));
        std::printf("generated plane %d: IoU %.4f, class agreement %.4f over %zu CPU pixels\n", k, a.iou, a.classMatch, a.cpuPixels);
        ASSERT_GT(a.cpuPixels, 2000u) << "plane " << k;
        EXPECT_GE(a.iou, 0.98) << "plane " << k;
        EXPECT_GE(a.classMatch, 0.98) << "plane " << k;
    }
}

// The same check on the leaf tile `citylod build` writes for the building (buildingMesh, render
// optimisation, per-volume feature ids and the GLB round trip the runtime reads): caps from a tileset
// give each room, wall element and slab its class colour where the CPU profile of the model puts it.
TEST(SectionIou, GeneratedInteriorsFromTheLeafTile) {
    CITYLOD_REQUIRE_GL();
    const fs::path dir = citylod::test::processScratchDir("section_iou_tile");
    fs::remove_all(dir);
    gen::GenerateConfig g;
    g.buildings = 12;
    g.interiors = 12;
    g.textureSize = 16;
    g.seed = 4;
    ASSERT_TRUE(gen::generateDistrict(g, dir).ok());
    auto all = readCityModel(dir / "city.json");
    ASSERT_TRUE(all.ok()) << all.error().message;
    std::size_t best = 0, rooms = 0;
    for (std::size_t i = 0; i < all->buildings.size(); ++i) {
        std::size_t r = 0;
        for (const Volume& v : all->buildings[i].volumes) r += v.kind == VolumeKind::Room;
        if (r > rooms) rooms = r, best = i;
    }
    ASSERT_GT(rooms, 0u);
    CityModel one;
    one.buildings = {all->buildings[best]};
    closeOpenVolumes(one);  // as citylod build does before meshing
    NodeMesh mesh = buildingMesh(one, 0);
    optimizeForRendering(mesh);
    GlbContent content;
    content.mesh = &mesh;
    content.atlasUvs.assign(mesh.vertexCount(), glm::vec2(0.0f));
    content.center = mesh.bounds().center();
    content.name = "leaf";
    ASSERT_TRUE(assignTileFeatures(mesh, one, {0}, true, content).ok());
    auto glb = encodeGlb(content);
    ASSERT_TRUE(glb.ok()) << glb.error().message;
    auto tile = readGltfSceneFromMemory(*glb, "leaf.glb", {});
    ASSERT_TRUE(tile.ok()) << tile.error().message;
    EXPECT_EQ(closedFeatureVertices(*tile).openFeatures, 0u) << "every volume of the tile is closed on its own";
    const glm::dvec3 c = one.bounds().center();
    const ProfilePlane planes[] = {unitPlane({1, 0, 0}, c), unitPlane({0, 0, -1}, c + glm::dvec3(0, 0, 1.3)),
                                   unitPlane({1, 0.4, 0.2}, c)};
    int k = 0;
    for (const ProfilePlane& p : planes) {
        const Agreement a = compare(one, p, "iou_tile_" + std::to_string(k++), &*tile);
        std::printf("leaf tile plane %d: IoU %.4f, class agreement %.4f over %zu CPU pixels\n", k, a.iou, a.classMatch,
                    a.cpuPixels);
        ASSERT_GT(a.cpuPixels, 2000u) << "plane " << k;
        EXPECT_GE(a.iou, 0.98) << "plane " << k;
        EXPECT_GE(a.classMatch, 0.98) << "plane " << k;
    }
}
