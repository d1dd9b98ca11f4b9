// Feature ids in tiles (assignTileFeatures, TileWriter.h): a leaf tile of a generated building with
// interiors gives every volumetric feature (body, rooms, wall elements, slabs) its own _FEATURE_ID_0 and a
// property-table row naming building, volume and class; read back as the runtime reads tiles, the tile's
// solids and their exact profile are the model's.
#include "ImageCompare.h"
#include "citylod/core/GltfSceneReader.h"
#include "citylod/preprocess/CloseVolumes.h"
#include "citylod/preprocess/Generate.h"
#include "citylod/preprocess/Readers.h"
#include "citylod/preprocess/SectionProfile.h"
#include "citylod/preprocess/Simplify.h"
#include "citylod/preprocess/TileWriter.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

using namespace citylod;
namespace fs = std::filesystem;

namespace {

// The generated building with the most rooms, alone, closed as `citylod build` closes it.
const CityModel& buildingWithRooms() {
    static const CityModel model = [] {
        const fs::path dir = citylod::test::processScratchDir("tile_features_generated");
        fs::remove_all(dir);
        gen::GenerateConfig g;
        g.buildings = 12;
        g.interiors = 12;
        g.textureSize = 16;
        g.seed = 4;
        EXPECT_TRUE(gen::generateDistrict(g, dir).ok());
        auto all = readCityModel(dir / "city.json");
        EXPECT_TRUE(all.ok()) << (all.ok() ? "" : all.error().message);
        CityModel one;
        if (!all) return one;
        std::size_t best = 0, rooms = 0;
        for (std::size_t i = 0; i < all->buildings.size(); ++i) {
            std::size_t r = 0;
            for (const Volume& v : all->buildings[i].volumes) r += v.kind == VolumeKind::Room;
            if (r > rooms) rooms = r, best = i;
        }
        one.buildings = {all->buildings[best]};
        closeOpenVolumes(one);
        return one;
    }();
    return model;
}

struct Tile {
    GlbContent content;
    std::vector<std::uint8_t> glb;
    Scene scene;
};

// The leaf tile `citylod build` writes for building 0 (same mesh path: buildingMesh, optimizeForRendering).
Tile leafTile(const CityModel& model, const NodeMesh& mesh, bool perVolume) {
    Tile t;
    t.content.mesh = &mesh;
    t.content.atlasUvs.assign(mesh.vertexCount(), glm::vec2(0.0f));
    t.content.center = mesh.bounds().center();
    t.content.name = "leaf";
    auto f = assignTileFeatures(mesh, model, {0}, perVolume, t.content);
    EXPECT_TRUE(f.ok()) << (f.ok() ? "" : f.error().message);
    auto glb = encodeGlb(t.content);
    EXPECT_TRUE(glb.ok()) << (glb.ok() ? "" : glb.error().message);
    if (!glb) return t;
    t.glb = std::move(*glb);
    auto scene = readGltfSceneFromMemory(t.glb, "leaf.glb", {});
    EXPECT_TRUE(scene.ok()) << (scene.ok() ? "" : scene.error().message);
    if (scene) t.scene = std::move(*scene);
    return t;
}

std::map<SemanticClass, double> areaByClass(const SectionProfile& p) {
    std::map<SemanticClass, double> a;
    for (const ProfilePolygon& q : p.polygons) a[q.cls] += q.area;
    return a;
}

std::multiset<SemanticClass> classesOf(const std::vector<SectionSolid>& solids) {
    std::multiset<SemanticClass> c;
    for (const SectionSolid& s : solids) c.insert(s.cls);
    return c;
}

} // namespace

TEST(TileFeatures, EveryVolumeOfALeafHasItsOwnIdAndPropertyRow) {
    const CityModel& model = buildingWithRooms();
    ASSERT_EQ(model.buildings.size(), 1u);
    const std::vector<SectionSolid> solids = sectionSolids(model);  // body, then each volume
    ASSERT_GT(solids.size(), 4u) << "a body, rooms and wall elements";
    NodeMesh mesh = buildingMesh(model, 0);
    optimizeForRendering(mesh);
    const Tile tile = leafTile(model, mesh, true);
    ASSERT_EQ(tile.content.featureCount, solids.size()) << "one id per volumetric feature, as sectionSolids groups them";
    ASSERT_EQ(tile.content.featureRows.size(), solids.size());
    // Ids follow sectionSolids' order: row k names solid k (the body first, under the building's id).
    EXPECT_EQ(tile.content.featureRows[0].cls, "building");
    for (std::size_t k = 0; k < solids.size(); ++k) {
        EXPECT_EQ(tile.content.featureRows[k].volume, solids[k].id) << k;
        EXPECT_EQ(tile.content.featureRows[k].building, model.buildings[0].id);
        if (solids[k].cls == SemanticClass::Room) EXPECT_EQ(tile.content.featureRows[k].cls, "room") << k;
    }

    // The GLB carries the table: EXT_structural_metadata, property table 0 with featureCount rows, the
    // feature id set pointing at it, and the class strings decode from the binary chunk as written.
    ASSERT_GT(tile.glb.size(), 20u);
    std::uint32_t jsonLength = 0;
    std::memcpy(&jsonLength, tile.glb.data() + 12, 4);
    const auto json = nlohmann::json::parse(tile.glb.begin() + 20, tile.glb.begin() + 20 + jsonLength);
    const auto& prim = json["meshes"][0]["primitives"][0];
    EXPECT_EQ(prim["extensions"]["EXT_mesh_features"]["featureIds"][0]["propertyTable"], 0);
    EXPECT_EQ(prim["extensions"]["EXT_mesh_features"]["featureIds"][0]["featureCount"], solids.size());
    const auto& table = json["extensions"]["EXT_structural_metadata"]["propertyTables"][0];
    EXPECT_EQ(table["count"], solids.size());
    EXPECT_EQ(json["extensions"]["EXT_structural_metadata"]["schema"]["classes"]["feature"]["properties"]["class"]["type"],
              "STRING");
    const std::size_t binStart = 20 + jsonLength + 8;
    const auto view = [&](int index) {
        const auto& v = json["bufferViews"][std::size_t(index)];
        const std::size_t offset = v["byteOffset"].get<std::size_t>();
        EXPECT_EQ(offset % 8, 0u) << "property table views are 8-byte aligned";
        return tile.glb.data() + binStart + offset;
    };
    const std::uint8_t* values = view(table["properties"]["class"]["values"].get<int>());
    const std::uint8_t* offsets = view(table["properties"]["class"]["stringOffsets"].get<int>());
    for (std::size_t k = 0; k < solids.size(); ++k) {
        std::uint32_t a = 0, b = 0;
        std::memcpy(&a, offsets + 4 * k, 4);
        std::memcpy(&b, offsets + 4 * (k + 1), 4);
        EXPECT_EQ(std::string(reinterpret_cast<const char*>(values) + a, b - a), tile.content.featureRows[k].cls) << k;
    }
}

TEST(TileFeatures, TheTilesSolidsAndProfileAreTheModels) {
    // Read back as the runtime reads tiles, the leaf's features are the model's volumes: the same number of
    // solids with the same classes, and a plane through the middle gives the same areas per class (to float
    // precision of the tile's positions). With one id per building (the old tiles) the rooms, walls and
    // slabs that touch merge into fewer, non-manifold solids: the reason for per-volume ids.
    const CityModel& model = buildingWithRooms();
    ASSERT_EQ(model.buildings.size(), 1u);
    NodeMesh mesh = buildingMesh(model, 0);
    optimizeForRendering(mesh);
    const Tile tile = leafTile(model, mesh, true);
    const std::vector<SectionSolid> fromModel = sectionSolids(model);
    const std::vector<SectionSolid> fromTile = sectionSolids(tile.scene, 1e-4);
    EXPECT_EQ(fromTile.size(), fromModel.size());
    EXPECT_EQ(classesOf(fromTile), classesOf(fromModel));

    const glm::dvec3 c = model.bounds().center();
    for (const glm::dvec3 n : {glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1)}) {
        const ProfilePlane plane{n, -glm::dot(n, c + glm::dvec3(0.13, 0.17, 0.21))};
        const auto expected = areaByClass(sectionProfile(fromModel, plane));
        ProfileOptions po;
        po.weldGrid = 1e-4;  // the tile's float positions
        const SectionProfile fromTileProfile = sectionProfile(fromTile, plane, po);
        EXPECT_EQ(fromTileProfile.openChains.size(), 0u);
        const auto got = areaByClass(fromTileProfile);
        ASSERT_TRUE(expected.count(SemanticClass::Room)) << "the plane cuts rooms";
        for (const auto& [cls, area] : expected) {
            ASSERT_TRUE(got.count(cls)) << int(cls);
            EXPECT_NEAR(got.at(cls), area, 1e-4 * area + 1e-6) << "class " << int(cls) << ", normal " << n.x << n.y << n.z;
        }
    }

    const Tile perBuilding = leafTile(model, mesh, false);
    EXPECT_EQ(perBuilding.content.featureCount, 1u);
    EXPECT_LT(sectionSolids(perBuilding.scene, 1e-4).size(), fromModel.size());
}

TEST(TileFeatures, InconsistentMeshesAreInternalErrors) {
    // A vertex of a building the node does not list, and a patch naming a volume the building lacks, are
    // builder bugs: reported with the tile and vertex, never written as wrong ids.
    const CityModel& model = buildingWithRooms();
    ASSERT_EQ(model.buildings.size(), 1u);
    NodeMesh mesh = buildingMesh(model, 0);
    GlbContent c;
    c.name = "node 7";
    auto outside = assignTileFeatures(mesh, model, {}, true, c);
    ASSERT_FALSE(outside.ok());
    EXPECT_NE(outside.error().message.find("node 7: vertex 0 belongs to a building outside the node"), std::string::npos)
        << outside.error().message;
    mesh.patchTable[0].volume = int(model.buildings[0].volumes.size());
    auto badVolume = assignTileFeatures(mesh, model, {0}, true, c);
    ASSERT_FALSE(badVolume.ok());
    EXPECT_NE(badVolume.error().message.find("names volume"), std::string::npos) << badVolume.error().message;
    // Without per-volume ids the same mesh is one feature: the volume is not looked at.
    ASSERT_TRUE(assignTileFeatures(mesh, model, {0}, false, c).ok());
    EXPECT_EQ(c.featureCount, 1u);
    EXPECT_EQ(c.featureRows[0].cls, "building");
}

namespace {
// A generated district with interiors in every building that can have them, closed as `citylod build`
// closes it.
CityModel districtWithInteriors(std::uint64_t seed) {
    const fs::path dir = citylod::test::processScratchDir("tile_features_level1_" + std::to_string(seed));
    fs::remove_all(dir);
    gen::GenerateConfig g;
    g.buildings = 16;
    g.interiors = 16;
    g.textureSize = 16;
    g.seed = seed;
    EXPECT_TRUE(gen::generateDistrict(g, dir).ok());
    auto all = readCityModel(dir / "city.json");
    EXPECT_TRUE(all.ok()) << (all.ok() ? "" : all.error().message);
    if (!all) return {};
    closeOpenVolumes(*all);
    return std::move(*all);
}
} // namespace

// Level-1 parents (the default conflate+qem operator over all buildings of a district as one group) keep
// every room, wall element and slab closed, so `citylod build` gives them per-volume ids too: the tile has
// one id per (building, volume) and each volume's triangles are still a closed part. QEM does reduce them
// (fewer triangles), so this is not the leaves passed through.
TEST(TileFeatures, LevelOneParentsKeepVolumesClosedAndGetPerVolumeIds) {
    const Operator op = defaultOperator(HlodOptions{});
    for (std::uint64_t seed : {4u, 7u, 11u}) {
        const CityModel model = districtWithInteriors(seed);
        ASSERT_FALSE(model.buildings.empty());
        std::vector<NodeMesh> leaves;
        std::vector<const NodeMesh*> children;
        std::vector<int> buildings;
        std::size_t volumes = 0, leafTriangles = 0;
        for (std::size_t b = 0; b < model.buildings.size(); ++b) leaves.push_back(buildingMesh(model, b));
        for (std::size_t b = 0; b < leaves.size(); ++b) {
            ASSERT_TRUE(volumesStayClosed(leaves[b])) << "seed " << seed << " building " << b;
            children.push_back(&leaves[b]);
            buildings.push_back(int(b));
            std::set<int> v;
            for (const std::uint32_t p : leaves[b].patches) v.insert(leaves[b].patchTable[p].volume);
            volumes += v.size();
            leafTriangles += leaves[b].triangleCount();
        }
        auto parent = op.apply(OperatorInput{1, children, &model, buildings});
        ASSERT_TRUE(parent.ok());
        EXPECT_LT(parent->triangleCount(), leafTriangles * 3 / 4) << "seed " << seed << ": simplified";
        EXPECT_TRUE(volumesStayClosed(*parent)) << "seed " << seed;
        GlbContent content;
        content.name = "level 1";
        ASSERT_TRUE(assignTileFeatures(*parent, model, buildings, true, content).ok());
        EXPECT_EQ(content.featureCount, volumes) << "seed " << seed << ": every volume survives with its own id";
        std::size_t rooms = 0;
        for (const auto& row : content.featureRows) rooms += row.cls == "room";
        EXPECT_GT(rooms, 10u) << "seed " << seed;
    }
}

// The check fails where caps would be wrong: a volume with a triangle missing (open), and a triangle whose
// corners belong to different volumes (its id would be split between them).
TEST(TileFeatures, VolumesStayClosedRejectsOpenAndMixedVolumes) {
    const CityModel& model = buildingWithRooms();
    const NodeMesh closed = buildingMesh(model, 0);
    ASSERT_TRUE(volumesStayClosed(closed));
    NodeMesh open = closed;
    open.indices.resize(open.indices.size() - 3);
    EXPECT_FALSE(volumesStayClosed(open));
    NodeMesh mixed = closed;
    // Give one corner of the first triangle a patch of another volume (a copy of the vertex, same position,
    // so the edges stay paired and only the mixing is wrong).
    const std::uint32_t v = mixed.indices[0];
    const int volume = mixed.patchTable[mixed.patches[v]].volume;
    MeshPatch other = mixed.patchTable[mixed.patches[v]];
    other.volume = volume + 1;
    mixed.patchTable.push_back(other);
    mixed.positions.push_back(mixed.positions[v]);
    mixed.normals.push_back(mixed.normals[v]);
    mixed.uvs.push_back(mixed.uvs[v]);
    mixed.features.push_back(mixed.features[v]);
    mixed.semantics.push_back(mixed.semantics[v]);
    mixed.patches.push_back(std::uint32_t(mixed.patchTable.size() - 1));
    mixed.indices[0] = std::uint32_t(mixed.positions.size() - 1);
    EXPECT_FALSE(volumesStayClosed(mixed));
}
