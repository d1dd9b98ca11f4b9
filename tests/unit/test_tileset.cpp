// Tileset reader/writer on small hand-written tilesets: round trip, external tilesets (uri rebasing,
// transforms, refine inheritance), cycles, hostile input, and the bounding-volume math.
#include "ImageCompare.h"
#include "citylod/core/FileIo.h"
#include "citylod/core/Tileset.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

using namespace citylod;
namespace fs = std::filesystem;

namespace {

const char* kBox = R"([5, 5, 5, 5, 0, 0, 0, 5, 0, 0, 0, 5])";

std::string tileset(const std::string& root, const std::string& extra = "") {
    return R"({"asset": {"version": "1.1"}, "geometricError": 100, )" + extra + R"("root": )" + root + "}";
}

fs::path dir(const std::string& name) {
    const fs::path d = fs::path(test::testOutputDir()) / "tileset" / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

void put(const fs::path& p, const std::string& text) { ASSERT_TRUE(writeFileAtomic(p, std::string_view(text)).ok()); }

Result<TileTree> parse(const std::string& json) { return parseTileset(json, "t.json", fs::path(".")); }

} // namespace

TEST(Tileset, RoundTripKeepsNodesBoundsAndExtras) {
    TileTree t;
    t.geometricError = 64.0;
    t.nodes.resize(3);
    t.nodes[0].boundingVolume.box = {{10, 20, 5}, glm::dmat3(10, 0, 0, 0, 20, 0, 0, 0, 5)};
    t.nodes[0].geometricError = 8.0;
    t.nodes[0].contentUri = "tiles/0.glb";
    t.nodes[0].transform[3] = glm::dvec4(1000.5, -2000.25, 12.0, 1.0);
    t.nodes[0].children = {1, 2};
    t.nodes[0].citylod = CitylodExtras{2, "morphology", {{10, 20, 5}, 23.0}, {"b1", "b2", "b/3"}, 12345};
    for (int i = 1; i <= 2; ++i) {
        t.nodes[i].parent = 0;
        t.nodes[i].boundingVolume.kind = BoundingVolumeKind::Sphere;
        t.nodes[i].boundingVolume.sphere = {{5.0 * i, 3, 1}, 4.0};
        t.nodes[i].geometricError = 0.0;
        t.nodes[i].contentUri = "tiles/" + std::to_string(i) + ".glb";
        t.nodes[i].citylod = CitylodExtras{0, "original", {{5.0 * i, 3, 1}, 4.0}, {"b" + std::to_string(i)}, 100u * i};
    }
    const fs::path d = dir("roundtrip");
    ASSERT_TRUE(writeTileset(t, d / "tileset.json").ok());
    auto r = readTileset(d / "tileset.json");
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->nodes.size(), 3u);
    EXPECT_EQ(r->assetVersion, "1.1");
    EXPECT_EQ(r->geometricError, 64.0);
    for (int i = 0; i < 3; ++i) {
        const TileNode &a = t.nodes[i], &b = r->nodes[i];
        EXPECT_EQ(a.contentUri, b.contentUri);
        EXPECT_EQ(a.geometricError, b.geometricError);
        EXPECT_EQ(a.boundingVolume.kind, b.boundingVolume.kind);
        EXPECT_EQ(a.transform, b.transform);  // doubles written with round-trip precision
        ASSERT_TRUE(b.citylod.has_value());
        EXPECT_EQ(a.citylod->buildingIds, b.citylod->buildingIds);
        EXPECT_EQ(a.citylod->triangleCount, b.citylod->triangleCount);
        EXPECT_EQ(a.citylod->op, b.citylod->op);
        EXPECT_EQ(a.citylod->level, b.citylod->level);
        EXPECT_EQ(a.citylod->sphere.radius, b.citylod->sphere.radius);
    }
    EXPECT_EQ(r->nodes[0].boundingVolume.box.halfAxes, t.nodes[0].boundingVolume.box.halfAxes);
    EXPECT_EQ(r->nodes[2].boundingVolume.sphere.center, t.nodes[2].boundingVolume.sphere.center);
    // Children inherit the root transform: world = root transform, so the citylod sphere moves with it.
    EXPECT_EQ(r->nodes[1].worldTransform, t.nodes[0].transform);
    EXPECT_NEAR(worldBoundingSphere(r->nodes[1]).center.x, 1005.5, 1e-9);
    EXPECT_EQ(r->contentPath(1), d / "tiles/1.glb");
    // Writing what was read gives the same bytes (a stable format, diff-friendly).
    EXPECT_EQ(tilesetToJson(*r).value(), tilesetToJson(t).value());
}

TEST(Tileset, WriterRefusesBrokenTrees) {
    TileTree t;
    t.nodes.resize(2);
    t.nodes[0].children = {1};
    t.nodes[1].parent = 0;
    t.nodes[1].geometricError = std::nan("");
    auto r = tilesetToJson(t);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("node 1"), std::string::npos) << r.error().message;
    t.nodes[1].geometricError = 0;
    t.nodes[0].children = {0};  // a cycle
    EXPECT_FALSE(tilesetToJson(t).ok());
}

TEST(Tileset, ExternalTilesetsAreSplicedWithTransformsAndRebasedUris) {
    const fs::path d = dir("external");
    // The root (translated by 100 in x, ADD) references sub/child.json whose root is translated by 10 in
    // y and has no refine: it inherits ADD; its content "a b.glb" (percent-encoded) is relative to sub/.
    put(d / "tileset.json",
        tileset(R"({"refine": "ADD", "geometricError": 10, "boundingVolume": {"box": )" + std::string(kBox) +
                R"(}, "transform": [1,0,0,0, 0,1,0,0, 0,0,1,0, 100,0,0,1],
                   "children": [{"geometricError": 5, "boundingVolume": {"box": )" + kBox +
                R"(}, "content": {"uri": "sub/child.json"}}]})"));
    put(d / "sub" / "child.json",
        tileset(R"({"geometricError": 2, "boundingVolume": {"sphere": [0, 0, 0, 3]},
                   "transform": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,10,0,1], "content": {"uri": "a%20b.glb?v=2"}})"));
    auto r = readTileset(d / "tileset.json");
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->nodes.size(), 3u);
    EXPECT_TRUE(r->nodes[1].contentUri.empty()) << "the link tile holds the external root as a child, not content";
    ASSERT_EQ(r->nodes[1].children, std::vector<std::uint32_t>{2});
    const TileNode& ext = r->nodes[2];
    EXPECT_EQ(ext.contentUri, "sub/a b.glb");
    EXPECT_EQ(ext.refine, Refine::Add);
    const Sphere s = worldBoundingSphere(ext);
    EXPECT_NEAR(s.center.x, 100.0, 1e-12);
    EXPECT_NEAR(s.center.y, 10.0, 1e-12);
    EXPECT_NEAR(s.radius, 3.0, 1e-12);
}

TEST(Tileset, CyclesAndDepthBombsEndInErrors) {
    const fs::path d = dir("cycle");
    const std::string link = R"({"geometricError": 1, "boundingVolume": {"box": )" + std::string(kBox) + R"(}, "content": {"uri": ")";
    put(d / "a.json", tileset(link + R"(b.json"}})"));
    put(d / "b.json", tileset(link + R"(a.json"}})"));
    auto r = readTileset(d / "a.json");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("cycle: a.json -> b.json -> a.json"), std::string::npos) << r.error().message;
    // 100,000 nested children: an Error, not a stack overflow.
    std::string deep;
    for (int i = 0; i < 100000; ++i) deep += R"({"geometricError": 1, "boundingVolume": {"sphere": [0,0,0,1]}, "children": [)";
    deep += R"({"geometricError": 1, "boundingVolume": {"sphere": [0,0,0,1]}})";
    for (int i = 0; i < 100000; ++i) deep += "]}";
    auto deepResult = parse(tileset(deep));
    ASSERT_FALSE(deepResult.ok());
    EXPECT_NE(deepResult.error().message.find("deeper than 512"), std::string::npos) << deepResult.error().message;
}

TEST(Tileset, DefectsNameTheFilePointerAndReason) {
    const std::string box = R"("boundingVolume": {"box": )" + std::string(kBox) + "}";
    const struct {
        std::string json;
        const char* expected;
        ErrorCode code;
    } cases[] = {
        {tileset(R"({"geometricError": -1, )" + box + "}"), "t.json: /root/geometricError: negative", ErrorCode::InvalidInput},
        {tileset(R"({"geometricError": 1, "boundingVolume": {"box": [1,2,3]}})"), "/root/boundingVolume/box: expected 12 numbers",
         ErrorCode::InvalidInput},
        {tileset(R"({"geometricError": 1, )" + box + R"(, "children": [{"geometricError": 1, "boundingVolume": {"sphere": [0,0,0,"x"]}}]})"),
         "/root/children/0/boundingVolume/sphere/3: expected a number", ErrorCode::InvalidInput},
        {tileset(R"({"geometricError": 1, )" + box + R"(, "refine": "replace"})"), "/root/refine: \"replace\" is not", ErrorCode::InvalidInput},
        {tileset(R"({"geometricError": 1, )" + box + R"(, "transform": [1,0,0,0, 0,1,0,0, 0,0,0,0, 0,0,0,1]})"),
         "/root/transform: not invertible", ErrorCode::InvalidInput},
        {tileset(R"({"geometricError": 1, )" + box + R"(, "children": {}})"), "/root/children: expected an array", ErrorCode::InvalidInput},
        {tileset(R"({"geometricError": 1, "boundingVolume": {"region": [0, 1, 0.1, 0.5, 0, 10]}})"), "south is greater than north",
         ErrorCode::InvalidInput},
        {tileset(R"({"geometricError": 1, )" + box + "}", R"("extensionsRequired": ["EXT_unknown"], )"),
         "/extensionsRequired/0: requires extension EXT_unknown", ErrorCode::Unsupported},
        {R"({"asset": {"version": "2.0"}, "geometricError": 1, "root": {}})", "/asset/version: version \"2.0\"", ErrorCode::Unsupported},
        {R"({"asset": {}, "geometricError": 1})", "/asset/version: missing", ErrorCode::InvalidInput},
        {"{\"asset\": ", "t.json: /: not valid JSON", ErrorCode::InvalidInput},
        {tileset(R"({"geometricError": 1, )" + box + R"(, "extras": {"citylod": {"level": 1}}})"), "/root/extras/citylod: missing \"operator\"",
         ErrorCode::InvalidInput},
    };
    for (const auto& c : cases) {
        auto r = parse(c.json);
        ASSERT_FALSE(r.ok()) << c.expected;
        EXPECT_EQ(r.error().code, c.code) << r.error().message;
        EXPECT_NE(r.error().message.find(c.expected), std::string::npos) << r.error().message;
    }
}

TEST(Tileset, BoundingSpheresContainTheirVolumes) {
    TileNode n;
    // A box with half axes 3, 4, 12 has corners at distance 13 from its centre.
    n.boundingVolume.box = {{1, 2, 3}, glm::dmat3(3, 0, 0, 0, 4, 0, 0, 0, 12)};
    EXPECT_NEAR(worldBoundingSphere(n).radius, 13.0, 1e-12);
    // Scaling by 2 in x only: the sphere grows to contain the stretched box (corner |(6, 4, 12)| = 14).
    n.transform = n.worldTransform = glm::dmat4(glm::dvec4(2, 0, 0, 0), glm::dvec4(0, 1, 0, 0), glm::dvec4(0, 0, 1, 0), glm::dvec4(0, 0, 0, 1));
    EXPECT_NEAR(worldBoundingSphere(n).radius, 14.0, 1e-12);
    EXPECT_NEAR(worldBoundingSphere(n).center.x, 2.0, 1e-12);
    // A region: every corner and the centre of the region (at both heights) lies inside its sphere.
    TileNode g;
    g.boundingVolume.kind = BoundingVolumeKind::Region;
    g.boundingVolume.region = {0.1, 0.8, 0.1003, 0.8002, 0.0, 80.0};
    const Sphere s = worldBoundingSphere(g);
    for (double lon : {0.1, 0.10015, 0.1003})
        for (double lat : {0.8, 0.8001, 0.8002})
            for (double h : {0.0, 40.0, 80.0}) EXPECT_LE(glm::length(geodeticToEcef(lon, lat, h) - s.center), s.radius);
    EXPECT_LT(s.radius, 2000.0);  // ~1.9 km x 1.3 km region: a tight-ish bound, not the whole Earth
    // S2: token "1" is face 0 (centred on +x) and "89c25" a small cell; points of a cell lie in its sphere.
    ASSERT_TRUE(s2CellFromToken("89c25").has_value());
    EXPECT_FALSE(s2CellFromToken("X").has_value());
    EXPECT_EQ(s2TokenFromCell(*s2CellFromToken("89c25")), "89c25");
    EXPECT_NEAR(glm::length(s2CellPoint(*s2CellFromToken("1"), 0.5, 0.5) - glm::dvec3(1, 0, 0)), 0.0, 1e-12);
}
