// WGS84 geodesy (Geodesy.h), the runtime's placement of geocentric tilesets (placeInLocalFrame), glTF's
// y-up convention under a georeferenced root transform, and b3dm tile content (TileContent.h).
#include "citylod/core/Geodesy.h"
#include "citylod/core/GltfSceneReader.h"
#include "citylod/core/TileContent.h"
#include "citylod/core/Tileset.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

using namespace citylod;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
glm::dvec3 apply(const glm::dmat4& m, const glm::dvec3& p) { return glm::dvec3(m * glm::dvec4(p, 1.0)); }
void expectNear(const glm::dvec3& a, const glm::dvec3& b, double tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

// One glTF triangle (JSON with an embedded base64 buffer) with the given y-up vertices.
std::string triangleGltf(const glm::vec3 (&v)[3]) {
    unsigned char bytes[36];
    std::memcpy(bytes, v, 36);
    static const char* b64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string enc;
    for (int i = 0; i < 36; i += 3) {
        const unsigned n = (unsigned(bytes[i]) << 16) | (unsigned(bytes[i + 1]) << 8) | bytes[i + 2];
        for (int k = 3; k >= 0; --k) enc.push_back(b64[(n >> (6 * k)) & 63]);
    }
    glm::vec3 lo = glm::min(glm::min(v[0], v[1]), v[2]), hi = glm::max(glm::max(v[0], v[1]), v[2]);
    char mm[200];
    std::snprintf(mm, sizeof mm, "\"min\":[%g,%g,%g],\"max\":[%g,%g,%g]", lo.x, lo.y, lo.z, hi.x, hi.y, hi.z);
    return std::string(R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,)") +
           enc + R"("}],"bufferViews":[{"buffer":0,"byteLength":36}],"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",)" +
           mm + R"(}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],"scene":0})";
}

std::span<const std::uint8_t> bytesOf(const std::string& s) { return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}; }
} // namespace

TEST(Geodesy, EastNorthUpAtTheEquatorAndThePole) {
    // At lon 0, lat 0 the surface point is (a, 0, 0); east is +y, north +z, up +x.
    const glm::dmat4 f = eastNorthUpToEcef({0.0, 0.0, 0.0});
    expectNear(glm::dvec3(f[3]), {6378137.0, 0.0, 0.0}, 1e-9);
    expectNear(glm::dvec3(f[0]), {0, 1, 0}, 1e-15);
    expectNear(glm::dvec3(f[1]), {0, 0, 1}, 1e-15);
    expectNear(glm::dvec3(f[2]), {1, 0, 0}, 1e-15);
    // 10 m east, 20 m north, 30 m up of that point.
    expectNear(apply(f, {10, 20, 30}), {6378167.0, 10.0, 20.0}, 1e-9);
    // At lon 90 east is -x; at the north pole up is +z and the point is at the semi-minor axis b.
    expectNear(glm::dvec3(eastNorthUpToEcef({90 * kDeg, 0.0, 0.0})[0]), {-1, 0, 0}, 1e-15);
    const glm::dmat4 pole = eastNorthUpToEcef({0.0, 90 * kDeg, 100.0});
    expectNear(glm::dvec3(pole[3]), {0, 0, 6356752.314245 + 100.0}, 1e-5);
    expectNear(glm::dvec3(pole[2]), {0, 0, 1}, 1e-15);
}

TEST(Geodesy, EcefToGeodeticInvertsGeodeticToEcef) {
    for (double lat : {-89.9999, -47.3, 0.0, 12.5, 47.37, 89.99999})
        for (double lon : {-179.9, -3.0, 0.0, 8.54, 151.2})
            for (double h : {-420.0, 0.0, 448.0, 8848.0, 100000.0}) {
                const Geodetic g = ecefToGeodetic(geodeticToEcef(lon * kDeg, lat * kDeg, h));
                EXPECT_NEAR(g.longitude / kDeg, lon, 1e-10);
                EXPECT_NEAR(g.latitude / kDeg, lat, 1e-10);
                EXPECT_NEAR(g.height, h, 1e-6) << lon << " " << lat;
            }
    EXPECT_TRUE(nearEllipsoidSurface({6378137.0, 0, 0}));
    EXPECT_FALSE(nearEllipsoidSurface({0, 0, 0}));
    EXPECT_FALSE(nearEllipsoidSurface({2684572.0, 1246323.0, 448.0}));  // Swiss grid metres, not ECEF
    EXPECT_FALSE(nearEllipsoidSurface({6378137.0 + 2e5, 0, 0}));
}

TEST(Geodesy, GltfYUpUnderAGeoreferencedRootLandsNorth) {
    // glTF is y-up: a vertex at glTF (0, 0, -10) is 10 m north (3D Tiles: y-up -> z-up is (x, -z, y)).
    // Under a root transform = ENU at lon 0, lat 0, north is ECEF +z, so it lands at (a, 0, 10); a vertex
    // at glTF y = 5 is 5 m up, ECEF x = a + 5. This is the order CesiumJS applies: rotate, then transform.
    const glm::vec3 tri[3] = {{0, 0, -10}, {1, 0, -10}, {0, 5, -10}};
    auto scene = readGltfSceneFromMemory(bytesOf(triangleGltf(tri)), "tri.gltf", {});
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    const MeshPrimitive& p = scene->primitives.at(0);
    const glm::dmat4 root = eastNorthUpToEcef({0.0, 0.0, 0.0});
    std::vector<glm::dvec3> ecef;
    for (const auto& v : p.positions) ecef.push_back(apply(root, p.origin + glm::dvec3(v)));
    ASSERT_EQ(ecef.size(), 3u);
    expectNear(ecef[0], {6378137.0, 0.0, 10.0}, 1e-6);
    expectNear(ecef[1], {6378137.0, 1.0, 10.0}, 1e-6);
    expectNear(ecef[2], {6378142.0, 0.0, 10.0}, 1e-6);
}

TEST(Geodesy, PlaceInLocalFrameUndoesAGeoreferencedRoot) {
    // Root: ENU at 8.5 E, 47.4 N, 400 m; child box centred at local (100, -50, 10). After placing, the
    // world frame is that ENU frame, so the child sits at (100, -50, 10) again (to float-free precision).
    TileTree t;
    t.nodes.resize(2);
    t.nodes[0].children = {1};
    t.nodes[1].parent = 0;
    t.nodes[0].transform = t.nodes[0].worldTransform = eastNorthUpToEcef({8.5 * kDeg, 47.4 * kDeg, 400.0});
    t.nodes[1].worldTransform = t.nodes[0].worldTransform;
    for (auto& n : t.nodes) n.boundingVolume.box.halfAxes = glm::dmat3(5.0);
    t.nodes[1].boundingVolume.box.center = {100, -50, 10};
    ASSERT_TRUE(placeInLocalFrame(t));
    expectNear(worldBoundingSphere(t.nodes[1]).center, {100, -50, 10}, 1e-6);
    // The written transform is untouched (only the runtime's worldTransform moves).
    EXPECT_EQ(t.nodes[0].transform, eastNorthUpToEcef({8.5 * kDeg, 47.4 * kDeg, 400.0}));

    // A region-only tileset (ECEF by definition) is centred on its region, z up: the top of a 1 km
    // region between 0 and 100 m is ~100 m above the bottom along +z, and the centre is near the origin.
    TileTree r;
    r.nodes.resize(1);
    r.nodes[0].boundingVolume.kind = BoundingVolumeKind::Region;
    r.nodes[0].boundingVolume.region = {-1.3197, 0.6988, -1.3195, 0.6990, 0.0, 100.0};
    ASSERT_TRUE(placeInLocalFrame(r));
    const Sphere s = worldBoundingSphere(r.nodes[0], r.worldFromTileset);
    EXPECT_LT(glm::length(s.center), 5.0);
    EXPECT_GT(s.radius, 600.0);
    EXPECT_LT(s.radius, 1500.0);

    // A local tileset (a translation to Swiss grid metres, not ECEF) stays as it is.
    TileTree l;
    l.nodes.resize(1);
    l.nodes[0].transform = l.nodes[0].worldTransform = glm::dmat4(glm::dvec4(1, 0, 0, 0), glm::dvec4(0, 1, 0, 0),
                                                                  glm::dvec4(0, 0, 1, 0), glm::dvec4(2.6e6, 1.2e6, 0, 1));
    EXPECT_FALSE(placeInLocalFrame(l));
    EXPECT_EQ(l.worldFromTileset, glm::dmat4(1.0));
    EXPECT_EQ(l.nodes[0].worldTransform[3].x, 2.6e6);
}

namespace {
// A b3dm around `glb` with the given feature table JSON (padded to 8 bytes as the spec requires).
std::vector<std::uint8_t> b3dm(const std::string& featureTable, std::span<const std::uint8_t> glb, std::uint32_t version = 1) {
    std::string ft = featureTable;
    while ((28 + ft.size()) % 8) ft.push_back(' ');
    // Sized once and filled with memcpy (GCC 12 warns falsely about insert() after a sized vector).
    std::vector<std::uint8_t> out(28 + ft.size() + glb.size());
    const std::uint32_t h[7] = {0, version, std::uint32_t(out.size()), std::uint32_t(ft.size()), 0, 0, 0};
    std::memcpy(out.data(), h, 28);
    std::memcpy(out.data(), "b3dm", 4);
    std::memcpy(out.data() + 28, ft.data(), ft.size());
    std::memcpy(out.data() + 28 + ft.size(), glb.data(), glb.size());
    return out;
}

// The triangle as a GLB (JSON chunk only needs the embedded data URI buffer).
std::vector<std::uint8_t> triangleGlb() {
    const glm::vec3 tri[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    std::string json = triangleGltf(tri);
    while (json.size() % 4) json.push_back(' ');
    std::vector<std::uint8_t> out(20 + json.size());
    const std::uint32_t h[5] = {0, 2, std::uint32_t(out.size()), std::uint32_t(json.size()), 0x4E4F534Au};
    std::memcpy(out.data(), h, 20);
    std::memcpy(out.data(), "glTF", 4);
    std::memcpy(out.data() + 20, json.data(), json.size());
    return out;
}
} // namespace

TEST(TileContent, B3dmAddsRtcCenterAfterTheYUpRotation) {
    const auto glb = triangleGlb();
    auto plain = readTileContent(glb, "t.glb", {});
    ASSERT_TRUE(plain.ok()) << plain.error().message;
    auto with = readTileContent(b3dm(R"({"BATCH_LENGTH":0,"RTC_CENTER":[1000,2000,3000]})", glb), "t.b3dm", {});
    ASSERT_TRUE(with.ok()) << with.error().message;
    // RTC_CENTER is in the z-up tile frame: the whole scene moves by exactly (1000, 2000, 3000).
    expectNear(with->bounds.min, plain->bounds.min + glm::dvec3(1000, 2000, 3000), 1e-9);
    expectNear(with->bounds.max, plain->bounds.max + glm::dvec3(1000, 2000, 3000), 1e-9);
    // Without RTC_CENTER: unchanged.
    auto bare = readTileContent(b3dm(R"({"BATCH_LENGTH":0})", glb), "t.b3dm", {});
    ASSERT_TRUE(bare.ok());
    expectNear(bare->bounds.min, plain->bounds.min, 1e-12);
}

TEST(TileContent, BadB3dmAndOtherFormatsAreNamed) {
    const auto glb = triangleGlb();
    auto b = b3dm("{}", glb);
    const struct {
        std::vector<std::uint8_t> bytes;
        const char* message;
        ErrorCode code;
    } cases[] = {
        {std::vector<std::uint8_t>(b.begin(), b.begin() + 20), "t.b3dm: b3dm header: truncated", ErrorCode::InvalidInput},
        {b3dm("{}", glb, 2), "b3dm header: version 2", ErrorCode::Unsupported},
        {[&] { auto x = b; x[8] = 0xFF; x[9] = 0xFF; return x; }(), "byteLength", ErrorCode::InvalidInput},
        {[&] { auto x = b; x[20] = 0; x[21] = 0; x[22] = 0; x[23] = 0x30; return x; }(), "legacy", ErrorCode::Unsupported},
        {b3dm(R"({"RTC_CENTER":[1,2]})", glb), "RTC_CENTER: expected 3 numbers", ErrorCode::InvalidInput},
        {b3dm(R"({"RTC_CENTER":{"byteOffset":4}})", glb), "exceeds the feature table binary", ErrorCode::InvalidInput},
        {[&] { auto x = b; std::memcpy(x.data(), "pnts", 4); return x; }(), "a point cloud (pnts)", ErrorCode::Unsupported},
        // As a composite, its bytes 16.. are read as inner tile headers: the first claims byteLength 0.
        {[&] { auto x = b; std::memcpy(x.data(), "cmpt", 4); return x; }(), "cmpt inner tile 0 (byte 16): byteLength 0",
         ErrorCode::InvalidInput},
        {std::vector<std::uint8_t>{'P', 'K', 3, 4, 0}, "not a glTF, GLB, b3dm or cmpt tile", ErrorCode::InvalidInput},
    };
    for (const auto& c : cases) {
        auto r = readTileContent(c.bytes, "t.b3dm", {});
        ASSERT_FALSE(r.ok()) << c.message;
        EXPECT_EQ(r.error().code, c.code) << r.error().message;
        EXPECT_NE(r.error().message.find(c.message), std::string::npos) << r.error().message;
    }
}

namespace {
// A composite (cmpt) of the given inner tiles: 16-byte header, then the tiles as they are.
std::vector<std::uint8_t> cmpt(const std::vector<std::vector<std::uint8_t>>& tiles) {
    std::size_t size = 16;
    for (const auto& t : tiles) size += t.size();
    std::vector<std::uint8_t> out(size);
    const std::uint32_t h[4] = {0, 1, std::uint32_t(size), std::uint32_t(tiles.size())};
    std::memcpy(out.data(), h, 16);
    std::memcpy(out.data(), "cmpt", 4);
    std::size_t at = 16;
    for (const auto& t : tiles) {
        std::memcpy(out.data() + at, t.data(), t.size());
        at += t.size();
    }
    return out;
}

// A 28-byte tile header of another format (its body is never read).
std::vector<std::uint8_t> otherTile(const char* magic) {
    std::vector<std::uint8_t> t(32, 0);
    const std::uint32_t h[3] = {0, 1, 32};
    std::memcpy(t.data(), h, 12);
    std::memcpy(t.data(), magic, 4);
    return t;
}
} // namespace

TEST(TileContent, CmptMergesItsB3dmAndGlbTilesAndNamesWhatItSkips) {
    const auto glb = triangleGlb();
    auto plain = readTileContent(glb, "t.glb", {});
    ASSERT_TRUE(plain.ok()) << plain.error().message;
    const auto moved = b3dm(R"({"RTC_CENTER":[100,0,0]})", glb);
    // b3dm (moved 100 m east) + GLB + a nested composite holding the GLB: three triangles, the union of
    // the plain triangle's bounds and the moved one's, nothing skipped.
    auto all = readTileContent(cmpt({moved, glb, cmpt({glb})}), "c.cmpt", {});
    ASSERT_TRUE(all.ok()) << all.error().message;
    EXPECT_EQ(all->triangleCount(), 3 * plain->triangleCount());
    expectNear(all->bounds.min, plain->bounds.min, 1e-9);
    expectNear(all->bounds.max, plain->bounds.max + glm::dvec3(100, 0, 0), 1e-9);
    EXPECT_TRUE(all->warnings.empty());
    // An inner point cloud is skipped with a warning naming it; the b3dm is still drawn.
    auto mixed = readTileContent(cmpt({moved, otherTile("pnts")}), "m.cmpt", {});
    ASSERT_TRUE(mixed.ok()) << mixed.error().message;
    EXPECT_EQ(mixed->triangleCount(), plain->triangleCount());
    ASSERT_EQ(mixed->warnings.size(), 1u);
    EXPECT_NE(mixed->warnings[0].find("m.cmpt: cmpt inner tile 1 (byte " + std::to_string(16 + moved.size()) +
                                      ") is a point cloud (pnts), not drawn"),
              std::string::npos)
        << mixed->warnings[0];
    // Nothing drawable: the tile fails, Unsupported, naming every inner format.
    auto none = readTileContent(cmpt({otherTile("i3dm"), otherTile("pnts")}), "n.cmpt", {});
    ASSERT_FALSE(none.ok());
    EXPECT_EQ(none.error().code, ErrorCode::Unsupported);
    for (const char* part : {"n.cmpt: tile content is a composite (cmpt) with nothing citylod draws",
                             "inner tile 0 (byte 16) is an instanced 3D model (i3dm)", "inner tile 1 (byte 48) is a point cloud (pnts)"})
        EXPECT_NE(none.error().message.find(part), std::string::npos) << none.error().message;
    // Broken composites are InvalidInput naming the place: a tile count beyond the bytes, an inner
    // byteLength beyond the composite, a broken inner b3dm; a composite nested 9 deep is refused.
    auto counted = cmpt({glb});
    counted[12] = 2;
    auto shortInner = cmpt({glb});
    shortInner[16 + 11] = 0x7F;  // the inner GLB claims about 2 GB
    std::vector<std::uint8_t> deep = glb;
    for (int i = 0; i < 9; ++i) deep = cmpt({deep});
    const struct {
        std::vector<std::uint8_t> bytes;
        const char* message;
    } cases[] = {
        {counted, "b.cmpt: cmpt inner tile 1 (byte "},
        {shortInner, "b.cmpt: cmpt inner tile 0 (byte 16): byteLength"},
        {cmpt({std::vector<std::uint8_t>(moved.begin(), moved.begin() + 20)}), "cmpt inner tile 0 (byte 16)"},
        {std::vector<std::uint8_t>(counted.begin(), counted.begin() + 10), "b.cmpt: cmpt header: truncated"},
        {deep, "composites nested deeper than 8 levels"},
    };
    for (const auto& c : cases) {
        auto r = readTileContent(c.bytes, "b.cmpt", {});
        ASSERT_FALSE(r.ok()) << c.message;
        EXPECT_EQ(r.error().code, ErrorCode::InvalidInput) << r.error().message;
        EXPECT_NE(r.error().message.find(c.message), std::string::npos) << r.error().message;
    }
}
