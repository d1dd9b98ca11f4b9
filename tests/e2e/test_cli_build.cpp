// End-to-end: `citylod generate` -> `citylod build` -> `citylod inspect`, as a user runs them. An
// interrupted build (killed by the time limit) resumes to the same bytes as a clean build; every GLB
// passes the Khronos glTF validator (npm gltf-validator, installed by tools/run under <build>/npm).

#include "RunProcess.h"
#include "citylod/core/FileIo.h"

#include "ImageCompare.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>

using namespace citylod;
using namespace citylod::test;
namespace fs = std::filesystem;

namespace {
const fs::path& workDir() {
    static const fs::path d = [] {
        const fs::path p = fs::path(processScratchDir("e2e_build"));
        fs::remove_all(p);
        auto r = runProcess({citylodExe(), "generate", "-n", "200", "--interiors", "0", "--texture-size", "64", "--out",
                             (p / "in").string()});
        EXPECT_EQ(r.exitCode, 0) << r.err;
        return p;
    }();
    return d;
}

std::vector<std::string> buildArgs(const fs::path& out, bool resume) {
    const fs::path in = workDir() / "in";
    std::vector<std::string> a = {citylodExe(), "build", (in / "city.json").string(), "--roads", (in / "roads.geojson").string(),
                                  "--out", out.string(), "--leaf-texels", "65536"};
    if (resume) a.push_back("--resume");
    return a;
}

std::map<std::string, std::string> hashes(const fs::path& dir) {
    std::map<std::string, std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (!e.is_regular_file() || e.path().filename() == "build-manifest.json") continue;
        auto bytes = readFileBytes(e.path());
        EXPECT_TRUE(bytes.ok());
        std::uint64_t h = 1469598103934665603ull;
        for (auto b : *bytes) h = (h ^ b) * 1099511628211ull;
        out[fs::relative(e.path(), dir).string()] = std::to_string(h);
    }
    return out;
}

const fs::path& cleanBuild() {
    static const fs::path out = [] {
        const fs::path o = workDir() / "clean";
        auto r = runProcess(buildArgs(o, false));
        EXPECT_EQ(r.exitCode, 0) << r.err;
        return o;
    }();
    return out;
}
} // namespace

TEST(CliBuild, HelpNamesEveryOption) {
    auto r = runProcess({citylodExe(), "build", "--help"});
    EXPECT_EQ(r.exitCode, 0);
    for (const char* opt : {"--roads", "--out", "--threads", "--lod", "--resume", "--delta", "--conflation", "--budget-ratio",
                            "--max-error", "--tau", "--texel-factor", "--max-atlas", "--leaf-texels", "--jpeg-quality"})
        EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
}

TEST(CliBuild, MissingInputIsBadInput) {
    auto r = runProcess({citylodExe(), "build", "/nonexistent/city.json", "--out", (workDir() / "none").string()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("/nonexistent/city.json"), std::string::npos) << r.err;
}

TEST(CliBuild, BuildsAndInspects) {
    const fs::path& out = cleanBuild();
    ASSERT_TRUE(fs::exists(out / "tileset.json"));
    auto r = runProcess({citylodExe(), "inspect", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("level"), std::string::npos);
    EXPECT_NE(r.out.find("triangles"), std::string::npos);
}

TEST(CliBuild, InterruptedBuildResumesToTheSameTileset) {
    const fs::path& clean = cleanBuild();
    const fs::path out = workDir() / "interrupted";
    fs::remove_all(out);
    // Killed once a third of the clean build's tiles exist: mid-way whatever the machine's speed.
    std::size_t cleanTiles = 0;
    for (const auto& e : fs::directory_iterator(clean / "tiles")) cleanTiles += e.path().extension() == ".glb";
    ASSERT_GT(cleanTiles, 30u);
    ProcessOptions killMidway;
    killMidway.killWhen = [&] {
        std::size_t n = 0;
        std::error_code ec;
        for (fs::directory_iterator it(out / "tiles", ec), end; !ec && it != end; it.increment(ec))
            n += it->path().extension() == ".glb";
        return n >= cleanTiles / 3;
    };
    auto first = runProcess(buildArgs(out, false), killMidway);
    ASSERT_TRUE(first.killedByCondition) << "the build finished before a third of its tiles existed?\n" << first.err;
    ASSERT_FALSE(fs::exists(out / "tileset.json"));
    auto second = runProcess(buildArgs(out, true));
    ASSERT_EQ(second.exitCode, 0) << second.err;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(second.out, m, std::regex(R"(\((\d+) written, (\d+) resumed\))"))) << second.out;
    EXPECT_GT(std::stoi(m[2]), 0) << "nothing was resumed";
    EXPECT_EQ(hashes(out), hashes(clean));
}

TEST(CliBuild, EveryGlbPassesTheKhronosValidator) {
    const fs::path& out = cleanBuild();
    const GlbValidation v = validateGlbFolder((out / "tiles").string());
    if (!v.skipReason.empty()) GTEST_SKIP() << v.skipReason;
    EXPECT_EQ(v.result.exitCode, 0) << v.result.out << v.result.err;
    EXPECT_NE(v.result.out.find("invalid 0"), std::string::npos) << v.result.out;
    EXPECT_EQ(v.result.out.find("validated 0 "), std::string::npos) << v.result.out;
}
