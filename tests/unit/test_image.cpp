#include "ImageCompare.h"
#include "citylod/core/Image.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace citylod;

TEST(Image, PngRoundTripKeepsPixels) {
    Image img = makeImage(5, 3, 4, 0);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            img.at(x, y)[0] = std::uint8_t(x * 50);
            img.at(x, y)[1] = std::uint8_t(y * 100);
            img.at(x, y)[2] = 7;
            img.at(x, y)[3] = 255;
        }
    const auto path = std::filesystem::path(test::testOutputDir()) / "roundtrip.png";
    ASSERT_TRUE(writePng(path, img).ok());
    auto back = loadImage(path, 4);
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->width, 5);
    EXPECT_EQ(back->height, 3);
    EXPECT_EQ(back->pixels, img.pixels);  // PNG is lossless
}

TEST(Image, FlipRowsSwapsTopAndBottom) {
    Image img = makeImage(1, 3, 1, 0);
    img.pixels = {1, 2, 3};
    flipRows(img);
    EXPECT_EQ(img.pixels, (std::vector<std::uint8_t>{3, 2, 1}));
}

TEST(Image, DecodeGarbageIsAnErrorNamingTheSource) {
    const std::vector<std::uint8_t> junk{0x00, 0x01, 0x02, 0x03, 0x04};
    auto r = decodeImage(junk, "junk.png");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::InvalidInput);
    EXPECT_NE(r.error().message.find("junk.png"), std::string::npos);
}

TEST(Image, LoadMissingFileIsNotFound) {
    auto r = loadImage("/nonexistent/citylod/none.png");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::NotFound);
}

TEST(Image, ChannelMeansOfUniformImage) {
    const Image img = makeImage(4, 4, 3, 90);
    const auto m = channelMeans(img);
    ASSERT_EQ(m.size(), 3u);
    EXPECT_DOUBLE_EQ(m[0], 90.0);
}
