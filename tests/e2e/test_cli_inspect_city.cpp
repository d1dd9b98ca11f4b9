// End-to-end: `citylod inspect` on city models (CityJSON, CityJSONSeq) as a user runs it.
#include "ImageCompare.h"
#include "RunProcess.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace citylod::test;

namespace {
ProcessResult inspect(std::vector<std::string> args) {
    args.insert(args.begin(), {citylodExe(), "inspect"});
    ProcessOptions o;
    o.timeoutSeconds = 60;
    return runProcess(args, o);
}
} // namespace

TEST(CliInspectCity, ZurichTableShowsCountsLodsSemanticsAndCrs) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cjio-testdata/zurich/zurich_subset_lod2.json");
    auto r = inspect({file});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    for (const char* expected : {"CityJSON", "EPSG:2056", "49 (161 parts merged)", "BuildingPart 161", "roof",
                                 "wall", "ground", "LoDs chosen", "triangles"})
        EXPECT_NE(r.out.find(expected), std::string::npos) << expected << "\n" << r.out;
}

TEST(CliInspectCity, JsonForMachines) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cjio-testdata/delft.json");
    auto r = inspect({file, "--json"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["buildings"], 160);
    EXPECT_EQ(j["skippedObjects"]["Road"], 143);
    EXPECT_EQ(j["crs"]["epsg"], 7415);
    EXPECT_GT(j["triangles"].get<int>(), 0);
    EXPECT_TRUE(j["bounds"].contains("min"));
}

TEST(CliInspectCity, RotterdamListsMissingTextures) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cjio-testdata/rotterdam/rotterdam_subset.json");
    auto r = inspect({file, "--json"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_GT(j["textures"]["found"].get<int>(), 0);
    EXPECT_GT(j["textures"]["missing"].size(), 0u);
    EXPECT_EQ(j["textures"]["total"].get<std::size_t>(),
              j["textures"]["found"].get<std::size_t>() + j["textures"]["missing"].size());
}

TEST(CliInspectCity, CityJsonSeqWithExactLod) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cityjsonseq-3dbag/small.city.jsonl");
    auto r = inspect({file, "--json", "--lod", "1.2"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["format"], "CityJSONSeq");
    EXPECT_EQ(j["lods"]["chosen"]["1.2"], 3);
}

TEST(CliInspectCity, InvalidFileIsOneLineExitTwo) {
    CITYLOD_REQUIRE_SHARED_FILE(
        file, "conformance/cityjson-corpus/invalid/invalid_out_of_range_vertex_index/invalid_out_of_range_vertex_index.json");
    auto r = inspect({file});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_EQ(r.signal, 0);
    const auto errLines = lines(r.err);
    ASSERT_EQ(errLines.size(), 1u) << r.err;
    EXPECT_NE(errLines[0].find("/boundaries/0/0/0/2: vertex index 99 out of range"), std::string::npos) << errLines[0];
}
