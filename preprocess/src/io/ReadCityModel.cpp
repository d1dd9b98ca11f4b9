// readCityModel: picks the reader from the extension and, for ambiguous extensions, the first bytes.
#include "citylod/preprocess/Readers.h"

#include "citylod/preprocess/FormatReaders.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <system_error>

namespace citylod {

const char* toString(CityFormat format) {
    switch (format) {
    case CityFormat::CityJson: return "CityJSON";
    case CityFormat::CityJsonSeq: return "CityJSONSeq";
    case CityFormat::CityGml: return "CityGML";
    case CityFormat::Gltf: return "glTF";
    case CityFormat::Obj: return "OBJ";
    case CityFormat::GeoJson: return "GeoJSON";
    case CityFormat::OsmXml: return "OSM XML";
    case CityFormat::Unknown: break;
    }
    return "unknown";
}

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

// The first few KiB, enough to see a JSON object's "type" or an XML root element.
std::string head(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::string text(8192, '\0');
    in.read(text.data(), std::streamsize(text.size()));
    text.resize(std::size_t(std::max<std::streamsize>(in.gcount(), 0)));
    return text;
}

// The value of the first "type" member in a JSON text's opening bytes (no full parse: the file may be
// huge). Good enough to tell CityJSON, CityJSONFeature and GeoJSON apart, which all put "type" near the top
// or at least in the first object.
std::string jsonType(const std::string& text) {
    const auto key = text.find("\"type\"");
    if (key == std::string::npos) return {};
    auto quote = text.find('"', text.find(':', key + 6) + 1);
    if (quote == std::string::npos) return {};
    const auto end = text.find('"', quote + 1);
    if (end == std::string::npos) return {};
    return text.substr(quote + 1, end - quote - 1);
}

// The options the other formats' readers share with CityJSON; their own settings keep their defaults.
FormatReadOptions formatOptions(const ReadOptions& options) {
    FormatReadOptions out;
    out.lod = options.lod;
    out.skipInvalid = options.skipInvalid;
    return out;
}

} // namespace

CityFormat detectCityFormat(const std::filesystem::path& path) {
    const std::string name = lower(path.filename().string());
    auto endsWith = [&](const char* suffix) {
        const std::string s(suffix);
        return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
    };
    if (endsWith(".jsonl") || endsWith(".cityjsonl")) return CityFormat::CityJsonSeq;
    if (endsWith(".gml")) return CityFormat::CityGml;
    if (endsWith(".gltf") || endsWith(".glb")) return CityFormat::Gltf;
    if (endsWith(".obj")) return CityFormat::Obj;
    if (endsWith(".geojson")) return CityFormat::GeoJson;
    if (endsWith(".osm")) return CityFormat::OsmXml;
    const std::string text = head(path);
    if (endsWith(".xml")) {
        if (text.find("<osm") != std::string::npos) return CityFormat::OsmXml;
        if (text.find("CityModel") != std::string::npos) return CityFormat::CityGml;
        return CityFormat::Unknown;
    }
    if (endsWith(".json") || endsWith(".cityjson")) {
        const std::string type = jsonType(text);
        if (type == "CityJSONFeature") return CityFormat::CityJsonSeq;  // a single feature, no header
        if (type == "FeatureCollection" || type == "Feature") return CityFormat::GeoJson;
        return CityFormat::CityJson;  // CityJSON, or malformed: the CityJSON reader says what is wrong
    }
    return CityFormat::Unknown;
}

Result<CityModel> readCityModel(const std::filesystem::path& path, const ReadOptions& options) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        return makeError(ErrorCode::NotFound, path.string() + ": no such file");
    const CityFormat format = detectCityFormat(path);
    switch (format) {
    case CityFormat::CityJson: return readCityJson(path, options);
    case CityFormat::CityJsonSeq: return readCityJsonSeq(path, options);
    // ---- other formats (FormatReaders.h); their helpers extend this list and formatOptions() ----
    case CityFormat::CityGml: return readCityGml(path, formatOptions(options));
    case CityFormat::Gltf: return readGltfCity(path, formatOptions(options));
    case CityFormat::Obj: return readObj(path, formatOptions(options));
    case CityFormat::GeoJson: return readGeoJsonFootprints(path, formatOptions(options));
    // ---- end of other formats (OSM XML is a road network: RoadNetwork.h) ----
    case CityFormat::Unknown:
        return makeError(ErrorCode::Unsupported,
                         path.string() + ": unknown city model format (expected .json/.city.json CityJSON, "
                                         ".city.jsonl CityJSONSeq, .gml CityGML, .gltf/.glb, .obj, .geojson)");
    default: break;
    }
    return makeError(ErrorCode::Unsupported,
                     path.string() + ": " + toString(format) + " input is not supported by this build yet");
}

} // namespace citylod
