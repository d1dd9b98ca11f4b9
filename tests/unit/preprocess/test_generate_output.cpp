// Generator files: city.json is structurally valid CityJSON 2.0 (checked member by member with nlohmann,
// since no CityJSON validator is installed), the CityJSONSeq features are self-contained, roads are
// GeoJSON LineStrings with class, width and name, and our own CityJSON reader reads the output back.

#include "citylod/preprocess/Generate.h"
#include "citylod/preprocess/Readers.h"

#include "ImageCompare.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <set>

using namespace citylod;
using namespace citylod::gen;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
constexpr std::size_t kN = 60;

const fs::path& outDir() {
    static const fs::path dir = [] {
        const fs::path d = fs::path(citylod::test::processScratchDir("generate_output"));
        fs::remove_all(d);
        GenerateConfig c;
        c.buildings = kN;
        c.seed = 9;
        c.seq = true;
        c.interiors = 2;
        c.textureSize = 64;
        auto r = generateDistrict(c, d);
        EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
        return d;
    }();
    return dir;
}

json load(const fs::path& p) {
    std::ifstream in(p);
    return json::parse(in);
}

// Checks one geometry's boundaries against the vertex count and returns the ring sizes in order.
void checkGeometry(const json& g, std::size_t vertexCount, std::size_t uvCount, std::size_t textureCount,
                   std::size_t materialCount, const std::string& where) {
    const std::string type = g.at("type");
    ASSERT_TRUE(type == "Solid" || type == "MultiSolid") << where;
    ASSERT_TRUE(g.at("lod").is_string()) << where;
    // Normalise to a list of solids: [solid][shell][surface][ring][vertex].
    json solids = type == "Solid" ? json::array({g["boundaries"]}) : g["boundaries"];
    json sem = type == "Solid" ? json::array({g["semantics"]["values"]}) : g["semantics"]["values"];
    json mat = type == "Solid" ? json::array({g["material"]["colour"]["values"]}) : g["material"]["colour"]["values"];
    const bool textured = g.contains("texture");
    json tex = textured ? (type == "Solid" ? json::array({g["texture"]["rgbTexture"]["values"]})
                                           : g["texture"]["rgbTexture"]["values"])
                        : json();
    const std::size_t surfaceTypes = g["semantics"]["surfaces"].size();
    ASSERT_EQ(sem.size(), solids.size()) << where;
    for (std::size_t s = 0; s < solids.size(); ++s) {
        ASSERT_EQ(solids[s].size(), 1u) << where << ": one shell per solid";
        for (std::size_t sh = 0; sh < solids[s].size(); ++sh) {
            const json& shell = solids[s][sh];
            ASSERT_EQ(sem[s][sh].size(), shell.size()) << where;
            ASSERT_EQ(mat[s][sh].size(), shell.size()) << where;
            if (textured) ASSERT_EQ(tex[s][sh].size(), shell.size()) << where;
            for (std::size_t f = 0; f < shell.size(); ++f) {
                ASSERT_TRUE(sem[s][sh][f].is_number_integer()) << where;
                ASSERT_LT(sem[s][sh][f].get<std::size_t>(), surfaceTypes) << where;
                if (!mat[s][sh][f].is_null()) ASSERT_LT(mat[s][sh][f].get<std::size_t>(), materialCount) << where;
                for (std::size_t r = 0; r < shell[f].size(); ++r) {
                    const json& ring = shell[f][r];
                    ASSERT_GE(ring.size(), 3u) << where;
                    for (const auto& v : ring) {
                        ASSERT_TRUE(v.is_number_unsigned()) << where;
                        ASSERT_LT(v.get<std::size_t>(), vertexCount) << where;
                    }
                    if (!textured) continue;
                    const json& t = tex[s][sh][f].at(r);
                    if (t.size() == 1 && t[0].is_null()) continue;
                    ASSERT_EQ(t.size(), ring.size() + 1) << where << ": texture index + one uv per vertex";
                    ASSERT_LT(t[0].get<std::size_t>(), textureCount) << where;
                    for (std::size_t k = 1; k < t.size(); ++k) ASSERT_LT(t[k].get<std::size_t>(), uvCount) << where;
                }
            }
        }
    }
}
} // namespace

TEST(GenerateOutput, CityJsonIsStructurallyValid) {
    const json j = load(outDir() / "city.json");
    EXPECT_EQ(j.at("type"), "CityJSON");
    EXPECT_EQ(j.at("version"), "2.0");
    ASSERT_EQ(j.at("transform").at("scale").size(), 3u);
    ASSERT_EQ(j.at("transform").at("translate").size(), 3u);
    EXPECT_EQ(j.at("metadata").at("referenceSystem"), "https://www.opengis.net/def/crs/EPSG/0/32633");
    ASSERT_EQ(j["metadata"].at("geographicalExtent").size(), 6u);
    const auto& verts = j.at("vertices");
    for (const auto& v : verts) {
        ASSERT_EQ(v.size(), 3u);
        for (const auto& c : v) ASSERT_TRUE(c.is_number_integer());
    }
    const auto& app = j.at("appearance");
    const std::size_t uvCount = app.at("vertices-texture").size(), texCount = app.at("textures").size();
    const std::size_t matCount = app.at("materials").size();
    for (const auto& t : app["textures"]) {
        EXPECT_EQ(t.at("type"), "PNG");
        EXPECT_TRUE(fs::exists(outDir() / t.at("image").get<std::string>())) << t["image"];
    }
    std::map<std::string, int> types;
    for (const auto& [id, o] : j.at("CityObjects").items()) {
        ++types[o.at("type").get<std::string>()];
        for (const auto& c : o.value("children", json::array()))
            EXPECT_EQ(j["CityObjects"].at(c.get<std::string>()).at("parents")[0], id) << id;
        if (!o.contains("geometry")) continue;
        for (const auto& g : o["geometry"]) checkGeometry(g, verts.size(), uvCount, texCount, matCount, id);
        if (o["type"] == "Building") {
            std::set<std::string> sem;
            for (const auto& s : o["geometry"][0]["semantics"]["surfaces"]) sem.insert(s.at("type").get<std::string>());
            EXPECT_TRUE(sem.count("RoofSurface") && sem.count("WallSurface") && sem.count("GroundSurface")) << id;
        }
    }
    EXPECT_EQ(types["Building"], int(kN));
    EXPECT_GT(types["BuildingRoom"], 0);
    EXPECT_GT(types["BuildingStorey"], 0);

    const json sum = load(outDir() / "summary.json");
    EXPECT_EQ(sum.at("buildings"), kN);
    EXPECT_EQ(sum.at("vertices"), verts.size());
    EXPECT_EQ(sum.at("buildingsWithInteriors"), 2);
}

TEST(GenerateOutput, CityJsonSeqFeaturesAreSelfContained) {
    std::ifstream in(outDir() / "city.city.jsonl");
    std::string line;
    ASSERT_TRUE(std::getline(in, line));
    const json head = json::parse(line);
    EXPECT_EQ(head.at("type"), "CityJSON");
    EXPECT_TRUE(head.at("CityObjects").empty());
    EXPECT_TRUE(head.at("vertices").empty());
    EXPECT_TRUE(head.contains("transform"));
    std::size_t features = 0;
    while (std::getline(in, line)) {
        const json f = json::parse(line);
        ASSERT_EQ(f.at("type"), "CityJSONFeature");
        const std::string id = f.at("id");
        ASSERT_TRUE(f.at("CityObjects").contains(id));
        EXPECT_EQ(f["CityObjects"][id]["type"], "Building");
        const auto& app = f.at("appearance");
        for (const auto& [oid, o] : f["CityObjects"].items())
            for (const auto& g : o.value("geometry", json::array()))
                checkGeometry(g, f.at("vertices").size(), app.at("vertices-texture").size(), app.at("textures").size(),
                              app.at("materials").size(), oid);
        ++features;
    }
    EXPECT_EQ(features, kN);
}

TEST(GenerateOutput, RoadsAreGeoJsonLineStringsInTheSameCrs) {
    const json r = load(outDir() / "roads.geojson");
    EXPECT_EQ(r.at("type"), "FeatureCollection");
    EXPECT_NE(r.at("crs").dump().find("EPSG::32633"), std::string::npos);
    std::set<std::string> classes;
    for (const auto& f : r.at("features")) {
        ASSERT_EQ(f.at("geometry").at("type"), "LineString");
        const auto& p = f.at("properties");
        classes.insert(p.at("highway").get<std::string>());
        EXPECT_GT(p.at("width").get<double>(), 0.0);
        EXPECT_FALSE(p.at("name").get<std::string>().empty());
        for (const auto& c : f["geometry"]["coordinates"]) {
            // Near the documented origin (E 601000, N 5340000) in UTM 33N metres.
            EXPECT_NEAR(c[0].get<double>(), 601000.0, 5000.0);
            EXPECT_NEAR(c[1].get<double>(), 5340000.0, 5000.0);
        }
    }
    EXPECT_EQ(classes, (std::set<std::string>{"primary", "secondary", "residential"}));
}

TEST(GenerateOutput, ReadsBackWithTheCityJsonReader) {
    ReadOptions o;
    o.triangulate = false;
    auto m = readCityJson(outDir() / "city.json", o);
    ASSERT_TRUE(m.ok()) << m.error().message;
    EXPECT_EQ(m->buildings.size(), kN);  // children (rooms, storeys, slabs) merge into their building
    ASSERT_EQ(m->textures.size(), std::size_t(3 * kStyleCount));
    EXPECT_EQ(m->textures.missingCount(), 0u);
    EXPECT_EQ(m->epsg, 32633);
    std::size_t roofs = 0, textured = 0;
    for (const auto& b : m->buildings)
        for (const auto& s : b.surfaces) {
            roofs += s.semantic == SemanticClass::Roof;
            textured += s.texture >= 0;
        }
    EXPECT_GE(roofs, kN);
    EXPECT_GT(textured, 4 * kN);
}
