#pragma once
// Image comparison with tolerances, for golden-image tests. Never compares exact pixels: drivers and
// rasterisers differ by a few levels along edges, so a test states how much difference it accepts.
//
// Refresh the golden images after an intended change with:
//     CITYLOD_UPDATE_GOLDEN=1 ctest --test-dir build -L gl
// which rewrites tests/golden/*.png from the current output (review them before committing).

#include "citylod/core/Image.h"

#include <gtest/gtest.h>

#include <string>

namespace citylod::test {

struct ImageTolerance {
    int pixelThreshold = 24;        // a pixel "differs" when any channel differs by more than this
    double maxDifferingShare = 0.01;  // at most this share of pixels may differ
    double maxMeanDiff = 2.0;       // mean absolute channel difference over the image, in levels
    int maxChannelDiff = 256;       // largest single channel difference allowed (256: unlimited)
};

struct ImageComparison {
    bool sameSize = false;
    int maxChannelDiff = 0;
    double meanDiff = 0.0;
    double differingShare = 0.0;
    bool passed = false;
    std::string summary() const;
};

// Compares RGB (alpha ignored) of two images of any channel count >= 3.
ImageComparison compareImages(const Image& actual, const Image& expected, const ImageTolerance& tolerance);

// |actual - expected| per channel, amplified 4x, opaque; red marks pixels beyond the threshold.
Image differenceImage(const Image& actual, const Image& expected, int pixelThreshold);

// Compares with tests/golden/<name>.png. On failure writes <name>.actual.png, .expected.png and .diff.png
// under the test output folder and says where. With CITYLOD_UPDATE_GOLDEN=1 writes the golden instead.
::testing::AssertionResult matchesGolden(const Image& actual, const std::string& name, const ImageTolerance& tolerance);

// Folder for files tests write (build/test-output), created on demand.
std::string testOutputDir();
// A folder under testOutputDir() unique to this process (ctest runs tests of one binary as parallel
// processes, so a fixed name would be shared by concurrent tests). Not created.
std::string processScratchDir(const std::string& name);
// The shared third-party data folder (CITYLOD_SHARED_DATA); empty when it does not exist.
std::string sharedDataDir();

} // namespace citylod::test

// Skips the current test with a clear message when the shared data folder or a file in it is absent.
#define CITYLOD_REQUIRE_SHARED_FILE(var, relative)                                                    \
    const std::string var = ::citylod::test::sharedDataDir() + "/" + (relative);                      \
    if (::citylod::test::sharedDataDir().empty() || !std::filesystem::exists(var))                    \
    GTEST_SKIP() << "shared data file missing: " << (relative) << " (set -DCITYLOD_SHARED_DATA=...)"
