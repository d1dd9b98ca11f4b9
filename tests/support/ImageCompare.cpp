#include "ImageCompare.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <unistd.h>

namespace citylod::test {

namespace fs = std::filesystem;

std::string ImageComparison::summary() const {
    if (!sameSize) return "image sizes differ";
    std::ostringstream s;
    s << "max channel diff " << maxChannelDiff << ", mean diff " << meanDiff << " levels, "
      << differingShare * 100.0 << "% of pixels differ";
    return s.str();
}

ImageComparison compareImages(const Image& a, const Image& e, const ImageTolerance& tol) {
    ImageComparison c;
    c.sameSize = a.width == e.width && a.height == e.height && a.channels >= 3 && e.channels >= 3;
    if (!c.sameSize || a.empty()) return c;
    std::size_t differing = 0;
    double total = 0.0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            const std::uint8_t* pa = a.at(x, y);
            const std::uint8_t* pe = e.at(x, y);
            int pixelMax = 0;
            for (int ch = 0; ch < 3; ++ch) {
                const int d = std::abs(int(pa[ch]) - int(pe[ch]));
                pixelMax = std::max(pixelMax, d);
                total += d;
            }
            c.maxChannelDiff = std::max(c.maxChannelDiff, pixelMax);
            if (pixelMax > tol.pixelThreshold) ++differing;
        }
    const double pixels = double(a.width) * a.height;
    c.meanDiff = total / (pixels * 3.0);
    c.differingShare = double(differing) / pixels;
    c.passed = c.differingShare <= tol.maxDifferingShare && c.meanDiff <= tol.maxMeanDiff &&
               c.maxChannelDiff <= tol.maxChannelDiff;
    return c;
}

Image differenceImage(const Image& a, const Image& e, int threshold) {
    Image d = makeImage(a.width, a.height, 4, 255);
    if (a.width != e.width || a.height != e.height) return d;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            std::uint8_t* pd = d.at(x, y);
            int pixelMax = 0;
            for (int ch = 0; ch < 3; ++ch) {
                const int diff = std::abs(int(a.at(x, y)[ch]) - int(e.at(x, y)[ch]));
                pixelMax = std::max(pixelMax, diff);
                pd[ch] = std::uint8_t(std::min(255, diff * 4));
            }
            if (pixelMax > threshold) {
                pd[0] = 255;
                pd[1] = 0;
                pd[2] = 0;
            }
        }
    return d;
}

std::string testOutputDir() {
    const fs::path dir = CITYLOD_TEST_OUTPUT_DIR;
    std::error_code ec;
    fs::create_directories(dir, ec);
    return dir.string();
}

std::string processScratchDir(const std::string& name) {
    return (fs::path(testOutputDir()) / (name + "-" + std::to_string(::getpid()))).string();
}

std::string sharedDataDir() {
    const char* env = std::getenv("CITYLOD_SHARED_DATA");
    const fs::path dir = env && *env ? fs::path(env) : fs::path(CITYLOD_SHARED_DATA);
    std::error_code ec;
    return fs::is_directory(dir, ec) ? fs::canonical(dir, ec).string() : std::string();
}

::testing::AssertionResult matchesGolden(const Image& actual, const std::string& name, const ImageTolerance& tol) {
    const fs::path golden = fs::path(CITYLOD_GOLDEN_DIR) / (name + ".png");
    const char* update = std::getenv("CITYLOD_UPDATE_GOLDEN");
    if (update && std::string(update) == "1") {
        auto w = writePng(golden, actual);
        if (!w) return ::testing::AssertionFailure() << "cannot write golden: " << w.error().message;
        std::printf("[ golden ] updated %s\n", golden.c_str());
        return ::testing::AssertionSuccess();
    }
    auto expected = loadImage(golden, 4);
    if (!expected)
        return ::testing::AssertionFailure()
               << "golden image " << golden << " missing (" << expected.error().message
               << "); create it with CITYLOD_UPDATE_GOLDEN=1 ctest --test-dir build -L gl";
    const ImageComparison c = compareImages(actual, *expected, tol);
    if (c.passed) return ::testing::AssertionSuccess() << c.summary();
    const fs::path out = testOutputDir();
    (void)writePng(out / (name + ".actual.png"), actual);
    (void)writePng(out / (name + ".expected.png"), *expected);
    if (c.sameSize) (void)writePng(out / (name + ".diff.png"), differenceImage(actual, *expected, tol.pixelThreshold));
    return ::testing::AssertionFailure() << "'" << name << "' differs from its golden image: " << c.summary()
                                         << " (allowed: " << tol.maxDifferingShare * 100.0 << "% over "
                                         << tol.pixelThreshold << " levels, mean " << tol.maxMeanDiff
                                         << "); see " << (out / name).string() << ".{actual,expected,diff}.png";
}

} // namespace citylod::test
