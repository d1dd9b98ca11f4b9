// Implicit tiling (engine/src/core/TilesetImplicit.cpp): hand-written quadtrees and octrees whose trees
// follow from their availability bits by hand, defects named by file and JSON pointer, and the 3D Tiles
// validator's spec data: its two implicit samples and its subtree conformance files.
#include "ImageCompare.h"
#include "citylod/core/FileIo.h"
#include "citylod/core/Tileset.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <filesystem>
#include <map>
#include <set>

using namespace citylod;
namespace fs = std::filesystem;

namespace {

void put(const fs::path& file, std::string_view bytes) {
    fs::create_directories(file.parent_path());
    ASSERT_TRUE(writeFileAtomic(file, bytes).ok()) << file;
}

// A binary subtree file: "subt", version 1, JSON (space-padded to 8 bytes), binary chunk.
std::string binarySubtree(const nlohmann::json& j, const std::string& binary, std::uint32_t version = 1) {
    std::string text = j.dump();
    while (text.size() % 8)
        text.push_back(' ');
    std::string out(24, '\0');
    const std::uint64_t lengths[2] = {text.size(), binary.size()};
    std::memcpy(out.data(), "subt", 4);
    std::memcpy(out.data() + 4, &version, 4);
    std::memcpy(out.data() + 8, lengths, 16);
    return out + text + binary;
}

nlohmann::json implicitTileset(const nlohmann::json& volume, const char* scheme, int subtreeLevels,
                               int availableLevels, const std::string& content, const std::string& subtrees) {
    return {{"asset", {{"version", "1.1"}}},
            {"geometricError", 32},
            {"root",
             {{"boundingVolume", volume},
              {"geometricError", 16},
              {"refine", "REPLACE"},
              {"content", {{"uri", content}}},
              {"implicitTiling",
               {{"subdivisionScheme", scheme},
                {"subtreeLevels", subtreeLevels},
                {"availableLevels", availableLevels},
                {"subtrees", {{"uri", subtrees}}}}}}}};
}

// Quadtree, box 16 x 16 x 4 m at the origin, 2 levels per subtree, 4 levels. Root subtree 0.0.0 (JSON,
// bits in st/bits.bin): tiles 0b10011 = root, child 0 (1, 0, 0) and child 3 (1, 1, 1); content 0b10001 =
// root and (1, 1, 1); child subtrees: bit 13 only. Bit 13 = Morton 0b11'01 two levels down: x = 0b11 = 3,
// y = 0b10 = 2, so st/2.3.2.json, whose tiles and content are all available: (2, 3, 2) and its four
// children at level 3, x 6..7, y 4..5. (1, 0, 0)'s child subtrees (bits 0..3) are absent. 8 tiles.
fs::path writeQuadtree(const std::string& name, const std::string& bits = std::string("\x13\x11\x00\x20", 4),
                       std::uint64_t childViewLength = 2) {
    const fs::path dir = fs::path(citylod::test::processScratchDir("implicit")) / name;
    fs::remove_all(dir);
    const nlohmann::json box = {{"box", {0, 0, 0, 8, 0, 0, 0, 8, 0, 0, 0, 2}}};
    put(dir / "tileset.json",
        implicitTileset(box, "QUADTREE", 2, 4, "c/{level}_{x}_{y}.glb", "st/{level}.{x}.{y}.json").dump());
    put(dir / "st/bits.bin", bits);
    const nlohmann::json root = {{"buffers", {{{"byteLength", bits.size()}, {"uri", "bits.bin"}}}},
                                 {"bufferViews",
                                  {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 1}},
                                   {{"buffer", 0}, {"byteOffset", 1}, {"byteLength", 1}},
                                   {{"buffer", 0}, {"byteOffset", 2}, {"byteLength", childViewLength}}}},
                                 {"tileAvailability", {{"bitstream", 0}}},
                                 {"contentAvailability", {{{"bitstream", 1}}}},
                                 {"childSubtreeAvailability", {{"bitstream", 2}}}};
    put(dir / "st/0.0.0.json", root.dump());
    const nlohmann::json full = {{"tileAvailability", {{"constant", 1}}},
                                 {"contentAvailability", {{{"constant", 1}}}},
                                 {"childSubtreeAvailability", {{"constant", 0}}}};
    put(dir / "st/2.3.2.json", full.dump());
    return dir;
}

std::string key(int level, int x, int y) {
    return std::to_string(level) + "_" + std::to_string(x) + "_" + std::to_string(y);
}

} // namespace

TEST(TilesetImplicit, QuadtreeFollowsTheAvailabilityBits) {
    const fs::path dir = writeQuadtree("quadtree");
    auto tree = readTileset(dir / "tileset.json");
    ASSERT_TRUE(tree.ok()) << tree.error().message;
    ASSERT_EQ(tree->nodes.size(), 8u);
    // Depth first, children in Morton order: root, (1,0,0), (1,1,1), (2,3,2), then (3,6,4) (3,7,4) (3,6,5)
    // (3,7,5).
    const std::vector<std::pair<std::string, bool>> expected = {
        {key(0, 0, 0), true}, {key(1, 0, 0), false}, {key(1, 1, 1), true}, {key(2, 3, 2), true},
        {key(3, 6, 4), true}, {key(3, 7, 4), true},  {key(3, 6, 5), true}, {key(3, 7, 5), true}};
    for (std::size_t i = 0; i < expected.size(); ++i) {
        const TileNode& n = tree->nodes[i];
        EXPECT_EQ(n.contentUri, expected[i].second ? "c/" + expected[i].first + ".glb" : "") << i;
        const int level = expected[i].first[0] - '0';
        EXPECT_DOUBLE_EQ(n.geometricError, 16.0 / (1 << level)) << i; // halves per level
        EXPECT_EQ(n.refine, Refine::Replace);
    }
    EXPECT_EQ(tree->nodes[0].children, (std::vector<std::uint32_t>{1, 2}));
    EXPECT_TRUE(tree->nodes[1].children.empty());
    EXPECT_EQ(tree->nodes[2].children, (std::vector<std::uint32_t>{3}));
    EXPECT_EQ(tree->nodes[3].children, (std::vector<std::uint32_t>{4, 5, 6, 7}));
    // (1, 1, 1) is the north-east quarter: x, y in [0, 8], centre (4, 4); (3, 6, 4) is x in [4, 6] and
    // y in [0, 2] of the eighths of [-8, 8]: centre (5, 1), half size 1; the height is never split.
    EXPECT_EQ(tree->nodes[2].boundingVolume.box.center, glm::dvec3(4, 4, 0));
    EXPECT_EQ(tree->nodes[2].boundingVolume.box.halfAxes, glm::dmat3(4, 0, 0, 0, 4, 0, 0, 0, 2));
    EXPECT_EQ(tree->nodes[4].boundingVolume.box.center, glm::dvec3(5, 1, 0));
    EXPECT_EQ(tree->nodes[4].boundingVolume.box.halfAxes, glm::dmat3(1, 0, 0, 0, 1, 0, 0, 0, 2));
    // The runtime reads it like any tree: a written copy is an explicit tileset with the same tiles.
    ASSERT_TRUE(writeTileset(*tree, dir / "explicit.json").ok());
    auto again = readTileset(dir / "explicit.json");
    ASSERT_TRUE(again.ok()) << again.error().message;
    EXPECT_EQ(again->nodes.size(), 8u);
}

TEST(TilesetImplicit, OctreeRegionWithBinarySubtrees) {
    // Octree over a region, one level per subtree: the root subtree holds the root tile only (content
    // constant 1) and child-subtree bits 0b1000'0001 in its binary chunk: children 0 (1, 0, 0, 0) and 7
    // (1, 1, 1, 1), each a subtree whose single tile is available without content. Regions split in
    // longitude, latitude and (octree) height into halves.
    const fs::path dir = fs::path(citylod::test::processScratchDir("implicit")) / "octree";
    fs::remove_all(dir);
    const nlohmann::json region = {{"region", {0.0, 0.0, 0.4, 0.2, 0.0, 100.0}}};
    put(dir / "tileset.json",
        implicitTileset(region, "OCTREE", 1, 2, "r/{level}/{x}/{y}/{z}.glb", "s/{level}.{x}.{y}.{z}.subtree")
            .dump());
    put(dir / "s/0.0.0.0.subtree", binarySubtree({{"buffers", {{{"byteLength", 8}}}},
                                                  {"bufferViews", {{{"buffer", 0}, {"byteLength", 1}}}},
                                                  {"tileAvailability", {{"constant", 1}}},
                                                  {"contentAvailability", {{{"constant", 1}}}},
                                                  {"childSubtreeAvailability", {{"bitstream", 0}}}},
                                                 std::string("\x81\0\0\0\0\0\0\0", 8)));
    const nlohmann::json leaf = {{"tileAvailability", {{"constant", 1}}},
                                 {"childSubtreeAvailability", {{"constant", 0}}}};
    put(dir / "s/1.0.0.0.subtree", binarySubtree(leaf, ""));
    put(dir / "s/1.1.1.1.subtree", binarySubtree(leaf, ""));
    auto tree = readTileset(dir / "tileset.json");
    ASSERT_TRUE(tree.ok()) << tree.error().message;
    ASSERT_EQ(tree->nodes.size(), 3u);
    EXPECT_EQ(tree->nodes[0].contentUri, "r/0/0/0/0.glb");
    EXPECT_EQ(tree->nodes[1].contentUri, "");
    const GeoRegion& a = tree->nodes[1].boundingVolume.region;
    const GeoRegion& b = tree->nodes[2].boundingVolume.region;
    EXPECT_EQ(tree->nodes[1].boundingVolume.kind, BoundingVolumeKind::Region);
    EXPECT_DOUBLE_EQ(a.east, 0.2);
    EXPECT_DOUBLE_EQ(a.north, 0.1);
    EXPECT_DOUBLE_EQ(a.maximumHeight, 50.0);
    EXPECT_DOUBLE_EQ(b.west, 0.2);
    EXPECT_DOUBLE_EQ(b.south, 0.1);
    EXPECT_DOUBLE_EQ(b.minimumHeight, 50.0);
    EXPECT_DOUBLE_EQ(b.maximumHeight, 100.0);
    EXPECT_DOUBLE_EQ(tree->nodes[2].geometricError, 8.0);
}

TEST(TilesetImplicit, DefectsNameTheFileAndPointer) {
    // A child-subtree bitstream of 1 byte where 4^2 = 16 bits need 2: the subtree file and its pointer.
    {
        const fs::path dir = writeQuadtree("short", std::string("\x13\x11\x00\x20", 4), 1);
        auto r = readTileset(dir / "tileset.json");
        ASSERT_FALSE(r.ok());
        EXPECT_NE(r.error().message.find(
                      "0.0.0.json: /childSubtreeAvailability/bitstream: bufferView 2 has 1 bytes, 16 "
                      "availability bits need 2"),
                  std::string::npos)
            << r.error().message;
    }
    // A subtree that is available but missing: the tileset file, the pointer and the tile.
    {
        const fs::path dir = writeQuadtree("missing");
        fs::remove(dir / "st/2.3.2.json");
        auto r = readTileset(dir / "tileset.json");
        ASSERT_FALSE(r.ok());
        EXPECT_EQ(r.error().code, ErrorCode::NotFound);
        EXPECT_NE(r.error().message.find(
                      "tileset.json: /root/implicitTiling/subtrees/uri: subtree of tile (level 2, 3, 2)"),
                  std::string::npos)
            << r.error().message;
    }
    // Eager expansion stays within maxNodes.
    {
        const fs::path dir = writeQuadtree("bounded");
        TilesetReadOptions o;
        o.maxNodes = 5;
        auto r = readTileset(dir / "tileset.json", o);
        ASSERT_FALSE(r.ok());
        EXPECT_NE(r.error().message.find("/root/implicitTiling: more than 5 tiles"), std::string::npos)
            << r.error().message;
    }
    // Defects of the implicitTiling object or the root tile, from the tileset text alone.
    const nlohmann::json box = {{"box", {0, 0, 0, 8, 0, 0, 0, 8, 0, 0, 0, 2}}};
    const auto base =
        implicitTileset(box, "QUADTREE", 2, 4, "c/{level}_{x}_{y}.glb", "st/{level}.{x}.{y}.json");
    const auto with = [&](const char* ptr, const nlohmann::json& value) {
        auto j = base;
        j[nlohmann::json::json_pointer(ptr)] = value;
        return j;
    };
    const struct {
        nlohmann::json doc;
        const char* message;
    } cases[] = {
        {with("/root/content/uri", "c/{level}_{w}.glb"), "t.json: /root/content/uri: template variable {w}"},
        {with("/root/implicitTiling/subtrees/uri", "st/{level}.{x}.json"),
         "/root/implicitTiling/subtrees/uri: template"},
        {with("/root/implicitTiling/subdivisionScheme", "BINARY"),
         "/root/implicitTiling/subdivisionScheme: \"BINARY\" is not"},
        {with("/root/implicitTiling/subtreeLevels", 0),
         "/root/implicitTiling/subtreeLevels: must be at least 1"},
        {with("/root/implicitTiling/availableLevels", "6"),
         "/root/implicitTiling/availableLevels: expected an integer"},
        {with("/root/boundingVolume", {{"sphere", {0, 0, 0, 5}}}),
         "/root/boundingVolume: implicit tiling needs a box"},
        {with("/root/children", nlohmann::json::array({base["root"]})),
         "/root/children: a tile with implicitTiling"},
        {with("/root/content/boundingVolume", box), "/root/content/boundingVolume: not allowed"},
    };
    for (const auto& c : cases) {
        auto r = parseTileset(c.doc.dump(), "t.json", citylod::test::processScratchDir("implicit"));
        ASSERT_FALSE(r.ok()) << c.message;
        EXPECT_NE(r.error().message.find(c.message), std::string::npos) << r.error().message;
    }
    // A binary subtree of an unknown version.
    const fs::path dir = writeQuadtree("version");
    put(dir / "st/2.3.2.json", binarySubtree({{"tileAvailability", {{"constant", 1}}}}, "", 2));
    auto r = readTileset(dir / "tileset.json");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Unsupported);
    EXPECT_NE(r.error().message.find("2.3.2.json: /: subtree version 2 (expected 1)"), std::string::npos)
        << r.error().message;
}

TEST(TilesetImplicit, SparseImplicitQuadtreeSample) {
    // The 3D Tiles sample: 6 levels, 3 per subtree. Its nine subtree files declare availableCount 7 tiles
    // each (63 in all) and 4 contents in each of the eight level-3 subtrees (32): exactly the 32 files
    // in content/, all at level 5 (geometric error 32 / 2^5 = 1).
    CITYLOD_REQUIRE_SHARED_FILE(file,
                                "conformance/3dtiles-validator/Samples/SparseImplicitQuadtree/tileset.json");
    auto tree = readTileset(file);
    ASSERT_TRUE(tree.ok()) << tree.error().message;
    EXPECT_EQ(tree->nodes.size(), 63u);
    std::set<std::string> referenced;
    for (std::uint32_t i = 0; i < tree->nodes.size(); ++i) {
        const TileNode& n = tree->nodes[i];
        if (n.contentUri.empty()) continue;
        EXPECT_TRUE(referenced.insert(n.contentUri).second) << n.contentUri;
        EXPECT_TRUE(fs::exists(tree->contentPath(i))) << n.contentUri;
        EXPECT_DOUBLE_EQ(n.geometricError, 1.0);
        EXPECT_EQ(n.refine, Refine::Add);
        // Each tile's box lies inside its parent's (axis-aligned here: compare extents).
        if (n.parent >= 0) {
            const OrientedBox& c = n.boundingVolume.box;
            const OrientedBox& p = tree->nodes[std::size_t(n.parent)].boundingVolume.box;
            for (int k = 0; k < 2; ++k) {
                EXPECT_GE(c.center[k] - c.halfAxes[k][k], p.center[k] - p.halfAxes[k][k] - 1e-12);
                EXPECT_LE(c.center[k] + c.halfAxes[k][k], p.center[k] + p.halfAxes[k][k] + 1e-12);
            }
        }
    }
    std::size_t files = 0;
    for (const auto& e : fs::directory_iterator(fs::path(file).parent_path() / "content"))
        files += e.is_regular_file();
    EXPECT_EQ(referenced.size(), 32u);
    EXPECT_EQ(files, 32u);
}

TEST(TilesetImplicit, ImplicitTileMetadataSampleWithSharedBuffer) {
    // Region quadtree, 2 levels in one JSON subtree whose bits live in ../shared.bin: tile bits 0x1f =
    // root and its four children, content constant 1, so five content uris. The sample ships four of the
    // b3dm files (content/1/1/0.b3dm is absent): the runtime fails that tile alone.
    CITYLOD_REQUIRE_SHARED_FILE(
        file, "conformance/3dtiles-validator/Samples/ImplicitTileMetadata/tileset_1.1.json");
    auto tree = readTileset(file);
    ASSERT_TRUE(tree.ok()) << tree.error().message;
    ASSERT_EQ(tree->nodes.size(), 5u);
    const char* uris[5] = {"content/0/0/0.b3dm", "content/1/0/0.b3dm", "content/1/1/0.b3dm",
                           "content/1/0/1.b3dm", "content/1/1/1.b3dm"};
    for (int i = 0; i < 5; ++i)
        EXPECT_EQ(tree->nodes[std::size_t(i)].contentUri, uris[i]);
    EXPECT_EQ(tree->nodes[0].boundingVolume.kind, BoundingVolumeKind::Region);
    EXPECT_DOUBLE_EQ(tree->nodes[1].geometricError, 35.0); // 70 / 2
}

TEST(TilesetImplicit, SubtreeConformanceFiles) {
    // The 3D Tiles validator's subtree spec data, each file read as the root subtree of a QUADTREE with
    // 3 levels per subtree (validSubtreeImplicitTiling.json.input) and availableLevels 3, so that child
    // subtrees are checked but never followed. valid* (and binarySubtreeValid) must read; the others carry
    // the defect their name says and are rejected unless listed here with the reason a reader can take them
    // as they are.
    CITYLOD_REQUIRE_SHARED_FILE(dir, "conformance/3dtiles-validator/subtrees");
    // Name prefixes of defects that cannot change the tree citylod reads.
    const std::map<std::string, const char*> tolerated = {
        {"subtreeTileMetadata", "metadata is not read"},
        {"subtreeContentMetadata", "metadata is not read"},
        {"subtreePropertyTables", "metadata is not read"},
        {"subtreeTileAvailabilityAvailableCount",
         "availableCount is a validator's cross-check; the bits are read"},
        {"subtreeTileAvailabilityBitstreamLengthTooLarge", "the bits needed are there; the rest is ignored"},
        {"subtreeTileAvailabilityForParentMissingForAvailableTile",
         "tiles are reached from the root through available parents only, so an orphan is never read"},
        {"subtreeTileAvailabilityMissingForAvailableContent",
         "content bits of unavailable tiles are never read"},
        {"binarySubtreeInvalidJsonByteLengthAlignment", "padding: the lengths still fit the file"},
    };
    const auto toleratedFor = [&](const std::string& name) {
        for (const auto& [prefix, why] : tolerated)
            if (name.rfind(prefix, 0) == 0) return why;
        return static_cast<const char*>(nullptr);
    };
    const fs::path scratch = fs::path(citylod::test::processScratchDir("implicit")) / "conformance";
    int valid = 0, rejected = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (name.ends_with(".bin") || name.ends_with(".input")) continue;
        fs::remove_all(scratch);
        const nlohmann::json box = {{"box", {0, 0, 0, 8, 0, 0, 0, 8, 0, 0, 0, 2}}};
        put(scratch / "tileset.json",
            implicitTileset(box, "QUADTREE", 3, 3, "c/{level}_{x}_{y}.glb", "st/{level}.{x}.{y}.sub").dump());
        fs::create_directories(scratch / "st");
        fs::copy_file(e.path(), scratch / "st/0.0.0.sub");
        for (const auto& b : fs::directory_iterator(dir))
            if (b.path().extension() == ".bin") fs::copy_file(b.path(), scratch / "st" / b.path().filename());
        auto tree = readTileset(scratch / "tileset.json");
        if (name.starts_with("valid") || name.starts_with("binarySubtreeValid.")) {
            ++valid;
            EXPECT_TRUE(tree.ok()) << name << ": " << tree.error().message;
        } else if (const char* why = toleratedFor(name)) {
            EXPECT_TRUE(tree.ok()) << name << " is listed as tolerated (" << why
                                   << "): " << tree.error().message;
        } else {
            ++rejected;
            EXPECT_FALSE(tree.ok()) << name << " has a defect by its name but read";
            if (!tree)
                EXPECT_NE(tree.error().message.find("0.0.0.sub: /"), std::string::npos)
                    << tree.error().message;
        }
    }
    EXPECT_GE(valid, 5);
    EXPECT_GE(rejected, 20);
}
