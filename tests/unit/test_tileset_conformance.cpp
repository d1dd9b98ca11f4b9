// The tileset reader against CesiumGS/3d-tiles-validator's spec data (../shared/data/conformance/
// 3dtiles-validator). Files are named after what they contain: `valid*` must read; the others carry the
// defect their name says, and the reader rejects them unless the defect is one only a validator cares
// about: those are listed below with the reason, and the test fails if the list and the reader disagree
// either way (a listed file that is rejected, or an unlisted defect that reads).
#include "ImageCompare.h"
#include "citylod/core/FileIo.h"
#include "citylod/core/Tileset.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

using namespace citylod;
namespace fs = std::filesystem;

namespace {

// A file is tileset JSON (not a schema, subtree or buffer fixture) when it mentions a root tile, asset or
// geometricError; invalidJson.json and the gzipped sample count too (they are tilesets a reader meets).
bool isTilesetJson(const fs::path& p) {
    auto bytes = readFileBytes(p);
    if (!bytes) return false;
    const std::string text(bytes->begin(), bytes->end());
    if (p.filename() == "invalidJson.json") return true;
    if (!text.empty() && static_cast<unsigned char>(text[0]) == 0x1f) return true;  // gzip
    return text.find("\"root\"") != std::string::npos || text.find("\"geometricError\"") != std::string::npos;
}

// pattern: a path prefix relative to the conformance folder. A folder pattern (ending in '/') tolerates the
// payload defects of the files in it, which may still be rejected for a structural defect; a file
// pattern must match files that read.
struct Deviation {
    const char* pattern;
    const char* reason;
};

// Files that read although they are not named valid*. Each still gives an unambiguous tree.
const Deviation kAccepted[] = {
    // Not named after a defect at all.
    {"Samples/PaddingIssues/", "sample; its defect is b3dm padding, i.e. tile content (the streamer's job)"},
    {"Samples/TilesetOfTilesets/", "sample of external tilesets, valid"},
    {"Samples/TilesetOfTilesetsWithError/", "sample; the error is inside a b3dm tile (content), the JSON is valid"},
    {"Samples/TilesetWithFullMetadata/", "sample, valid"},
    {"Samples/SparseImplicitQuadtree/", "sample of implicit tiling (binary subtrees), valid"},
    {"Samples/ImplicitTileMetadata/", "sample of implicit tiling (JSON subtree, shared buffer); its metadata is not used"},
    {"tilesets/packages/", "3tz/3dtiles package fixtures; their tileset.json is valid"},
    {"tilesets/tiles/", "content fixture folder; its tileset.json is valid"},
    {"tilesets/tilesetWithMultipleExternal", "external tilesets referenced twice: valid"},
    // Metadata (schema, metadata, groups, statistics, 1.0 properties): citylod never reads it, so a
    // defect there cannot change the tree; validating metadata is a validator's job.
    {"tilesets/group", "metadata: groups are not used"},
    {"tilesets/properties", "metadata: 1.0 properties are not used"},
    {"tilesets/statistics", "metadata: statistics are not used"},
    {"tilesets/tileContentGroup", "metadata: content groups are not used"},
    {"tilesets/tileMetadata", "metadata: tile metadata is not used"},
    {"tilesets/tilesetMetadata", "metadata: tileset metadata is not used"},
    {"tilesets/tilesetSchemaUriInvalidType", "metadata: schemaUri is not used"},
    {"tilesets/tilesetWithSchemaAndSchemaUri", "metadata: schema is not used"},
    // Extension payloads citylod does not use (their schemas are the validator's).
    {"extensions/gpm/", "NGA_gpm_local payload (positional accuracy metadata) is not used"},
    {"extensions/maxarContentGeojson/", "MAXAR_content_geojson schema/payload: content, decoded (or failed) per tile"},
    {"extensions/maxarExtent/", "MAXAR_extent payload (a GeoJSON footprint) is not used"},
    {"extensions/maxarGrid/", "MAXAR_grid payload is not used"},
    {"extensions/contentGltf/", "glTF extension lists inside 3DTILES_content_gltf concern glTF content"},
    // Declaration consistency: whether an extension is listed in extensionsUsed/Required where it is
    // found. A reader only needs extensionsRequired to refuse what it cannot handle.
    {"tilesets/extensionFoundButNotUsed", "declaration consistency"},
    {"tilesets/extensionNotDeclared", "declaration consistency"},
    {"tilesets/extensionNotNecessary", "declaration consistency"},
    {"tilesets/extensionUsedButNotFound", "declaration consistency"},
    {"tilesets/externalTilesetExtensions/", "declaration consistency across external tilesets"},
    {"tilesets/extensionsRequiredInvalidArrayLength", "an empty extensionsRequired requires nothing"},
    {"tilesets/extensionsUsedInvalidArrayLength", "an empty extensionsUsed declares nothing"},
    {"tilesets/extensionsUsedDuplicateElement", "a duplicate in extensionsUsed changes nothing"},
    // Structure a reader can take as it is.
    {"tilesets/tileChildrenEmptyArray", "an empty children array is a leaf"},
    {"tilesets/tileRefineMissingInRoot", "REPLACE by default (the validator treats validTilesetWithTileMetadata's "
                                         "missing root refine as a warning)"},
    {"tilesets/extrasUnexpectedType", "extras may hold anything (a validator warning)"},
    {"tilesets/tilesetWithUnicodeBOM", "a UTF-8 BOM is skipped"},
    {"tilesets/tileGeometricErrorNotSmallerThanParentGeometricError", "selection does not need monotonic errors"},
    {"tilesets/tileContentBoundingVolumeNotIn", "a content volume outside the tile volume: culling uses the tile volume"},
    {"tilesets/tileContentBoundingVolumeWith", "content volumes under transforms: valid JSON, checked only by validators"},
};

const Deviation* deviationFor(const std::string& rel) {
    for (const auto& d : kAccepted)
        if (rel.rfind(d.pattern, 0) == 0) return &d;
    return nullptr;
}

} // namespace

TEST(TilesetConformance, ValidReadAndDefectsAreRejectedOrListed) {
    CITYLOD_REQUIRE_SHARED_FILE(dir, "conformance/3dtiles-validator");
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file() && e.path().extension() == ".json" && isTilesetJson(e.path())) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    ASSERT_GT(files.size(), 400u) << "the conformance folder looks incomplete";

    int valid = 0, validRead = 0, defects = 0, defectsRejected = 0, tolerated = 0, mustCatch = 0, mustCatchRejected = 0;
    std::map<std::string, int> rejectCodes;
    for (const fs::path& p : files) {
        const std::string rel = fs::relative(p, dir).generic_string();
        const bool isValid = p.filename().string().rfind("valid", 0) == 0;
        auto tree = readTileset(p);
        if (isValid) {
            ++valid;
            if (tree) ++validRead;
            EXPECT_TRUE(tree.ok()) << rel << " must read: " << tree.error().message;
            if (tree) {
                EXPECT_FALSE(tree->nodes.empty()) << rel;
            }
            continue;
        }
        ++defects;
        const Deviation* deviation = deviationFor(rel);
        const bool folderPattern = deviation && std::string(deviation->pattern).ends_with('/');
        if (!deviation) ++mustCatch;
        if (!tree) {
            ++defectsRejected;
            ++rejectCodes[toString(tree.error().code)];
            // The message names the file and a JSON pointer.
            EXPECT_NE(tree.error().message.find(".json"), std::string::npos) << tree.error().message;
            EXPECT_NE(tree.error().message.find(": /"), std::string::npos) << tree.error().message;
            if (!deviation) ++mustCatchRejected;
            EXPECT_TRUE(!deviation || folderPattern)
                << rel << " is listed as tolerated (" << deviation->reason << ") but was rejected: " << tree.error().message;
        } else {
            ++tolerated;
            EXPECT_NE(deviation, nullptr) << rel << " has a defect by its name but read without error";
        }
    }
    std::cout << "[ conformance ] " << files.size() << " tileset files: valid " << validRead << "/" << valid
              << " read; defects " << defectsRejected << "/" << defects << " rejected, " << tolerated
              << " tolerated by the deviation list; match rate "
              << 100.0 * (validRead + defectsRejected) / static_cast<double>(files.size()) << "% by name\n";
    std::cout << "[ conformance ] defects a reader must catch (not in the deviation list): " << mustCatchRejected << "/"
              << mustCatch << " rejected\n";
    for (const auto& [code, n] : rejectCodes) std::cout << "[ conformance ]   rejected as " << code << ": " << n << "\n";
}
