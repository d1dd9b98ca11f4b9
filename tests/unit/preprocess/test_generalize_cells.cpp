// Cell blocks (seed 001 §21.3.1) on a hand-made 100 x 100 m cell whose block height, area and outliers are
// known in closed form.

#include "GeneralizeShapes.h"

#include "citylod/preprocess/Generalize.h"

#include <gtest/gtest.h>

using namespace citylod;

namespace {

FootprintPolygon square(double x0, double y0, double x1, double y1) {
    return FootprintPolygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};
}

CellBlockBuilding building(int id, double area, double height, bool landmark = false) {
    CellBlockBuilding b;
    b.building = id;
    b.footprintArea = area;
    b.height = height;
    b.landmark = landmark;
    return b;
}

} // namespace

TEST(CellBlock, HeightIsTheAreaWeightedMeanAndStreetsAreCutOut) {
    // Two buildings, 1000 m² at 8 m and 3000 m² at 12 m: h = (1000·8 + 3000·12) / 4000 = 11 m (a plain mean
    // would give 10). A 10 m wide road runs along the cell's south edge (y = 0), so its 5 m half-buffer
    // comes off the cell: the block is 100 x 95 m, volume 100 · 95 · 11 = 104,500 m³.
    const std::vector<CellBlockBuilding> members{building(0, 1000, 8), building(1, 3000, 12)};
    Road road;
    road.points = {{-20, 0}, {120, 0}};
    road.width = 10.0;
    auto r = cellBlock(square(0, 0, 100, 100), std::span<const Road>(&road, 1), members);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_NEAR(r->height, 11.0, 1e-12);
    EXPECT_TRUE(r->apart.empty());
    EXPECT_TRUE(checkMesh(r->block).closedAndOriented());
    EXPECT_NEAR(signedVolume(r->block), 100.0 * 95.0 * 11.0, 1e-3);
    const Box3 box = r->block.bounds();
    EXPECT_NEAR(box.min.y, 5.0, 1e-9);
    EXPECT_NEAR(box.max.z, 11.0, 1e-9);
}

TEST(CellBlock, TwoSigmaOutlierAndLandmarkStayApart) {
    // Ten 100 m² houses at 10 m and one 100 m² tower at 40 m: h̄ = (10·1000 + 40·100)/1100 = 12.73,
    // σ² = (10·100·2.73² + 100·27.27²)/1100 = 74.4, σ = 8.63, h̄ + 2σ = 29.98 < 40, so the tower is an
    // outlier; a landmark (whatever its height) is apart too. The block is the houses' mean: 10 m.
    std::vector<CellBlockBuilding> members;
    for (int i = 0; i < 10; ++i) members.push_back(building(i, 100, 10));
    members.push_back(building(10, 100, 40));
    members.push_back(building(11, 100, 11, true));
    auto r = cellBlock(square(0, 0, 60, 60), {}, members);
    ASSERT_TRUE(r.ok());
    EXPECT_NEAR(r->meanAll, 14000.0 / 1100.0, 1e-9);
    EXPECT_EQ(r->apart, (std::vector<int>{10, 11}));
    EXPECT_NEAR(r->height, 10.0, 1e-12);
    EXPECT_TRUE(checkMesh(r->block).closedAndOriented());
}

TEST(CellBlock, SparseCellKeepsItsBuildings) {
    // 100 m² of buildings in a 10,000 m² cell is a 1% share, under the 10% bound: no block, all apart.
    const std::vector<CellBlockBuilding> members{building(3, 60, 9), building(4, 40, 6)};
    auto r = cellBlock(square(0, 0, 100, 100), {}, members);
    ASSERT_TRUE(r.ok());
    EXPECT_TRUE(r->block.empty());
    EXPECT_EQ(r->apart, (std::vector<int>{3, 4}));
}

TEST(CellBlock, ClockwiseCellIsAnError) {
    FootprintPolygon cw = square(0, 0, 10, 10);
    std::reverse(cw.outer.begin(), cw.outer.end());
    auto r = cellBlock(cw, {}, std::vector<CellBlockBuilding>{building(0, 50, 5)});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::InvalidInput);
}
