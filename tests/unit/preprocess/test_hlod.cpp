// The HLOD build (library level) on a generated 100-building district and on real data; the tileset
// checks are in test_hlod_tiles.cpp (see test_hlod_fixture.h for why).

#include "test_hlod_fixture.h"

#include "citylod/preprocess/Build.h"
#include "citylod/preprocess/Generate.h"
#include "citylod/preprocess/Readers.h"
#include "citylod/preprocess/RoadNetwork.h"

#include "ImageCompare.h"

#include <gtest/gtest.h>

using namespace citylod;
namespace fs = std::filesystem;

namespace citylod::hlodtest {
namespace {
BuiltInfo buildFrom(const fs::path& city, const fs::path& roads, const fs::path& out, std::size_t leafBudget) {
    BuiltInfo info;
    auto model = readCityModel(city);
    EXPECT_TRUE(model.ok()) << (model.ok() ? "" : model.error().message);
    if (!model) return info;
    if (!roads.empty()) {
        RoadReadOptions rr;
        rr.targetEpsg = model->epsg;
        rr.origin = model->origin;
        auto r = readRoadsGeoJson(roads, rr);
        EXPECT_TRUE(r.ok());
        if (r) model->roads = r->roads;
    }
    auto c = clusterCity(*model);
    EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().message);
    if (!c) return info;
    fs::remove_all(out);
    BuildOptions o;
    o.out = out;
    o.leafTexelBudget = leafBudget;
    auto rep = buildTileset(*model, c->tree, o);
    EXPECT_TRUE(rep.ok()) << (rep.ok() ? "" : rep.error().message);
    if (!rep) return info;
    info.ok = true;
    info.out = out;
    for (const auto& b : model->buildings) info.buildingIds.push_back(b.id);
    for (std::size_t n = 0; n < c->tree.nodes.size(); ++n)
        if (c->tree.nodes[n].children.empty()) info.leafNodes.push_back(int(n));
    info.clusterNodes = c->tree.nodes.size();
    for (const auto& l : rep->levels) {
        info.levelNodes.push_back(l.nodes + l.kdHalves);  // every node of the level, k-d halves included
        info.levelTriangles.push_back(l.triangles);
        EXPECT_LE(l.largestAtlasSide, 4096) << "level " << l.level;  // no atlas over the cap
    }
    info.missingTextureWarnings = rep->missingTextureWarnings;
    info.originX = model->origin.x;
    return info;
}
} // namespace

const BuiltInfo& builtDistrict() {
    static const BuiltInfo b = [] {
        const fs::path dir = fs::path(citylod::test::processScratchDir("hlod_district"));
        gen::GenerateConfig g;
        g.buildings = 100;
        g.interiors = 0;
        g.textureSize = 64;
        auto s = gen::generateDistrict(g, dir / "in");
        EXPECT_TRUE(s.ok());
        return buildFrom(dir / "in" / "city.json", dir / "in" / "roads.geojson", dir / "out", 128 * 128);
    }();
    return b;
}

BuiltInfo buildRealFile(const std::string& file, const std::string& name, std::size_t leafTexelBudget) {
    return buildFrom(file, {}, fs::path(citylod::test::processScratchDir("hlod_" + name)), leafTexelBudget);
}

} // namespace citylod::hlodtest

TEST(HlodDistrict, BuildsOneLeafPerBuilding) {
    const auto& b = hlodtest::builtDistrict();
    ASSERT_TRUE(b.ok);
    EXPECT_EQ(b.buildingIds.size(), 100u);
    ASSERT_GE(b.levelTriangles.size(), 3u);
    EXPECT_EQ(b.levelNodes.front(), 100u);  // level 0: one leaf per building
    EXPECT_EQ(b.leafNodes.size(), 100u);
}
