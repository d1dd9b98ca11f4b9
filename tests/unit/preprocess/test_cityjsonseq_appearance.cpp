// CityJSONSeq features that each repeat the same appearance (as 3DBAG and our generator write them) must
// not grow the model feature by feature: identical materials and texture files are reused.

#include "ImageCompare.h"
#include "citylod/core/FileIo.h"
#include "citylod/preprocess/Readers.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace citylod;

TEST(CityJsonSeqAppearance, RepeatedAppearanceIsReusedNotDuplicated) {
    const auto dir = std::filesystem::path(test::processScratchDir("seq-appearance"));
    std::filesystem::create_directories(dir);
    std::string text = R"({"type":"CityJSON","version":"2.0","transform":{"scale":[0.001,0.001,0.001],"translate":[0,0,0]},"CityObjects":{},"vertices":[]})";
    text += "\n";
    for (int i = 0; i < 50; ++i) {
        const std::string id = "b" + std::to_string(i);
        const std::string x = std::to_string(i * 20000);
        text += R"({"type":"CityJSONFeature","id":")" + id + R"(","CityObjects":{")" + id +
                R"(":{"type":"Building","geometry":[{"type":"MultiSurface","lod":"2","boundaries":[[[0,1,2]]],)"
                R"("material":{"m":{"values":[0]}},"texture":{"t":{"values":[[[0,0,1,2]]]}}}]}},)"
                R"("vertices":[[)" + x + R"(,0,0],[)" + x + R"(,1000,0],[)" + x + R"(,0,1000]],)"
                R"("appearance":{"materials":[{"name":"brick","diffuseColor":[0.8,0.2,0.1]}],)"
                R"("textures":[{"type":"PNG","image":"facade.png"}],"vertices-texture":[[0,0],[1,0],[1,1]]}})";
        text += "\n";
    }
    const auto file = dir / "district.city.jsonl";
    ASSERT_TRUE(writeFileAtomic(file, text).ok());

    auto model = readCityJsonSeq(file);
    ASSERT_TRUE(model.ok()) << model.error().message;
    EXPECT_EQ(model->buildings.size(), 50u);
    EXPECT_EQ(model->materials.size(), 1u);  // 50 features, one material
    EXPECT_EQ(model->textures.size(), 1u);   // and one texture entry
    int missingWarnings = 0;
    for (const auto& w : model->warnings) missingWarnings += w.find("facade.png") != std::string::npos;
    EXPECT_EQ(missingWarnings, 1);  // the missing image is named once, not once per feature
    for (const auto& b : model->buildings) {
        ASSERT_EQ(b.surfaces.size(), 1u);
        EXPECT_EQ(b.surfaces[0].material, 0);
        EXPECT_EQ(b.surfaces[0].texture, 0);
    }
}
