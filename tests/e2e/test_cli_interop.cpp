// End-to-end interoperability (issue #10): georeferenced builds (root transform to ECEF with PROJ,
// `inspect` printing the origin, --frame local), foreign 3D Tiles in our runtime (the validator's valid*
// tilesets, external tilesets, b3dm, cmpt, implicit tiling, formats we do not draw named clearly) and
// meshopt- and Draco-compressed glTF.
#include "ImageCompare.h"
#include "RunProcess.h"
#include "citylod/core/FileIo.h"
#include "citylod/core/Geodesy.h"
#include "citylod/core/GltfSceneReader.h"
#include "citylod/core/Tileset.h"
#include "citylod/preprocess/Georeference.h"
#include "citylod/preprocess/Readers.h"

#include <gtest/gtest.h>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <regex>

using namespace citylod;
using namespace citylod::test;
namespace fs = std::filesystem;

namespace {

ProcessResult runCli(std::vector<std::string> args, bool gl = false) {
    args.insert(args.begin(), citylodExe());
    ProcessOptions o = gl ? glContextOptions(180) : ProcessOptions{};
    o.env.emplace("DISPLAY", std::nullopt);
    o.env.emplace("WAYLAND_DISPLAY", std::nullopt);
    return runProcess(args, o);
}

// "drawn N nodes (...), T triangles" from `citylod render` on a tileset.
std::pair<int, long> drawn(const std::string& out) {
    std::smatch m;
    if (!std::regex_search(out, m, std::regex(R"(drawn (\d+) nodes \([^)]*\), (\d+) triangles)"))) return {-1, -1};
    return {std::stoi(m[1]), std::stol(m[2])};
}

const fs::path& zurichBuild() {
    static const fs::path dir = [] {
        const fs::path d = fs::path(processScratchDir("interop")) / "zurich";
        fs::remove_all(d);
        const std::string file = sharedDataDir() + "/cityjson/cjio-testdata/zurich/zurich_subset_lod2.json";
        if (fs::exists(file)) {
            auto r = runCli({"-q", "build", file, "--out", d.string()});
            EXPECT_EQ(r.exitCode, 0) << r.err;
        }
        return d;
    }();
    return dir;
}

} // namespace

TEST(InteropGeoreference, ZurichRootTransformPutsTheCentreWherePROJDoes) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cjio-testdata/zurich/zurich_subset_lod2.json");
    auto tree = readTileset(zurichBuild() / "tileset.json");
    ASSERT_TRUE(tree.ok()) << tree.error().message;
    auto model = readCityModel(file);
    ASSERT_TRUE(model.ok()) << model.error().message;
    ASSERT_EQ(model->epsg, 2056);  // metadata.referenceSystem of the file
    // The model centre (root box centre) and a corner of the root box, through the written root
    // transform, against PROJ's EPSG:2056 -> lon/lat of the same CRS coordinates.
    const TileNode& root = tree->nodes[tree->root];
    const OrientedBox& box = root.boundingVolume.box;
    constexpr double deg = std::numbers::pi / 180.0;
    // The centre must be exact to centimetres. A corner ~7 km away at the box's mid height (~110 m above
    // the origin) moves horizontally by height x distance / R (the anchor's up is not the corner's
    // ellipsoid normal): ~0.12 m, the limit of one affine root transform (Georeference.h).
    for (const auto& [local, tolerance] : {std::pair{box.center, 0.05}, std::pair{box.center - box.halfAxes[0] - box.halfAxes[1], 0.25}}) {
        const Geodetic g = ecefToGeodetic(glm::dvec3(root.transform * glm::dvec4(local, 1.0)));
        auto proj = projectToLonLat(2056, model->origin + local);
        ASSERT_TRUE(proj.ok()) << proj.error().message;
        const double north = (g.latitude / deg - proj->y) * deg * 6.371e6;
        const double east = (g.longitude / deg - proj->x) * deg * 6.371e6 * std::cos(proj->y * deg);
        EXPECT_LT(std::hypot(east, north), tolerance) << "local " << local.x << ", " << local.y;
    }
    // Zurich is at about 8.5 E, 47.4 N: a gross check that the axes were not swapped.
    const Geodetic c = ecefToGeodetic(glm::dvec3(root.transform * glm::dvec4(box.center, 1.0)));
    EXPECT_NEAR(c.longitude / deg, 8.5, 0.2);
    EXPECT_NEAR(c.latitude / deg, 47.4, 0.2);
    // The local z axis is the ellipsoid normal there (up), so buildings stand upright in CesiumJS.
    const glm::dvec3 up = glm::normalize(glm::dvec3(root.transform[2]));
    const glm::dvec3 normal(std::cos(c.latitude) * std::cos(c.longitude), std::cos(c.latitude) * std::sin(c.longitude),
                            std::sin(c.latitude));
    EXPECT_GT(glm::dot(up, normal), std::cos(1e-3));
}

TEST(InteropGeoreference, InspectPrintsTheOriginAndTheRuntimeDrawsIt) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cjio-testdata/zurich/zurich_subset_lod2.json");
    auto r = runCli({"inspect", zurichBuild().string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.out, m, std::regex(R"(origin: lon ([0-9.]+), lat ([0-9.]+), height (-?[0-9.]+) m)")))
        << r.out;
    EXPECT_NEAR(std::stod(m[1]), 8.5, 0.2);
    EXPECT_NEAR(std::stod(m[2]), 47.4, 0.2);
    // The origin's height is the model's lowest vertex (about 395 m, heights taken as ellipsoidal).
    EXPECT_NEAR(std::stod(m[3]), 400.0, 100.0);
    // Our runtime opens the ECEF tileset in an east-north-up frame and draws the whole selection.
    auto shot = runCli({"render", zurichBuild().string(), "--width", "160", "--height", "120", "--tau", "30", "--out",
                         (fs::path(testOutputDir()) / "interop-zurich.png").string()},
                        true);
    ASSERT_EQ(shot.exitCode, 0) << shot.err;
    EXPECT_GT(drawn(shot.out).second, 1000) << shot.out;
    EXPECT_NE(shot.out.find(", 0 failed"), std::string::npos) << shot.out;
}

TEST(InteropGeoreference, FrameLocalWritesNoRootTransform) {
    CITYLOD_REQUIRE_SHARED_FILE(file, "cityjson/cjio-testdata/zurich/zurich_subset_lod2.json");
    const fs::path out = fs::path(processScratchDir("interop")) / "zurich-local";
    fs::remove_all(out);
    auto b = runCli({"-q", "build", file, "--frame", "local", "--out", out.string()});
    ASSERT_EQ(b.exitCode, 0) << b.err;
    auto tree = readTileset(out / "tileset.json");
    ASSERT_TRUE(tree.ok()) << tree.error().message;
    EXPECT_EQ(tree->nodes[tree->root].transform, glm::dmat4(1.0));
    auto r = runCli({"inspect", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("frame: local"), std::string::npos) << r.out;
    // An unknown --frame is a usage error.
    EXPECT_EQ(runCli({"build", file, "--frame", "globe", "--out", out.string()}).exitCode, 2);
}

// Every valid* tileset of the 3D Tiles validator's spec data: our runtime reads and renders it (exit 0,
// no crash); the ones whose content is GLB, glTF or b3dm that the validator accepts draw triangles with
// no failed tile. Content we do not draw fails that tile alone, with a message naming the format.
TEST(InteropForeign, ValidatorSamplesRender) {
    CITYLOD_REQUIRE_SHARED_FILE(root, "conformance/3dtiles-validator");
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
        const std::string n = e.path().filename().string();
        if (e.is_regular_file() && n.rfind("valid", 0) == 0 && n.ends_with(".json") &&
            (e.path().string().find("/tilesets/") != std::string::npos ||
             e.path().string().find("/extensions/") != std::string::npos))
            files.push_back(e.path());
    }
    for (const char* s : {"Samples/TilesetOfTilesets/tileset.json", "Samples/TilesetWithFullMetadata/tileset.json"})
        files.push_back(fs::path(root) / s);
    std::sort(files.begin(), files.end());
    ASSERT_GT(files.size(), 30u);
    // Tilesets whose content the validator accepts and citylod draws: they must draw triangles.
    const std::map<std::string, long> mustDraw = {
        {"validTilesetWithValidB3dm.json", 120},          // b3dm with RTC_CENTER
        {"validTilesetWithValidGltf.json", 1},
        {"validTileset_1_1_withGltf.json", 1},
        {"validTileset_1_0_withGltf.json", 1},
        {"validTilesetWithGltfWithWarnings.json", 1},
    };
    int rendered = 0;
    for (const fs::path& f : files) {
        // A tileset that is not a tileset (a schema named valid*) is refused by the reader with exit 2.
        auto r = runCli({"render", f.string(), "--metric", "sse", "--sse", "0.5", "--width", "96", "--height", "64",
                          "--out", (fs::path(processScratchDir("interop")) / "foreign.png").string()},
                         true);
        const std::string name = f.filename().string();
        if (name == "valid_optional_without_defaults_schema.json") {
            EXPECT_EQ(r.exitCode, 2) << f << "\n" << r.err;
            continue;
        }
        EXPECT_EQ(r.exitCode, 0) << f << "\n" << r.out << r.err;
        ++rendered;
        if (auto it = mustDraw.find(name); it != mustDraw.end()) {
            EXPECT_GE(drawn(r.out).second, it->second) << f << "\n" << r.out << r.err;
            EXPECT_NE(r.out.find(", 0 failed"), std::string::npos) << f << "\n" << r.out;
        }
        if (f.string().find("TilesetOfTilesets") != std::string::npos) {
            // 5 b3dm tiles of 120 triangles (ADD refinement) across 3 files; the parent and the tiles of
            // both external files must be drawn (the camera frames the whole set, one may be culled).
            EXPECT_GE(drawn(r.out).second, 360) << r.out;
            EXPECT_NE(r.out.find(", 0 failed"), std::string::npos) << r.out;
        }
        if (name == "validTilesetWithValidCmptWithGlbInfo.json") {
            // A composite of a b3dm (drawn) and an i3dm (skipped, said once by name).
            EXPECT_GT(drawn(r.out).second, 0) << r.out << r.err;
            EXPECT_NE(r.out.find(", 0 failed"), std::string::npos) << r.out;
            EXPECT_NE(r.err.find("cmpt inner tile 1 (byte "), std::string::npos) << r.err;
            EXPECT_NE(r.err.find("is an instanced 3D model (i3dm), not drawn"), std::string::npos) << r.err;
        }
        if (name == "validTilesetWithInvalidI3dm.json")
            EXPECT_NE(r.err.find("instanced 3D model (i3dm)"), std::string::npos) << r.err;
    }
    EXPECT_GT(rendered, 30);
}

TEST(InteropForeign, ImplicitTilingSamplesRender) {
    // Implicit tiling is expanded when the tileset is read (TilesetImplicit.cpp); the samples draw. The
    // quadtree's 32 GLB leaves are at level 5 with ADD refinement; a 0.5 px error bound refines to them.
    CITYLOD_REQUIRE_SHARED_FILE(root, "conformance/3dtiles-validator/Samples");
    const std::string out = (fs::path(processScratchDir("interop")) / "implicit.png").string();
    auto r = runCli({"render", root + "/SparseImplicitQuadtree/tileset.json", "--metric", "sse", "--sse", "0.5", "--width", "96",
                     "--height", "64", "--out", out},
                    true);
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_GT(drawn(r.out).first, 1) << r.out;
    EXPECT_GT(drawn(r.out).second, 0) << r.out;
    EXPECT_NE(r.out.find(", 0 failed"), std::string::npos) << r.out;
    // Region quadtree with b3dm content (one of its five files is absent from the sample: that tile
    // alone may fail); it draws.
    auto m = runCli({"render", root + "/ImplicitTileMetadata/tileset_1.1.json", "--metric", "sse", "--sse", "0.5", "--width",
                     "96", "--height", "64", "--out", out},
                    true);
    ASSERT_EQ(m.exitCode, 0) << m.out << m.err;
    EXPECT_GT(drawn(m.out).second, 0) << m.out;
    // Still refused as a whole, with the reason: gzip-compressed tileset JSON.
    auto g = runCli({"render", root + "/TilesetGzipped/tileset.json", "--out", out});
    EXPECT_EQ(g.exitCode, 2);
    EXPECT_NE(g.err.find("gzip-compressed tileset JSON is not supported"), std::string::npos) << g.err;
}

TEST(InteropForeign, InspectCountsTilesAsTheRuntimeReadsThem) {
    // `citylod inspect` goes through the runtime's reader: the sparse implicit quadtree has 63 available
    // tiles (the sample's subtree says so in its availableCount fields) although its tileset.json holds one.
    CITYLOD_REQUIRE_SHARED_FILE(root, "conformance/3dtiles-validator/Samples");
    auto r = runCli({"inspect", root + "/SparseImplicitQuadtree/tileset.json"});
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.out.find(": 63 tiles"), std::string::npos) << r.out;
    // A malformed tileset gets the reader's error and exit 2.
    auto bad = runCli({"inspect", root + "/TilesetGzipped/tileset.json"});
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_NE(bad.err.find("gzip-compressed"), std::string::npos) << bad.err;
}

namespace {

// GLB container: JSON chunk (space-padded) and BIN chunk (bin must be 4-byte aligned).
std::vector<std::uint8_t> assembleGlb(const nlohmann::json& j, const std::vector<std::uint8_t>& bin) {
    std::string text = j.dump();
    while (text.size() % 4) text.push_back(' ');
    std::vector<std::uint8_t> out(12 + 8 + text.size() + 8 + bin.size());
    const std::uint32_t header[5] = {2, std::uint32_t(out.size()), std::uint32_t(text.size()), 0x4E4F534Au, 0};
    std::memcpy(out.data(), "glTF", 4);
    std::memcpy(out.data() + 4, header, 16);
    std::memcpy(out.data() + 20, text.data(), text.size());
    const std::uint32_t binHeader[2] = {std::uint32_t(bin.size()), 0x004E4942u};
    std::memcpy(out.data() + 20 + text.size(), binHeader, 8);
    std::memcpy(out.data() + 28 + text.size(), bin.data(), bin.size());
    return out;
}

// A GLB with one triangle-list primitive: POSITION (float3) and uint16 indices, the two buffer views
// optionally meshopt-compressed (EXT_meshopt_compression, with an empty fallback buffer as gltfpack
// writes them), or with the index stream corrupted.
std::vector<std::uint8_t> makeGlb(const std::vector<glm::vec3>& positions, const std::vector<std::uint16_t>& indices,
                                  bool meshopt, bool corrupt = false) {
    // Byte vectors are grown with resize + memcpy: GCC 12 warns falsely about insert() here.
    std::vector<std::uint8_t> bin;
    const auto pad = [&] { bin.resize((bin.size() + 3) / 4 * 4, 0); };
    const auto append = [&](const void* data, std::size_t n) {
        const std::size_t at = bin.size();
        bin.resize(at + n);
        if (n) std::memcpy(bin.data() + at, data, n);
    };
    nlohmann::json j;
    j["asset"] = {{"version", "2.0"}};
    const std::size_t posBytes = positions.size() * 12, idxBytes = indices.size() * 2;
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const auto& p : positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    if (!meshopt) {
        bin.resize(posBytes + idxBytes);
        std::memcpy(bin.data(), positions.data(), posBytes);
        std::memcpy(bin.data() + posBytes, indices.data(), idxBytes);
        pad();
        j["buffers"] = {{{"byteLength", bin.size()}}};
        j["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", posBytes}},
                            {{"buffer", 0}, {"byteOffset", posBytes}, {"byteLength", idxBytes}}};
    } else {
        std::vector<std::uint8_t> v(meshopt_encodeVertexBufferBound(positions.size(), 12));
        v.resize(meshopt_encodeVertexBuffer(v.data(), v.size(), positions.data(), positions.size(), 12));
        std::vector<std::uint32_t> idx32(indices.begin(), indices.end());
        std::vector<std::uint8_t> ib(meshopt_encodeIndexBufferBound(idx32.size(), positions.size()));
        ib.resize(meshopt_encodeIndexBuffer(ib.data(), ib.size(), idx32.data(), idx32.size()));
        if (corrupt) ib.resize(ib.size() / 2);
        append(v.data(), v.size());
        pad();
        const std::size_t ibOffset = bin.size();
        append(ib.data(), ib.size());
        pad();
        j["buffers"] = {{{"byteLength", bin.size()}},
                        {{"byteLength", posBytes + idxBytes}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}}};
        const auto ext = [](std::size_t off, std::size_t len, int stride, std::size_t count, const char* mode) {
            return nlohmann::json{{"EXT_meshopt_compression", {{"buffer", 0}, {"byteOffset", off}, {"byteLength", len},
                                                               {"byteStride", stride}, {"count", count}, {"mode", mode}}}};
        };
        j["bufferViews"] = {{{"buffer", 1}, {"byteOffset", 0}, {"byteLength", posBytes}, {"byteStride", 12},
                             {"extensions", ext(0, v.size(), 12, positions.size(), "ATTRIBUTES")}},
                            {{"buffer", 1}, {"byteOffset", posBytes}, {"byteLength", idxBytes},
                             {"extensions", ext(ibOffset, ib.size(), 2, indices.size(), "TRIANGLES")}}};
        j["extensionsUsed"] = {"EXT_meshopt_compression"};
        j["extensionsRequired"] = {"EXT_meshopt_compression"};
    }
    j["accessors"] = {{{"bufferView", 0}, {"componentType", 5126}, {"count", positions.size()}, {"type", "VEC3"},
                       {"min", {lo.x, lo.y, lo.z}}, {"max", {hi.x, hi.y, hi.z}}},
                      {{"bufferView", 1}, {"componentType", 5123}, {"count", indices.size()}, {"type", "SCALAR"}}};
    j["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}};
    j["nodes"] = {{{"mesh", 0}}};
    j["scenes"] = {{{"nodes", {0}}}};
    j["scene"] = 0;
    return assembleGlb(j, bin);
}

// A 10 x 10 grid of quads (121 vertices, 200 triangles) with some relief, so the vertex codec has work.
void grid(std::vector<glm::vec3>& positions, std::vector<std::uint16_t>& indices) {
    for (int y = 0; y <= 10; ++y)
        for (int x = 0; x <= 10; ++x) positions.push_back({float(x), float((x * y) % 7) * 0.25f, float(-y)});
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 10; ++x) {
            const auto a = std::uint16_t(y * 11 + x), b = std::uint16_t(a + 1), c = std::uint16_t(a + 11), d = std::uint16_t(a + 12);
            indices.insert(indices.end(), {a, b, d, a, d, c});
        }
}

} // namespace

TEST(InteropMeshopt, CompressedGlbDecodesToTheSameMesh) {
    std::vector<glm::vec3> positions;
    std::vector<std::uint16_t> indices;
    grid(positions, indices);
    const fs::path dir = processScratchDir("interop-meshopt");
    ASSERT_TRUE(writeFileAtomic(dir / "plain.glb", makeGlb(positions, indices, false)).ok());
    const auto packed = makeGlb(positions, indices, true);
    ASSERT_TRUE(writeFileAtomic(dir / "meshopt.glb", packed).ok());
    auto plain = readGltfScene(dir / "plain.glb");
    ASSERT_TRUE(plain.ok()) << plain.error().message;
    auto decoded = readGltfScene(dir / "meshopt.glb");
    ASSERT_TRUE(decoded.ok()) << decoded.error().message;
    // The vertex and index codecs are lossless: the same triangles at the same places.
    ASSERT_EQ(decoded->triangleCount(), 200u);
    ASSERT_EQ(decoded->triangleCount(), plain->triangleCount());
    EXPECT_EQ(decoded->bounds.min, plain->bounds.min);
    EXPECT_EQ(decoded->bounds.max, plain->bounds.max);
    const MeshPrimitive &a = plain->primitives.at(0), &b = decoded->primitives.at(0);
    ASSERT_EQ(a.indices.size(), b.indices.size());
    // The index codec keeps the triangle order and winding but may rotate a triangle's corners.
    const auto corner = [](const MeshPrimitive& p, std::size_t i) { return glm::dvec3(p.positions[p.indices[i]]) + p.origin; };
    for (std::size_t t = 0; t < a.indices.size(); t += 3) {
        bool same = false;
        for (std::size_t r = 0; r < 3 && !same; ++r)
            same = corner(a, t) == corner(b, t + r) && corner(a, t + 1) == corner(b, t + (r + 1) % 3) &&
                   corner(a, t + 2) == corner(b, t + (r + 2) % 3);
        ASSERT_TRUE(same) << "triangle " << t / 3;
    }
    // And the CLI draws it.
    auto r = runCli({"render", (dir / "meshopt.glb").string(), "--width", "64", "--height", "48", "--out",
                      (dir / "meshopt.png").string()},
                     true);
    EXPECT_EQ(r.exitCode, 0) << r.err;
}

TEST(InteropMeshopt, CorruptStreamIsAnErrorNamingTheBufferView) {
    std::vector<glm::vec3> positions;
    std::vector<std::uint16_t> indices;
    grid(positions, indices);
    const auto bad = makeGlb(positions, indices, true, true);
    auto r = readGltfSceneFromMemory(bad, "bad.glb", {});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::InvalidInput);
    EXPECT_NE(r.error().message.find("bad.glb: bufferView 1 EXT_meshopt_compression"), std::string::npos) << r.error().message;
}

// Draco-compressed glTF in detail: tests/unit/test_gltf_draco.cpp (the unit suite, so it also runs under
// ASan+UBSan). Here: a Draco file written by another tool, drawn by the CLI and streamed as tile content.
TEST(InteropDraco, MilkTruckRendersAndStreamsAsTileContent) {
    // Khronos' CesiumMilkTruck, Draco-compressed: 3624 triangles (test_gltf_reader.cpp says why).
    CITYLOD_REQUIRE_SHARED_FILE(truck, "gltf/cesium-native-gltf/CesiumGltfReader/DracoCompressed/CesiumMilkTruck.gltf");
    const fs::path dir = fs::path(processScratchDir("interop")) / "draco";
    fs::remove_all(dir);
    fs::create_directories(dir);
    auto model = runCli({"render", truck, "--width", "96", "--height", "64", "--out", (dir / "truck.png").string()}, true);
    ASSERT_EQ(model.exitCode, 0) << model.err;
    EXPECT_NE(model.out.find("3624 triangles"), std::string::npos) << model.out;
    // One tile whose content is the .gltf (its 0.bin and texture beside it): the streamer decodes it.
    const nlohmann::json tileset = {
        {"asset", {{"version", "1.1"}}},
        {"geometricError", 10},
        {"root",
         {{"boundingVolume", {{"sphere", {0, 0, 1, 5}}}},
          {"geometricError", 0},
          {"content", {{"uri", fs::relative(truck, dir).generic_string()}}}}}};
    ASSERT_TRUE(writeFileAtomic(dir / "tileset.json", tileset.dump()).ok());
    auto tiles = runCli({"render", (dir / "tileset.json").string(), "--width", "96", "--height", "64", "--out",
                         (dir / "tiles.png").string()},
                        true);
    ASSERT_EQ(tiles.exitCode, 0) << tiles.err;
    EXPECT_EQ(drawn(tiles.out).second, 3624) << tiles.out;
    EXPECT_NE(tiles.out.find(", 0 failed"), std::string::npos) << tiles.out << tiles.err;
}

TEST(InteropMeshopt, GltfpackDucksMatchTheUncompressedDuck) {
    // cesium-native's test data: the Khronos Duck and gltfpack outputs with positions, UVs and normals
    // quantized to N bits (-vp N -vt N -vn N) and meshopt-compressed (octahedral normals). Same triangles;
    // positions within the quantization step (extent / 2^N, doubled for rounding both ends).
    CITYLOD_REQUIRE_SHARED_FILE(dir, "gltf/cesium-native-gltf/CesiumGltfReader/DucksMeshopt");
    auto plain = readGltfScene(fs::path(dir) / "Duck.glb");
    ASSERT_TRUE(plain.ok()) << plain.error().message;
    const glm::dvec3 extent = plain->bounds.max - plain->bounds.min;
    for (int bits : {3, 6, 9, 12, 15}) {
        const std::string n = std::to_string(bits);
        auto packed = readGltfScene(fs::path(dir) / ("Duck-vp-" + n + "-vt-" + n + "-vn-" + n + ".glb"));
        ASSERT_TRUE(packed.ok()) << packed.error().message;
        EXPECT_EQ(packed->triangleCount(), plain->triangleCount()) << bits;
        const double step = 2.0 * std::max({extent.x, extent.y, extent.z}) / double(1 << bits);
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(packed->bounds.min[k], plain->bounds.min[k], step) << bits << " bits, axis " << k;
            EXPECT_NEAR(packed->bounds.max[k], plain->bounds.max[k], step) << bits << " bits, axis " << k;
        }
    }
}
