// CityJSON 1.0 / 1.1 / 2.0 documents: parsed whole with simdjson's DOM (the fastest of the parsers we
// measured, see docs/benchmarks.md), then validated and converted member by member.
#include "io/CityJsonDetail.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <system_error>

namespace citylod {
namespace cityjson {

namespace {

// Accepts everything and remembers where the syntax error is; builds nothing, so a huge broken file costs
// no memory on the error path.
struct SyntaxErrorLocator : nlohmann::json_sax<nlohmann::json> {
    std::size_t byte = 0;
    bool found = false;
    bool null() override { return true; }
    bool boolean(bool) override { return true; }
    bool number_integer(number_integer_t) override { return true; }
    bool number_unsigned(number_unsigned_t) override { return true; }
    bool number_float(number_float_t, const string_t&) override { return true; }
    bool string(string_t&) override { return true; }
    bool binary(binary_t&) override { return true; }
    bool start_object(std::size_t) override { return true; }
    bool key(string_t&) override { return true; }
    bool end_object() override { return true; }
    bool start_array(std::size_t) override { return true; }
    bool end_array() override { return true; }
    bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception&) override {
        byte = position;
        found = true;
        return false;
    }
};

} // namespace

// simdjson says what is wrong but not where; on this (rare) path nlohmann's SAX parser finds the byte,
// which is turned into a line and column.
std::string jsonSyntaxError(std::string_view text, const std::string& file, simdjson::error_code code) {
    std::string where;
    SyntaxErrorLocator locator;
    nlohmann::json::sax_parse(text.begin(), text.end(), &locator);
    if (locator.found) {
        const std::size_t byte = std::min<std::size_t>(locator.byte > 0 ? locator.byte - 1 : 0, text.size());
        std::size_t line = 1, column = 1;
        for (std::size_t i = 0; i < byte; ++i) {
            if (text[i] == '\n') {
                ++line;
                column = 1;
            } else {
                ++column;
            }
        }
        where = "line " + std::to_string(line) + ", column " + std::to_string(column) + ": ";
    }
    return file + ": " + where + "not valid JSON (" + simdjson::error_message(code) + ")";
}

Result<void> checkVersion(const object& root, const std::string& file, bool* lodNumbers) {
    std::string_view version;
    JsonPath path;
    path.push(std::string_view("version"));
    if (root["version"].get_string().get(version) != simdjson::SUCCESS)
        return invalidAt(file, path, "missing or not a string");
    *lodNumbers = version.rfind("1.0", 0) == 0;
    if (version.rfind("1.0", 0) == 0 || version.rfind("1.1", 0) == 0 || version.rfind("2.0", 0) == 0) return {};
    return makeError(ErrorCode::Unsupported, file + ": /version: CityJSON version " + std::string(version) +
                                                 " is not supported (1.0, 1.1 and 2.0 are)");
}

// Floor of the smallest coordinate on each axis: local coordinates become small and non-negative, and
// the origin is a round number a person can read in a message.
glm::dvec3 originFor(const std::vector<glm::dvec3>& vertices) {
    if (vertices.empty()) return glm::dvec3(0.0);
    glm::dvec3 lo = vertices[0];
    for (const auto& v : vertices) lo = glm::min(lo, v);
    return glm::floor(lo);
}

namespace {

Result<CityModel> readDocument(const simdjson::padded_string& text, const std::string& file,
                               const std::filesystem::path& baseDir, const ReadOptions& options) {
    simdjson::dom::parser parser;
    element doc;
    if (auto code = parser.parse(text).get(doc); code != simdjson::SUCCESS)
        return makeError(ErrorCode::InvalidInput,
                         jsonSyntaxError(std::string_view(text.data(), text.size()), file, code));
    object root;
    if (doc.get_object().get(root) != simdjson::SUCCESS)
        return makeError(ErrorCode::InvalidInput, file + ": /: not a JSON object");
    std::string_view type;
    JsonPath path;
    path.push(std::string_view("type"));
    if (root["type"].get_string().get(type) != simdjson::SUCCESS)
        return invalidAt(file, path, "missing; a CityJSON file has \"type\": \"CityJSON\"");
    if (type == "CityJSONFeature")
        return invalidAt(file, path, "is CityJSONFeature: read this file as CityJSONSeq (.city.jsonl)");
    if (type != "CityJSON") return invalidAt(file, path, "is \"" + std::string(type) + "\", not \"CityJSON\"");

    DocumentContext ctx;
    ctx.file = file;
    auto version = checkVersion(root, file, &ctx.lodIsNumberAllowed);
    if (!version) return version.error();
    object cityObjects;
    path.pop();
    path.push(std::string_view("CityObjects"));
    if (root["CityObjects"].get_object().get(cityObjects) != simdjson::SUCCESS)
        return invalidAt(file, path, "missing or not an object");
    path.pop();

    auto transform = parseTransform(root, file);
    if (!transform) return transform.error();
    element vertices;
    path.push(std::string_view("vertices"));
    if (root["vertices"].get(vertices) != simdjson::SUCCESS) return invalidAt(file, path, "missing");
    auto parsed = parseVertices(vertices, *transform, file, path, ctx.vertices);
    if (!parsed) return parsed.error();

    CityModel model;
    model.origin = originFor(ctx.vertices);
    for (auto& v : ctx.vertices) v -= model.origin;
    parseReferenceSystem(root, model);
    auto appearance = parseAppearance(root, file, baseDir, model, ctx.appearance);
    if (!appearance) return appearance.error();
    Templates templateTable;
    auto templates = parseTemplates(root, file, templateTable);
    if (!templates) return templates.error();
    ctx.templates = &templateTable;

    AssemblyStats stats;
    auto assembled = assembleCityObjects(cityObjects, ctx, options, model, model.buildings, stats);
    if (!assembled) return assembled.error();
    if (stats.lodFallbacks > 0)
        model.warnings.push_back(file + ": " + std::to_string(stats.lodFallbacks) + " buildings have no LoD " +
                                 options.lod + "; their highest LoD was used");
    return model;
}

} // namespace
} // namespace cityjson

Result<CityModel> readCityJson(const std::filesystem::path& path, const ReadOptions& options) {
    const std::string file = path.string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        return makeError(ErrorCode::NotFound, file + ": no such file");
    simdjson::padded_string text;
    if (simdjson::padded_string::load(file).get(text) != simdjson::SUCCESS)
        return makeError(ErrorCode::Io, file + ": cannot be read");
    return cityjson::readDocument(text, file, path.parent_path(), options);
}

Result<CityModel> readCityJsonText(std::string_view text, const std::string& name,
                                   const std::filesystem::path& baseDir, const ReadOptions& options) {
    const simdjson::padded_string padded(text);
    return cityjson::readDocument(padded, name, baseDir, options);
}

} // namespace citylod
