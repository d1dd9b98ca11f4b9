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

// runProcess execs without a PATH search.
std::string findOnPath(const std::string& name) {
    const char* path = std::getenv("PATH");
    std::string dirs = path ? path : "/usr/bin:/bin";
    std::size_t start = 0;
    while (start <= dirs.size()) {
        const std::size_t end = std::min(dirs.find(':', start), dirs.size());
        const fs::path candidate = fs::path(dirs.substr(start, end - start)) / name;
        if (!candidate.parent_path().empty() && fs::exists(candidate)) return candidate.string();
        start = end + 1;
    }
    return {};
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
    const fs::path validator = fs::path(citylodExe()).parent_path().parent_path().parent_path() / "npm" / "node_modules" / "gltf-validator";
    const std::string node = findOnPath("node");
    if (node.empty()) GTEST_SKIP() << "node is not on PATH: the GLB validator test needs Node.js";
    if (!fs::exists(validator)) GTEST_SKIP() << "gltf-validator not installed at " << validator << " (tools/run installs it)";
    const std::string script =
        "const v=require(process.argv[1]);const fs=require('fs');(async()=>{let bad=0,n=0;"
        "for(const f of fs.readdirSync(process.argv[2])){if(!f.endsWith('.glb'))continue;++n;"
        "const r=await v.validateBytes(new Uint8Array(fs.readFileSync(process.argv[2]+'/'+f)));"
        "if(r.issues.numErrors>0){++bad;console.log(f,JSON.stringify(r.issues.messages.slice(0,3)));}}"
        "console.log('validated',n,'invalid',bad);process.exit(bad?1:0);})();";
    auto r = runProcess({node, "-e", script, validator.string(), (out / "tiles").string()});
    EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("invalid 0"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("validated 0 "), std::string::npos) << r.out;
}
