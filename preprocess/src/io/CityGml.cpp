// CityGML 2.0 / 1.0 buildings: features, boundary surfaces, openings, rooms, geometry with xlinks, LoD
// choice. Appearances are in CityGmlAppearance.cpp.
#include "citylod/preprocess/FormatReaders.h"

#include "citylod/preprocess/Triangulate.h"
#include "io/CityGmlInternal.h"
#include "io/Projection.h"
#include "io/RoadsCommon.h"

#include <algorithm>
#include <set>

namespace citylod {
namespace {

using namespace io::gml;

constexpr int kMaxDepth = 256;  // XML nesting / xlink chain depth we follow before calling the input hostile

// One polygon reached while walking a building, before the LoD is chosen.
struct PolygonUse {
    int lod = 0;
    SemanticClass semantic = SemanticClass::Other;
    int volume = -1;
    pugi::xml_node polygon;
    bool reversed = false;
    int material = -1;
};

// A boundary-surface class beats a room's generic class, which beats no class at all.
int specificity(SemanticClass c) {
    if (c == SemanticClass::Other) return 0;
    if (c == SemanticClass::Room || c == SemanticClass::Installation) return 1;
    return 2;
}

std::vector<pugi::xml_node> elementChildren(const pugi::xml_node& node) {
    std::vector<pugi::xml_node> out;
    for (const pugi::xml_node c : node.children())
        if (c.type() == pugi::node_element) out.push_back(c);
    return out;
}

class BuildingWalker {
public:
    BuildingWalker(const Document& doc, const AppearanceIndex& appearance, Building& building)
        : doc_(doc), appearance_(appearance), building_(building) {}

    std::vector<PolygonUse> uses;

    // Walks the children of a feature (Building, BuildingPart, a boundary surface, an opening, a Room...).
    Result<void> feature(const pugi::xml_node& node, SemanticClass semantic, int volume, int depth) {
        if (depth > kMaxDepth) return tooDeep(node);
        for (const pugi::xml_node child : elementChildren(node)) {
            const std::string_view ln = localName(child);
            if (ln.size() > 4 && ln.starts_with("lod") && ln[3] >= '0' && ln[3] <= '4') {
                const int lod = ln[3] - '0';
                const std::string_view kind = ln.substr(4);
                SemanticClass s = semantic;
                if (kind == "FootPrint" && s == SemanticClass::Other) s = SemanticClass::Ground;
                if (kind == "RoofEdge" && s == SemanticClass::Other) s = SemanticClass::Roof;
                if (kind == "Solid" || kind == "MultiSurface" || kind == "CompositeSurface" || kind == "Geometry" ||
                    kind == "FootPrint" || kind == "RoofEdge") {
                    std::vector<pugi::xml_node> stack;
                    if (auto r = geometry(child, lod, s, volume, false, -1, depth + 1, stack); !r) return r;
                } else if (kind == "ImplicitRepresentation") {
                    warnOnce("ImplicitRepresentation", doc_.where(child) + ": implicit geometry is not supported; ignored");
                }
                continue;  // MultiCurve, TerrainIntersection: not surfaces
            }
            if (ln == "boundedBy" || ln == "opening") {
                for (const pugi::xml_node surface : featureMembers(child)) {
                    const SemanticClass s = semanticClassFromName(localName(surface)).value_or(semantic);
                    if (auto r = feature(surface, s, volume, depth + 1); !r) return r;
                }
            } else if (ln == "consistsOfBuildingPart") {
                for (const pugi::xml_node part : featureMembers(child)) {
                    const int v = addVolume(part, VolumeKind::BuildingPart, SemanticClass::Other, volume);
                    building_.partIds.emplace_back(gmlId(part));
                    if (auto r = feature(part, semantic, v, depth + 1); !r) return r;
                }
            } else if (ln == "interiorRoom") {
                for (const pugi::xml_node room : featureMembers(child)) {
                    const int v = addVolume(room, VolumeKind::Room, SemanticClass::Room, volume);
                    if (auto r = feature(room, SemanticClass::Room, v, depth + 1); !r) return r;
                }
            } else if (ln == "interiorFurniture" || ln == "roomInstallation" || ln == "outerBuildingInstallation" ||
                       ln == "interiorBuildingInstallation") {
                for (const pugi::xml_node thing : featureMembers(child)) {
                    const int v = addVolume(thing, VolumeKind::Installation, SemanticClass::Installation, volume);
                    if (auto r = feature(thing, SemanticClass::Installation, v, depth + 1); !r) return r;
                }
            }
        }
        return {};
    }

private:
    const Document& doc_;
    const AppearanceIndex& appearance_;
    Building& building_;
    std::set<std::string> warned_;

    Error tooDeep(const pugi::xml_node& node) const {
        return makeError(ErrorCode::InvalidInput, doc_.where(node) + ": nesting or xlink chain deeper than " +
                                                      std::to_string(kMaxDepth) + " levels");
    }

    void warnOnce(const std::string& key, std::string message) {
        if (warned_.insert(key).second) warnings.push_back(std::move(message));
    }

public:
    std::vector<std::string> warnings;  // collected here, appended to the model by the caller

private:
    // The features a property holds: its element children, or the one an xlink:href points to.
    std::vector<pugi::xml_node> featureMembers(const pugi::xml_node& property) const {
        std::vector<pugi::xml_node> members = elementChildren(property);
        if (members.empty())
            if (const std::string_view id = hrefTarget(property); !id.empty())
                if (auto it = doc_.ids.find(std::string(id)); it != doc_.ids.end()) members.push_back(it->second);
        return members;
    }

    int addVolume(const pugi::xml_node& node, VolumeKind kind, SemanticClass semantic, int parent) {
        Volume v;
        v.id = std::string(gmlId(node));
        if (v.id.empty()) v.id = std::string(localName(node)) + " " + std::to_string(building_.volumes.size());
        v.kind = kind;
        v.semantic = semantic;
        v.parent = parent;
        building_.volumes.push_back(std::move(v));
        return int(building_.volumes.size()) - 1;
    }

    Result<void> geometry(const pugi::xml_node& node, int lod, SemanticClass semantic, int volume, bool reversed,
                          int material, int depth, std::vector<pugi::xml_node>& stack) {
        if (depth > kMaxDepth) return tooDeep(node);
        if (const std::string_view id = gmlId(node); !id.empty())
            if (auto it = appearance_.materialByTarget.find(std::string(id)); it != appearance_.materialByTarget.end())
                material = it->second;
        const std::string_view ln = localName(node);
        if (ln == "Polygon" || ln == "Triangle" || ln == "Rectangle") {
            uses.push_back({lod, semantic, volume, node, reversed, material});
            return {};
        }
        if (ln == "OrientableSurface" && std::string_view(node.attribute("orientation").value()) == "-")
            reversed = !reversed;
        if (const std::string_view id = hrefTarget(node); !id.empty()) {
            const auto it = doc_.ids.find(std::string(id));
            if (it == doc_.ids.end())
                return makeError(ErrorCode::InvalidInput, doc_.where(node) + ": xlink:href \"#" + std::string(id) +
                                                              "\" points to no element of the file");
            if (std::find(stack.begin(), stack.end(), it->second) != stack.end())
                return makeError(ErrorCode::InvalidInput,
                                 doc_.where(node) + ": xlink:href \"#" + std::string(id) + "\" forms a cycle");
            stack.push_back(it->second);
            auto r = geometry(it->second, lod, semantic, volume, reversed, material, depth + 1, stack);
            stack.pop_back();
            return r;
        }
        for (const pugi::xml_node child : elementChildren(node))
            if (auto r = geometry(child, lod, semantic, volume, reversed, material, depth + 1, stack); !r) return r;
        return {};
    }
};

int dimensionOf(pugi::xml_node node) {
    for (; node; node = node.parent())
        if (const pugi::xml_attribute a = node.attribute("srsDimension")) return a.as_int(3);
    return 3;
}

// Positions of a gml:LinearRing (posList, pos*, or GML 2 coordinates), closing vertex included.
Result<std::vector<glm::dvec3>> ringPositions(const pugi::xml_node& ring, const Document& doc) {
    std::vector<glm::dvec3> points;
    for (const pugi::xml_node c : elementChildren(ring)) {
        const std::string_view ln = localName(c);
        if (ln != "posList" && ln != "pos" && ln != "coordinates") continue;
        auto numbers = parseNumbers(c.child_value(), doc, c);
        if (!numbers) return numbers.error();
        int dim = ln == "posList" ? dimensionOf(c) : (numbers->size() == 2 ? 2 : 3);
        if (ln == "pos" && c.attribute("srsDimension")) dim = c.attribute("srsDimension").as_int(3);
        if ((dim != 2 && dim != 3) || numbers->size() % std::size_t(dim) != 0 || (ln == "pos" && numbers->size() != std::size_t(dim)))
            return makeError(ErrorCode::InvalidInput, doc.where(c) + ": <" + std::string(c.name()) + "> has " +
                                                          std::to_string(numbers->size()) +
                                                          " numbers, not a multiple of srsDimension " + std::to_string(dim));
        for (std::size_t i = 0; i < numbers->size(); i += std::size_t(dim))
            points.emplace_back((*numbers)[i], (*numbers)[i + 1], dim == 3 ? (*numbers)[i + 2] : 0.0);
    }
    return points;
}

// Turns one polygon use into a Surface: rings (closing and repeated vertices removed), holes, UVs.
Result<Surface> makeSurface(const PolygonUse& use, const Document& doc, const AppearanceIndex& appearance,
                            std::vector<std::string>& warnings) {
    Surface surface;
    surface.semantic = use.semantic;
    surface.volume = use.volume;
    surface.material = use.material;
    const std::string polygonId(gmlId(use.polygon));
    const PolygonTexture* texture = nullptr;
    if (auto it = appearance.textureByPolygon.find(polygonId); !polygonId.empty() && it != appearance.textureByPolygon.end())
        texture = &it->second;
    bool textured = texture != nullptr;
    for (const pugi::xml_node boundary : elementChildren(use.polygon)) {
        const std::string_view bn = localName(boundary);
        if (bn != "exterior" && bn != "interior" && bn != "outerBoundaryIs" && bn != "innerBoundaryIs") continue;
        const pugi::xml_node ring = boundary.find_child([](const pugi::xml_node& c) { return localName(c) == "LinearRing"; });
        if (!ring) return makeError(ErrorCode::InvalidInput, doc.where(boundary) + ": <" + std::string(boundary.name()) +
                                                                 "> holds no gml:LinearRing");
        if ((bn == "exterior" || bn == "outerBoundaryIs") != surface.rings.empty())
            return makeError(ErrorCode::InvalidInput, doc.where(boundary) + ": polygon " + polygonId +
                                                          " must have exactly one exterior ring, first");
        auto raw = ringPositions(ring, doc);
        if (!raw) return raw.error();
        const std::vector<glm::dvec2>* rawUvs = nullptr;
        if (textured) {
            auto uv = texture->ringUvs.find(std::string(gmlId(ring)));
            if (uv == texture->ringUvs.end() || uv->second.size() != raw->size()) {
                warnings.push_back(doc.where(ring) + ": texture coordinates of ring " + std::string(gmlId(ring)) +
                                   " are missing or do not match its " + std::to_string(raw->size()) +
                                   " positions; polygon left untextured");
                textured = false;
            } else {
                rawUvs = &uv->second;
            }
        }
        std::vector<glm::dvec3> points;
        std::vector<glm::dvec2> uvs;
        for (std::size_t i = 0; i < raw->size(); ++i) {
            const glm::dvec3& p = (*raw)[i];
            const bool closing = i + 1 == raw->size() && !points.empty() && p == points.front();
            if (closing || (!points.empty() && p == points.back())) continue;
            points.push_back(p);
            if (rawUvs) uvs.push_back((*rawUvs)[i]);
        }
        if (points.size() < 3)
            return makeError(ErrorCode::InvalidInput, doc.where(ring) + ": ring of polygon " + polygonId + " has " +
                                                          std::to_string(points.size()) +
                                                          " distinct vertices (at least 3 needed)");
        if (use.reversed) {
            std::reverse(points.begin(), points.end());
            std::reverse(uvs.begin(), uvs.end());
        }
        surface.rings.push_back(std::move(points));
        surface.uvs.push_back(std::move(uvs));
    }
    if (surface.rings.empty())
        return makeError(ErrorCode::InvalidInput, doc.where(use.polygon) + ": polygon " + polygonId + " has no exterior ring");
    if (textured) surface.texture = texture->texture;
    else surface.uvs.clear();
    return surface;
}

// "highest", "lowest" or a number; see FormatReadOptions::lod.
int chooseLod(const std::set<int>& available, const std::string& wanted) {
    if (wanted == "lowest") return *available.begin();
    if (wanted.empty() || wanted == "highest") return *available.rbegin();
    const int requested = std::atoi(wanted.c_str());
    auto above = available.upper_bound(requested);
    if (above != available.begin()) return *std::prev(above);  // requested or the highest below it
    return *available.begin();
}

void readAttributes(const pugi::xml_node& node, Building& building) {
    for (const pugi::xml_node c : elementChildren(node)) {
        const std::string_view ln = localName(c);
        if (ln.starts_with("lod") || ln == "boundedBy" || ln == "consistsOfBuildingPart" || ln == "interiorRoom" ||
            ln == "appearance" || ln == "address" || ln.ends_with("Installation") || ln == "opening")
            continue;
        if (ln.ends_with("Attribute") && c.attribute("name")) {  // gen:stringAttribute name=".."><gen:value>
            const pugi::xml_node value = c.find_child([](const pugi::xml_node& v) { return localName(v) == "value"; });
            building.attributes[c.attribute("name").value()] = value ? value.child_value() : "";
            continue;
        }
        if (elementChildren(c).empty()) building.attributes[std::string(ln)] = c.child_value();
    }
    if (auto it = building.attributes.find("measuredHeight"); it != building.attributes.end()) {
        char* end = nullptr;
        const double h = std::strtod(it->second.c_str(), &end);
        if (end != it->second.c_str() && std::isfinite(h)) building.sourceHeight = h;
    }
}

Result<Building> readBuilding(const pugi::xml_node& node, const Document& doc, const AppearanceIndex& appearance,
                              const FormatReadOptions& options, std::vector<std::string>& warnings) {
    Building building;
    building.id = std::string(gmlId(node));
    if (building.id.empty()) building.id = "Building at line " + std::to_string(io::lineOfOffset(doc.text, std::size_t(std::max<std::ptrdiff_t>(node.offset_debug(), 0))));
    building.type = "Building";
    readAttributes(node, building);
    BuildingWalker walker(doc, appearance, building);
    if (auto r = walker.feature(node, SemanticClass::Other, -1, 0); !r) return r.error();
    for (auto& w : walker.warnings) warnings.push_back(std::move(w));
    std::set<int> lods;
    for (const auto& use : walker.uses) lods.insert(use.lod);
    if (lods.empty()) {
        warnings.push_back(doc.where(node) + ": building " + building.id + " has no surface geometry");
        return building;
    }
    for (int lod : lods) building.lodsAvailable.push_back(std::to_string(lod));
    const int lod = chooseLod(lods, options.lod);
    building.lod = std::to_string(lod);
    // Each polygon once per LoD, with its most specific use (a boundary surface beats an lodNSolid xlink).
    std::vector<PolygonUse> chosen;
    std::unordered_map<const void*, std::size_t> seen;
    for (const auto& use : walker.uses) {
        if (use.lod != lod) continue;
        const void* key = use.polygon.internal_object();
        auto [it, fresh] = seen.emplace(key, chosen.size());
        if (fresh) chosen.push_back(use);
        else if (specificity(use.semantic) > specificity(chosen[it->second].semantic)) chosen[it->second] = use;
    }
    for (const auto& use : chosen) {
        auto surface = makeSurface(use, doc, appearance, warnings);
        if (!surface) return surface.error();
        building.surfaces.push_back(std::move(*surface));
    }
    return building;
}

} // namespace

Result<CityModel> readCityGmlFromString(std::string_view text, const std::string& name,
                                        const std::filesystem::path& baseDir, const FormatReadOptions& options) {
    pugi::xml_document xml;
    const pugi::xml_parse_result parsed = xml.load_buffer(text.data(), text.size(), pugi::parse_default);
    if (!parsed)
        return makeError(ErrorCode::InvalidInput,
                         name + ": line " + std::to_string(io::lineOfOffset(text, std::size_t(parsed.offset))) +
                             ": not well-formed XML (" + parsed.description() + ")");
    const pugi::xml_node root = xml.document_element();
    if (localName(root) != "CityModel")
        return makeError(ErrorCode::InvalidInput, name + ": root element <" + std::string(root.name()) +
                                                      "> is not a CityGML CityModel");
    for (const pugi::xml_attribute a : root.attributes())
        if (std::string_view(a.value()).find("opengis.net/citygml/3.0") != std::string_view::npos)
            return makeError(ErrorCode::Unsupported, name + ": CityGML 3.0 is not supported (only 1.0 and 2.0)");

    Document doc;
    doc.text = text;
    doc.name = name;
    doc.inputFile = baseDir / name;
    CityModel model;
    for (const pugi::xpath_node& n : xml.select_nodes("//*[@*[local-name()='id']]")) {
        const std::string_view id = gmlId(n.node());
        if (!id.empty()) doc.ids.emplace(std::string(id), n.node());
    }
    if (const pugi::xpath_node srs = xml.select_node("//*[@srsName]")) {
        model.crs = srs.node().attribute("srsName").value();
        model.epsg = io::epsgFromCrsName(model.crs);
    }
    AppearanceIndex appearance;
    if (auto r = collectAppearances(xml, doc, model, appearance); !r) return r.error();

    for (const pugi::xml_node member : elementChildren(root)) {
        if (localName(member) != "cityObjectMember") continue;
        for (const pugi::xml_node object : elementChildren(member)) {
            if (localName(object) != "Building") {
                ++model.skippedObjects[std::string(localName(object))];
                continue;
            }
            auto building = readBuilding(object, doc, appearance, options, model.warnings);
            if (!building) {
                if (!options.skipInvalid) return building.error();
                model.warnings.push_back(building.error().message + "; building skipped");
                continue;
            }
            model.buildings.push_back(std::move(*building));
        }
    }
    moveToLocalOrigin(model);
    triangulateModel(model);
    return model;
}

Result<CityModel> readCityGml(const std::filesystem::path& path, const FormatReadOptions& options) {
    auto text = io::readWholeFile(path);
    if (!text) return text.error();
    return readCityGmlFromString(*text, path.filename().string(), path.parent_path(), options);
}

} // namespace citylod
