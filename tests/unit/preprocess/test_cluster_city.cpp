// The whole clustering pipeline (clusterCity) on a hand-made district with a known answer, and on real data.

#include "HandMadeBuildings.h"
#include "ImageCompare.h"
#include "citylod/preprocess/Clustering.h"
#include "citylod/preprocess/Readers.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

using namespace citylod;

namespace {

Building box(const std::string& id, double x0, double y0, double x1, double y1, double z1) {
    Building b;
    b.id = id;
    test::addBox(b, x0, y0, x1, y1, 0.0, z1);
    return b;
}

Road road(std::vector<glm::dvec2> pts, int hierarchy) {
    Road r;
    r.points = std::move(pts);
    r.hierarchy = hierarchy;
    r.width = 8.0;
    return r;
}

void expectPartitionAtEveryLevel(const ClusterTree& t, std::size_t buildingCount) {
    for (int level = 0; level < t.levels; ++level) {
        std::vector<int> count(buildingCount, 0);
        for (const auto& n : t.nodes)
            if (n.level <= level && (n.parent < 0 || t.nodes[std::size_t(n.parent)].level > level))
                for (int b : n.buildings) ++count[std::size_t(b)];
        for (std::size_t b = 0; b < buildingCount; ++b) ASSERT_EQ(count[b], 1) << "building " << b << " level " << level;
    }
}

} // namespace

TEST(ClusterCity, CrossShapedStreetsGiveFourCellsAndATowerStaysAlone) {
    // A 400 m square ring road (hierarchy 0) with two crossing local streets (hierarchy 3) through its
    // centre: four cells. In each quadrant a row of four 10 m houses 4 m apart; in the south-west one of
    // them is a 50 m tower: 40 m above its neighbours, so a landmark.
    CityModel m;
    m.roads.push_back(road({{-200, -200}, {200, -200}, {200, 200}, {-200, 200}, {-200, -200}}, 0));
    m.roads.push_back(road({{-200, 0}, {200, 0}}, 3));
    m.roads.push_back(road({{0, -200}, {0, 200}}, 3));
    int n = 0;
    for (const glm::dvec2 q : {glm::dvec2(-100, -100), glm::dvec2(100, -100), glm::dvec2(-100, 100), glm::dvec2(100, 100)})
        for (int i = 0; i < 4; ++i) {
            const double x = q.x - 30 + i * 16.0, y = q.y;
            const bool tower = q.x < 0 && q.y < 0 && i == 1;
            m.buildings.push_back(box("b" + std::to_string(n++), x, y, x + 12, y + 12, tower ? 50.0 : 10.0));
        }
    auto r = clusterCity(m);
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_FALSE(r->cells.levels.empty());
    // Finest partition: four bounded cells hold the buildings, four per cell.
    std::set<int> cells(r->cells.levels.front().cellOfBuilding.begin(), r->cells.levels.front().cellOfBuilding.end());
    EXPECT_EQ(cells.size(), 4u);
    EXPECT_TRUE(r->landmark[1]);
    for (std::size_t b = 0; b < m.buildings.size(); ++b)
        if (b != 1) EXPECT_FALSE(r->landmark[b]) << b;
    // The tower's leaf hangs directly under its road cell (level 2), not under a group.
    const ClusterNode& tower = r->tree.nodes[std::size_t(r->tree.leafOfBuilding[1])];
    ASSERT_GE(tower.parent, 0);
    EXPECT_EQ(r->tree.nodes[std::size_t(tower.parent)].level, 2);
    // The other rows are groups: buildings 4..7 share one.
    EXPECT_EQ(r->groupOfBuilding[4], r->groupOfBuilding[7]);
    EXPECT_NE(r->groupOfBuilding[4], r->groupOfBuilding[8]);
    expectPartitionAtEveryLevel(r->tree, m.buildings.size());
    EXPECT_TRUE(r->tree.fallback.empty());
}

TEST(ClusterCity, RealZurichClustersAndDrawsItsMap) {
    CITYLOD_REQUIRE_SHARED_FILE(path, "cityjson/cjio-testdata/zurich/zurich_subset_lod2.json");
    auto model = readCityModel(path);
    ASSERT_TRUE(model.ok()) << model.error().message;
    auto r = clusterCity(*model);
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->facts.size(), 49u);
    expectPartitionAtEveryLevel(r->tree, 49);
    EXPECT_EQ(r->tree.nodes[std::size_t(r->tree.root)].buildings.size(), 49u);
    EXPECT_FALSE(r->tree.fallback.empty());  // no roads in the file: it says which fallback it used
    for (const auto& f : r->facts) EXPECT_GT(f.footprintArea, 1.0);
    const auto dir = std::filesystem::path(test::testOutputDir());
    ASSERT_TRUE(writeClusterSvg(dir / "zurich-cluster.svg", *model, *r).ok());
    ASSERT_TRUE(writeClusterTreeJson(dir / "zurich-cluster.json", *model, *r).ok());
    EXPECT_GT(std::filesystem::file_size(dir / "zurich-cluster.svg"), 1000u);
}

TEST(ClusterCity, RealDelftUsesItsRoadSurfacesAsTheNetwork) {
    // Delft models its streets as CityJSON Road objects; their outlines become the road network, so the
    // 160 buildings fall into road cells (no fallback) and every level partitions them.
    CITYLOD_REQUIRE_SHARED_FILE(path, "cityjson/cjio-testdata/delft.json");
    auto model = readCityModel(path);
    ASSERT_TRUE(model.ok()) << model.error().message;
    ASSERT_EQ(model->buildings.size(), 160u);
    ASSERT_FALSE(model->roads.empty());
    auto r = clusterCity(*model);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(r->tree.fallback.empty()) << r->tree.fallback;
    EXPECT_FALSE(r->cells.levels.empty());
    EXPECT_GT(r->proximity.size(), 100u);  // terraced rows: many neighbours
    expectPartitionAtEveryLevel(r->tree, 160);
    // Groups are real: far fewer than buildings, and none spans two finest cells.
    std::set<int> groups(r->groupOfBuilding.begin(), r->groupOfBuilding.end());
    EXPECT_LT(groups.size(), 80u);
    const auto& cellOf = r->cells.levels.front().cellOfBuilding;
    for (std::size_t a = 0; a < 160; ++a)
        for (std::size_t b = a + 1; b < 160; ++b)
            if (r->groupOfBuilding[a] == r->groupOfBuilding[b]) EXPECT_EQ(cellOf[a], cellOf[b]);
    ASSERT_TRUE(writeClusterSvg(std::filesystem::path(test::testOutputDir()) / "delft-cluster.svg", *model, *r).ok());
}
