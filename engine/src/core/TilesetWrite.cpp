// writeTileset / tilesetToJson: a TileTree as one 3D Tiles 1.1 tileset.json (asset 1.1).
#include "citylod/core/Tileset.h"

#include "TilesetJson.h"
#include "citylod/core/FileIo.h"

#include <cmath>

namespace citylod {

using namespace tileset_json;

namespace {

constexpr int kMaxWriteDepth = 512;  // same bound the reader applies by default

Error bad(std::uint32_t node, const std::string& reason) {
    return makeError(ErrorCode::InvalidInput, "tile tree: node " + std::to_string(node) + ": " + reason);
}

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

Json numbers(std::initializer_list<double> values) {
    Json a = Json::array();
    for (double v : values) a.push_back(v);
    return a;
}

Result<Json> volumeJson(const BoundingVolume& bv, std::uint32_t node) {
    Json out = Json::object();
    switch (bv.kind) {
    case BoundingVolumeKind::Box: {
        const auto& c = bv.box.center;
        const auto& h = bv.box.halfAxes;
        if (!finite(c) || !finite(h[0]) || !finite(h[1]) || !finite(h[2])) return bad(node, "box is not finite");
        out["box"] = numbers({c.x, c.y, c.z, h[0].x, h[0].y, h[0].z, h[1].x, h[1].y, h[1].z, h[2].x, h[2].y, h[2].z});
        break;
    }
    case BoundingVolumeKind::Sphere:
        if (!finite(bv.sphere.center) || !std::isfinite(bv.sphere.radius) || bv.sphere.radius < 0.0)
            return bad(node, "sphere is not finite or has a negative radius");
        out["sphere"] = numbers({bv.sphere.center.x, bv.sphere.center.y, bv.sphere.center.z, bv.sphere.radius});
        break;
    case BoundingVolumeKind::Region: {
        const GeoRegion& g = bv.region;
        for (double v : {g.west, g.south, g.east, g.north, g.minimumHeight, g.maximumHeight})
            if (!std::isfinite(v)) return bad(node, "region is not finite");
        out["region"] = numbers({g.west, g.south, g.east, g.north, g.minimumHeight, g.maximumHeight});
        break;
    }
    case BoundingVolumeKind::S2:
        if (!std::isfinite(bv.s2.minimumHeight) || !std::isfinite(bv.s2.maximumHeight)) return bad(node, "S2 heights are not finite");
        out["extensions"]["3DTILES_bounding_volume_S2"] = Json{{"token", s2TokenFromCell(bv.s2.cellId)},
                                                             {"minimumHeight", bv.s2.minimumHeight},
                                                             {"maximumHeight", bv.s2.maximumHeight}};
        break;
    }
    return out;
}

class Writer {
public:
    explicit Writer(const TileTree& tree) : tree_(tree) {}

    Result<Json> tile(std::uint32_t index, int depth) {
        if (depth > kMaxWriteDepth) return bad(index, "tree deeper than " + std::to_string(kMaxWriteDepth) + " levels");
        if (index >= tree_.nodes.size()) return bad(index, "index out of range");
        if (++visited_ > tree_.nodes.size()) return bad(index, "the tree has a cycle or a node with two parents");
        const TileNode& n = tree_.nodes[index];
        Json t = Json::object();
        auto bv = volumeJson(n.boundingVolume, index);
        if (!bv) return bv.error();
        t["boundingVolume"] = std::move(*bv);
        if (!std::isfinite(n.geometricError) || n.geometricError < 0.0) return bad(index, "geometricError is negative or not finite");
        t["geometricError"] = n.geometricError;
        t["refine"] = n.refine == Refine::Add ? "ADD" : "REPLACE";
        if (n.transform != glm::dmat4(1.0)) {
            Json m = Json::array();
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) {
                    if (!std::isfinite(n.transform[c][r])) return bad(index, "transform is not finite");
                    m.push_back(n.transform[c][r]);
                }
            t["transform"] = std::move(m);
        }
        if (!n.contentUri.empty()) t["content"] = Json{{"uri", n.contentUri}};
        if (n.citylod) {
            const CitylodExtras& x = *n.citylod;
            if (!finite(x.sphere.center) || !std::isfinite(x.sphere.radius) || x.sphere.radius < 0.0)
                return bad(index, "citylod sphere is not finite or has a negative radius");
            t["extras"]["citylod"] = Json{{"level", x.level},
                                          {"operator", x.op},
                                          {"sphere", numbers({x.sphere.center.x, x.sphere.center.y, x.sphere.center.z, x.sphere.radius})},
                                          {"buildingIds", x.buildingIds},
                                          {"triangleCount", x.triangleCount}};
        }
        if (!n.children.empty()) {
            Json children = Json::array();
            for (std::uint32_t c : n.children) {
                if (c >= tree_.nodes.size()) return bad(index, "child index " + std::to_string(c) + " out of range");
                if (tree_.nodes[c].parent != static_cast<std::int32_t>(index))
                    return bad(c, "parent index does not match the node listing it as a child");
                auto child = tile(c, depth + 1);
                if (!child) return child.error();
                children.push_back(std::move(*child));
            }
            t["children"] = std::move(children);
        }
        return t;
    }

private:
    const TileTree& tree_;
    std::size_t visited_ = 0;
};

} // namespace

Result<std::string> tilesetToJson(const TileTree& tree) {
    if (tree.nodes.empty()) return makeError(ErrorCode::InvalidInput, "tile tree: no nodes");
    if (!std::isfinite(tree.geometricError) || tree.geometricError < 0.0)
        return makeError(ErrorCode::InvalidInput, "tile tree: geometricError is negative or not finite");
    Writer writer(tree);
    auto root = writer.tile(tree.root, 0);
    if (!root) return root.error();
    Json doc = Json::object();
    doc["asset"] = Json{{"version", "1.1"}, {"generator", "citylod"}};
    std::vector<std::string> required;
    for (const std::string& e : tree.extensionsRequired)
        if (e != "3DTILES_content_gltf" && e != "3DTILES_bounding_volume_S2") required.push_back(e);  // gltf: core in 1.1
    for (const TileNode& n : tree.nodes)
        if (n.boundingVolume.kind == BoundingVolumeKind::S2) {
            required.push_back("3DTILES_bounding_volume_S2");
            break;
        }
    if (!required.empty()) {
        doc["extensionsUsed"] = required;
        doc["extensionsRequired"] = required;
    }
    doc["geometricError"] = tree.geometricError;
    doc["root"] = std::move(*root);
    return doc.dump(1, '\t');
}

Result<void> writeTileset(const TileTree& tree, const std::filesystem::path& tilesetJson) {
    auto text = tilesetToJson(tree);
    if (!text) return makeError(text.error().code, tilesetJson.string() + ": " + text.error().message);
    return writeFileAtomic(tilesetJson, std::string_view(*text));
}

} // namespace citylod
