#include "ImageCompare.h"

#include <gtest/gtest.h>

using namespace citylod;
using namespace citylod::test;

// The comparison helper guards every golden test, so it is tested itself: it must pass identical
// images, tolerate small noise, and catch a real change.

TEST(ImageCompare, IdenticalImagesPass) {
    const Image a = makeImage(10, 10, 4, 100);
    const auto c = compareImages(a, a, ImageTolerance{});
    EXPECT_TRUE(c.passed);
    EXPECT_EQ(c.maxChannelDiff, 0);
    EXPECT_DOUBLE_EQ(c.differingShare, 0.0);
}

TEST(ImageCompare, SmallNoiseWithinThresholdPasses) {
    Image a = makeImage(10, 10, 4, 100);
    Image b = a;
    for (std::size_t i = 0; i < b.pixels.size(); i += 4) b.pixels[i] = 110;  // +10 on red everywhere
    const auto c = compareImages(a, b, ImageTolerance{24, 0.0, 5.0});
    EXPECT_TRUE(c.passed) << c.summary();
    EXPECT_EQ(c.maxChannelDiff, 10);
    EXPECT_NEAR(c.meanDiff, 10.0 / 3.0, 1e-9);
}

TEST(ImageCompare, ChangedRegionBeyondShareFails) {
    Image a = makeImage(10, 10, 4, 100);
    Image b = a;
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 10; ++x) b.at(x, y)[1] = 250;  // 20% of pixels changed strongly
    const auto c = compareImages(a, b, ImageTolerance{24, 0.1, 100.0});
    EXPECT_FALSE(c.passed);
    EXPECT_NEAR(c.differingShare, 0.2, 1e-12);
    const Image d = differenceImage(a, b, 24);
    EXPECT_EQ(d.at(0, 0)[0], 255);  // marked red
    EXPECT_EQ(d.at(0, 5)[0], 0);
}

TEST(ImageCompare, DifferentSizesFail) {
    const auto c = compareImages(makeImage(4, 4, 4), makeImage(4, 5, 4), ImageTolerance{});
    EXPECT_FALSE(c.sameSize);
    EXPECT_FALSE(c.passed);
}

TEST(ImageCompare, AlphaIsIgnored) {
    Image a = makeImage(3, 3, 4, 50);
    Image b = a;
    for (std::size_t i = 3; i < b.pixels.size(); i += 4) b.pixels[i] = 0;
    EXPECT_TRUE(compareImages(a, b, ImageTolerance{0, 0.0, 0.0}).passed);
}
