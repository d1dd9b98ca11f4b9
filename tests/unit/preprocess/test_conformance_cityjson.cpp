// Peer conformance suites for CityJSON (cityjson-corpus, cjval) and hostile copies of the real samples:
// every case accepted or rejected as its suite expects, and no input crashes or hangs the reader.
#include "citylod/core/FileIo.h"
#include "citylod/preprocess/Readers.h"

#include "ImageCompare.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

using namespace citylod;

TEST(CityJsonConformance, CorpusCasesAcceptedOrRejectedAsExpected) {
    CITYLOD_REQUIRE_SHARED_FILE(summary, "conformance/cityjson-corpus/EXPECTED_SUMMARY.tsv");
    std::ifstream in(summary);
    std::string line;
    int cases = 0, matched = 0;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream fields(line);
        std::string dir, fixture, expected;
        std::getline(fields, dir, '\t');
        std::getline(fields, fixture, '\t');
        std::getline(fields, expected, '\t');
        const std::filesystem::path file =
            std::filesystem::path(summary).parent_path() / dir / fixture;
        auto m = readCityModel(file);
        const bool accepted = m.ok();
        const bool ok = accepted == (expected == "accept");
        ++cases;
        matched += ok;
        EXPECT_TRUE(ok) << dir << ": expected " << expected << ", got "
                        << (accepted ? std::string("accept") : "reject: " + m.error().message);
        if (!accepted) {
            EXPECT_EQ(m.error().message.rfind(file.string(), 0), 0u) << m.error().message;
        }
    }
    EXPECT_EQ(cases, 39);
    std::cout << "cityjson-corpus: " << matched << "/" << cases << " cases as expected\n";
}

TEST(CityJsonConformance, CjvalFilesAcceptedOrRejectedAsExpected) {
    CITYLOD_REQUIRE_SHARED_FILE(dir, "conformance/cjval/data");
    // From conformance/cjval/EXPECTED.md (hand-derived from cjval's tests). The noise/potatoes/extension
    // cases concern extension schemas, which a reader that ignores extension members accepts.
    struct Case {
        const char* file;
        bool valid;
    };
    const Case cases[] = {
        {"texture1.city.json", false},  // texture index 1 of 1 texture
        {"texture2.city.json", false},  // ring of 3 vertices with 4 uv values
        {"texture3.city.json", true},   {"texture4.city.json", true}, {"texture5.city.json", true},
        {"texture6.city.json", false},  // 2.1 used as a uv index
        {"texture7.city.json", true},
        {"material.city.json", false},  // material index 2 of 2
        {"material2.city.json", false}, // material index 3 of 2
        {"material3.city.json", true},
        {"japanese.city.json", true},
        {"o4.json", false},             // version 0.9
    };
    int matched = 0;
    for (const Case& c : cases) {
        auto m = readCityModel(dir + "/" + c.file);
        const bool ok = m.ok() == c.valid;
        matched += ok;
        EXPECT_TRUE(ok) << c.file << ": expected " << (c.valid ? "valid" : "invalid") << ", got "
                        << (m.ok() ? std::string("accepted") : "rejected: " + m.error().message);
    }
    std::cout << "cjval: " << matched << "/" << std::size(cases) << " files as expected\n";
}

TEST(CityJsonConformance, ZeroScaleTransformIsRejected) {
    // noise_extension.city.jsonl has "scale": [0, 0, 0]: every vertex would collapse onto the translate,
    // i.e. wrong geometry, so it must be rejected.
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cityjsonseq-3dbag/noise_extension.city.jsonl");
    auto m = readCityModel(file);
    ASSERT_FALSE(m);
    EXPECT_NE(m.error().message.find("line 1: /transform/scale: scale has a zero component"), std::string::npos)
        << m.error().message;
}

namespace {

// Deterministic bytes for corruption (a fixed LCG, so a failure reproduces).
std::uint32_t nextRandom(std::uint32_t& state) {
    state = state * 1664525u + 1013904223u;
    return state >> 8;
}

} // namespace

TEST(CityJsonConformance, TruncatedAndCorruptedSamplesGiveErrorsNotCrashes) {
    const char* samples[] = {"cityjson/cjio-testdata/cube.json", "cityjson/cjio-testdata/dummy/dummy.json",
                             "cityjson/fzk-haus-lod2-textured/01-FZK-Haus-LoD2-Tex-no-Storey-CG30-V01_formatted.json",
                             "cityjson/cjio-testdata/DH_01_subs.city.json", "cityjson/cjio-testdata/material/mt-1.json"};
    int runs = 0, rejected = 0;
    for (const char* sample : samples) {
        CITYLOD_REQUIRE_SHARED_FILE(file, sample);
        auto bytes = readFileBytes(file);
        ASSERT_TRUE(bytes);
        const std::string text(bytes->begin(), bytes->end());
        const std::filesystem::path base = std::filesystem::path(file).parent_path();
        // Truncations at 40 places: all but the full length must fail with the name in the message.
        for (int k = 0; k < 40; ++k) {
            const std::size_t cut = text.size() * std::size_t(k) / 40;
            auto m = readCityJsonText(std::string_view(text).substr(0, cut), "cut.json", base);
            ++runs;
            if (!m) {
                ++rejected;
                EXPECT_EQ(m.error().message.rfind("cut.json: ", 0), 0u) << m.error().message;
            }
            EXPECT_FALSE(m.ok()) << "truncated at " << cut << " of " << text.size() << " accepted";
        }
        // 60 copies with 1..8 random bytes replaced: any outcome but a crash is fine; errors are clear.
        std::uint32_t state = 12345;
        for (int k = 0; k < 60; ++k) {
            std::string bad = text;
            const int flips = 1 + int(nextRandom(state) % 8);
            for (int f = 0; f < flips; ++f) {
                const char pool[] = "0123456789-.eE,[]{}\":9\x7f\xff n";
                bad[nextRandom(state) % bad.size()] = pool[nextRandom(state) % (sizeof pool - 1)];
            }
            auto m = readCityJsonText(bad, "corrupt.json", base);
            ++runs;
            if (!m) {
                ++rejected;
                EXPECT_EQ(m.error().message.rfind("corrupt.json: ", 0), 0u) << m.error().message;
            }
        }
    }
    std::cout << "hostile copies: " << runs << " reads, " << rejected << " rejected, none crashed\n";
}

TEST(CityJsonConformance, TruncatedCityJsonSeqIsAClearError) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cityjsonseq-3dbag/small.city.jsonl");
    auto bytes = readFileBytes(file);
    ASSERT_TRUE(bytes);
    const std::string text(bytes->begin(), bytes->end());
    const std::string out = test::testOutputDir() + "/truncated.city.jsonl";
    for (int k = 1; k < 20; ++k) {
        const std::size_t cut = text.size() * std::size_t(k) / 20;
        ASSERT_TRUE(writeFileAtomic(out, std::string_view(text).substr(0, cut)));
        auto m = readCityJsonSeq(out);
        // A cut that falls exactly after a complete line is a shorter valid stream; any other is an error.
        const bool atLineEnd = text[cut - 1] == '\n';
        EXPECT_EQ(m.ok(), atLineEnd) << "cut at " << cut;
        if (!m) {
            EXPECT_EQ(m.error().message.rfind(out + ": ", 0), 0u) << m.error().message;
        }
    }
}
