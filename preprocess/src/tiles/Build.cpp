// citylod build: the HLOD tileset job (seed 002 §3.6–3.7; DESIGN.md "Formats"): node meshes bottom-up,
// TBB-parallel over the nodes of a level, per node atlas + error + GLB, a resumable manifest, and the
// 3D Tiles 1.1 tileset.json through core's writer. See Build.h.

#include "citylod/preprocess/Build.h"

#include "citylod/core/FileIo.h"
#include "citylod/preprocess/Conflate.h"
#include "citylod/preprocess/Georeference.h"
#include "citylod/preprocess/Simplify.h"
#include "citylod/preprocess/TileWriter.h"
#include "tiles/BuildJournal.h"
#include "tiles/TileOutput.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <unordered_map>

namespace citylod {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

using tiles::ManifestEntry;

std::string tileUri(int node) { return "tiles/" + std::to_string(node) + ".glb"; }

std::map<int, ManifestEntry> loadManifest(const std::filesystem::path& path, const std::string& fingerprint) {
    std::map<int, ManifestEntry> out;
    auto bytes = readFileBytes(path);
    if (!bytes) return out;
    try {
        const auto j = nlohmann::json::parse(bytes->begin(), bytes->end());
        if (j.value("fingerprint", std::string()) != fingerprint) {
            spdlog::warn("{}: written for other inputs or options: rebuilding every node", path.string());
            return out;
        }
        for (const auto& [k, v] : j.at("nodes").items())
            out[std::stoi(k)] = ManifestEntry{v.at("hash").get<std::string>(), v.at("bytes").get<std::size_t>(),
                                              v.at("error").get<double>()};
    } catch (const std::exception& e) {
        spdlog::warn("{}: unreadable manifest ({}): rebuilding every node", path.string(), e.what());
        out.clear();
    }
    return out;
}

Result<void> saveManifest(const std::filesystem::path& path, const std::string& fingerprint,
                          const std::map<int, ManifestEntry>& entries) {
    nlohmann::json j;
    j["fingerprint"] = fingerprint;
    j["nodes"] = nlohmann::json::object();
    for (const auto& [k, e] : entries) j["nodes"][std::to_string(k)] = {{"hash", e.hash}, {"bytes", e.bytes}, {"error", e.error}};
    return writeFileAtomic(path, j.dump(1));
}

struct NodeOut {
    std::shared_ptr<const NodeMesh> mesh;
    Box3 box;
    Sphere sphere;
    std::size_t triangles = 0, bytes = 0, atlasTexels = 0;
    int atlasSide = 0;
    double error = 0.0;  // measured (before the monotonic pass)
    std::string op;
};
} // namespace

std::string hashHex(std::span<const std::uint8_t> bytes) {
    std::uint64_t h = 1469598103934665603ull;
    for (auto b : bytes) h = (h ^ b) * 1099511628211ull;
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

Result<CityModel> readCityModels(const std::vector<std::filesystem::path>& paths, const ReadOptions& options) {
    if (paths.empty()) return makeError(ErrorCode::InvalidInput, "build: no city files given");
    auto first = readCityModel(paths[0], options);
    if (!first) return first.error();
    CityModel model = std::move(*first);
    for (std::size_t i = 1; i < paths.size(); ++i) {
        auto next = readCityModel(paths[i], options);
        if (!next) return next.error();
        if (model.epsg && next->epsg && *model.epsg != *next->epsg)
            return makeError(ErrorCode::InvalidInput, paths[i].string() + ": CRS EPSG:" + std::to_string(*next->epsg) +
                                                          " differs from " + paths[0].string() + "'s EPSG:" +
                                                          std::to_string(*model.epsg));
        const glm::dvec3 shift = next->origin - model.origin;
        const int materialBase = int(model.materials.size());
        std::vector<int> textureOf(next->textures.size());
        for (std::size_t t = 0; t < next->textures.size(); ++t) textureOf[t] = model.textures.add(next->textures.entry(int(t)));
        model.materials.insert(model.materials.end(), next->materials.begin(), next->materials.end());
        for (auto& b : next->buildings) {
            for (auto& s : b.surfaces) {
                for (auto& ring : s.rings)
                    for (auto& p : ring) p += shift;
                if (s.material >= 0) s.material += materialBase;
                if (s.texture >= 0) s.texture = textureOf[std::size_t(s.texture)];
            }
            model.buildings.push_back(std::move(b));
        }
        for (auto& r : next->roads) {
            for (auto& p : r.points) p += glm::dvec2(shift);
            model.roads.push_back(std::move(r));
        }
        for (auto& w : next->warnings) model.warnings.push_back(paths[i].string() + ": " + w);
    }
    return model;
}

Result<BuildReport> buildTileset(const CityModel& model, const ClusterTree& tree, const BuildOptions& o) {
    const auto wallStart = Clock::now();
    BuildReport report;
    const std::size_t nodeCount = tree.nodes.size();
    if (nodeCount == 0 || tree.root < 0) return makeError(ErrorCode::InvalidInput, "build: the cluster tree is empty");
    std::error_code ec;
    std::filesystem::create_directories(o.out / "tiles", ec);
    if (ec) return makeError(ErrorCode::Io, (o.out / "tiles").string() + ": cannot create: " + ec.message());
    // A killed build leaves half-written temporaries next to the finished files; they are never valid.
    if (const std::size_t stale = removeStaleTemporaries(o.out) + removeStaleTemporaries(o.out / "tiles"))
        spdlog::info("build: removed {} unfinished temporary files of an interrupted build", stale);
    const auto manifestPath = o.out / "build-manifest.json";
    std::map<int, ManifestEntry> manifest;
    const auto journalPath = o.out / "build-journal.txt";
    if (o.resume) {
        manifest = loadManifest(manifestPath, o.fingerprint);
        if (const std::size_t n = tiles::BuildJournal::load(journalPath, o.fingerprint, manifest))
            spdlog::info("build: the journal of an interrupted build lists {} finished nodes", n);
    }
    tiles::BuildJournal journal;
    if (auto j = journal.open(journalPath, o.fingerprint, o.resume); !j) return j.error();
    std::mutex manifestMutex;

    // Leaf meshes, one per building: leaves draw them, every node's error is measured against them.
    std::vector<std::shared_ptr<const NodeMesh>> leafMesh(model.buildings.size());
    tbb::parallel_for(std::size_t(0), model.buildings.size(), [&](std::size_t b) {
        leafMesh[b] = std::make_shared<const NodeMesh>(buildingMesh(model, b));
    });

    // Bottom-up by height (leaves 0, else 1 + the highest child): a k-d split node may share its parent's
    // level, so levels alone do not order children before parents.
    std::vector<int> height(nodeCount, -1);
    std::function<int(int)> heightOf = [&](int n) {
        int& h = height[std::size_t(n)];
        if (h >= 0) return h;
        int best = 0;
        for (int c : tree.nodes[std::size_t(n)].children) best = std::max(best, heightOf(c) + 1);
        return h = best;
    };
    std::map<int, std::vector<int>> byLevel;  // by height
    for (std::size_t i = 0; i < nodeCount; ++i) byLevel[heightOf(int(i))].push_back(int(i));
    std::vector<NodeOut> out(nodeCount);
    const Operator fallbackOp = defaultOperator(o.hlod);
    MipCache mips;  // source textures' mip chains, built once for all nodes
    std::atomic<std::size_t> done{0}, resumed{0}, written{0};
    std::atomic<std::int64_t> nsMesh{0}, nsAtlas{0}, nsError{0}, nsWrite{0};
    std::atomic<std::size_t> edgesIn{0}, edgesCollapse{0}, edgesRemove{0};
    std::mutex warnMutex, logMutex;
    std::set<int> warnedTextures;
    auto lastLog = Clock::now();
    std::optional<Error> failure;
    std::mutex failureMutex;
    auto ns = [](Clock::time_point t) { return std::int64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t).count()); };

    auto processNode = [&](int index) -> Result<void> {
        const ClusterNode& cn = tree.nodes[std::size_t(index)];
        NodeOut& no = out[std::size_t(index)];
        auto t0 = Clock::now();
        const bool leaf = cn.children.empty();
        if (leaf) {
            if (cn.buildings.size() != 1) return makeError(ErrorCode::InvalidInput, "build: leaf node " + std::to_string(index) + " holds " + std::to_string(cn.buildings.size()) + " buildings");
            NodeMesh m = *leafMesh[std::size_t(cn.buildings[0])];
            optimizeForRendering(m);
            no.mesh = std::make_shared<const NodeMesh>(std::move(m));
            no.op = "building";
        } else {
            auto it = o.hlod.operators.find(cn.level);
            const Operator& op = it != o.hlod.operators.end() ? it->second : fallbackOp;
            std::vector<const NodeMesh*> children;
            for (int c : cn.children) children.push_back(out[std::size_t(c)].mesh.get());
            OperatorInput in{cn.level, children, &model, cn.buildings};
            auto mesh = op.apply(in);
            if (!mesh) return mesh.error();
            no.mesh = std::make_shared<const NodeMesh>(std::move(*mesh));
            no.op = op.name;
            if (cn.level == 1 && o.compareConflationModes) {
                NodeMesh merged;
                for (const NodeMesh* c : children) merged.append(*c);
                edgesIn += boundaryEdgeCount(merged);
                edgesCollapse += boundaryEdgeCount(conflate(merged, {o.hlod.conflationDelta, ConflateMode::Collapse}).mesh);
                edgesRemove += boundaryEdgeCount(conflate(merged, {o.hlod.conflationDelta, ConflateMode::Remove}).mesh);
            }
        }
        const NodeMesh& mesh = *no.mesh;
        no.box = mesh.bounds();
        no.sphere = boundingSphere(mesh);
        no.triangles = mesh.triangleCount();
        nsMesh += ns(t0);
        if (mesh.empty()) return {};

        const std::string uri = tileUri(index);
        const auto path = o.out / uri;
        if (o.resume) {
            std::unique_lock lock(manifestMutex);
            auto it = manifest.find(index);
            if (it != manifest.end()) {
                const ManifestEntry entry = it->second;
                lock.unlock();
                auto bytes = readFileBytes(path);
                if (bytes && bytes->size() == entry.bytes && hashHex(*bytes) == entry.hash) {
                    no.error = entry.error;
                    no.bytes = entry.bytes;
                    ++resumed;
                    return {};
                }
            }
        }
        t0 = Clock::now();
        AtlasOptions ao = o.atlas;
        ao.texelBudget = leaf ? o.leafTexelBudget : texelBudgetForPixels(o.tau, o.texelFactor);
        AtlasResult atlas = buildAtlas(mesh, model.textures, ao, &mips);
        for (int t : atlas.missingTextures) {
            std::lock_guard lock(warnMutex);
            if (warnedTextures.insert(t).second && warnedTextures.size() <= 5)
                spdlog::warn("texture {} ({}) is missing or undecodable: drawn in its material's flat colour",
                             model.textures.entry(t).name, model.textures.entry(t).path.string());
        }
        auto jpeg = encodeJpeg(atlas.image, o.jpegQuality);
        if (!jpeg) return jpeg.error();
        no.atlasSide = std::max(atlas.image.width, atlas.image.height);
        no.atlasTexels = std::size_t(atlas.image.width) * std::size_t(atlas.image.height);
        nsAtlas += ns(t0);

        t0 = Clock::now();
        if (!leaf) {
            NodeMesh leaves;
            for (int b : cn.buildings) leaves.append(*leafMesh[std::size_t(b)]);
            no.error = sampledHausdorff(mesh, leaves, o.hlod.errorSamples, std::uint64_t(index) + 1);
        }
        nsError += ns(t0);

        t0 = Clock::now();
        GlbContent content;
        content.mesh = &mesh;
        content.atlasUvs = std::move(atlas.uvs);
        content.atlasJpeg = std::move(*jpeg);
        content.center = no.box.center();
        content.name = "node " + std::to_string(index);
        // Leaves: one feature id per volume (room, wall element, slab) for cross-section caps and profiles;
        // level-1 parents too where every volume stayed closed through conflation and QEM; coarser levels:
        // one per building (their interiors are merged away). TileWriter.h.
        const bool perVolume = leaf || (cn.level == 1 && volumesStayClosed(mesh));
        if (auto f = assignTileFeatures(mesh, model, cn.buildings, perVolume, content); !f)
            return makeError(f.error().code, "build: " + f.error().message);
        auto glb = encodeGlb(content);
        if (!glb) return glb.error();
        // No fsync per tile: --resume re-hashes every tile against the manifest before trusting it.
        if (auto w = writeFileAtomic(path, *glb, WriteSync::ProcessCrashSafe); !w) return w;
        no.bytes = glb->size();
        ++written;
        {
            std::lock_guard lock(manifestMutex);
            const ManifestEntry entry{hashHex(*glb), glb->size(), no.error};
            manifest[index] = entry;
            if (auto w = journal.append(index, entry); !w) return w;
        }
        nsWrite += ns(t0);
        return {};
    };

    for (auto& [level, nodes] : byLevel) {
        tbb::parallel_for(std::size_t(0), nodes.size(), [&](std::size_t k) {
            {
                std::lock_guard lock(failureMutex);
                if (failure) return;
            }
            auto r = processNode(nodes[k]);
            if (!r) {
                std::lock_guard lock(failureMutex);
                if (!failure) failure = r.error();
                return;
            }
            const std::size_t d = ++done;
            std::lock_guard lock(logMutex);
            if (since(lastLog) > 2.0 || d == nodeCount) {
                lastLog = Clock::now();
                const double el = since(wallStart);
                spdlog::info("build: {}/{} nodes (height {}), {:.1f} s, ETA {:.0f} s", d, nodeCount, level, el,
                             el / double(d) * double(nodeCount - d));
            }
        });
        if (failure) return *failure;
        // Children of this level are no longer needed (leaf meshes stay in leafMesh).
        for (int n : nodes)
            for (int c : tree.nodes[std::size_t(n)].children) out[std::size_t(c)].mesh.reset();
    }
    if (auto w = saveManifest(manifestPath, o.fingerprint, manifest); !w) return w.error();
    journal.finish();  // everything it held is in the manifest now
    if (warnedTextures.size() > 5)
        spdlog::warn("{} textures in all are missing or undecodable (first 5 named above)", warnedTextures.size());
    report.missingTextureWarnings = warnedTextures.size();

    // Monotonic error: children before parents (heights ascending).
    std::vector<double> error(nodeCount, 0.0);
    for (auto& [level, nodes] : byLevel)
        for (int n : nodes) {
            double e = out[std::size_t(n)].error;
            for (int c : tree.nodes[std::size_t(n)].children) e = std::max(e, error[std::size_t(c)]);
            error[std::size_t(n)] = e;
        }

    // Tileset: breadth-first from the root, so a parent precedes its children.
    std::vector<int> order{tree.root};
    std::vector<std::int32_t> tileOf(nodeCount, -1);
    for (std::size_t k = 0; k < order.size(); ++k)
        for (int c : tree.nodes[std::size_t(order[k])].children) order.push_back(c);
    for (std::size_t k = 0; k < order.size(); ++k) tileOf[std::size_t(order[k])] = std::int32_t(k);
    std::vector<tiles::TileOut> tileList(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
        const int n = order[k];
        const ClusterNode& cn = tree.nodes[std::size_t(n)];
        const NodeOut& no = out[std::size_t(n)];
        tiles::TileOut& t = tileList[k];
        t.parent = cn.parent >= 0 ? tileOf[std::size_t(cn.parent)] : -1;
        for (int c : cn.children) t.children.push_back(std::uint32_t(tileOf[std::size_t(c)]));
        t.box = no.box;
        if (t.box.empty())  // nothing to draw: the children's boxes
            for (int c : cn.children) t.box.extend(out[std::size_t(c)].box);
        t.geometricError = error[std::size_t(n)];
        if (no.triangles > 0) t.uri = tileUri(n);
        t.level = cn.level;
        t.op = no.op;
        t.sphere = no.sphere;
        for (int b : cn.buildings) t.buildingIds.push_back(model.buildings[std::size_t(b)].id);
        t.triangles = no.triangles;
    }
    // The root transform places the local frame on the globe (ECEF, Georeference.h) or keeps it local.
    report.tileset = o.out / "tileset.json";
    const double rootError = std::max(error[std::size_t(tree.root)], out[std::size_t(tree.root)].sphere.radius);
    auto geo = georeference(model, o.frame);
    if (!geo) return geo.error();
    if (auto w = tiles::writeTilesetFile(report.tileset, tileList, geo->rootTransform, rootError); !w) return w.error();

    std::map<int, LevelStats> stats;
    for (std::size_t n = 0; n < nodeCount; ++n) {
        const NodeOut& no = out[n];
        LevelStats& s = stats[tree.nodes[n].level];
        if (s.nodes == 0) s.minError = s.maxError = error[n];
        s.level = tree.nodes[n].level;
        if (tree.nodes[n].reason.find("(k-d half)") != std::string::npos) {
            ++s.kdHalves;
            s.kdTriangles += no.triangles;
        } else {
            ++s.nodes;
            s.triangles += no.triangles;
        }
        s.bytes += no.bytes;
        s.atlasTexels += no.atlasTexels;
        s.largestAtlasSide = std::max(s.largestAtlasSide, no.atlasSide);
        s.minError = std::min(s.minError, error[n]);
        s.maxError = std::max(s.maxError, error[n]);
    }
    for (auto& [l, s] : stats) report.levels.push_back(s);
    report.nodesWritten = written;
    report.nodesResumed = resumed;
    report.boundaryEdgesInput = edgesIn, report.boundaryEdgesCollapse = edgesCollapse, report.boundaryEdgesRemove = edgesRemove;
    report.secondsMeshes = double(nsMesh.load()) * 1e-9;
    report.secondsAtlas = double(nsAtlas.load()) * 1e-9;
    report.secondsError = double(nsError.load()) * 1e-9;
    report.secondsWrite = double(nsWrite.load()) * 1e-9;
    report.secondsWall = since(wallStart);
    return report;
}

} // namespace citylod
