// JPEG decoding through libjpeg-turbo (engine/src/core/JpegDecode.cpp), on files made by the atlas encoder
// (encodeJpeg, Atlas.h) the way `citylod build` writes tile textures. Here rather than with the core's
// image tests because the encoder lives in preprocess.

#include "core/JpegDecode.h"

#include "citylod/core/Image.h"
#include "citylod/preprocess/Atlas.h"

#include <gtest/gtest.h>

#include <cstdlib>

using namespace citylod;

namespace {

// 64 x 48 RGB: a red ramp across, a green ramp down, a blue one along the diagonal. Smooth, so JPEG at
// quality 95 (chroma at half resolution) stays within a few levels of it; and swapped channels, flipped
// rows or a wrong stride are tens of levels off almost everywhere.
Image testPattern() {
    Image image = makeImage(64, 48, 3);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            std::uint8_t* p = image.at(x, y);
            p[0] = std::uint8_t(x * 4);
            p[1] = std::uint8_t(y * 5);
            p[2] = std::uint8_t(x + 2 * y);
        }
    return image;
}

std::vector<std::uint8_t> encoded(const Image& image) {
    auto jpeg = encodeJpeg(image, 95);
    EXPECT_TRUE(jpeg.ok());
    return jpeg ? *jpeg : std::vector<std::uint8_t>{};
}

// Mean absolute difference over the first three channels of two images of one size.
double meanError(const Image& a, const Image& b) {
    double sum = 0.0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = 0; c < 3; ++c) sum += std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c]));
    return sum / (3.0 * a.width * a.height);
}

} // namespace

TEST(JpegDecode, AnAtlasDecodesToRgbaCloseToWhatWasEncoded) {
    const Image source = testPattern();
    const auto bytes = encoded(source);
    ASSERT_TRUE(looksLikeJpeg(bytes));
    auto rgba = decodeImage(bytes, "atlas.jpg", 4);
    ASSERT_TRUE(rgba.ok()) << rgba.error().message;
    ASSERT_EQ(rgba->width, 64);
    ASSERT_EQ(rgba->height, 48);
    ASSERT_EQ(rgba->channels, 4);
    EXPECT_LT(meanError(*rgba, source), 3.0);
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x) ASSERT_EQ(rgba->at(x, y)[3], 255) << "alpha at " << x << "," << y;
    // The file's own channel count (0) is RGB, and the same pixels.
    auto rgb = decodeJpeg(bytes, "atlas.jpg", 0);
    ASSERT_TRUE(rgb.ok()) << rgb.error().message;
    EXPECT_EQ(rgb->channels, 3);
    EXPECT_LT(meanError(*rgb, source), 3.0);
}

TEST(JpegDecode, GreyStaysOneChannelOrWidensToEqualRgb) {
    Image grey = makeImage(32, 16, 1);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 32; ++x) grey.at(x, y)[0] = std::uint8_t(x * 8);
    const auto bytes = encoded(grey);
    auto one = decodeImage(bytes, "grey.jpg");
    ASSERT_TRUE(one.ok()) << one.error().message;
    EXPECT_EQ(one->channels, 1);
    auto rgba = decodeImage(bytes, "grey.jpg", 4);
    ASSERT_TRUE(rgba.ok()) << rgba.error().message;
    for (int x = 0; x < 32; ++x) {
        const std::uint8_t* p = rgba->at(x, 8);
        EXPECT_EQ(p[0], p[1]);
        EXPECT_EQ(p[1], p[2]);
        EXPECT_NEAR(int(p[0]), x * 8, 4);
    }
}

// libjpeg only warns about a file cut short (and decodes its missing rows grey); decodeJpeg refuses it, so
// a damaged atlas is never drawn half grey by this decoder. decodeImage then gives stb_image its try.
TEST(JpegDecode, ATruncatedFileIsAnErrorNamingIt) {
    auto bytes = encoded(testPattern());
    bytes.resize(bytes.size() * 6 / 10);
    auto r = decodeJpeg(bytes, "tiles/7.glb image 0", 4);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::InvalidInput);
    EXPECT_NE(r.error().message.find("tiles/7.glb image 0: cannot decode JPEG"), std::string::npos) << r.error().message;
}

// A header may claim any size up to 65535 x 65535 (16 GiB as RGBA); such a file is refused before its
// pixels are allocated, and not handed on to stb_image, which would try.
TEST(JpegDecode, AHugeClaimedSizeIsRefusedBeforeAllocating) {
    auto bytes = encoded(testPattern());
    // The baseline frame header (FF C0): length (2 bytes), precision (1), then height and width (2 each).
    std::size_t sof = 0;
    for (std::size_t i = 2; i + 9 < bytes.size(); ++i)
        if (bytes[i] == 0xFF && bytes[i + 1] == 0xC0) { sof = i; break; }
    ASSERT_NE(sof, 0u) << "no SOF0 marker";
    for (std::size_t k = 5; k < 9; ++k) bytes[sof + k] = 0xFE;  // 65278 x 65278
    auto r = decodeImage(bytes, "big.jpg", 4);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Unsupported);
    EXPECT_NE(r.error().message.find("too large"), std::string::npos) << r.error().message;
}

TEST(JpegDecode, OnlyTheStartOfAJpegLooksLikeOne) {
    const std::vector<std::uint8_t> png{0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    EXPECT_FALSE(looksLikeJpeg(png));
    EXPECT_FALSE(looksLikeJpeg(std::vector<std::uint8_t>{0xFF, 0xD8}));
    EXPECT_TRUE(looksLikeJpeg(std::vector<std::uint8_t>{0xFF, 0xD8, 0xFF, 0xE0}));
    EXPECT_FALSE(decodeJpeg(std::vector<std::uint8_t>{0xFF, 0xD8, 0xFF, 0xE0}, "x.jpg", 2).ok()) << "two channels are refused";
}
