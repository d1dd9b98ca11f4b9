// generateDistrict: plan, textures, then buildings in chunks (parallel geometry and text, sequential
// writes in building order) streamed into city.json, its vertex/uv side files and city.city.jsonl.
// Memory holds the plan and one chunk, never the whole document.

#include "generate/Writer.h"

#include "citylod/core/Bounds.h"
#include "citylod/core/FileIo.h"

#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include <cerrno>
#include <cstring>
#include <limits>

#include <unistd.h>

namespace citylod::gen {

namespace fs = std::filesystem;
using namespace detail;

namespace detail {

StreamFile::~StreamFile() { discard(); }

void StreamFile::discard() {
    if (f_) std::fclose(f_);
    f_ = nullptr;
    if (!tmp_.empty()) {
        std::error_code ec;
        fs::remove(tmp_, ec);
        tmp_.clear();
    }
}

Result<void> StreamFile::open(const fs::path& finalPath) {
    final_ = finalPath;
    tmp_ = finalPath.parent_path() / ("." + finalPath.filename().string() + ".tmp" + std::to_string(::getpid()));
    f_ = std::fopen(tmp_.c_str(), "w+b");
    if (!f_) {
        tmp_.clear();
        return makeError(ErrorCode::Io, finalPath.string() + ": cannot create: " + std::strerror(errno));
    }
    std::setvbuf(f_, nullptr, _IOFBF, 1 << 20);
    return {};
}

void StreamFile::write(std::string_view s) {
    if (!f_ || s.empty()) return;
    if (std::fwrite(s.data(), 1, s.size(), f_) != s.size()) failed_ = true;
    bytes_ += s.size();
}

Result<void> StreamFile::append(const fs::path& other) {
    std::FILE* in = std::fopen(other.c_str(), "rb");
    if (!in) return makeError(ErrorCode::Io, other.string() + ": cannot reopen: " + std::strerror(errno));
    std::vector<char> buf(1 << 20);
    std::size_t n;
    while ((n = std::fread(buf.data(), 1, buf.size(), in)) > 0) write({buf.data(), n});
    std::fclose(in);
    return {};
}

Result<void> StreamFile::close() {
    if (!f_) return makeError(ErrorCode::Internal, final_.string() + ": not open");
    const bool ok = !failed_ && std::fflush(f_) == 0;
    const bool closed = std::fclose(f_) == 0;
    f_ = nullptr;
    if (!ok || !closed) return makeError(ErrorCode::Io, final_.string() + ": write failed: " + std::strerror(errno));
    return {};
}

Result<void> StreamFile::commit() {
    if (!f_) return makeError(ErrorCode::Internal, final_.string() + ": not open");
    const bool ok = !failed_ && std::fflush(f_) == 0 && ::fsync(::fileno(f_)) == 0;
    const bool closed = std::fclose(f_) == 0;
    f_ = nullptr;
    if (!ok || !closed) return makeError(ErrorCode::Io, final_.string() + ": write failed: " + std::strerror(errno));
    std::error_code ec;
    fs::rename(tmp_, final_, ec);
    if (ec) return makeError(ErrorCode::Io, final_.string() + ": cannot rename temporary file: " + ec.message());
    tmp_.clear();
    return {};
}

} // namespace detail

namespace {

std::string transformJson(const GenerateConfig& c) {
    std::string s = "{\"scale\":[0.001,0.001,0.001],\"translate\":[";
    appendFixed(s, c.origin.x, 3);
    s += ',';
    appendFixed(s, c.origin.y, 3);
    s += ",0.0]}";
    return s;
}

std::string metadataJson(const GenerateConfig& c, const Box3* extent) {
    std::string s = "{\"identifier\":\"citylod-generate-" + std::to_string(c.seed) + "-" + std::to_string(c.buildings) +
                    "\",\"title\":\"citylod procedural district (seed " + std::to_string(c.seed) + ", " +
                    std::to_string(c.buildings) + " buildings)\",\"referenceSystem\":\"https://www.opengis.net/def/crs/EPSG/0/" +
                    std::to_string(c.epsg) + "\"";
    if (extent && !extent->empty()) {
        s += ",\"geographicalExtent\":[";
        const double v[6] = {extent->min.x, extent->min.y, extent->min.z, extent->max.x, extent->max.y, extent->max.z};
        for (int k = 0; k < 6; ++k) {
            if (k) s += ',';
            appendFixed(s, v[k], 3);
        }
        s += ']';
    }
    return s + "}";
}

Result<void> writeRoads(const DistrictPlan& plan, const fs::path& path) {
    std::string s = "{\"type\":\"FeatureCollection\",\"name\":\"citylod generated streets\",\"crs\":{\"type\":\"name\","
                    "\"properties\":{\"name\":\"urn:ogc:def:crs:EPSG::" + std::to_string(plan.config.epsg) + "\"}},\"features\":[\n";
    for (std::size_t i = 0; i < plan.streets.size(); ++i) {
        const Street& st = plan.streets[i];
        s += i ? ",\n" : "";
        s += "{\"type\":\"Feature\",\"properties\":{\"highway\":\"" + std::string(highwayTag(st.cls)) + "\",\"class\":\"" +
             std::string(toString(st.cls)) + "\",\"width\":";
        appendFixed(s, st.width, 1);
        s += ",\"name\":" + jsonEscape(st.name) + "},\"geometry\":{\"type\":\"LineString\",\"coordinates\":[";
        for (std::size_t k = 0; k < st.points.size(); ++k) {
            s += k ? ",[" : "[";
            appendFixed(s, plan.config.origin.x + st.points[k].x, 2);
            s += ',';
            appendFixed(s, plan.config.origin.y + st.points[k].y, 2);
            s += ']';
        }
        s += "]}}";
    }
    s += "\n]}\n";
    return writeFileAtomic(path, s);
}

std::string countsJson(const std::map<std::string, std::size_t>& m) {
    std::string s = "{";
    for (const auto& [k, v] : m) s += (s.size() > 1 ? "," : "") + jsonEscape(k) + ":" + std::to_string(v);
    return s + "}";
}

} // namespace

Result<GenerateSummary> generateDistrict(const GenerateConfig& config, const fs::path& outDir) {
    std::error_code ec;
    fs::create_directories(outDir / "textures", ec);
    if (ec) return makeError(ErrorCode::Io, outDir.string() + ": cannot create folder: " + ec.message());

    spdlog::info("generate: planning {} buildings (seed {})", config.buildings, config.seed);
    auto planned = planDistrict(config);
    if (!planned) return planned.error();
    const DistrictPlan& plan = *planned;
    spdlog::info("generate: district {:.0f} m x {:.0f} m, {} streets, {} blocks, {} parcels", plan.extent, plan.extent,
                 plan.streets.size(), plan.blocks.size(), plan.parcels.size());

    GenerateSummary sum;
    sum.extent = plan.extent;
    sum.streets = plan.streets.size();
    sum.parcels = plan.parcels.size();
    for (const auto& st : plan.streets) ++sum.streetsByClass[std::string(toString(st.cls))];

    const auto textures = makeTextures(config);
    for (const auto& t : textures) {
        auto r = writePng(outDir / t.file, t.image);
        if (!r) return r.error();
        sum.files.push_back(t.file);
    }
    sum.textures = textures.size();
    if (auto r = writeRoads(plan, outDir / "roads.geojson"); !r) return r.error();
    sum.files.push_back("roads.geojson");

    const bool seq = config.seq || config.buildings > config.seqThreshold;
    StreamFile main, verts, uvs, jsonl;
    if (auto r = main.open(outDir / "city.json"); !r) return r.error();
    if (auto r = verts.open(outDir / "city.vertices"); !r) return r.error();
    if (auto r = uvs.open(outDir / "city.uvs"); !r) return r.error();
    if (seq) {
        if (auto r = jsonl.open(outDir / "city.city.jsonl"); !r) return r.error();
        jsonl.write("{\"type\":\"CityJSON\",\"version\":\"2.0\",\"transform\":" + transformJson(config) +
                    ",\"metadata\":" + metadataJson(config, nullptr) + ",\"CityObjects\":{},\"vertices\":[]}\n");
    }
    main.write("{\"type\":\"CityJSON\",\"version\":\"2.0\",\"transform\":" + transformJson(config) + ",\"CityObjects\":{");

    const auto& materials = materialTable();
    // Smaller chunks with --detail (about 30x the geometry per building) keep peak memory flat.
    const std::size_t n = plan.buildings.size(), chunk = config.detail ? 256 : 2048;
    std::uint64_t vOffset = 0, tOffset = 0;
    bool firstVertex = true, firstUv = true;
    std::array<std::int64_t, 3> qmin{std::numeric_limits<std::int64_t>::max(), std::numeric_limits<std::int64_t>::max(),
                                     std::numeric_limits<std::int64_t>::max()};
    std::array<std::int64_t, 3> qmax{std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::min(),
                                     std::numeric_limits<std::int64_t>::min()};
    std::size_t nextReport = n / 10;
    for (std::size_t begin = 0; begin < n; begin += chunk) {
        const std::size_t end = std::min(n, begin + chunk), m = end - begin;
        std::vector<EncodedFeature> enc(m);
        tbb::parallel_for(std::size_t(0), m, [&](std::size_t i) { enc[i] = encodeFeature(buildFeature(plan, begin + i)); });
        std::vector<std::uint64_t> vo(m), to(m);
        for (std::size_t i = 0; i < m; ++i) {
            vo[i] = vOffset;
            to[i] = tOffset;
            vOffset += enc[i].vertices.size();
            tOffset += enc[i].uvs.size();
        }
        std::vector<std::string> objText(m), seqText(m);
        tbb::parallel_for(std::size_t(0), m, [&](std::size_t i) {
            bool first = (begin + i == 0);
            appendCityObjects(objText[i], enc[i], vo[i], to[i], nullptr, nullptr, first);
            if (!seq) return;
            // CityJSONFeature: own vertices (0-based) and an appearance with only what it uses.
            const EncodedFeature& f = enc[i];
            std::vector<int> texMap(textures.size(), -1), matMap(materials.size(), -1);
            for (std::size_t k = 0; k < f.texturesUsed.size(); ++k) texMap[std::size_t(f.texturesUsed[k])] = int(k);
            for (std::size_t k = 0; k < f.materialsUsed.size(); ++k) matMap[std::size_t(f.materialsUsed[k])] = int(k);
            std::string& s = seqText[i];
            s = "{\"type\":\"CityJSONFeature\",\"id\":" + jsonEscape(f.objects.front().id) + ",\"CityObjects\":{";
            bool firstSeq = true;
            appendCityObjects(s, f, 0, 0, &texMap, &matMap, firstSeq);
            s += "},\"vertices\":[";
            bool fv = true, fu = true;
            appendVertices(s, f, fv);
            s += "],\"appearance\":{\"materials\":[";
            for (std::size_t k = 0; k < f.materialsUsed.size(); ++k) {
                if (k) s += ',';
                appendMaterial(s, materials[std::size_t(f.materialsUsed[k])]);
            }
            s += "],\"textures\":[";
            for (std::size_t k = 0; k < f.texturesUsed.size(); ++k) {
                if (k) s += ',';
                appendTexture(s, textures[std::size_t(f.texturesUsed[k])]);
            }
            s += "],\"vertices-texture\":[";
            appendUvs(s, f, fu);
            s += "],\"default-theme-texture\":\"rgbTexture\",\"default-theme-material\":\"colour\"}}\n";
        });
        std::string vtext, ttext;
        for (std::size_t i = 0; i < m; ++i) {
            main.write(objText[i]);
            if (seq) jsonl.write(seqText[i]);
            vtext.clear();
            ttext.clear();
            appendVertices(vtext, enc[i], firstVertex);
            appendUvs(ttext, enc[i], firstUv);
            verts.write(vtext);
            uvs.write(ttext);
            for (const auto& v : enc[i].vertices)
                for (int k = 0; k < 3; ++k) {
                    qmin[std::size_t(k)] = std::min(qmin[std::size_t(k)], v[std::size_t(k)]);
                    qmax[std::size_t(k)] = std::max(qmax[std::size_t(k)], v[std::size_t(k)]);
                }
            const PlannedBuilding& b = plan.buildings[begin + i];
            sum.surfaces += enc[i].surfaces;
            sum.cityObjects += enc[i].objects.size();
            for (const auto& o : enc[i].objects) ++sum.objectsByType[o.type];
            ++sum.roofs[std::string(toString(b.roof))];
            ++sum.footprints[std::string(toString(b.shape))];
            ++sum.styles[std::string(styleName(b.style))];
            sum.landmarks += b.landmark;
            sum.withInteriors += b.interiors;
        }
        if (end >= nextReport || end == n) {
            spdlog::info("generate: {}/{} buildings ({}%)", end, n, end * 100 / n);
            while (nextReport <= end) nextReport += std::max<std::size_t>(1, n / 10);
        }
    }
    sum.buildings = n;
    sum.vertices = vOffset;

    // Close the document: vertices, appearance, metadata (extent now known).
    if (auto r = verts.close(); !r) return r.error();
    if (auto r = uvs.close(); !r) return r.error();
    main.write("},\"vertices\":[");
    if (auto r = main.append(verts.tempPath()); !r) return r.error();
    main.write("],\"appearance\":{\"materials\":[");
    for (std::size_t k = 0; k < materials.size(); ++k) {
        if (k) main.write(",");
        std::string s;
        appendMaterial(s, materials[k]);
        main.write(s);
    }
    main.write("],\"textures\":[");
    for (std::size_t k = 0; k < textures.size(); ++k) {
        std::string s = k ? "," : "";
        appendTexture(s, textures[k]);
        main.write(s);
    }
    main.write("],\"vertices-texture\":[");
    if (auto r = main.append(uvs.tempPath()); !r) return r.error();
    main.write("],\"default-theme-texture\":\"rgbTexture\",\"default-theme-material\":\"colour\"}");
    Box3 extent;
    if (vOffset > 0) {
        extent.extend(glm::dvec3(config.origin.x + qmin[0] * 0.001, config.origin.y + qmin[1] * 0.001, qmin[2] * 0.001));
        extent.extend(glm::dvec3(config.origin.x + qmax[0] * 0.001, config.origin.y + qmax[1] * 0.001, qmax[2] * 0.001));
    }
    main.write(",\"metadata\":" + metadataJson(config, &extent) + "}\n");
    if (auto r = main.commit(); !r) return r.error();
    verts.discard();
    uvs.discard();
    sum.files.push_back("city.json");
    if (seq) {
        if (auto r = jsonl.commit(); !r) return r.error();
        sum.files.push_back("city.city.jsonl");
        sum.wroteSeq = true;
    }

    std::string s = "{\n  \"generator\": \"citylod generate\",\n  \"seed\": " + std::to_string(config.seed) +
                    ",\n  \"detail\": " + (config.detail ? "true" : "false") +
                    ",\n  \"crs\": \"EPSG:" + std::to_string(config.epsg) + "\",\n  \"origin\": [";
    appendFixed(s, config.origin.x, 3);
    s += ", ";
    appendFixed(s, config.origin.y, 3);
    s += "],\n  \"extentMetres\": ";
    appendFixed(s, plan.extent, 1);
    s += ",\n  \"buildings\": " + std::to_string(sum.buildings) + ",\n  \"landmarks\": " + std::to_string(sum.landmarks) +
         ",\n  \"buildingsWithInteriors\": " + std::to_string(sum.withInteriors) +
         ",\n  \"cityObjects\": " + std::to_string(sum.cityObjects) + ",\n  \"objectsByType\": " + countsJson(sum.objectsByType) +
         ",\n  \"surfaces\": " + std::to_string(sum.surfaces) + ",\n  \"vertices\": " + std::to_string(sum.vertices) +
         ",\n  \"textures\": " + std::to_string(sum.textures) + ",\n  \"streets\": " + std::to_string(sum.streets) +
         ",\n  \"streetsByClass\": " + countsJson(sum.streetsByClass) + ",\n  \"parcels\": " + std::to_string(sum.parcels) +
         ",\n  \"roofs\": " + countsJson(sum.roofs) + ",\n  \"footprints\": " + countsJson(sum.footprints) +
         ",\n  \"styles\": " + countsJson(sum.styles) + ",\n  \"files\": [\"city.json\", \"roads.geojson\"" +
         (seq ? ", \"city.city.jsonl\"" : "") + ", \"textures/\"]\n}\n";
    if (auto r = writeFileAtomic(outDir / "summary.json", s); !r) return r.error();
    sum.files.push_back("summary.json");
    spdlog::info("generate: wrote {} buildings ({} city objects, {} vertices, {} landmarks, {} with interiors) to {}",
                 sum.buildings, sum.cityObjects, sum.vertices, sum.landmarks, sum.withInteriors, outDir.string());
    return sum;
}

} // namespace citylod::gen
