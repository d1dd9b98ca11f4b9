// CityJSONSeq (.city.jsonl): a CityJSON header, then one CityJSONFeature per value, read one value at a
// time so memory holds one feature whatever the file's size.
#include "io/CityJsonDetail.h"

#include <cmath>
#include <fstream>
#include <system_error>

namespace citylod {
namespace cityjson {
namespace {

// Largest single JSON value accepted; a value larger than this is hostile or not CityJSONSeq at all.
constexpr std::size_t kMaxValueBytes = std::size_t(1) << 30;

// Splits a stream into top-level JSON values by tracking nesting outside strings. Values normally sit one
// per line; a value spread over several lines (pretty-printed) is accepted too.
class JsonValueStream {
public:
    explicit JsonValueStream(std::ifstream& in) : in_(in) {}

    // false at the end of input; *error set when the input ends inside a value or holds stray bytes.
    bool next(std::string& value, std::size_t& firstLine, std::string* error) {
        value.clear();
        int depth = 0;
        bool inString = false, escaped = false, started = false;
        while (true) {
            if (pos_ == size_) {
                in_.read(buffer_, sizeof buffer_);
                size_ = std::size_t(in_.gcount());
                pos_ = 0;
                if (size_ == 0) {
                    if (started) *error = "file ends inside the JSON value that starts on line " + std::to_string(firstLine);
                    return false;
                }
            }
            for (; pos_ < size_; ++pos_) {
                const char c = buffer_[pos_];
                if (c == '\n') ++line_;
                if (!started) {
                    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') continue;
                    if (c != '{') {
                        *error = "line " + std::to_string(line_) + ": expected a JSON object, found '" +
                                 std::string(1, c) + "'";
                        return false;
                    }
                    started = true;
                    firstLine = line_;
                    depth = 1;
                    value.push_back(c);
                    continue;
                }
                if (inString) {
                    if (escaped)
                        escaped = false;
                    else if (c == '\\')
                        escaped = true;
                    else if (c == '"')
                        inString = false;
                } else if (c == '"') {
                    inString = true;
                } else if (c == '{' || c == '[') {
                    ++depth;
                } else if (c == '}' || c == ']') {
                    if (--depth == 0) {
                        value.push_back(c);
                        ++pos_;
                        return true;
                    }
                }
                value.push_back(c);
            }
            if (value.size() > kMaxValueBytes) {
                *error = "line " + std::to_string(firstLine) + ": JSON value larger than 1 GiB";
                return false;
            }
        }
    }

private:
    std::ifstream& in_;
    char buffer_[1 << 16];
    std::size_t pos_ = 0, size_ = 0, line_ = 1;
};

struct SeqState {
    std::string file;
    std::filesystem::path baseDir;
    simdjson::dom::parser headerParser;   // kept alive: templates point into the header's document
    simdjson::dom::parser featureParser;  // reused per feature
    Transform transform;
    Appearance headerAppearance;
    Templates templates;
    bool lodNumbers = false;
    bool originFixed = false;
    std::size_t features = 0;
};

Error atLine(const SeqState& s, std::size_t line, const std::string& message) {
    return makeError(ErrorCode::InvalidInput, s.file + ": line " + std::to_string(line) + ": " + message);
}

// Prefixes the line to an error from the document-level helpers ("file: /pointer: reason").
Error withLine(const SeqState& s, std::size_t line, const Error& e) {
    std::string message = e.message;
    if (message.rfind(s.file + ": ", 0) == 0) message = message.substr(s.file.size() + 2);
    return makeError(e.code, s.file + ": line " + std::to_string(line) + ": " + message);
}

Result<void> readHeader(SeqState& s, const object& root, std::size_t line, CityModel& context) {
    auto version = checkVersion(root, s.file, &s.lodNumbers);
    if (!version) return withLine(s, line, version.error());
    auto transform = parseTransform(root, s.file);
    if (!transform) return withLine(s, line, transform.error());
    s.transform = *transform;
    parseReferenceSystem(root, context);
    auto appearance = parseAppearance(root, s.file, s.baseDir, context, s.headerAppearance);
    if (!appearance) return withLine(s, line, appearance.error());
    auto templates = parseTemplates(root, s.file, s.templates);
    if (!templates) return withLine(s, line, templates.error());
    if (s.transform.present) {
        context.origin = glm::floor(s.transform.translate);
        s.originFixed = true;
    }
    return {};
}

Result<void> readFeature(SeqState& s, const object& root, std::size_t line, const ReadOptions& options,
                         CityModel& context, const BuildingCallback& onBuilding) {
    std::string_view id;
    if (root["id"].get_string().get(id) != simdjson::SUCCESS)
        return atLine(s, line, "/id: a CityJSONFeature needs an \"id\" string");
    object cityObjects;
    if (root["CityObjects"].get_object().get(cityObjects) != simdjson::SUCCESS)
        return atLine(s, line, "/CityObjects: missing or not an object");
    element ignored;
    if (cityObjects[id].get(ignored) != simdjson::SUCCESS)
        return atLine(s, line, "/id: \"" + std::string(id) + "\" names no object in the feature's CityObjects");

    DocumentContext ctx;
    ctx.file = s.file;
    ctx.lodIsNumberAllowed = s.lodNumbers;
    element vertices;
    JsonPath path;
    path.push(std::string_view("vertices"));
    if (root["vertices"].get(vertices) != simdjson::SUCCESS)
        return atLine(s, line, "/vertices: missing");
    auto parsed = parseVertices(vertices, s.transform, s.file, path, ctx.vertices);
    if (!parsed) return withLine(s, line, parsed.error());
    if (!s.originFixed && !ctx.vertices.empty()) {
        context.origin = originFor(ctx.vertices);
        s.originFixed = true;
    }
    for (auto& v : ctx.vertices) v -= context.origin;
    element appearance;
    if (root["appearance"].get(appearance) == simdjson::SUCCESS) {
        auto done = parseAppearance(root, s.file, s.baseDir, context, ctx.appearance);
        if (!done) return withLine(s, line, done.error());
    } else {
        ctx.appearance = s.headerAppearance;
    }
    // Templates live in the header and index the header's appearance, not the feature's.
    ctx.templates = &s.templates;
    ctx.templateAppearance = &s.headerAppearance;

    std::vector<Building> buildings;
    AssemblyStats stats;
    auto assembled = assembleCityObjects(cityObjects, ctx, options, context, buildings, stats);
    if (!assembled) return withLine(s, line, assembled.error());
    if (stats.lodFallbacks > 0)
        context.warnings.push_back(s.file + ": line " + std::to_string(line) + ": feature " + std::string(id) +
                                   " has no LoD " + options.lod + "; its highest LoD was used");
    for (auto& b : buildings) {
        auto done = onBuilding(std::move(b), context);
        if (!done) return done.error();
    }
    return {};
}

} // namespace
} // namespace cityjson

Result<CityModel> readCityJsonSeq(const std::filesystem::path& path, const ReadOptions& options,
                                  const BuildingCallback& onBuilding) {
    using namespace cityjson;
    SeqState s;
    s.file = path.string();
    s.baseDir = path.parent_path();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return makeError(ErrorCode::NotFound, s.file + ": no such file");
    std::ifstream in(path, std::ios::binary);
    if (!in) return makeError(ErrorCode::Io, s.file + ": cannot be opened");
    JsonValueStream stream(in);
    CityModel context;
    std::string text, error;
    std::size_t line = 0;
    bool first = true;
    while (stream.next(text, line, &error)) {
        const simdjson::padded_string padded(text);
        simdjson::dom::parser& parser = first ? s.headerParser : s.featureParser;
        element doc;
        if (auto code = parser.parse(padded).get(doc); code != simdjson::SUCCESS) {
            const std::string message = jsonSyntaxError(text, "", code);
            return atLine(s, line, message.substr(2));  // "line N: line L, column C: ..." within the value
        }
        object root;
        std::string_view type;
        if (doc.get_object().get(root) != simdjson::SUCCESS || root["type"].get_string().get(type))
            return atLine(s, line, "/type: missing");
        if (type == "CityJSON") {
            if (!first) return atLine(s, line, "a second CityJSON header; only the first value may be one");
            auto done = readHeader(s, root, line, context);
            if (!done) return done.error();
            // The header holds the shared members only; objects belong in features.
            object objects;
            if (root["CityObjects"].get_object().get(objects) == simdjson::SUCCESS && objects.size() > 0)
                return atLine(s, line, "/CityObjects: the header of a CityJSONSeq must have no objects");
        } else if (type == "CityJSONFeature") {
            auto done = readFeature(s, root, line, options, context, onBuilding);
            if (!done) return done.error();
            ++s.features;
        } else {
            return atLine(s, line, "/type: \"" + std::string(type) + "\" is neither CityJSON nor CityJSONFeature");
        }
        first = false;
    }
    if (!error.empty()) return makeError(ErrorCode::InvalidInput, s.file + ": " + error);
    if (first) return makeError(ErrorCode::InvalidInput, s.file + ": empty file (no CityJSON header)");
    return context;
}

Result<CityModel> readCityJsonSeq(const std::filesystem::path& path, const ReadOptions& options) {
    std::vector<Building> buildings;
    auto context = readCityJsonSeq(path, options, [&](Building&& b, const CityModel&) -> Result<void> {
        buildings.push_back(std::move(b));
        return {};
    });
    if (!context) return context.error();
    CityModel model = std::move(*context);
    model.buildings = std::move(buildings);
    return model;
}

} // namespace citylod
