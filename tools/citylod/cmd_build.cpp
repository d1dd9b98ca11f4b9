// citylod build: city models (+ roads) -> cluster tree -> HLOD node meshes, atlases, errors -> 3D Tiles 1.1
// (tileset.json + tiles/<node>.glb). Also the tileset summary `citylod inspect DIR` prints.

#include "Commands.h"

#include "citylod/core/FileIo.h"
#include "citylod/core/Geodesy.h"
#include "citylod/core/Tileset.h"
#include "citylod/preprocess/Build.h"
#include "citylod/preprocess/CloseVolumes.h"
#include "citylod/preprocess/FeatureBudget.h"
#include "citylod/preprocess/Clustering.h"
#include "citylod/preprocess/Generalize.h"
#include "citylod/preprocess/Georeference.h"
#include "citylod/preprocess/Readers.h"
#include "citylod/preprocess/RoadNetwork.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>

namespace citylod::cli {

namespace {
struct BuildCliOptions {
    std::vector<std::string> cities;
    std::string roads;
    std::string out;
    std::string lod = "highest";
    int threads = 0;
    bool resume = false;
    double delta = 0.2;
    std::string conflation = "collapse";
    double budgetRatio = 0.5;
    double trianglesPerPixel = 0.5;
    double maxError = 0.02;
    double tau = 120.0;
    double texelFactor = 4.0;
    int maxAtlas = 4096;
    std::size_t leafTexels = 512 * 512;
    int jpegQuality = 85;
    int maxChildren = 16;
    std::string frame = "auto";
    std::string operators;  // level policy, e.g. "level2=morphology,level3=hull" (Generalize.h)
    std::string generalizedAppearance = "projected";  // projected | class (GeneralizeContext::projectTextures)
    std::string taxonomy;  // JSON taxonomy of the semantic operator (GeneralizeContext::taxonomy); empty: default
};

double secondsSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::string fingerprintOf(const BuildCliOptions& o) {
    std::string f;
    for (const auto& c : o.cities) {
        std::error_code ec;
        const auto size = std::filesystem::file_size(c, ec);
        const auto time = std::filesystem::last_write_time(c, ec).time_since_epoch().count();
        f += c + ":" + std::to_string(size) + ":" + std::to_string(time) + ";";
    }
    f += "roads=" + o.roads + ";lod=" + o.lod + ";delta=" + std::to_string(o.delta) + ";mode=" + o.conflation +
         ";budget=" + std::to_string(o.budgetRatio) + ";tpp=" + std::to_string(o.trianglesPerPixel) + ";err=" + std::to_string(o.maxError) + ";tau=" + std::to_string(o.tau) +
         ";k=" + std::to_string(o.texelFactor) + ";atlas=" + std::to_string(o.maxAtlas) + ";q=" + std::to_string(o.jpegQuality) + ";leaf=" + std::to_string(o.leafTexels) +
         ";children=" + std::to_string(o.maxChildren) + ";operators=" + o.operators + ";appearance=" + o.generalizedAppearance + ";taxonomy=" + o.taxonomy;
    if (!o.taxonomy.empty()) {  // size and time, as for the cities: an edited taxonomy must not resume old tiles
        std::error_code ec;
        f += ":" + std::to_string(std::filesystem::file_size(o.taxonomy, ec)) + ":" +
             std::to_string(std::filesystem::last_write_time(o.taxonomy, ec).time_since_epoch().count());
    }
    return hashHex(std::span(reinterpret_cast<const std::uint8_t*>(f.data()), f.size()));
}

Result<void> run(const BuildCliOptions& o) {
    const auto start = std::chrono::steady_clock::now();
    std::unique_ptr<tbb::global_control> threads;
    if (o.threads > 0)
        threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, std::size_t(o.threads));
    // The taxonomy first: a bad file fails before the long read.
    std::optional<Taxonomy> taxonomy;
    if (!o.taxonomy.empty()) {
        auto read = readTaxonomy(o.taxonomy);
        if (!read) return makeError(ErrorCode::InvalidInput, "--taxonomy: " + read.error().message);
        taxonomy = std::move(*read);
    }
    ReadOptions ro;
    ro.lod = o.lod;
    std::vector<std::filesystem::path> paths(o.cities.begin(), o.cities.end());
    auto model = readCityModels(paths, ro);
    if (!model) return model.error();
    for (const auto& w : model->warnings) spdlog::warn("{}", w);
    if (model->buildings.empty()) return makeError(ErrorCode::InvalidInput, o.cities[0] + ": contains no buildings to build");
    if (!o.roads.empty()) {
        RoadReadOptions rr;
        rr.targetEpsg = model->epsg;
        rr.origin = model->origin;
        const bool osm = o.roads.ends_with(".osm") || o.roads.ends_with(".xml");
        auto roads = osm ? readRoadsOsm(o.roads, rr) : readRoadsGeoJson(o.roads, rr);
        if (!roads) return roads.error();
        for (const auto& w : roads->warnings) spdlog::warn("{}", w);
        model->roads.insert(model->roads.end(), roads->roads.begin(), roads->roads.end());
    }
    const double tRead = secondsSince(start);
    // Georeference before the long work, so a missing CRS with --frame ecef fails at once.
    auto geo = georeference(*model, *tilesetFrameFromName(o.frame));
    if (!geo) return makeError(geo.error().code, o.cities[0] + ": " + geo.error().message);
    if (geo->geocentric)
        spdlog::info("georeferenced (EPSG:{} -> ECEF with PROJ): origin lon {:.8f}, lat {:.8f}, height {:.2f} m; grid "
                     "convergence {:.4f} deg, scale {:.7f}",
                     *model->epsg, geo->longitude, geo->latitude, geo->height, geo->convergenceDegrees, geo->scaleFactor);
    else
        spdlog::info("{}", geo->note);
    spdlog::info("read {} buildings, {} roads, {} triangles in {:.2f} s", model->buildings.size(), model->roads.size(),
                 model->triangleCount(), tRead);
    // Stencil caps and profiles need closed volumes: fill door/window openings and glue T-junctions now, so
    // every level of the tileset starts from closed solids (CloseVolumes.h, seed 004 §3.3).
    const auto closeStart = std::chrono::steady_clock::now();
    const CloseReport closed = closeOpenVolumes(*model);
    spdlog::info("closed volumes: {} of {} features were open, {} now closed ({} closure surfaces, {} virtual edges, "
                 "{} contours left open) in {:.2f} s",
                 closed.featuresOpen, closed.featuresChecked, closed.featuresClosed, closed.virtualSurfaces,
                 closed.virtualEdges, closed.openContours, secondsSince(closeStart));

    const auto clusterStart = std::chrono::steady_clock::now();
    ClusterOptions co;
    co.tree.maxChildren = o.maxChildren;
    auto clustering = clusterCity(*model, co);
    if (!clustering) return clustering.error();
    const double tCluster = secondsSince(clusterStart);
    spdlog::info("clustered into {} nodes, {} levels in {:.2f} s", clustering->tree.nodes.size(), clustering->tree.levels, tCluster);
    if (!clustering->tree.fallback.empty()) spdlog::info("cluster tree: {}", clustering->tree.fallback);

    BuildOptions bo;
    bo.out = o.out;
    bo.hlod.conflationDelta = o.delta;
    bo.hlod.crackFreeConflation = o.conflation == "collapse";
    bo.hlod.budgetRatio = o.budgetRatio;
    bo.hlod.maxNodeTriangles = o.trianglesPerPixel > 0 ? nodeTriangleCap(o.tau, 0.1, o.trianglesPerPixel) : 0;
    bo.hlod.maxSimplifyError = o.maxError;
    if (!o.operators.empty()) {
        GeneralizeContext context;
        context.clustering = &*clustering;
        context.projectTextures = o.generalizedAppearance == "projected";
        if (taxonomy) context.taxonomy = &*taxonomy;
        context.tau = o.tau;
        auto ops = parseOperatorPolicy(o.operators, bo.hlod, context);
        if (!ops) return ops.error();
        bo.hlod.operators = std::move(*ops);
    }
    bo.tau = o.tau;
    bo.texelFactor = o.texelFactor;
    bo.atlas.maxSide = o.maxAtlas;
    bo.leafTexelBudget = o.leafTexels;
    bo.jpegQuality = o.jpegQuality;
    bo.resume = o.resume;
    bo.fingerprint = fingerprintOf(o);
    bo.frame = *tilesetFrameFromName(o.frame);
    const auto buildStart = std::chrono::steady_clock::now();
    auto report = buildTileset(*model, clustering->tree, bo);
    if (!report) return report.error();
    const double tBuild = secondsSince(buildStart);

    std::printf("%zu buildings -> %zu nodes (%zu written, %zu resumed) -> %s\n", model->buildings.size(),
                clustering->tree.nodes.size(), report->nodesWritten, report->nodesResumed, report->tileset.string().c_str());
    std::printf("%-6s %8s %10s %12s %10s %12s %-16s %s\n", "level", "nodes", "triangles", "bytes", "max atlas", "texels",
                "error (m)", "k-d halves (tris)");
    for (const auto& l : report->levels)
        std::printf("%-6d %8zu %10zu %12zu %10d %12zu %6.3f .. %-6.3f %zu (%zu)\n", l.level, l.nodes, l.triangles, l.bytes,
                    l.largestAtlasSide, l.atlasTexels, l.minError, l.maxError, l.kdHalves, l.kdTriangles);
    std::printf("(triangles: what each level's cut draws; k-d halves split large fan-outs below a node of the same level)\n");
    std::printf("conflation boundary edges on level-1 input: %zu; after collapse (default): %zu; after remove (paper): %zu\n",
                report->boundaryEdgesInput, report->boundaryEdgesCollapse, report->boundaryEdgesRemove);
    if (report->missingTextureWarnings) std::printf("missing textures drawn flat: %zu\n", report->missingTextureWarnings);
    std::printf("time: read %.2f s, cluster %.2f s, build %.2f s (thread-seconds: meshes %.2f, atlas %.2f, error %.2f, "
                "glb+write %.2f), total %.2f s\n",
                tRead, tCluster, tBuild, report->secondsMeshes, report->secondsAtlas, report->secondsError,
                report->secondsWrite, secondsSince(start));
    return {};
}
} // namespace

Result<void> inspectTileset(const std::string& path, bool json) {
    std::filesystem::path p = path;
    if (std::filesystem::is_directory(p)) p /= "tileset.json";
    // Through the runtime's reader, so external tilesets and implicit tiling count as the viewer sees them
    // (and a malformed file gets the reader's error, naming the file and JSON pointer).
    auto read = readTileset(p);
    if (!read) return read.error();
    const TileTree& tree = *read;
    struct Level { std::size_t nodes = 0, triangles = 0, bytes = 0, withContent = 0; double minE = 1e300, maxE = 0; };
    std::map<int, Level> levels;
    const std::size_t total = tree.nodes.size();
    std::vector<int> depth(tree.nodes.size(), 0);
    for (std::size_t i = 0; i < tree.nodes.size(); ++i) {  // parents precede children (TileTree contract)
        const TileNode& t = tree.nodes[i];
        if (t.parent >= 0) depth[i] = depth[std::size_t(t.parent)] + 1;
        const int level = t.citylod ? t.citylod->level : depth[i];
        Level& l = levels[level];
        ++l.nodes;
        if (t.citylod) l.triangles += t.citylod->triangleCount;
        l.minE = std::min(l.minE, t.geometricError), l.maxE = std::max(l.maxE, t.geometricError);
        if (!t.contentUri.empty()) {
            ++l.withContent;
            std::error_code ec;
            const auto size = std::filesystem::file_size(tree.contentPath(std::uint32_t(i)), ec);
            if (!ec) l.bytes += size;
        }
    }
    // Where the tileset sits on Earth: the ENU frame the runtime uses (root transform origin, or the root
    // volume's centre for regions and ECEF volumes); none for a local tileset.
    std::optional<Geodetic> origin;
    if (TileTree placed = tree; placeInLocalFrame(placed)) {
        const glm::dmat4 ecefFromWorld = glm::inverse(placed.worldFromTileset);
        origin = ecefToGeodetic(glm::dvec3(ecefFromWorld[3]));
    }
    constexpr double deg = 180.0 / 3.14159265358979323846;
    if (json) {
        nlohmann::json o;
        o["file"] = p.string();
        o["tiles"] = total;
        if (origin)
            o["origin"] = {{"longitude", origin->longitude * deg}, {"latitude", origin->latitude * deg}, {"height", origin->height}};
        o["frame"] = origin ? "ecef" : "local";
        for (const auto& [lv, l] : levels)
            o["levels"].push_back({{"level", lv}, {"nodes", l.nodes}, {"triangles", l.triangles}, {"bytes", l.bytes},
                                   {"minError", l.minE}, {"maxError", l.maxE}});
        std::printf("%s\n", o.dump(2).c_str());
        return {};
    }
    std::printf("%s: %zu tiles\n", p.string().c_str(), total);
    if (origin)
        std::printf("origin: lon %.8f, lat %.8f, height %.3f m (WGS84; the tileset is in ECEF)\n", origin->longitude * deg,
                    origin->latitude * deg, origin->height);
    else
        std::printf("frame: local (no georeference: the tileset is not placed on the globe)\n");
    std::printf("%-6s %8s %10s %12s %s\n", "level", "nodes", "triangles", "bytes", "geometric error (m)");
    for (const auto& [lv, l] : levels)
        std::printf("%-6d %8zu %10zu %12zu %.3f .. %.3f\n", lv, l.nodes, l.triangles, l.bytes, l.minE, l.maxE);
    return {};
}

Command registerBuild(CLI::App& app) {
    auto o = std::make_shared<BuildCliOptions>();
    CLI::App* sub = app.add_subcommand(
        "build", "Build the HLOD tileset (3D Tiles 1.1: tileset.json + tiles/<node>.glb): cluster the buildings, conflate "
                 "and simplify a mesh per node, pack a texture atlas per node, measure geometric errors");
    sub->add_option("cities", o->cities, "City model files (CityJSON, CityJSONSeq, CityGML, glTF, OBJ, GeoJSON); several "
                                         "are merged into the first one's frame")->required();
    sub->add_option("--roads", o->roads, "Road network: GeoJSON LineStrings or OSM XML with highway tags (road cells)");
    sub->add_option("-o,--out", o->out, "Output folder (tileset.json, tiles/, build-manifest.json)")->required();
    sub->add_option("--threads", o->threads, "Worker threads (0: all cores)")->check(kNonNegative)->capture_default_str();
    sub->add_option("--lod", o->lod, "LoD per building: highest, lowest or e.g. 2.2")->capture_default_str();
    sub->add_flag("--resume", o->resume, "Keep the nodes an interrupted build already wrote (GLB present and matching the manifest)");
    sub->add_option("--delta", o->delta, "Conflation: triangles below delta x mean triangle area go (seed 002 eq. 6)")
        ->check(CLI::Range(0.0, 10.0))->capture_default_str();
    sub->add_option("--conflation", o->conflation, "collapse: small triangles' shortest edges collapse (closed meshes stay "
                                                   "closed); remove: the paper's deletion (leaves cracks)")
        ->check(CLI::IsMember({"collapse", "remove"}))->capture_default_str();
    sub->add_option("--budget-ratio", o->budgetRatio, "A parent keeps at most this share of its children's triangles (QEM)")
        ->check(CLI::Range(0.01, 1.0))->capture_default_str();
    sub->add_option("--triangles-per-pixel", o->trianglesPerPixel,
                    "A parent keeps at most this many triangles per pixel it can cover when drawn (pi/4 (1.1 tau)^2 "
                    "pixels); beyond that its smallest buildings are left out. 0: no bound")
        ->check(CLI::Range(0.0, 100.0))->capture_default_str();
    sub->add_option("--max-error", o->maxError, "Largest QEM error relative to the node's extent")
        ->check(CLI::Range(0.0, 1.0))->capture_default_str();
    sub->add_option("--tau", o->tau, "Pixel threshold of refinement: a non-leaf node's atlas holds at most (tau*k)^2 texels")
        ->check(kPositive)->capture_default_str();
    sub->add_option("--texel-factor", o->texelFactor, "k in (tau*k)^2")->check(kPositive)->capture_default_str();
    sub->add_option("--max-atlas", o->maxAtlas, "Largest atlas side (texels)")->check(CLI::Range(64, 16384))->capture_default_str();
    sub->add_option("--leaf-texels", o->leafTexels, "Most texels in a leaf's atlas (leaves have no pixel bound; repeated "
                                                     "UVs are baked, which multiplies texels)")
        ->check(CLI::Range(std::size_t(16), std::size_t(1) << 26))->capture_default_str();
    sub->add_option("--jpeg-quality", o->jpegQuality, "JPEG quality of the atlases")->check(CLI::Range(1, 100))->capture_default_str();
    sub->add_option("--operator", o->operators, "Generalization operator per level, e.g. level2=morphology,level3=hull (one entry may be "
                                                "levelN+=op: level N and every level above it): "
                                                "conflate+qem (the default), morphology[:t] (closing by a cube of t metres, "
                                                "default 2^(level-1)), voxel[:t] (voxelize, close/open, blur, iso-surface), hull (convex hull "
                                                "per building), cellblock (road cell extruded "
                                                "at the mean height, outliers apart), aggregate[:p] (neighbouring buildings of similar height "
                                                "merged into one prism over their footprints closed by p pixels at the node's "
                                                "largest display size, default 1), roof[:g] (per building: facade planes, "
                                                "cell decomposition and roof primitives, g default 2^level m), "
                                                "semantic[:t] (closed parts of one material closer than t metres merged, "
                                                "closed by E(t), QEM, named by the taxonomy's lowest common ancestor; t "
                                                "default 2^(level-1))");
    sub->add_option("--taxonomy", o->taxonomy, "JSON taxonomy of the semantic operator, {\"parents\": {\"WallSurface\": "
                                               "\"BuildingPart\", ...}} (default: CityGML classes, walls + roof + ground -> "
                                               "BuildingPart -> Building, Window + Door -> Opening)");
    sub->add_option("--generalized-appearance", o->generalizedAppearance,
                    "Appearance of the meshes the --operator operators build: projected (the children's textures at "
                    "the nearest source surface, flat mean colour where a triangle spans surfaces) or class (flat "
                    "colours per semantic class)")
        ->check(CLI::IsMember({"projected", "class"}))->capture_default_str();
    sub->add_option("--max-children", o->maxChildren, "Largest fan-out of the cluster tree")->check(CLI::Range(2, 1024))->capture_default_str();
    sub->add_option("--frame", o->frame, "Tileset frame: ecef (root transform places the model on the WGS84 globe "
                                         "with PROJ, as CesiumJS expects), local (no root transform), auto (ecef when "
                                         "the input names its CRS, else local)")
        ->check(CLI::IsMember({"auto", "ecef", "local"}))->capture_default_str();
    return [o] { return run(*o); };
}

} // namespace citylod::cli
