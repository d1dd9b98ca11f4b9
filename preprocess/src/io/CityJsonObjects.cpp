// CityObjects -> Buildings: the children/parents hierarchy (parts merged under their root building),
// LoD choice per building, attributes, volumes; non-building objects validated and counted. Buildings
// are parsed and triangulated in parallel (TBB); results are merged in document order, so the output
// and the first error reported do not depend on scheduling.
#include "io/CityJsonDetail.h"

#include "citylod/preprocess/Triangulate.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <set>
#include <unordered_map>

namespace citylod::cityjson {

bool isBuildingFamily(std::string_view type) {
    return type == "Building" || type == "BuildingPart" || type == "BuildingInstallation" ||
           type == "BuildingStorey" || type == "BuildingRoom" || type == "BuildingUnit" ||
           type == "BuildingConstructiveElement" || type == "BuildingFurniture";
}

bool lodLess(const std::string& a, const std::string& b) {
    double x = 0.0, y = 0.0;
    const auto ra = std::from_chars(a.data(), a.data() + a.size(), x);
    const auto rb = std::from_chars(b.data(), b.data() + b.size(), y);
    const bool na = ra.ec == std::errc() && ra.ptr == a.data() + a.size();
    const bool nb = rb.ec == std::errc() && rb.ptr == b.data() + b.size();
    if (na != nb) return nb;  // non-numeric first
    if (na && x != y) return x < y;
    return a < b;
}

namespace {

struct ObjectInfo {
    std::string_view id;
    std::string_view type;
    element body;
    std::vector<std::uint32_t> children;  // union of "children" and objects naming this one in "parents"
    bool hasFamilyParent = false;
    bool invalid = false;                 // skipped (skipInvalid) because its own members are malformed
};

VolumeKind volumeKind(std::string_view type) {
    if (type == "BuildingPart") return VolumeKind::BuildingPart;
    if (type == "BuildingStorey") return VolumeKind::Storey;
    if (type == "BuildingRoom") return VolumeKind::Room;
    if (type == "BuildingConstructiveElement") return VolumeKind::Wall;
    if (type == "BuildingInstallation" || type == "BuildingFurniture") return VolumeKind::Installation;
    return VolumeKind::Other;
}

SemanticClass volumeSemantic(VolumeKind kind) {
    if (kind == VolumeKind::Room) return SemanticClass::Room;
    if (kind == VolumeKind::Installation) return SemanticClass::Installation;
    return SemanticClass::Other;
}

std::string attributeText(const element& value) {
    std::string_view s;
    if (value.get_string().get(s) == simdjson::SUCCESS) return std::string(s);
    std::int64_t i = 0;
    if (value.get_int64().get(i) == simdjson::SUCCESS) return std::to_string(i);
    double d = 0.0;
    if (value.is_double() && value.get_double().get(d) == simdjson::SUCCESS) {
        char buf[32];
        auto r = std::to_chars(buf, buf + sizeof buf, d);
        return std::string(buf, r.ptr);
    }
    return simdjson::minify(value);  // bools, null, nested objects and arrays as JSON
}

struct Member {
    std::uint32_t object;
    int volume;  // index into Building::volumes, -1 for the root
};

struct BuildingResult {
    std::optional<Building> building;
    std::optional<Error> error;
    std::vector<std::string> warnings;
    bool lodFallback = false;
};

Result<void> parseObjectGeometry(const ObjectInfo& info, const DocumentContext& ctx,
                                 std::vector<ParsedGeometry>& out) {
    element list;
    if (info.body["geometry"].get(list) != simdjson::SUCCESS || list.is_null()) return {};
    JsonPath path;
    path.push(std::string_view("CityObjects"));
    path.push(info.id);
    path.push(std::string_view("geometry"));
    array geometries;
    if (list.get_array().get(geometries) != simdjson::SUCCESS) return invalidAt(ctx.file, path, "is not an array");
    std::size_t g = 0;
    for (element geometry : geometries) {
        PathScope scope(path, g++);
        ParsedGeometry parsed;
        auto done = parseGeometry(geometry, ctx, path, parsed);
        if (!done) return done.error();
        out.push_back(std::move(parsed));
    }
    return {};
}

BuildingResult buildBuilding(const std::vector<ObjectInfo>& objects, const std::vector<Member>& members,
                             const DocumentContext& ctx, const ReadOptions& options) {
    BuildingResult result;
    const ObjectInfo& root = objects[members[0].object];
    Building b;
    b.id = std::string(root.id);
    b.type = std::string(root.type);
    std::vector<std::vector<ParsedGeometry>> geometry(members.size());
    std::set<std::string, decltype(&lodLess)> lods(&lodLess);
    for (std::size_t m = 0; m < members.size(); ++m) {
        const ObjectInfo& info = objects[members[m].object];
        auto done = parseObjectGeometry(info, ctx, geometry[m]);
        if (!done) {
            result.error = done.error();
            return result;
        }
        for (const auto& g : geometry[m])
            if (!g.surfaces.empty()) lods.insert(g.lod);
        if (m > 0) {
            b.partIds.emplace_back(info.id);
            const VolumeKind kind = volumeKind(info.type);
            const int parentVolume = members[m].volume;  // parent's volume, set by the caller
            b.volumes.push_back(Volume{std::string(info.id), kind, volumeSemantic(kind), parentVolume});
        }
    }
    b.lodsAvailable.assign(lods.begin(), lods.end());
    if (!lods.empty()) {
        if (options.lod == "lowest") {
            b.lod = *lods.begin();
        } else if (options.lod == "highest" || options.lod.empty()) {
            b.lod = *lods.rbegin();
        } else if (lods.count(options.lod)) {
            b.lod = options.lod;
        } else {
            b.lod = *lods.rbegin();
            result.lodFallback = true;
        }
    }
    for (std::size_t m = 0; m < members.size(); ++m) {
        const int volume = m == 0 ? -1 : int(m) - 1;
        const SemanticClass fallback = m == 0 ? SemanticClass::Other : b.volumes[std::size_t(volume)].semantic;
        for (auto& g : geometry[m]) {
            if (g.lod != b.lod) continue;
            for (auto& w : g.warnings) result.warnings.push_back(std::move(w));
            for (auto& s : g.surfaces) {
                s.volume = volume;
                if (s.semantic == SemanticClass::Other) s.semantic = fallback;
                b.surfaces.push_back(std::move(s));
            }
        }
    }
    object attributes;
    if (root.body["attributes"].get_object().get(attributes) == simdjson::SUCCESS) {
        for (auto [key, value] : attributes) b.attributes.emplace(std::string(key), attributeText(value));
        double h = 0.0;
        if (attributes["measuredHeight"].get_double().get(h) == simdjson::SUCCESS && std::isfinite(h))
            b.sourceHeight = h;
    }
    if (options.triangulate) {
        std::vector<Surface> kept;
        kept.reserve(b.surfaces.size());
        for (std::size_t s = 0; s < b.surfaces.size(); ++s) {
            auto done = triangulateSurface(b.surfaces[s]);
            if (done)
                kept.push_back(std::move(b.surfaces[s]));
            else
                result.warnings.push_back(ctx.file + ": building " + b.id + " surface " + std::to_string(s) + ": " +
                                          done.error().message + "; surface dropped");
        }
        b.surfaces = std::move(kept);
    }
    result.building = std::move(b);
    return result;
}

} // namespace

namespace {
bool isTransportation(std::string_view type) {
    return type == "Road" || type == "Railway" || type == "TransportSquare" || type == "Waterway";
}

// The outlines of a transportation object's surfaces at its highest LoD, as closed ground polylines.
void addRoadOutlines(const std::vector<ParsedGeometry>& geometry, std::string_view type, CityModel& model) {
    const ParsedGeometry* best = nullptr;
    for (const auto& g : geometry)
        if (!g.surfaces.empty() && (!best || lodLess(best->lod, g.lod))) best = &g;
    if (!best) return;
    for (const Surface& s : best->surfaces) {
        if (s.rings.empty() || s.rings[0].size() < 3) continue;
        Road r;
        for (const auto& p : s.rings[0]) r.points.emplace_back(p.x, p.y);
        r.points.push_back(r.points.front());
        r.highway = "cityjson:" + std::string(type);
        r.roadClass = RoadClass::Other;
        r.hierarchy = 3;
        r.width = 0.0;
        model.roads.push_back(std::move(r));
    }
}
} // namespace

Result<void> assembleCityObjects(const object& cityObjects, const DocumentContext& ctx, const ReadOptions& options,
                                 CityModel& model, std::vector<Building>& buildings, AssemblyStats& stats) {
    std::vector<ObjectInfo> objects;
    std::unordered_map<std::string_view, std::uint32_t> byId;
    objects.reserve(cityObjects.size());
    JsonPath path;
    path.push(std::string_view("CityObjects"));
    auto reject = [&](const Error& e) -> Result<void> {
        if (!options.skipInvalid) return e;
        model.warnings.push_back(e.message + " (object skipped)");
        return {};
    };
    for (auto [id, body] : cityObjects) {
        PathScope scope(path, id);
        ObjectInfo info{id, {}, body, {}, false, false};
        if (body.type() != simdjson::dom::element_type::OBJECT || body["type"].get_string().get(info.type)) {
            auto r = reject(invalidAt(ctx.file, path, "city object has no \"type\" string"));
            if (!r) return r;
            info.invalid = true;
        }
        if (byId.count(id)) {
            auto r = reject(invalidAt(ctx.file, path, "duplicate city object id"));
            if (!r) return r;
            continue;
        }
        byId.emplace(id, std::uint32_t(objects.size()));
        objects.push_back(info);
    }
    // Hierarchy links; both directions are honoured, unknown ids are an error.
    for (std::uint32_t i = 0; i < objects.size(); ++i) {
        if (objects[i].invalid) continue;
        for (const char* member : {"children", "parents"}) {
            element list;
            if (objects[i].body[member].get(list) != simdjson::SUCCESS || list.is_null()) continue;
            PathScope scope(path, objects[i].id);
            PathScope inner(path, std::string_view(member));
            array a;
            if (list.get_array().get(a) != simdjson::SUCCESS) {
                auto r = reject(invalidAt(ctx.file, path, "is not an array of ids"));
                if (!r) return r;
                objects[i].invalid = true;
                continue;
            }
            std::size_t k = 0;
            for (element e : a) {
                PathScope at(path, k++);
                std::string_view other;
                auto it = e.get_string().get(other) == simdjson::SUCCESS ? byId.find(other) : byId.end();
                if (it == byId.end()) {
                    auto r = reject(invalidAt(ctx.file, path, "does not name a city object in this file"));
                    if (!r) return r;
                    continue;
                }
                const std::uint32_t parent = member[0] == 'c' ? i : it->second;
                const std::uint32_t child = member[0] == 'c' ? it->second : i;
                if (parent == child) continue;
                auto& list2 = objects[parent].children;
                if (std::find(list2.begin(), list2.end(), child) == list2.end()) list2.push_back(child);
                if (isBuildingFamily(objects[parent].type)) objects[child].hasFamilyParent = true;
            }
        }
    }
    // Buildings: family roots and their family descendants (breadth first, each object once).
    std::vector<std::vector<Member>> trees;
    std::vector<char> assigned(objects.size(), 0);
    for (std::uint32_t i = 0; i < objects.size(); ++i) {
        const ObjectInfo& o = objects[i];
        if (o.invalid || !isBuildingFamily(o.type) || o.hasFamilyParent) continue;
        std::vector<Member> members{{i, -1}};
        assigned[i] = 1;
        for (std::size_t m = 0; m < members.size(); ++m) {
            for (std::uint32_t c : objects[members[m].object].children) {
                if (assigned[c] || objects[c].invalid || !isBuildingFamily(objects[c].type)) continue;
                assigned[c] = 1;
                // Member m owns volume m - 1 (the root owns none).
                members.push_back({c, m == 0 ? -1 : int(m) - 1});
            }
        }
        trees.push_back(std::move(members));
    }
    std::vector<std::uint32_t> others;
    for (std::uint32_t i = 0; i < objects.size(); ++i) {
        if (objects[i].invalid || assigned[i]) continue;
        if (isBuildingFamily(objects[i].type)) {
            // Only reachable through a cycle of parents.
            PathScope scope(path, objects[i].id);
            auto r = reject(invalidAt(ctx.file, path, "building part whose parents form a cycle"));
            if (!r) return r;
            continue;
        }
        others.push_back(i);
    }

    std::vector<BuildingResult> results(trees.size());
    std::vector<std::optional<Error>> otherErrors(others.size());
    std::vector<std::vector<ParsedGeometry>> otherGeometry(others.size());
    tbb::parallel_for(std::size_t(0), trees.size() + others.size(), [&](std::size_t k) {
        if (k < trees.size()) {
            results[k] = buildBuilding(objects, trees[k], ctx, options);
            return;
        }
        // Non-building objects: geometry validated, then dropped (transportation kept as roads below).
        auto done = parseObjectGeometry(objects[others[k - trees.size()]], ctx, otherGeometry[k - trees.size()]);
        if (!done) otherErrors[k - trees.size()] = done.error();
    });
    for (auto& r : results) {
        if (r.error) {
            auto rj = reject(*r.error);
            if (!rj) return rj;
            continue;
        }
        for (auto& w : r.warnings) model.warnings.push_back(std::move(w));
        if (r.lodFallback) ++stats.lodFallbacks;
        buildings.push_back(std::move(*r.building));
    }
    for (std::size_t k = 0; k < others.size(); ++k) {
        if (otherErrors[k]) {
            auto rj = reject(*otherErrors[k]);
            if (!rj) return rj;
            continue;
        }
        const std::string_view type = objects[others[k]].type;
        ++model.skippedObjects[std::string(type)];
        if (options.transportationAsRoads && isTransportation(type)) addRoadOutlines(otherGeometry[k], type, model);
    }
    return {};
}

} // namespace citylod::cityjson
