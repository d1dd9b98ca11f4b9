// End-to-end: `citylod generate` as a user runs it. Same seed -> byte-identical folders; bad arguments
// -> exit code 2 with one line on stderr.

#include "RunProcess.h"
#include "citylod/core/FileIo.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

using namespace citylod;
using namespace citylod::test;
namespace fs = std::filesystem;

namespace {
ProcessResult generate(const std::vector<std::string>& extra) {
    std::vector<std::string> args = {citylodExe(), "generate"};
    args.insert(args.end(), extra.begin(), extra.end());
    return runProcess(args);
}

fs::path freshDir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("citylod_e2e_generate_" + name);
    fs::remove_all(d);
    return d;
}

std::set<std::string> filesUnder(const fs::path& dir) {
    std::set<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file()) out.insert(fs::relative(e.path(), dir).string());
    return out;
}
} // namespace

TEST(CliGenerate, HelpNamesEveryOption) {
    auto r = generate({"--help"});
    EXPECT_EQ(r.exitCode, 0);
    for (const char* opt : {"--buildings", "--seed", "--out", "--detail", "--interiors", "--seq", "EPSG:32633"})
        EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
}

TEST(CliGenerate, SameSeedSameBytesDifferentSeedDiffers) {
    const fs::path a = freshDir("a"), b = freshDir("b"), c = freshDir("c");
    for (const auto& [dir, seed] : {std::pair{a, "7"}, std::pair{b, "7"}, std::pair{c, "8"}}) {
        auto r = generate({"--buildings", "120", "--seed", seed, "--out", dir.string(), "--seq", "--interiors", "3"});
        ASSERT_EQ(r.exitCode, 0) << r.err;
        EXPECT_NE(r.out.find("buildings                120"), std::string::npos) << r.out;
    }
    const auto files = filesUnder(a);
    // city.json, city.city.jsonl, roads.geojson, summary.json and 18 textures; no temporaries left.
    EXPECT_EQ(files.size(), 22u);
    for (const char* f : {"city.json", "city.city.jsonl", "roads.geojson", "summary.json"}) EXPECT_TRUE(files.count(f)) << f;
    for (const auto& f : files) EXPECT_NE(f.rfind('.', 0), 0u) << "temporary left behind: " << f;
    EXPECT_EQ(filesUnder(b), files);
    for (const auto& f : files) {
        auto x = readFileBytes(a / f), y = readFileBytes(b / f);
        ASSERT_TRUE(x && y) << f;
        EXPECT_TRUE(*x == *y) << f << " differs between two runs with the same seed";
    }
    auto x = readFileBytes(a / "city.json"), z = readFileBytes(c / "city.json");
    ASSERT_TRUE(x && z);
    EXPECT_FALSE(*x == *z) << "seeds 7 and 8 gave the same city.json";
    for (const auto& d : {a, b, c}) fs::remove_all(d);
}

TEST(CliGenerate, BadArgumentsExitTwo) {
    auto r = generate({"--buildings", "0", "--out", freshDir("bad").string()});
    EXPECT_EQ(r.exitCode, 2);
    auto m = generate({"--buildings", "10"});  // --out missing
    EXPECT_EQ(m.exitCode, 2);
}
