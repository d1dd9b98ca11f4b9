#pragma once
// Internal: CityJSON text for generated features (CityJsonWriter.cpp) and a streaming atomic file
// (WriteDistrict.cpp). Text is produced with std::to_chars / fixed formats only, so bytes never depend on
// the locale or on thread scheduling.

#include "citylod/preprocess/Generate.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace citylod::gen::detail {

// One building with its children, vertices quantised to millimetres (local frame) and deduplicated,
// texture coordinates quantised to 1e-4 and deduplicated, each in first-use order.
struct EncodedFeature {
    std::vector<GenObject> objects;
    std::vector<std::array<std::int64_t, 3>> vertices;
    std::vector<std::array<std::int64_t, 2>> uvs;
    std::vector<std::uint32_t> vertexIndex;  // every ring vertex, in traversal order
    std::vector<std::uint32_t> uvIndex;      // every vertex of a textured ring, in traversal order
    std::vector<int> texturesUsed, materialsUsed;  // sorted
    std::size_t surfaces = 0;
};

EncodedFeature encodeFeature(std::vector<GenObject> objects);

// Appends `"id":{...},` members of CityObjects (comma-separated, a leading comma unless *first).
// Vertex and uv indices are shifted by the offsets; texture and material indices go through the maps
// (index -> written index) when given, else are written as they are.
void appendCityObjects(std::string& out, const EncodedFeature& f, std::uint64_t vertexOffset,
                       std::uint64_t uvOffset, const std::vector<int>* textureMap,
                       const std::vector<int>* materialMap, bool& first);
void appendVertices(std::string& out, const EncodedFeature& f, bool& first);
void appendUvs(std::string& out, const EncodedFeature& f, bool& first);
void appendMaterial(std::string& out, const MaterialDef& m);
void appendTexture(std::string& out, const StyleTexture& t);
void appendInt(std::string& out, std::int64_t v);
void appendFixed(std::string& out, double v, int decimals);
std::string jsonEscape(std::string_view s);

// A file written through a temporary name in the same folder and renamed by commit(); destroyed
// without commit (error, exception, interrupted run), the temporary is removed.
class StreamFile {
public:
    StreamFile() = default;
    StreamFile(const StreamFile&) = delete;
    StreamFile& operator=(const StreamFile&) = delete;
    ~StreamFile();
    Result<void> open(const std::filesystem::path& finalPath);
    void write(std::string_view s);
    Result<void> commit();  // flush, fsync, close, rename
    Result<void> close();   // flush and close, keep the temporary (a side file read back by append())
    // Copies another (temporary) file's bytes into this one.
    Result<void> append(const std::filesystem::path& other);
    std::size_t bytes() const { return bytes_; }
    const std::filesystem::path& tempPath() const { return tmp_; }
    // Closes and deletes the temporary without renaming.
    void discard();

private:
    std::FILE* f_ = nullptr;
    std::filesystem::path final_, tmp_;
    std::size_t bytes_ = 0;
    bool failed_ = false;
};

} // namespace citylod::gen::detail
