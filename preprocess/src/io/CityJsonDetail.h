#pragma once
// Internals shared by the CityJSON and CityJSONSeq readers (src/io/CityJson*.cpp): JSON pointers for
// messages, the per-document context (vertices, appearance, templates), geometry parsing, and the
// assembly of city objects into buildings. Not a public header.

#include "citylod/core/Result.h"
#include "citylod/preprocess/CityModel.h"
#include "citylod/preprocess/Readers.h"

#include <simdjson.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace citylod::cityjson {

using simdjson::dom::array;
using simdjson::dom::element;
using simdjson::dom::object;

// A JSON pointer (RFC 6901) built as the parser descends; rendered only when an error is reported, so
// pushing and popping costs no allocation on the happy path (keys are views into the parsed document).
class JsonPath {
public:
    void push(std::string_view key) { parts_.emplace_back(key); }
    void push(std::size_t index) { parts_.emplace_back(index); }
    void pop() { parts_.pop_back(); }
    std::size_t depth() const { return parts_.size(); }
    void truncate(std::size_t depth) { parts_.resize(depth); }
    std::string str() const;

private:
    std::vector<std::variant<std::string_view, std::size_t>> parts_;
};

// Scoped push/pop.
class PathScope {
public:
    template <class K> PathScope(JsonPath& path, K key) : path_(path) { path_.push(key); }
    ~PathScope() { path_.pop(); }
    PathScope(const PathScope&) = delete;
    PathScope& operator=(const PathScope&) = delete;

private:
    JsonPath& path_;
};

// "<file>: <pointer>: <reason>" as an InvalidInput error.
Error invalidAt(const std::string& file, const JsonPath& path, const std::string& reason);

struct Transform {
    glm::dvec3 scale{1.0};
    glm::dvec3 translate{0.0};
    bool present = false;
};

// The appearance tables of a document (or a CityJSONSeq header plus the current feature), mapped into
// the CityModel being built.
struct Appearance {
    std::vector<int> materials;         // appearance.materials[i] -> model.materials index
    std::vector<int> textures;          // appearance.textures[i] -> model.textures index
    std::vector<glm::dvec2> uvs;        // appearance["vertices-texture"]
};

struct Templates {
    std::vector<element> geometries;    // geometry-templates.templates
    std::vector<glm::dvec3> vertices;   // geometry-templates["vertices-templates"], real coordinates
};

// Everything geometry parsing reads; immutable while objects are parsed (parsing runs in parallel).
struct DocumentContext {
    std::string file;                   // for messages
    std::vector<glm::dvec3> vertices;   // local frame (transformed, minus origin)
    Appearance appearance;
    const Templates* templates = nullptr;               // null when the file has none
    const Appearance* templateAppearance = nullptr;     // null: templates use `appearance`
    bool lodIsNumberAllowed = false;    // CityJSON 1.0 wrote "lod": 2
};

struct ParsedGeometry {
    std::string lod;
    std::vector<Surface> surfaces;
    std::vector<std::string> warnings;  // polygons dropped because they cover no area
};

// Parses one geometry object (any type) into surfaces; path points at the geometry.
Result<void> parseGeometry(const element& geometry, const DocumentContext& ctx, JsonPath& path,
                           ParsedGeometry& out);

// Vertex list ([[x, y, z], ...]) times the transform, into real coordinates; path points at the list.
Result<void> parseVertices(const element& list, const Transform& transform, const std::string& file,
                           JsonPath& path, std::vector<glm::dvec3>& out);

Result<Transform> parseTransform(const object& root, const std::string& file);

// appearance -> model.materials / model.textures (with path checks and warnings) and the uv table.
Result<void> parseAppearance(const object& root, const std::string& file,
                             const std::filesystem::path& baseDir, CityModel& model, Appearance& out);

// geometry-templates; template vertices are real coordinates (not transformed).
Result<void> parseTemplates(const object& root, const std::string& file, Templates& out);

// metadata.referenceSystem -> model.crs / model.epsg.
void parseReferenceSystem(const object& root, CityModel& model);

// Counters the object assembly fills besides the buildings.
struct AssemblyStats {
    int lodFallbacks = 0;  // buildings lacking the requested exact LoD
};

// Turns the CityObjects of one document (or one CityJSONSeq feature) into buildings appended to
// `buildings`; non-building objects are counted in model.skippedObjects; with options.skipInvalid a bad
// building (or other object) is dropped with a warning in model.warnings. Triangulates when asked.
Result<void> assembleCityObjects(const object& cityObjects, const DocumentContext& ctx,
                                 const ReadOptions& options, CityModel& model,
                                 std::vector<Building>& buildings, AssemblyStats& stats);

// "<file>: line L, column C: not valid JSON (<simdjson's reason>)".
std::string jsonSyntaxError(std::string_view text, const std::string& file, simdjson::error_code code);

// "version" is 1.0, 1.1 or 2.0 (Unsupported otherwise); *lodNumbers is set for 1.0.
Result<void> checkVersion(const object& root, const std::string& file, bool* lodNumbers);

// Floor of the smallest coordinate per axis (0 for no vertices).
glm::dvec3 originFor(const std::vector<glm::dvec3>& vertices);

// Object types that form a building (merged under their root).
bool isBuildingFamily(std::string_view type);

// Numeric order of LoD strings ("1" < "1.2" < "2" < "2.2"); non-numeric LoDs sort first, by text.
bool lodLess(const std::string& a, const std::string& b);

// Largest vertex index a reader accepts, so index arithmetic never overflows.
constexpr std::uint64_t kMaxIndex = 0x7fffffffu;

} // namespace citylod::cityjson
