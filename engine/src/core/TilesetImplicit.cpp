// Implicit tiling as the 3D Tiles 1.1 specification defines it ("Implicit Tiling": subdivision schemes,
// template URIs, the subtree file format and availability bitstreams indexed in Morton order, level by
// level), expanded eagerly into explicit tiles (see TilesetImplicit.h for that simplification).
#include "TilesetImplicit.h"

#include "citylod/core/FileIo.h"

#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace citylod::implicit_tiling {

namespace fs = std::filesystem;
using namespace tileset_json;

namespace {

// The implicitTiling object, checked.
struct Scheme {
    int dims = 2; // 2: QUADTREE, 3: OCTREE (bits per Morton digit)
    int subtreeLevels = 1;
    int availableLevels = 1;
    std::string subtreeTemplate;
};

bool hasScheme(const std::string& uri) {
    return uri.find("://") != std::string::npos || uri.rfind("data:", 0) == 0;
}

// (N^level - 1) / (N - 1) with N = 2^dims: the number of tiles above `level` in a subtree, i.e. the bit
// index of the level's first tile in tile and content availability.
std::uint64_t levelOffset(int level, int dims) {
    const std::uint64_t n = std::uint64_t(1) << dims;
    return ((std::uint64_t(1) << (dims * level)) - 1) / (n - 1);
}

// Only {level}, {x}, {y} and, for OCTREE, {z}; with `requireAll` each of them must appear (subtree
// files: otherwise two subtrees would share one file).
Result<void> checkTemplate(const std::string& uri, int dims, bool requireAll, const std::string& file,
                           const std::string& ptr) {
    static const char* const vars[4] = {"level", "x", "y", "z"};
    bool seen[4] = {};
    for (std::size_t i = uri.find('{'); i != std::string::npos; i = uri.find('{', i + 1)) {
        const std::size_t close = uri.find('}', i);
        if (close == std::string::npos) return invalid(file, ptr, "unclosed '{' in template \"" + uri + "\"");
        const std::string v = uri.substr(i + 1, close - i - 1);
        int k = -1;
        for (int j = 0; j < 2 + dims - 1; ++j)
            if (v == vars[j]) k = j;
        if (k < 0)
            return invalid(file, ptr,
                           "template variable {" + v + "} in \"" + uri +
                               "\" is not one of {level}, {x}, {y}" + (dims == 3 ? ", {z}" : ""));
        seen[k] = true;
    }
    if (requireAll)
        for (int j = 0; j < 2 + dims - 1; ++j)
            if (!seen[j]) return invalid(file, ptr, "template \"" + uri + "\" lacks {" + vars[j] + "}");
    return {};
}

std::string substitute(std::string t, int level, std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    const std::pair<const char*, std::string> vars[4] = {{"{level}", std::to_string(level)},
                                                         {"{x}", std::to_string(x)},
                                                         {"{y}", std::to_string(y)},
                                                         {"{z}", std::to_string(z)}};
    for (const auto& [key, value] : vars)
        for (std::size_t at = t.find(key); at != std::string::npos; at = t.find(key, at + value.size()))
            t.replace(at, std::strlen(key), value);
    return t;
}

Result<int> positiveInt(const Json& obj, const char* key, const std::string& file, const std::string& ptr) {
    auto it = obj.find(key);
    if (it == obj.end()) return invalid(file, ptr + "/" + key, "missing (required)");
    if (!it->is_number_integer())
        return invalid(file, ptr + "/" + key, std::string("expected an integer, found ") + typeName(*it));
    if (it->get<std::int64_t>() < 1) return invalid(file, ptr + "/" + key, "must be at least 1");
    if (it->get<std::int64_t>() > 1000)
        return unsupported(file, ptr + "/" + key, std::to_string(it->get<std::int64_t>()) + " levels");
    return int(it->get<std::int64_t>());
}

Result<Scheme> readScheme(const Json& t, const std::string& file, const std::string& ptr) {
    if (!t.is_object()) return invalid(file, ptr, std::string("expected an object, found ") + typeName(t));
    Scheme s;
    auto sub = t.find("subdivisionScheme");
    if (sub == t.end()) return invalid(file, ptr + "/subdivisionScheme", "missing (required)");
    if (!sub->is_string())
        return invalid(file, ptr + "/subdivisionScheme",
                       std::string("expected a string, found ") + typeName(*sub));
    if (*sub == "QUADTREE")
        s.dims = 2;
    else if (*sub == "OCTREE")
        s.dims = 3;
    else
        return invalid(file, ptr + "/subdivisionScheme",
                       "\"" + sub->get<std::string>() + "\" is not QUADTREE or OCTREE");
    auto levels = positiveInt(t, "subtreeLevels", file, ptr);
    if (!levels) return levels.error();
    s.subtreeLevels = *levels;
    auto available = positiveInt(t, "availableLevels", file, ptr);
    if (!available) return available.error();
    s.availableLevels = *available;
    // Tile coordinates are 32-bit and a subtree's child-subtree bits (N^subtreeLevels) must fit 64 bits.
    if (s.availableLevels > 32)
        return unsupported(file, ptr + "/availableLevels",
                           std::to_string(s.availableLevels) + " levels (citylod reads up to 32)");
    if (s.subtreeLevels * s.dims > 60)
        return unsupported(file, ptr + "/subtreeLevels",
                           std::to_string(s.subtreeLevels) + " levels per subtree is too many");
    auto subtrees = t.find("subtrees");
    if (subtrees == t.end()) return invalid(file, ptr + "/subtrees", "missing (required)");
    if (!subtrees->is_object())
        return invalid(file, ptr + "/subtrees",
                       std::string("expected an object, found ") + typeName(*subtrees));
    auto uri = subtrees->find("uri");
    if (uri == subtrees->end()) return invalid(file, ptr + "/subtrees/uri", "missing (required)");
    if (!uri->is_string())
        return invalid(file, ptr + "/subtrees/uri",
                       std::string("expected a string, found ") + typeName(*uri));
    s.subtreeTemplate = uri->get<std::string>();
    if (auto r = checkTemplate(s.subtreeTemplate, s.dims, true, file, ptr + "/subtrees/uri"); !r)
        return r.error();
    if (hasScheme(s.subtreeTemplate))
        return unsupported(file, ptr + "/subtrees/uri", "subtrees are not local files");
    return s;
}

// Availability of one kind in one subtree: a constant, or bit i of a bitstream (byte i / 8, bit i % 8,
// least significant first).
struct Availability {
    bool constant = false;
    std::span<const std::uint8_t> bits; // empty: constant
    bool get(std::uint64_t i) const {
        return bits.empty() ? constant : ((bits[std::size_t(i >> 3)] >> (i & 7)) & 1) != 0;
    }
};

struct Subtree {
    std::vector<std::unique_ptr<std::vector<std::uint8_t>>> owned; // the file and buffer files (stable)
    Availability tiles, content, children;
};

class SubtreeReader {
  public:
    SubtreeReader(const Scheme& s, fs::path path)
        : scheme_(s), path_(std::move(path)), name_(path_.string()) {}

    // Errors are the subtree file's (its name, a JSON pointer in it); a missing file is the caller's.
    Result<std::shared_ptr<const Subtree>> read(std::vector<std::uint8_t> bytes) {
        auto st = std::make_shared<Subtree>();
        st->owned.push_back(std::make_unique<std::vector<std::uint8_t>>(std::move(bytes)));
        const std::vector<std::uint8_t>& b = *st->owned[0];
        std::string_view json(reinterpret_cast<const char*>(b.data()), b.size());
        if (b.size() >= 4 && std::memcmp(b.data(), "subt", 4) == 0) {
            if (b.size() < 24)
                return invalid(name_, "",
                               "binary subtree header truncated (" + std::to_string(b.size()) +
                                   " bytes, need 24)");
            std::uint32_t version = 0;
            std::uint64_t jsonLength = 0, binaryLength = 0;
            std::memcpy(&version, b.data() + 4, 4);
            std::memcpy(&jsonLength, b.data() + 8, 8);
            std::memcpy(&binaryLength, b.data() + 16, 8);
            if (version != 1)
                return unsupported(name_, "", "subtree version " + std::to_string(version) + " (expected 1)");
            const std::uint64_t body = b.size() - 24;
            if (jsonLength > body || binaryLength > body - jsonLength)
                return invalid(name_, "",
                               "JSON (" + std::to_string(jsonLength) + ") and binary (" +
                                   std::to_string(binaryLength) + ") lengths exceed the file's " +
                                   std::to_string(body) + " bytes after the header");
            json = std::string_view(reinterpret_cast<const char*>(b.data() + 24), std::size_t(jsonLength));
            binary_ = std::span(b.data() + 24 + jsonLength, std::size_t(binaryLength));
        }
        doc_ = Json::parse(json.begin(), json.end(), nullptr, false);
        if (doc_.is_discarded()) return invalid(name_, "", "subtree JSON is not valid JSON");
        if (!doc_.is_object())
            return invalid(name_, "", std::string("expected a JSON object, found ") + typeName(doc_));
        if (auto r = readLayout(); !r) return r.error();

        const std::uint64_t tileBits = levelOffset(scheme_.subtreeLevels, scheme_.dims);
        const std::uint64_t childBits = std::uint64_t(1) << (scheme_.dims * scheme_.subtreeLevels);
        auto tiles = availability(member("tileAvailability"), "/tileAvailability", tileBits, *st);
        if (!tiles) return tiles.error();
        st->tiles = *tiles;
        auto children =
            availability(member("childSubtreeAvailability"), "/childSubtreeAvailability", childBits, *st);
        if (!children) return children.error();
        st->children = *children;
        // contentAvailability: an array, one per content (3D Tiles 1.1); an object in pre-1.1 drafts.
        if (auto c = doc_.find("contentAvailability"); c != doc_.end()) {
            if (c->is_array()) {
                if (c->empty())
                    return invalid(name_, "/contentAvailability",
                                   "empty array (omit it when tiles have no content)");
                if (c->size() > 1)
                    return unsupported(name_, "/contentAvailability", "more than one content per tile");
                auto content = availability(&c->front(), "/contentAvailability/0", tileBits, *st);
                if (!content) return content.error();
                st->content = *content;
            } else {
                auto content = availability(&*c, "/contentAvailability", tileBits, *st);
                if (!content) return content.error();
                st->content = *content;
            }
        }
        return std::shared_ptr<const Subtree>(std::move(st));
    }

  private:
    const Json* member(const char* key) const {
        auto it = doc_.find(key);
        return it == doc_.end() ? nullptr : &*it;
    }

    struct BufferInfo {
        std::uint64_t byteLength = 0;
        std::optional<std::string> uri;
        std::span<const std::uint8_t> data; // set once loaded
        bool loaded = false;
    };
    struct ViewInfo {
        std::size_t buffer = 0;
        std::uint64_t byteOffset = 0, byteLength = 0;
    };

    Result<std::uint64_t> count(const Json& obj, const char* key, const std::string& ptr, bool required) {
        auto it = obj.find(key);
        if (it == obj.end()) {
            if (required) return invalid(name_, ptr + "/" + key, "missing (required)");
            return std::uint64_t(0);
        }
        if (!it->is_number_unsigned())
            return invalid(name_, ptr + "/" + key, "expected a non-negative integer");
        return it->get<std::uint64_t>();
    }

    Result<void> readLayout() {
        if (auto it = doc_.find("buffers"); it != doc_.end()) {
            if (!it->is_array())
                return invalid(name_, "/buffers", std::string("expected an array, found ") + typeName(*it));
            for (std::size_t i = 0; i < it->size(); ++i) {
                const Json& buf = (*it)[i];
                const std::string ptr = "/buffers/" + std::to_string(i);
                if (!buf.is_object())
                    return invalid(name_, ptr, std::string("expected an object, found ") + typeName(buf));
                BufferInfo info;
                auto length = count(buf, "byteLength", ptr, true);
                if (!length) return length.error();
                info.byteLength = *length;
                if (auto u = buf.find("uri"); u != buf.end()) {
                    if (!u->is_string())
                        return invalid(name_, ptr + "/uri",
                                       std::string("expected a string, found ") + typeName(*u));
                    info.uri = u->get<std::string>();
                }
                buffers_.push_back(std::move(info));
            }
        }
        if (auto it = doc_.find("bufferViews"); it != doc_.end()) {
            if (!it->is_array())
                return invalid(name_, "/bufferViews",
                               std::string("expected an array, found ") + typeName(*it));
            for (std::size_t i = 0; i < it->size(); ++i) {
                const Json& v = (*it)[i];
                const std::string ptr = "/bufferViews/" + std::to_string(i);
                if (!v.is_object())
                    return invalid(name_, ptr, std::string("expected an object, found ") + typeName(v));
                auto buffer = count(v, "buffer", ptr, true);
                if (!buffer) return buffer.error();
                if (*buffer >= buffers_.size())
                    return invalid(name_, ptr + "/buffer",
                                   "buffer " + std::to_string(*buffer) + " does not exist (" +
                                       std::to_string(buffers_.size()) + " buffers)");
                auto offset = count(v, "byteOffset", ptr, false);
                if (!offset) return offset.error();
                auto length = count(v, "byteLength", ptr, true);
                if (!length) return length.error();
                const std::uint64_t bufferLength = buffers_[std::size_t(*buffer)].byteLength;
                if (*offset > bufferLength || *length > bufferLength - *offset)
                    return invalid(name_, ptr,
                                   "byteOffset + byteLength (" + std::to_string(*offset) + " + " +
                                       std::to_string(*length) + ") exceed buffer " +
                                       std::to_string(*buffer) + "'s byteLength " +
                                       std::to_string(bufferLength));
                views_.push_back({std::size_t(*buffer), *offset, *length});
            }
        }
        return {};
    }

    // The bytes of buffer i: the binary chunk (no uri) or a file beside the subtree, read on first use.
    Result<std::span<const std::uint8_t>> bufferData(std::size_t i, Subtree& st) {
        BufferInfo& b = buffers_[i];
        if (b.loaded) return b.data;
        const std::string ptr = "/buffers/" + std::to_string(i);
        if (!b.uri) {
            if (b.byteLength > binary_.size())
                return invalid(name_, ptr + "/byteLength",
                               std::to_string(b.byteLength) + " exceeds the binary chunk (" +
                                   std::to_string(binary_.size()) + " bytes)");
            b.data = binary_.first(std::size_t(b.byteLength));
        } else {
            if (hasScheme(*b.uri))
                return unsupported(name_, ptr + "/uri", "buffer " + *b.uri + " is not a local file");
            const fs::path file = path_.parent_path() / *b.uri;
            auto bytes = readFileBytes(file);
            if (!bytes)
                return makeError(bytes.error().code, name_ + ": " + ptr + "/uri: " + bytes.error().message);
            if (bytes->size() < b.byteLength)
                return invalid(name_, ptr + "/byteLength",
                               file.string() + " has " + std::to_string(bytes->size()) +
                                   " bytes, byteLength is " + std::to_string(b.byteLength));
            st.owned.push_back(std::make_unique<std::vector<std::uint8_t>>(std::move(*bytes)));
            b.data = std::span<const std::uint8_t>(*st.owned.back()).first(std::size_t(b.byteLength));
        }
        b.loaded = true;
        return b.data;
    }

    // `found`: the availability object, null when absent.
    Result<Availability> availability(const Json* found, const std::string& ptr, std::uint64_t bits,
                                      Subtree& st) {
        if (!found) return invalid(name_, ptr, "missing (required)");
        const Json& a = *found;
        if (!a.is_object())
            return invalid(name_, ptr, std::string("expected an object, found ") + typeName(a));
        const auto constant = a.find("constant");
        const auto bitstream = a.find("bitstream");
        if ((constant == a.end()) == (bitstream == a.end()))
            return invalid(name_, ptr, "needs exactly one of \"constant\" and \"bitstream\"");
        Availability out;
        if (constant != a.end()) {
            if (!constant->is_number_integer() ||
                (constant->get<std::int64_t>() != 0 && constant->get<std::int64_t>() != 1))
                return invalid(name_, ptr + "/constant", "expected 0 or 1");
            out.constant = constant->get<std::int64_t>() == 1;
            return out;
        }
        if (!bitstream->is_number_unsigned())
            return invalid(name_, ptr + "/bitstream", "expected a bufferView index");
        const std::uint64_t v = bitstream->get<std::uint64_t>();
        if (v >= views_.size())
            return invalid(name_, ptr + "/bitstream",
                           "bufferView " + std::to_string(v) + " does not exist (" +
                               std::to_string(views_.size()) + " bufferViews)");
        const ViewInfo& view = views_[std::size_t(v)];
        const std::uint64_t needed = (bits + 7) / 8;
        if (view.byteLength < needed)
            return invalid(name_, ptr + "/bitstream",
                           "bufferView " + std::to_string(v) + " has " + std::to_string(view.byteLength) +
                               " bytes, " + std::to_string(bits) + " availability bits need " +
                               std::to_string(needed));
        auto data = bufferData(view.buffer, st);
        if (!data) return data.error();
        out.bits = data->subspan(std::size_t(view.byteOffset), std::size_t(needed));
        return out;
    }

    const Scheme& scheme_;
    fs::path path_;
    std::string name_;
    Json doc_;
    std::span<const std::uint8_t> binary_;
    std::vector<BufferInfo> buffers_;
    std::vector<ViewInfo> views_;
};

// The root volume's part for tile (level, x, y, z): boxes split along their half axes (the third only for
// OCTREE), regions in longitude, latitude (and height for OCTREE), in equal parts.
BoundingVolume subdivide(const BoundingVolume& v, int level, std::uint32_t x, std::uint32_t y,
                         std::uint32_t z, int dims) {
    const double n = std::ldexp(1.0, level);
    BoundingVolume out = v;
    if (v.kind == BoundingVolumeKind::Box) {
        const glm::dmat3& h = v.box.halfAxes;
        const double u = (2.0 * x + 1.0) / n - 1.0, w = (2.0 * y + 1.0) / n - 1.0,
                     t = dims == 3 ? (2.0 * z + 1.0) / n - 1.0 : 0.0;
        out.box.center = v.box.center + u * h[0] + w * h[1] + t * h[2];
        out.box.halfAxes = glm::dmat3(h[0] / n, h[1] / n, dims == 3 ? h[2] / n : h[2]);
    } else {
        const GeoRegion& r = v.region;
        const auto part = [n](double lo, double hi, std::uint32_t i, double& a, double& b) {
            a = lo + (hi - lo) * double(i) / n;
            b = lo + (hi - lo) * double(i + 1) / n;
        };
        part(r.west, r.east, x, out.region.west, out.region.east);
        part(r.south, r.north, y, out.region.south, out.region.north);
        if (dims == 3)
            part(r.minimumHeight, r.maximumHeight, z, out.region.minimumHeight, out.region.maximumHeight);
    }
    return out;
}

// A tile waiting to become a node: its subtree (null: the root of a child subtree not read yet), its
// place in the subtree (level, Morton index) and in the whole tree.
struct Pending {
    std::shared_ptr<const Subtree> subtree;
    int localLevel = 0;
    std::uint64_t morton = 0;
    int level = 0;
    std::uint32_t x = 0, y = 0, z = 0;
    std::uint32_t parent = 0;
};

} // namespace

Result<void> expand(const ImplicitRoot& root, TileTree& tree, const TilesetReadOptions& options) {
    const std::string tilingPtr = root.pointer + "/implicitTiling";
    auto scheme = readScheme(*root.tiling, root.file, tilingPtr);
    if (!scheme) return scheme.error();
    const Scheme& s = *scheme;
    if (!root.contentTemplate.empty())
        if (auto r = checkTemplate(root.contentTemplate, s.dims, false, root.file, root.contentPointer); !r)
            return r.error();
    const TileNode rootNode = tree.nodes[root.node]; // a copy: the vector grows below
    if (rootNode.boundingVolume.kind == BoundingVolumeKind::S2)
        return unsupported(root.file, root.pointer + "/boundingVolume",
                           "implicit tiling with an S2 volume is not supported");
    if (rootNode.boundingVolume.kind == BoundingVolumeKind::Sphere)
        return invalid(root.file, root.pointer + "/boundingVolume",
                       "implicit tiling needs a box, region or S2 volume, not a sphere");

    const auto contentUri = [&](int level, std::uint32_t x, std::uint32_t y, std::uint32_t z) {
        const std::string uri = substitute(root.contentTemplate, level, x, y, z);
        return hasScheme(uri) ? uri : (root.relDir / uri).lexically_normal().generic_string();
    };
    const auto readAt = [&](int level, std::uint32_t x, std::uint32_t y,
                            std::uint32_t z) -> Result<std::shared_ptr<const Subtree>> {
        const fs::path path = tree.baseDir / root.relDir / substitute(s.subtreeTemplate, level, x, y, z);
        auto bytes = readFileBytes(path);
        if (!bytes)
            return makeError(bytes.error().code,
                             root.file + ": " + tilingPtr + "/subtrees/uri: subtree of tile (level " +
                                 std::to_string(level) + ", " + std::to_string(x) + ", " + std::to_string(y) +
                                 (s.dims == 3 ? ", " + std::to_string(z) : std::string()) +
                                 "): " + bytes.error().message);
        return SubtreeReader(s, path).read(std::move(*bytes));
    };

    auto top = readAt(0, 0, 0, 0);
    if (!top) return top.error();
    if (!(*top)->tiles.get(0)) return {}; // nothing available: the root stays a tile without content
    if (!root.contentTemplate.empty() && (*top)->content.get(0))
        tree.nodes[root.node].contentUri = contentUri(0, 0, 0, 0);

    std::vector<Pending> stack;
    // Available children of `p` (now node `index`), pushed in reverse so they are indexed in Morton order.
    const auto pushChildren = [&](const Pending& p, std::uint32_t index) {
        if (p.level + 1 >= s.availableLevels) return;
        for (int c = (1 << s.dims) - 1; c >= 0; --c) {
            Pending child;
            child.level = p.level + 1;
            child.x = (p.x << 1) | std::uint32_t(c & 1);
            child.y = (p.y << 1) | std::uint32_t((c >> 1) & 1);
            child.z = (p.z << 1) | std::uint32_t((c >> 2) & 1);
            child.parent = index;
            const std::uint64_t morton = (p.morton << s.dims) | std::uint64_t(c);
            if (p.localLevel + 1 < s.subtreeLevels) {
                if (!p.subtree->tiles.get(levelOffset(p.localLevel + 1, s.dims) + morton)) continue;
                child.subtree = p.subtree;
                child.localLevel = p.localLevel + 1;
                child.morton = morton;
            } else if (!p.subtree->children.get(morton)) {
                continue; // the child subtree (rooted at this child) is not available
            }
            stack.push_back(std::move(child));
        }
    };
    pushChildren(Pending{*top, 0, 0, 0, 0, 0, 0, root.node}, root.node);
    while (!stack.empty()) {
        Pending p = std::move(stack.back());
        stack.pop_back();
        if (!p.subtree) { // the root of a child subtree
            auto st = readAt(p.level, p.x, p.y, p.z);
            if (!st) return st.error();
            if (!(*st)->tiles.get(0)) continue;
            p.subtree = *st;
        }
        if (tree.nodes.size() >= options.maxNodes)
            return invalid(root.file, tilingPtr,
                           "more than " + std::to_string(options.maxNodes) +
                               " tiles (implicit tiles are read eagerly)");
        if (root.depth + p.level >= options.maxTileDepth)
            return invalid(root.file, tilingPtr,
                           "tiles nested deeper than " + std::to_string(options.maxTileDepth) + " levels");
        TileNode node;
        node.parent = std::int32_t(p.parent);
        node.boundingVolume = subdivide(rootNode.boundingVolume, p.level, p.x, p.y, p.z, s.dims);
        node.geometricError = rootNode.geometricError / std::ldexp(1.0, p.level);
        node.refine = rootNode.refine;
        node.worldTransform = rootNode.worldTransform; // implicit tiles share the root's frame
        if (!root.contentTemplate.empty() &&
            p.subtree->content.get(levelOffset(p.localLevel, s.dims) + p.morton))
            node.contentUri = contentUri(p.level, p.x, p.y, p.z);
        const auto index = std::uint32_t(tree.nodes.size());
        tree.nodes.push_back(std::move(node));
        tree.nodes[p.parent].children.push_back(index);
        pushChildren(p, index);
    }
    return {};
}

} // namespace citylod::implicit_tiling
