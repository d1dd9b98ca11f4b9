#include "citylod/preprocess/CityModel.h"

#include <gtest/gtest.h>

using namespace citylod;

TEST(CityModel, CountsAndBoundsCoverEverySurface) {
    CityModel m;
    Building b;
    Surface s;
    s.rings = {{{0, 0, 0}, {10, 0, 0}, {10, 5, 0}}};
    s.triangles = {{0, 1, 2}};
    b.surfaces.push_back(s);
    s.rings = {{{0, 0, 3}, {2, 0, 3}, {2, 2, 8}, {0, 2, 3}}};
    s.triangles = {{0, 1, 2}, {0, 2, 3}};
    b.surfaces.push_back(s);
    m.buildings.push_back(b);
    EXPECT_EQ(m.surfaceCount(), 2u);
    EXPECT_EQ(m.triangleCount(), 3u);
    const Box3 box = m.bounds();
    EXPECT_EQ(box.min, glm::dvec3(0, 0, 0));
    EXPECT_EQ(box.max, glm::dvec3(10, 5, 8));
}

TEST(CityModel, TexturePoolDecodesLazilyAndCountsMissing) {
    TexturePool pool;
    const int missing = pool.add({"gone.jpg", "/nonexistent/gone.jpg", false});
    EXPECT_EQ(pool.missingCount(), 1u);
    EXPECT_TRUE(pool.image(missing).empty());  // a missing texture degrades to "no image", never throws
    EXPECT_TRUE(pool.image(42).empty());        // out of range is empty too
}

TEST(Semantics, NamesFromCityJsonAndCityGml) {
    EXPECT_EQ(semanticClassFromName("RoofSurface"), SemanticClass::Roof);
    EXPECT_EQ(semanticClassFromName("bldg:InteriorWallSurface"), SemanticClass::InteriorWall);
    EXPECT_EQ(semanticClassFromName("Door"), SemanticClass::Door);
    EXPECT_FALSE(semanticClassFromName("NoSuchSurface").has_value());
    EXPECT_EQ(toString(SemanticClass::InteriorWall), "interior wall");
}
