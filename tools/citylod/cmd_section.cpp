// citylod section: the exact profile where a plane cuts each volumetric feature of a city model or of a
// tileset's leaf tiles (SectionProfile.h), written as SVG or GeoJSON, with a per-class area summary.

#include "Commands.h"
#include "TilesetOptions.h"

#include "citylod/core/FileIo.h"
#include "citylod/engine/Section.h"
#include "citylod/engine/TileStreamer.h"
#include "citylod/engine/TilesetView.h"
#include "citylod/preprocess/CloseVolumes.h"
#include "citylod/preprocess/Readers.h"
#include "citylod/preprocess/SectionProfile.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <memory>

namespace citylod::cli {

namespace {

struct SectionOptions {
    std::string input;
    std::string plane;
    std::string out = "out/profile.svg";
    std::string lod = "highest";
    std::string origin = "world";
    double weldGrid = 1e-6;
    bool noClose = false;
};

// Leaf tiles of a tileset, each decoded into the world frame, as solids (one per connected component).
Result<std::vector<SectionSolid>> tilesetSolids(const std::string& path, double weldGrid) {
    auto tree = readTilesetArgument(path);
    if (!tree) return tree.error();
    // readTilesetArgument placed it in the frame citylod render and view use: the same plane cuts alike.
    const TileDecoder decode = makeFileTileDecoder(*tree);
    std::vector<SectionSolid> solids;
    std::size_t leaves = 0;
    for (std::uint32_t n = 0; n < tree->nodes.size(); ++n) {
        const TileNode& node = tree->nodes[n];
        if (!node.children.empty() || node.contentUri.empty()) continue;
        auto scene = decode(n);
        if (!scene) return makeError(scene.error().code, path + ": tile " + node.contentUri + ": " + scene.error().message);
        for (SectionSolid& s : sectionSolids(*scene, weldGrid)) {
            s.id = node.contentUri + " " + s.id;
            s.building = node.contentUri + " " + s.building;
            solids.push_back(std::move(s));
        }
        if (++leaves % 200 == 0) spdlog::info("read {} leaf tiles", leaves);
    }
    spdlog::info("{}: {} leaf tiles, {} solids", path, leaves, solids.size());
    return solids;
}

// CityJSON files end in .json like tileset.json: tell them apart by the "CityJSON" type near the start.
bool looksLikeCityJson(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string head(4096, '\0');
    in.read(head.data(), std::streamsize(head.size()));
    head.resize(std::size_t(in.gcount()));
    return head.find("\"CityJSON\"") != std::string::npos;
}

Result<void> run(const SectionOptions& o) {
    auto plane = parseSectionPlane(o.plane);
    if (!plane) return makeError(plane.error().code, "--plane: " + plane.error().message);
    const std::string ext = std::filesystem::path(o.out).extension().string();
    if (ext != ".svg" && ext != ".geojson" && ext != ".json")
        return makeError(ErrorCode::InvalidInput, "--out " + o.out + ": the extension must be .svg, .geojson or .json");
    std::vector<SectionSolid> solids;
    if (isTilesetArgument(o.input) && !looksLikeCityJson(o.input)) {
        auto s = tilesetSolids(o.input, o.weldGrid);
        if (!s) return s.error();
        solids = std::move(*s);
    } else {
        ReadOptions ro;
        ro.lod = o.lod;
        auto model = readCityModel(o.input, ro);
        if (!model) return model.error();
        if (!o.noClose) {
            const CloseReport c = closeOpenVolumes(*model);
            std::printf("closing: %zu features, %zu open, %zu closed by %zu virtual surfaces and %zu virtual edges, "
                        "%zu contours left open\n",
                        c.featuresChecked, c.featuresOpen, c.featuresClosed, c.virtualSurfaces, c.virtualEdges,
                        c.openContours);
        }
        solids = sectionSolids(*model);
    }
    // --origin center|x,y,z: the plane relative to the model (its bounds' centre at their base), as render's
    // --section-origin.
    Box3 bounds;
    for (const SectionSolid& s : solids)
        for (const glm::dvec3& p : s.positions) bounds.extend(p);
    auto origin = parseSectionOrigin(o.origin, bounds);
    if (!origin) return makeError(origin.error().code, "--origin: " + origin.error().message);
    const Plane world = planeFromOrigin(*plane, *origin);
    if (classify(world, bounds) != PlaneSide::Crossing)
        spdlog::warn("the plane {:.4f} x + {:.4f} y + {:.4f} z + {:.3f} = 0 does not cross the model's bounds x [{:.3f}, "
                     "{:.3f}], y [{:.3f}, {:.3f}], z [{:.3f}, {:.3f}] (try --origin center)",
                     world.normal.x, world.normal.y, world.normal.z, world.d, bounds.min.x, bounds.max.x, bounds.min.y,
                     bounds.max.y, bounds.min.z, bounds.max.z);
    ProfileOptions po;
    po.weldGrid = o.weldGrid;
    const SectionProfile profile = sectionProfile(solids, ProfilePlane{world.normal, world.d}, po);
    const std::string text = ext == ".svg" ? profileToSvg(profile) : profileToGeoJson(profile);
    if (auto w = writeFileAtomic(o.out, text); !w) return w;

    std::map<std::string, std::pair<std::size_t, double>> byClass;
    for (const ProfilePolygon& p : profile.polygons) {
        auto& e = byClass[std::string(toString(p.cls))];
        ++e.first;
        e.second += p.area;
    }
    std::printf("%s: %zu volumetric features, %zu cut by the plane, %zu polygons, %zu open (%zu open chains, no "
                "polygon for them)\n",
                o.input.c_str(), solids.size(), profile.solidsCut, profile.polygons.size(), profile.openSolids,
                profile.openChains.size());
    for (const auto& [cls, e] : byClass) std::printf("  %-14s %6zu polygons %14.6f m2\n", cls.c_str(), e.first, e.second);
    std::printf("wrote %s\n", o.out.c_str());
    return {};
}

} // namespace

Command registerSection(CLI::App& app) {
    auto o = std::make_shared<SectionOptions>();
    CLI::App* sub = app.add_subcommand(
        "section", "Exact cross-section profile of a city model or tileset: the polygons (with holes) where a plane "
                   "cuts each volumetric feature (building body, room, wall element, furniture), with class, id and area");
    sub->add_option("input", o->input, "City model (CityJSON, CityGML, glTF, OBJ, ...) or a tileset (tileset.json or "
                                       "its folder; its leaf tiles are cut)")
        ->required();
    sub->add_option("--plane", o->plane, "Plane nx,ny,nz,d in world metres (n.x + d = 0; for a city file the model's "
                                         "local frame as citylod inspect prints its bounds, for a tileset the frame "
                                         "citylod render uses)")
        ->required();
    sub->add_option("-o,--out", o->out, "Output: .svg (plane coordinates, coloured by class, open chains in red) or "
                                        ".geojson (world coordinates, properties class, id, building, area)")
        ->capture_default_str();
    sub->add_option("--origin", o->origin, "Origin of --plane: world, center (the centre of the model's bounds at "
                                           "their base) or x,y,z, as citylod render --section-origin")
        ->capture_default_str();
    sub->add_option("--lod", o->lod, "City files: LoD per building (highest, lowest or e.g. 2.2)")->capture_default_str();
    sub->add_option("--weld", o->weldGrid, "Welding grid in metres for snapping coincident vertices")
        ->check(CLI::Range(1e-9, 1.0))
        ->capture_default_str();
    sub->add_flag("--no-close", o->noClose, "City files: cut the volumes as read, without closing door and window "
                                            "openings by virtual surfaces first (CloseVolumes.h)");
    return [o] { return run(*o); };
}

} // namespace citylod::cli
