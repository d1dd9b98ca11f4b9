// Roof-primitive generalization of single buildings (Kada, "Generalisation of 3D building models by cell
// decomposition and primitive instancing", seed 003): facade planes (FacadePlanes.cpp) -> ground plan cell
// decomposition (CellDecomposition.cpp) -> one roof primitive per building cell (RoofPrimitiveMatch.cpp)
// -> neighbour rules: connecting pieces, continued ridges, common heights (RoofNeighbours.cpp) -> the union
// as one closed mesh (RoofPrimitiveMesh.cpp); and the `roof` HLOD operator, which applies it
// to every building (feature id) of a node.

#include "generalize/RoofPrimitives.h"

#include "citylod/preprocess/Simplify.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace citylod {
namespace {

// Flat roofs of edge-adjacent cells whose heights differ by less than `tolerance` get one height, their
// area-weighted mean (connected groups, union-find). A height step below half the generalisation
// distance is a detail of the size the operator removes in plan; and four cells at one corner whose
// heights alternate high-low-high-low by a few centimetres (real LoD2 roofs measured part by part) would
// make two diagonal cells touch along a vertical edge, a non-manifold union.
void levelFlatNeighbours(const std::vector<std::vector<glm::dvec2>>& cells, std::vector<RoofMatch>& roofs, double tolerance) {
    const auto flat = [&](std::size_t c) { return roofs[c].flat(); };
    std::vector<std::size_t> parent(cells.size());
    for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = i;
    const auto find = [&](std::size_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    using Key = std::pair<std::pair<double, double>, std::pair<double, double>>;
    std::map<Key, std::size_t> firstCell;  // welded cells: a shared side has bit-identical corners
    for (std::size_t c = 0; c < cells.size(); ++c) {
        if (!flat(c)) continue;
        for (std::size_t k = 0; k < cells[c].size(); ++k) {
            std::pair<double, double> a{cells[c][k].x, cells[c][k].y};
            std::pair<double, double> b{cells[c][(k + 1) % cells[c].size()].x, cells[c][(k + 1) % cells[c].size()].y};
            if (b < a) std::swap(a, b);
            const auto [it, inserted] = firstCell.emplace(Key{a, b}, c);
            if (!inserted && std::abs(roofs[it->second].eaveZ - roofs[c].eaveZ) < tolerance) parent[find(c)] = find(it->second);
        }
    }
    std::map<std::size_t, std::pair<double, double>> sums;  // root -> (Σ area·h, Σ area)
    for (std::size_t c = 0; c < cells.size(); ++c) {
        if (!flat(c)) continue;
        const double area = std::abs(generalize::signedArea(cells[c]));
        auto& s = sums[find(c)];
        s.first += area * roofs[c].eaveZ;
        s.second += area;
    }
    for (std::size_t c = 0; c < cells.size(); ++c) {
        if (!flat(c)) continue;
        const auto& s = sums[find(c)];
        if (s.second > 0.0) roofs[c].eaveZ = s.first / s.second;
    }
}

// Four cells around one corner whose roofs there alternate high-low-high-low would make the two high
// ones touch along a vertical edge (four walls on one edge: not a 2-manifold). Such cells get flat roofs
// at their own mean sample height, levelled as above, and if they still alternate, one common height (the
// area-weighted mean). Returns whether anything changed.
bool flattenAlternatingCorners(const std::vector<std::vector<glm::dvec2>>& cells, std::vector<RoofMatch>& roofs,
                               const std::vector<double>& meanHeights, double tolerance) {
    std::map<std::pair<double, double>, std::vector<std::size_t>> around;
    for (std::size_t c = 0; c < cells.size(); ++c)
        for (const glm::dvec2& p : cells[c]) around[{p.x, p.y}].push_back(c);
    bool changed = false;
    for (const auto& [corner, list] : around) {
        if (list.size() != 4) continue;
        const glm::dvec2 v(corner.first, corner.second);
        std::vector<std::pair<double, std::size_t>> order;
        for (std::size_t c : list) {
            glm::dvec2 centroid(0.0);
            for (const glm::dvec2& p : cells[c]) centroid += p;
            centroid /= double(cells[c].size());
            order.emplace_back(std::atan2(centroid.y - v.y, centroid.x - v.x), c);
        }
        std::sort(order.begin(), order.end());
        double h[4];
        for (int i = 0; i < 4; ++i) h[i] = roofs[order[std::size_t(i)].second].heightAt(v);
        const bool alternating = std::min(h[0], h[2]) > std::max(h[1], h[3]) + 1e-6 || std::min(h[1], h[3]) > std::max(h[0], h[2]) + 1e-6;
        if (!alternating) continue;
        const bool alreadyFlat = std::all_of(order.begin(), order.end(), [&](const auto& o) { return roofs[o.second].wings.empty(); });
        double sum = 0.0, area = 0.0;
        for (const auto& [angle, c] : order) {
            RoofMatch& r = roofs[c];
            if (!alreadyFlat) r.eaveZ = meanHeights[c];
            r.type = RoofPrimitive::Flat;
            r.eaveEdges.clear();
            r.wings.clear();
            r.slope = 0.0;
            const double a = std::abs(generalize::signedArea(cells[c]));
            sum += a * r.eaveZ;
            area += a;
        }
        if (alreadyFlat)
            for (const auto& [angle, c] : order) roofs[c].eaveZ = sum / area;
        changed = true;
    }
    if (changed) levelFlatNeighbours(cells, roofs, tolerance);
    return changed;
}

} // namespace

Result<RoofGeneralization> roofPrimitiveGeneralize(const NodeMesh& building, const RoofPrimitiveOptions& options) {
    if (!(options.distance > 0.0) || !std::isfinite(options.distance))
        return makeError(ErrorCode::InvalidInput, "roof primitives: the generalisation distance must be a positive number of metres");
    RoofGeneralization result;
    if (building.empty()) return makeError(ErrorCode::InvalidInput, "roof primitives: the building has no triangles");
    result.groundZ = 1e300;
    for (std::uint32_t i : building.indices) result.groundZ = std::min(result.groundZ, building.positions[i].z);
    const std::uint32_t feature = building.features.empty() ? 0u : building.features[building.indices.front()];

    result.planes = facadePlanes(building, options);
    snapFacadePlanes(result.planes, options);
    result.cells = decomposeGroundPlan(building, result.planes, options);
    if (result.cells.empty())
        return makeError(ErrorCode::InvalidInput, "roof primitives: building " + std::to_string(feature) +
                                                      " has no non-vertical triangle (no ground plan)");
    std::vector<std::vector<glm::dvec2>> polygons;
    for (std::size_t c = 0; c < result.cells.size(); ++c)
        if (result.cells[c].building) {
            result.buildingCells.push_back(int(c));
            polygons.push_back(result.cells[c].polygon);
        }
    if (polygons.empty()) {
        // No cell overlaps enough (planes too few or too coarse): the ground plan's bounding rectangle
        // along the main axes, so the building is not lost.
        const double angle = mainAxisAngle(building);
        const glm::dvec2 u(std::cos(angle), std::sin(angle)), v(-u.y, u.x);
        double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
        for (std::uint32_t i : building.indices) {
            const glm::dvec2 p(building.positions[i]);
            u0 = std::min(u0, glm::dot(p, u));
            u1 = std::max(u1, glm::dot(p, u));
            v0 = std::min(v0, glm::dot(p, v));
            v1 = std::max(v1, glm::dot(p, v));
        }
        GroundCell cell;
        cell.polygon = {u0 * u + v0 * v, u1 * u + v0 * v, u1 * u + v1 * v, u0 * u + v1 * v};
        cell.overlap = 0.0;
        cell.building = true;
        result.buildingCells.push_back(int(result.cells.size()));
        result.cells.push_back(cell);
        polygons.push_back(cell.polygon);
    }
    // Corners of neighbouring cells come from separate clips: make them one position before matching,
    // so the roofs and the mesh see the same cells. Cells that vanish were slivers.
    generalize::weldCells(polygons);
    {
        std::vector<int> cellsKept;
        std::vector<std::vector<glm::dvec2>> polygonsKept;
        for (std::size_t i = 0; i < polygons.size(); ++i) {
            result.cells[std::size_t(result.buildingCells[i])].polygon = polygons[i];  // what the mesh uses
            if (polygons[i].empty()) {
                result.cells[std::size_t(result.buildingCells[i])].building = false;
                continue;
            }
            cellsKept.push_back(result.buildingCells[i]);
            polygonsKept.push_back(std::move(polygons[i]));
        }
        result.buildingCells = std::move(cellsKept);
        polygons = std::move(polygonsKept);
    }

    const double spacing = options.sampleSpacing > 0.0 ? options.sampleSpacing : std::clamp(options.distance / 4.0, 0.25, 1.0);
    std::vector<double> meanHeights;
    std::vector<std::vector<RoofSample>> cellSamples;
    for (const auto& polygon : polygons) {
        std::vector<RoofSample> samples = sampleRoof(building, polygon, spacing);
        result.roofs.push_back(matchRoofPrimitive(polygon, samples, result.groundZ, options));
        double sum = 0.0;
        for (const RoofSample& s : samples) sum += s.z;
        meanHeights.push_back(samples.empty() ? result.roofs.back().eaveZ : std::max(result.groundZ + 0.5, sum / double(samples.size())));
        cellSamples.push_back(std::move(samples));
    }
    if (options.neighbourRules) generalize::applyRoofNeighbourRules(polygons, cellSamples, result.roofs, result.groundZ, options);
    levelFlatNeighbours(polygons, result.roofs, options.distance / 2.0);
    for (int pass = 0; pass < 3; ++pass)  // own means, then common heights, then a check that none is left
        if (!flattenAlternatingCorners(polygons, result.roofs, meanHeights, options.distance / 2.0)) break;
    result.mesh = generalize::buildRoofPrimitiveMesh(polygons, result.roofs, result.groundZ, feature);
    applyClassColours(result.mesh);
    return result;
}

namespace generalize {
namespace {

// The triangles of `mesh` listed in `triangles`, with every attribute, vertices renumbered.
NodeMesh subMesh(const NodeMesh& mesh, const std::vector<std::size_t>& triangles) {
    NodeMesh out;
    out.patchTable = mesh.patchTable;
    std::map<std::uint32_t, std::uint32_t> remap;
    const auto copy = [&](std::uint32_t v) {
        const auto [it, inserted] = remap.emplace(v, std::uint32_t(out.positions.size()));
        if (inserted) {
            out.positions.push_back(mesh.positions[v]);
            out.normals.push_back(v < mesh.normals.size() ? mesh.normals[v] : glm::vec3(0, 0, 1));
            out.uvs.push_back(v < mesh.uvs.size() ? mesh.uvs[v] : glm::vec2(0.0f));
            out.features.push_back(v < mesh.features.size() ? mesh.features[v] : 0u);
            out.semantics.push_back(v < mesh.semantics.size() ? mesh.semantics[v] : SemanticClass::Other);
            out.patches.push_back(v < mesh.patches.size() ? mesh.patches[v] : 0u);
        }
        return it->second;
    };
    for (std::size_t t : triangles)
        for (int c = 0; c < 3; ++c) out.indices.push_back(copy(mesh.indices[3 * t + std::size_t(c)]));
    if (out.patchTable.empty()) out.patchTable.push_back(MeshPatch{});
    return out;
}

} // namespace

Operator roofPrimitiveOperator(double distance) {
    Operator op;
    std::ostringstream label;
    label << "roof:" << distance;
    op.name = label.str();
    op.apply = [distance](const OperatorInput& in) -> Result<NodeMesh> {
        NodeMesh all;
        for (const NodeMesh* c : in.children)
            if (c) all.append(*c);
        std::map<std::uint32_t, std::vector<std::size_t>> byFeature;
        for (std::size_t t = 0; t < all.triangleCount(); ++t)
            byFeature[all.features.empty() ? 0u : all.features[all.indices[3 * t]]].push_back(t);
        RoofPrimitiveOptions options;
        options.distance = distance;
        NodeMesh generalized, kept;
        for (const auto& [feature, triangles] : byFeature) {
            NodeMesh building = subMesh(all, triangles);
            auto roof = roofPrimitiveGeneralize(building, options);
            if (roof && !roof->mesh.empty() && checkMesh(roof->mesh).closedAndOriented()) generalized.append(roof->mesh);
            else kept.append(building);  // no ground plan, or a result that is not closed: keep the input
        }
        applyClassColours(generalized);  // one patch per class for the node
        generalized.append(kept);
        optimizeForRendering(generalized);
        return generalized;
    };
    return op;
}

} // namespace generalize
} // namespace citylod
