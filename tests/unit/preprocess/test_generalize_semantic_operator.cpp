// The `semantic` operator (seed 000 §4.2–4.4 with closing + QEM post-processing) on hand-built nodes:
// touching parts of one material become one closed part named by the taxonomy's lowest common ancestor,
// parts of different materials stay apart, open pieces pass through, and the level policy parses it.

#include "GeneralizeShapes.h"
#include "ImageCompare.h"

#include "citylod/preprocess/CloseVolumes.h"
#include "citylod/preprocess/Generalize.h"
#include "citylod/preprocess/Readers.h"

#include <gtest/gtest.h>

using namespace citylod;
using citylod::test::boxMesh;
using citylod::test::componentCount;

namespace {
// Feature f has material materials[f].
std::function<int(std::uint32_t)> materials(std::vector<int> m) {
    return [m](std::uint32_t f) { return f < m.size() ? m[f] : -1; };
}

NodeMesh withClass(NodeMesh m, SemanticClass c) {
    std::fill(m.semantics.begin(), m.semantics.end(), c);
    return m;
}
} // namespace

TEST(SemanticOperator, DefaultTaxonomyJoinsSurfacesIntoABuildingPart) {
    // The embedded CityGML taxonomy: walls, roof and ground meet in BuildingPart, a part and an
    // installation in Building, a window and a door in Opening, a window and its wall in WallSurface.
    const Taxonomy& t = defaultTaxonomy();
    EXPECT_EQ(t.lowestCommonAncestor({"WallSurface", "RoofSurface", "GroundSurface"}), "BuildingPart");
    EXPECT_EQ(t.lowestCommonAncestor({"BuildingPart", "BuildingInstallation"}), "Building");
    EXPECT_EQ(t.lowestCommonAncestor({"Window", "Door"}), "Opening");
    EXPECT_EQ(t.lowestCommonAncestor({"Window", "WallSurface"}), "WallSurface");
    EXPECT_EQ(taxonomyName(SemanticClass::Installation), "BuildingInstallation");
}

TEST(SemanticOperator, TouchingRowHousesOfOneMaterialBecomeOneClosedPart) {
    // Two 6 x 8 x 5 m houses (features 0 and 1, one material) 0.2 m apart and a 0.4 x 8 x 0.3 m ledge box
    // (feature 2, class Installation, same material) against the first house's front at 3 m: every joint
    // is narrower than t = 1 m, so the graph joins all three; the closing fills the 0.2 m gap, so the
    // result is one connected closed solid. Its class is the LCA of BuildingPart (walls + roof + ground of
    // each house) and BuildingInstallation: Building.
    NodeMesh node = boxMesh({0, 0, 0}, {6, 8, 5}, 0);
    node.append(boxMesh({6.2, 0, 0}, {12.2, 8, 5}, 1));
    node.append(withClass(boxMesh({-0.4, 0, 3}, {0, 8, 3.3}, 2), SemanticClass::Installation));
    SemanticGeneralizeOptions o;
    o.t = 1.0;
    auto r = semanticGeneralize(node, materials({7, 7, 7}), defaultTaxonomy(), o);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->components, 3u);
    ASSERT_EQ(r->parts.size(), 1u);
    EXPECT_EQ(r->parts[0].semantic, "Building");
    EXPECT_EQ(r->parts[0].members, 3u);
    EXPECT_EQ(r->parts[0].material, 7);
    EXPECT_EQ(r->fallbackGroups, 0u);
    EXPECT_EQ(componentCount(r->mesh), 1u);
    EXPECT_TRUE(checkMesh(r->mesh).closedAndOriented());
    // Volume of the houses plus the bridged gap (12.2 x 8 x 5 = 488 m³), the ledge on top, within the
    // grid's half-metre steps.
    EXPECT_NEAR(signedVolume(r->mesh), 488.0, 30.0);
    // "Building" is above the surface level: each triangle keeps its nearest input class, so the roof is
    // still a roof in the tile.
    EXPECT_NE(std::find(r->mesh.semantics.begin(), r->mesh.semantics.end(), SemanticClass::Roof), r->mesh.semantics.end());
}

TEST(SemanticOperator, PartsOfDifferentMaterialsStayApart) {
    // The same two houses, but of materials 1 and 2: they never merge however close (§4.2), so two closed
    // parts come out, each a BuildingPart, and the 0.2 m gap stays open between them.
    NodeMesh node = boxMesh({0, 0, 0}, {6, 8, 5}, 0);
    node.append(boxMesh({6.2, 0, 0}, {12.2, 8, 5}, 1));
    SemanticGeneralizeOptions o;
    o.t = 1.0;
    auto r = semanticGeneralize(node, materials({1, 2}), defaultTaxonomy(), o);
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->parts.size(), 2u);
    for (const SemanticPart& p : r->parts) {
        EXPECT_EQ(p.members, 1u);
        EXPECT_EQ(p.semantic, "BuildingPart");
    }
    EXPECT_NE(r->parts[0].material, r->parts[1].material);
    EXPECT_EQ(componentCount(r->mesh), 2u);
    EXPECT_TRUE(checkMesh(r->mesh).closedAndOriented());
    EXPECT_NEAR(signedVolume(r->mesh), 2 * 240.0, 20.0);
}

TEST(SemanticOperator, SurfaceLevelAncestorNamesEveryTriangle) {
    // Two wall slabs (every face WallSurface) 0.3 m apart merge; their LCA is WallSurface itself, a class
    // of the tile's _SEMANTIC attribute, so every vertex of the part is Wall (the slabs' tops and bottoms
    // included).
    NodeMesh node = withClass(boxMesh({0, 0, 0}, {4, 0.4, 3}, 0), SemanticClass::Wall);
    node.append(withClass(boxMesh({0, 0.7, 0}, {4, 1.1, 3}, 1), SemanticClass::Wall));
    SemanticGeneralizeOptions o;
    o.t = 1.0;
    auto r = semanticGeneralize(node, materials({0, 0}), defaultTaxonomy(), o);
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r->parts.size(), 1u);
    EXPECT_EQ(r->parts[0].semantic, "WallSurface");
    for (SemanticClass c : r->mesh.semantics) EXPECT_EQ(c, SemanticClass::Wall);
}

TEST(SemanticOperator, OpenPiecesPassThroughUnchanged) {
    // A closed house and, far away, one open quad (a wall surface without a solid): the quad cannot be a
    // component (no inside to voxelize), so it is copied as is, and the house becomes a part.
    NodeMesh node = boxMesh({0, 0, 0}, {6, 8, 5}, 0);
    NodeMesh quad = boxMesh({50, 0, 0}, {54, 1, 3}, 1);
    quad.indices.erase(quad.indices.begin(), quad.indices.end() - 6);  // its last wall: two triangles, open borders
    node.append(quad);
    auto r = semanticGeneralize(node, materials({0, 0}), defaultTaxonomy(), {});
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->components, 1u);
    EXPECT_EQ(r->keptOpen, 1u);
    ASSERT_EQ(r->parts.size(), 1u);
    const auto check = checkMesh(r->mesh);
    EXPECT_EQ(check.boundaryEdges, 4u);  // the quad's border, nothing else
    EXPECT_EQ(r->mesh.triangleCount(), r->parts[0].triangleCount + 2);
}

TEST(SemanticOperator, PolicyParsesSemanticAndRefusesABadT) {
    HlodOptions options;
    auto ops = parseOperatorPolicy("level1=semantic:0.5,level2=semantic", options, {});
    ASSERT_TRUE(ops.ok()) << ops.error().message;
    EXPECT_EQ(ops->at(1).name, "semantic:0.5");
    EXPECT_EQ(ops->at(2).name, "semantic:2");  // default t = 2^(level-1)
    auto bad = parseOperatorPolicy("level1=semantic:-1", options, {});
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("semantic's t must be a positive number"), std::string::npos) << bad.error().message;
}

TEST(SemanticOperator, OperatorOnANodeOfTwoBuildingsIsClosed) {
    // Through the HLOD hook: children meshes of two touching houses (CityModel without materials: one
    // material for all) give one closed mesh, smaller than the children's triangles would be after voxels.
    NodeMesh a = boxMesh({0, 0, 0}, {6, 8, 5}, 0), b = boxMesh({6, 0, 0}, {12, 8, 7}, 1);
    const NodeMesh* children[] = {&a, &b};
    CityModel model;
    model.buildings.resize(2);
    HlodOptions options;
    GeneralizeContext context;
    context.projectTextures = false;
    auto op = makeNamedOperator("semantic:1", 1, options, context);
    ASSERT_TRUE(op.ok());
    OperatorInput in;
    in.level = 1;
    in.children = children;
    in.model = &model;
    in.buildings = {0, 1};
    auto mesh = op->apply(in);
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    EXPECT_TRUE(checkMesh(*mesh).closedAndOriented());
    EXPECT_EQ(componentCount(*mesh), 1u);
    // 6 x 8 x 5 + 6 x 8 x 7 = 576 m³ on a 0.5 m grid aligned with the walls: exact.
    EXPECT_NEAR(signedVolume(*mesh), 576.0, 1e-6);
}

TEST(SemanticOperator, ZurichLod2PartsComeOutClosed) {
    // Real LoD2 (cjio-testdata Zurich, 49 buildings of 161 BuildingParts, no materials: one material), closed
    // first as citylod build does, all in one node at t = 2 m: some components merge, every merged part is a
    // closed, consistently oriented solid (the voxel closing, QEM'd while it stays closed) named above the
    // surface level (BuildingPart or Building), and every part bounds positive volume (unmerged ones may be
    // their input: BuildingParts sharing wall faces, a union of solids but not a 2-manifold).
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cjio-testdata/zurich/zurich_subset_lod2.json");
    auto model = readCityModel(file);
    ASSERT_TRUE(model) << model.error().message;
    closeOpenVolumes(*model);
    NodeMesh node;
    for (std::size_t i = 0; i < model->buildings.size(); ++i) node.append(buildingMesh(*model, i));
    SemanticGeneralizeOptions o;
    o.t = 2.0;
    auto r = semanticGeneralize(node, materials({}), defaultTaxonomy(), o);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_GT(r->components, 0u);
    std::size_t merged = 0, partTriangles = 0;
    for (const SemanticPart& p : r->parts) {
        NodeMesh part;
        part.positions = r->mesh.positions;
        part.indices.assign(r->mesh.indices.begin() + std::ptrdiff_t(3 * p.firstTriangle),
                            r->mesh.indices.begin() + std::ptrdiff_t(3 * (p.firstTriangle + p.triangleCount)));
        partTriangles += p.triangleCount;
        if (p.members > 1) {
            ++merged;
            EXPECT_TRUE(checkMesh(part).closedAndOriented()) << p.semantic << ", " << p.members << " members";
            EXPECT_TRUE(p.semantic == "BuildingPart" || p.semantic == "Building") << p.semantic;
        }
        EXPECT_GT(signedVolume(part), 0.0);
    }
    EXPECT_GT(merged, 0u);
    EXPECT_LE(partTriangles, r->mesh.triangleCount());
}

TEST(SemanticOperator, TJunctionsStillBoundASolid) {
    // A box whose last wall quad is split at the midpoint m of its top edge (triangles v0 v1 v2, v0 v2 m,
    // v0 m v3) while the roof keeps the long edge v3 v2: no welded edge pairs up along the top, but the
    // segments v2 m and m v3 cancel v3 v2 on their common line, so the box bounds a solid and becomes a
    // component. The same box with the wall's last triangle removed has a real hole and stays open.
    NodeMesh box = boxMesh({0, 0, 0}, {4, 3, 2}, 0);
    const std::size_t n = box.indices.size();
    const std::uint32_t v0 = box.indices[n - 6], v1 = box.indices[n - 5], v2 = box.indices[n - 4], v3 = box.indices[n - 1];
    box.positions.push_back((box.positions[v2] + box.positions[v3]) / 2.0);
    box.normals.push_back(box.normals[v2]);
    box.uvs.push_back(box.uvs[v2]);
    box.features.push_back(0);
    box.semantics.push_back(SemanticClass::Wall);
    box.patches.push_back(0);
    const auto m = std::uint32_t(box.positions.size() - 1);
    box.indices.resize(n - 6);
    box.indices.insert(box.indices.end(), {v0, v1, v2, v0, v2, m, v0, m, v3});
    ASSERT_FALSE(checkMesh(box).closedAndOriented());  // boundary edges by welded position
    auto r = semanticGeneralize(box, materials({0}), defaultTaxonomy(), {});
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->components, 1u);
    EXPECT_EQ(r->keptOpen, 0u);

    NodeMesh holed = box;
    holed.indices.resize(holed.indices.size() - 3);
    auto h = semanticGeneralize(holed, materials({0}), defaultTaxonomy(), {});
    ASSERT_TRUE(h.ok());
    EXPECT_EQ(h->components, 0u);
    EXPECT_EQ(h->keptOpen, 1u);
}
