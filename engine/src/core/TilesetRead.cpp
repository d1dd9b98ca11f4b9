// readTileset / parseTileset: 3D Tiles 1.0/1.1 tileset.json into a TileTree. Tiles are visited with an
// explicit stack (no recursion), so a deeply nested or cyclic input ends in an Error, never a crash.
#include "citylod/core/Tileset.h"

#include "TilesetImplicit.h"
#include "TilesetJson.h"
#include "citylod/core/FileIo.h"

#include <algorithm>
#include <cctype>
#include <memory>
#include <numbers>

namespace citylod {

namespace fs = std::filesystem;
using namespace tileset_json;

const std::vector<std::string>& knownRequiredExtensions() {
    static const std::vector<std::string> known{"3DTILES_content_gltf", "3DTILES_bounding_volume_S2", "MAXAR_content_3tz",
                                                "MAXAR_content_geojson"};
    return known;
}

namespace {

struct SourceFile {
    Json doc;
    std::string name;   // as shown in messages
    fs::path absPath;   // weakly canonical; for cycle detection
    fs::path relDir;    // folder relative to the root tileset's folder
    int parent = -1;    // the file that referenced this one
    int depth = 0;      // external nesting depth (root file: 0)
};

struct PendingTile {
    const Json* tile = nullptr;
    std::string pointer;
    int file = 0;
    std::int32_t parent = -1;
    int depth = 0;
    Refine inherited = Refine::Replace;
    glm::dmat4 parentWorld{1.0};
};

std::string percentDecode(const std::string& s) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
            std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
            out.push_back(static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16)));
            i += 2;
        } else {
            out.push_back(s[i]);
        }
    }
    return out;
}

bool hasScheme(const std::string& uri) { return uri.find("://") != std::string::npos || uri.rfind("data:", 0) == 0; }

bool endsWithJson(const std::string& path) {
    if (path.size() < 5) return false;
    std::string tail = path.substr(path.size() - 5);
    std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) { return std::tolower(c); });
    return tail == ".json";
}

// "extensions", where present, must be an object whose values are objects.
Result<void> checkExtensions(const Json& obj, const std::string& file, const std::string& ptr) {
    auto it = obj.find("extensions");
    if (it == obj.end()) return {};
    if (!it->is_object()) return invalid(file, ptr + "/extensions", std::string("expected an object, found ") + typeName(*it));
    for (auto e = it->begin(); e != it->end(); ++e)
        if (!e->is_object())
            return invalid(file, ptr + "/extensions/" + e.key(), std::string("expected an object, found ") + typeName(*e));
    return {};
}

Result<std::vector<std::string>> stringArray(const Json& obj, const char* key, const std::string& file) {
    std::vector<std::string> out;
    auto it = obj.find(key);
    if (it == obj.end()) return out;
    const std::string ptr = std::string("/") + key;
    if (!it->is_array()) return invalid(file, ptr, std::string("expected an array, found ") + typeName(*it));
    for (std::size_t i = 0; i < it->size(); ++i) {
        if (!(*it)[i].is_string())
            return invalid(file, ptr + "/" + std::to_string(i), std::string("expected a string, found ") + typeName((*it)[i]));
        out.push_back((*it)[i].get<std::string>());
    }
    return out;
}

Result<BoundingVolume> readVolume(const Json& v, const std::string& file, const std::string& ptr) {
    if (!v.is_object()) return invalid(file, ptr, std::string("expected an object, found ") + typeName(v));
    if (auto e = checkExtensions(v, file, ptr); !e) return e.error();
    BoundingVolume bv;
    if (auto it = v.find("box"); it != v.end()) {
        double b[12];
        if (auto r = numberArray(*it, 12, b, file, ptr + "/box"); !r) return r.error();
        bv.kind = BoundingVolumeKind::Box;
        bv.box.center = {b[0], b[1], b[2]};
        bv.box.halfAxes = glm::dmat3(b[3], b[4], b[5], b[6], b[7], b[8], b[9], b[10], b[11]);
        return bv;
    }
    if (auto it = v.find("sphere"); it != v.end()) {
        double s[4];
        if (auto r = numberArray(*it, 4, s, file, ptr + "/sphere"); !r) return r.error();
        if (s[3] < 0.0) return invalid(file, ptr + "/sphere/3", "sphere radius is negative");
        bv.kind = BoundingVolumeKind::Sphere;
        bv.sphere = {{s[0], s[1], s[2]}, s[3]};
        return bv;
    }
    if (auto it = v.find("region"); it != v.end()) {
        double g[6];
        if (auto r = numberArray(*it, 6, g, file, ptr + "/region"); !r) return r.error();
        constexpr double pi = std::numbers::pi, halfPi = std::numbers::pi / 2;
        const char* names[6] = {"west", "south", "east", "north", "minimum height", "maximum height"};
        for (int i = 0; i < 4; ++i) {
            const double limit = (i % 2 == 0) ? pi : halfPi;
            if (g[i] < -limit || g[i] > limit)
                return invalid(file, ptr + "/region/" + std::to_string(i),
                               std::string(names[i]) + " " + std::to_string(g[i]) + " is outside [-" +
                                   std::to_string(limit) + ", " + std::to_string(limit) + "] radians");
        }
        if (g[1] > g[3]) return invalid(file, ptr + "/region", "south is greater than north");
        if (g[4] > g[5]) return invalid(file, ptr + "/region", "minimum height is greater than maximum height");
        bv.kind = BoundingVolumeKind::Region;
        bv.region = {g[0], g[1], g[2], g[3], g[4], g[5]};
        return bv;
    }
    if (auto it = v.find("extensions"); it != v.end() && it->contains("3DTILES_bounding_volume_S2")) {
        const std::string p = ptr + "/extensions/3DTILES_bounding_volume_S2";
        const Json& s2 = (*it)["3DTILES_bounding_volume_S2"];
        auto token = s2.find("token");
        if (token == s2.end()) return invalid(file, p + "/token", "missing (required)");
        if (!token->is_string()) return invalid(file, p + "/token", std::string("expected a string, found ") + typeName(*token));
        auto cell = s2CellFromToken(token->get<std::string>());
        if (!cell) return invalid(file, p + "/token", "\"" + token->get<std::string>() + "\" is not an S2 cell token");
        double h[2];
        const char* keys[2] = {"minimumHeight", "maximumHeight"};
        for (int i = 0; i < 2; ++i) {
            auto hv = s2.find(keys[i]);
            if (hv == s2.end()) return invalid(file, p + "/" + keys[i], "missing (required)");
            auto d = finiteNumber(*hv, file, p + "/" + keys[i]);
            if (!d) return d.error();
            h[i] = *d;
        }
        if (h[0] > h[1]) return invalid(file, p, "minimumHeight is greater than maximumHeight");
        bv.kind = BoundingVolumeKind::S2;
        bv.s2 = {*cell, h[0], h[1]};
        return bv;
    }
    return invalid(file, ptr, "bounding volume has none of box, sphere, region");
}

Result<CitylodExtras> readCitylod(const Json& v, const std::string& file, const std::string& ptr) {
    if (!v.is_object()) return invalid(file, ptr, std::string("expected an object, found ") + typeName(v));
    for (const char* key : {"level", "operator", "sphere", "buildingIds", "triangleCount"})
        if (!v.contains(key)) return invalid(file, ptr, std::string("missing \"") + key + "\"");
    CitylodExtras x;
    const Json& level = v["level"];
    if (!level.is_number_integer() || level.get<std::int64_t>() < 0 || level.get<std::int64_t>() > 1000)
        return invalid(file, ptr + "/level", "expected an integer in 0..1000");
    x.level = level.get<int>();
    if (!v["operator"].is_string()) return invalid(file, ptr + "/operator", "expected a string");
    x.op = v["operator"].get<std::string>();
    double s[4];
    if (auto r = numberArray(v["sphere"], 4, s, file, ptr + "/sphere"); !r) return r.error();
    if (s[3] < 0.0) return invalid(file, ptr + "/sphere/3", "sphere radius is negative");
    x.sphere = {{s[0], s[1], s[2]}, s[3]};
    const Json& ids = v["buildingIds"];
    if (!ids.is_array()) return invalid(file, ptr + "/buildingIds", "expected an array of strings");
    for (std::size_t i = 0; i < ids.size(); ++i) {
        if (!ids[i].is_string()) return invalid(file, ptr + "/buildingIds/" + std::to_string(i), "expected a string");
        x.buildingIds.push_back(ids[i].get<std::string>());
    }
    const Json& tri = v["triangleCount"];
    if (!tri.is_number_unsigned() && !(tri.is_number_integer() && tri.get<std::int64_t>() >= 0))
        return invalid(file, ptr + "/triangleCount", "expected a non-negative integer");
    x.triangleCount = tri.get<std::uint64_t>();
    return x;
}

class TilesetReader {
public:
    TilesetReader(fs::path baseDir, const TilesetReadOptions& options) : options_(options) {
        tree_.baseDir = std::move(baseDir);
    }

    Result<TileTree> run(std::string_view text, const std::string& name, const fs::path& absPath) {
        auto root = addFile(text, name, absPath, fs::path(), -1);
        if (!root) return root.error();
        const SourceFile& f = *files_[0];
        tree_.assetVersion = f.doc["asset"]["version"].get<std::string>();
        tree_.geometricError = f.doc["geometricError"].get<double>();
        stack_.push_back({&f.doc["root"], "/root", 0, -1, 0, Refine::Replace, glm::dmat4(1.0)});
        while (!stack_.empty()) {
            PendingTile p = std::move(stack_.back());
            stack_.pop_back();
            if (auto r = readTile(p); !r) return r.error();
        }
        return std::move(tree_);
    }

private:
    // Parses and checks one tileset file's top level; returns its index in files_.
    Result<int> addFile(std::string_view text, const std::string& name, const fs::path& absPath, const fs::path& relDir,
                        int parent) {
        if (text.size() >= 2 && static_cast<unsigned char>(text[0]) == 0x1f && static_cast<unsigned char>(text[1]) == 0x8b)
            return unsupported(name, "", "gzip-compressed tileset JSON is not supported (decompress it first)");
        auto f = std::make_unique<SourceFile>();
        try {
            f->doc = Json::parse(text.begin(), text.end());
        } catch (const Json::parse_error& e) {
            return invalid(name, "", std::string("not valid JSON (") + e.what() + ")");
        }
        f->name = name;
        f->absPath = absPath;
        f->relDir = relDir;
        f->parent = parent;
        f->depth = parent < 0 ? 0 : files_[static_cast<std::size_t>(parent)]->depth + 1;
        const Json& d = f->doc;
        if (!d.is_object()) return invalid(name, "", std::string("expected a JSON object, found ") + typeName(d));
        auto asset = d.find("asset");
        if (asset == d.end()) return invalid(name, "/asset", "missing (required)");
        if (!asset->is_object()) return invalid(name, "/asset", std::string("expected an object, found ") + typeName(*asset));
        auto version = asset->find("version");
        if (version == asset->end()) return invalid(name, "/asset/version", "missing (required)");
        if (!version->is_string()) return invalid(name, "/asset/version", std::string("expected a string, found ") + typeName(*version));
        if (*version != "1.0" && *version != "1.1")
            return unsupported(name, "/asset/version", "version \"" + version->get<std::string>() + "\" (expected 1.0 or 1.1)");
        if (auto tv = asset->find("tilesetVersion"); tv != asset->end() && !tv->is_string())
            return invalid(name, "/asset/tilesetVersion", std::string("expected a string, found ") + typeName(*tv));
        if (auto e = checkExtensions(d, name, ""); !e) return e.error();
        auto used = stringArray(d, "extensionsUsed", name);
        if (!used) return used.error();
        auto required = stringArray(d, "extensionsRequired", name);
        if (!required) return required.error();
        const auto& known = knownRequiredExtensions();
        for (std::size_t i = 0; i < required->size(); ++i) {
            const std::string& ext = (*required)[i];
            if (std::find(known.begin(), known.end(), ext) == known.end())
                return unsupported(name, "/extensionsRequired/" + std::to_string(i), "requires extension " + ext);
            if (std::find(tree_.extensionsRequired.begin(), tree_.extensionsRequired.end(), ext) == tree_.extensionsRequired.end())
                tree_.extensionsRequired.push_back(ext);
        }
        auto ge = d.find("geometricError");
        if (ge == d.end()) return invalid(name, "/geometricError", "missing (required)");
        auto e = finiteNumber(*ge, name, "/geometricError");
        if (!e) return e.error();
        if (*e < 0.0) return invalid(name, "/geometricError", "negative geometric error");
        auto root = d.find("root");
        if (root == d.end()) return invalid(name, "/root", "missing (required)");
        if (!root->is_object()) return invalid(name, "/root", std::string("expected an object, found ") + typeName(*root));
        files_.push_back(std::move(f));
        return static_cast<int>(files_.size() - 1);
    }

    Result<void> readTile(const PendingTile& p) {
        const SourceFile& file = *files_[static_cast<std::size_t>(p.file)];
        const std::string& fn = file.name;
        const Json& t = *p.tile;
        if (!t.is_object()) return invalid(fn, p.pointer, std::string("tile: expected an object, found ") + typeName(t));
        if (tree_.nodes.size() >= options_.maxNodes)
            return invalid(fn, p.pointer, "more than " + std::to_string(options_.maxNodes) + " tiles");
        if (p.depth >= options_.maxTileDepth)
            return invalid(fn, p.pointer, "tiles nested deeper than " + std::to_string(options_.maxTileDepth) + " levels");
        const bool implicit = t.contains("implicitTiling");  // expanded below (TilesetImplicit.cpp)
        if (auto e = checkExtensions(t, fn, p.pointer); !e) return e.error();

        TileNode node;
        node.parent = p.parent;
        auto ge = t.find("geometricError");
        if (ge == t.end()) return invalid(fn, p.pointer + "/geometricError", "missing (required)");
        auto e = finiteNumber(*ge, fn, p.pointer + "/geometricError");
        if (!e) return e.error();
        if (*e < 0.0) return invalid(fn, p.pointer + "/geometricError", "negative geometric error");
        node.geometricError = *e;

        node.refine = p.inherited;
        if (auto r = t.find("refine"); r != t.end()) {
            if (!r->is_string()) return invalid(fn, p.pointer + "/refine", std::string("expected a string, found ") + typeName(*r));
            if (*r == "REPLACE") node.refine = Refine::Replace;
            else if (*r == "ADD") node.refine = Refine::Add;
            else return invalid(fn, p.pointer + "/refine", "\"" + r->get<std::string>() + "\" is not REPLACE or ADD");
        }

        if (auto tr = t.find("transform"); tr != t.end()) {
            double m[16];
            if (auto r = numberArray(*tr, 16, m, fn, p.pointer + "/transform"); !r) return r.error();
            if (m[3] != 0.0 || m[7] != 0.0 || m[11] != 0.0 || m[15] != 1.0)
                return invalid(fn, p.pointer + "/transform", "not affine (the last row must be 0 0 0 1)");
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) node.transform[c][r] = m[c * 4 + r];
            const glm::dmat3 linear(node.transform);
            const double scale = glm::length(linear[0]) * glm::length(linear[1]) * glm::length(linear[2]);
            if (!(std::abs(glm::determinant(linear)) > 1e-12 * scale) || scale == 0.0)
                return invalid(fn, p.pointer + "/transform", "not invertible");
        }
        node.worldTransform = p.parentWorld * node.transform;

        auto bv = t.find("boundingVolume");
        if (bv == t.end()) return invalid(fn, p.pointer + "/boundingVolume", "missing (required)");
        auto volume = readVolume(*bv, fn, p.pointer + "/boundingVolume");
        if (!volume) return volume.error();
        node.boundingVolume = *volume;

        std::string uri;
        auto content = t.find("content");
        auto contents = t.find("contents");
        if (content != t.end() && contents != t.end())
            return invalid(fn, p.pointer, "tile has both content and contents");
        std::string contentPtr = p.pointer + "/content";
        const Json* c = content != t.end() ? &*content : nullptr;
        if (contents != t.end()) {
            if (!contents->is_array()) return invalid(fn, p.pointer + "/contents", std::string("expected an array, found ") + typeName(*contents));
            if (contents->size() > 1) return unsupported(fn, p.pointer + "/contents", "more than one content per tile");
            if (contents->size() == 1) c = &(*contents)[0];
            contentPtr = p.pointer + "/contents/0";
        }
        if (c) {
            if (!c->is_object()) return invalid(fn, contentPtr, std::string("expected an object, found ") + typeName(*c));
            if (auto ex = checkExtensions(*c, fn, contentPtr); !ex) return ex.error();
            auto u = c->find("uri");
            if (u == c->end()) u = c->find("url");  // 3D Tiles 1.0 pre-release spelling
            if (u == c->end()) return invalid(fn, contentPtr + "/uri", "missing (required)");
            if (!u->is_string()) return invalid(fn, contentPtr + "/uri", std::string("expected a string, found ") + typeName(*u));
            uri = u->get<std::string>();
            if (uri.empty()) return invalid(fn, contentPtr + "/uri", "empty uri");
            if (auto cbv = c->find("boundingVolume"); cbv != c->end())
                if (auto r = readVolume(*cbv, fn, contentPtr + "/boundingVolume"); !r) return r.error();
        }

        if (auto ex = t.find("extras"); ex != t.end() && ex->is_object())
            if (auto cl = ex->find("citylod"); cl != ex->end()) {
                auto x = readCitylod(*cl, fn, p.pointer + "/extras/citylod");
                if (!x) return x.error();
                node.citylod = std::move(*x);
            }

        auto children = t.find("children");
        if (children != t.end() && !children->is_array())
            return invalid(fn, p.pointer + "/children", std::string("expected an array, found ") + typeName(*children));
        // An implicit root's content uri is a template for all its tiles, and its children are implied.
        std::string contentTemplate;
        if (implicit) {
            if (children != t.end()) return invalid(fn, p.pointer + "/children", "a tile with implicitTiling must not have children");
            if (c && c->contains("boundingVolume"))
                return invalid(fn, contentPtr + "/boundingVolume", "not allowed on a tile with implicitTiling (it cannot be subdivided)");
            if (endsWithJson(uri))
                return unsupported(fn, contentPtr + "/uri", "implicit tiles whose content is an external tileset are not supported");
            contentTemplate = std::move(uri);
            uri.clear();
        }

        const auto index = static_cast<std::uint32_t>(tree_.nodes.size());
        bool external = false;
        if (!uri.empty()) {
            const bool scheme = hasScheme(uri);
            std::string path = scheme ? uri : percentDecode(uri.substr(0, uri.find_first_of("?#")));
            external = endsWithJson(path);
            if (external && scheme) return unsupported(fn, contentPtr + "/uri", "external tileset " + uri + " is not a local file");
            node.contentUri = scheme ? uri : (file.relDir / path).lexically_normal().generic_string();
        }
        const Refine refine = node.refine;
        const glm::dmat4 world = node.worldTransform;
        const std::string externalUri = external ? node.contentUri : std::string();
        if (external) node.contentUri.clear();
        tree_.nodes.push_back(std::move(node));
        if (p.parent >= 0) tree_.nodes[static_cast<std::size_t>(p.parent)].children.push_back(index);
        if (implicit)
            return implicit_tiling::expand({&t["implicitTiling"], fn, p.pointer, file.relDir, contentTemplate, contentPtr + "/uri",
                                            index, p.depth},
                                           tree_, options_);

        if (children != t.end())  // pushed in reverse so they are read (and indexed) in file order
            for (std::size_t i = children->size(); i-- > 0;)
                stack_.push_back({&(*children)[i], p.pointer + "/children/" + std::to_string(i), p.file,
                                  static_cast<std::int32_t>(index), p.depth + 1, refine, world});
        if (external) return followExternal(index, externalUri, p, contentPtr + "/uri", refine, world);
        return {};
    }

    Result<void> followExternal(std::uint32_t index, const std::string& relUri, const PendingTile& p,
                                const std::string& uriPtr, Refine refine, const glm::dmat4& world) {
        const SourceFile& from = *files_[static_cast<std::size_t>(p.file)];
        const fs::path path = tree_.baseDir / relUri;
        std::error_code ec;
        const fs::path canonical = fs::weakly_canonical(path, ec);
        std::string chain = path.filename().string();
        for (int f = p.file; f >= 0; f = files_[static_cast<std::size_t>(f)]->parent) {
            const SourceFile& a = *files_[static_cast<std::size_t>(f)];
            chain = a.absPath.filename().string() + " -> " + chain;
            if (!canonical.empty() && a.absPath == canonical)
                return invalid(from.name, uriPtr, "external tileset cycle: " + chain);
        }
        if (from.depth + 1 > options_.maxExternalDepth)
            return invalid(from.name, uriPtr, "external tilesets nested deeper than " + std::to_string(options_.maxExternalDepth));
        auto bytes = readFileBytes(path);
        if (!bytes) return makeError(bytes.error().code, from.name + ": " + uriPtr + ": external tileset: " + bytes.error().message);
        const std::string_view text(reinterpret_cast<const char*>(bytes->data()), bytes->size());
        auto f = addFile(text, path.string(), canonical, fs::path(relUri).parent_path(), p.file);
        if (!f) return f.error();
        stack_.push_back({&files_[static_cast<std::size_t>(*f)]->doc["root"], "/root", *f, static_cast<std::int32_t>(index),
                          p.depth + 1, refine, world});
        return {};
    }

    TilesetReadOptions options_;
    std::vector<std::unique_ptr<SourceFile>> files_;  // stable addresses: PendingTile points into docs
    std::vector<PendingTile> stack_;
    TileTree tree_;
};

} // namespace

Result<TileTree> parseTileset(std::string_view json, const std::string& name, const fs::path& baseDir,
                              const TilesetReadOptions& options) {
    TilesetReader reader(baseDir, options);
    std::error_code ec;
    return reader.run(json, name, fs::weakly_canonical(baseDir / fs::path(name).filename(), ec));
}

Result<TileTree> readTileset(const fs::path& tilesetJson, const TilesetReadOptions& options) {
    auto bytes = readFileBytes(tilesetJson);
    if (!bytes) return bytes.error();
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(tilesetJson, ec);
    TilesetReader reader(tilesetJson.parent_path(), options);
    return reader.run(std::string_view(reinterpret_cast<const char*>(bytes->data()), bytes->size()),
                      tilesetJson.string(), canonical);
}

} // namespace citylod
