// The `semantic` HLOD operator: semantic relationships and merging of Zhao et al., "Mathematical
// morphology-based generalization of complex 3D building models incorporating semantic relationships"
// (seed 000): components (§3.1), connectivity graph and merging (§4.2–4.3, SemanticMerge.cpp), semantic
// update to the lowest common ancestor in a taxonomy (§4.4), then the post-processing of §4.3: closing at
// the same scale parameter, then QEM.
//
// Choices, stated (the paper works on one building's hand-modelled parts; a city model gives less):
//   component  a piece of the node's mesh joined by two-triangle edges (and, at edges of more triangles,
//              by one feature) that bounds solids (boundsSolids: every edge traversed equally often both
//              ways, T-junctions allowed): a building solid, its BuildingParts sharing wall faces, a ledge
//              or chimney box, or a part merged at the level below. Open pieces (single surfaces, broken
//              solids) cannot be voxelized as solids and are copied unchanged. A group of surfaces of one
//              class is not a component: in LoD2 data the walls or the roof alone are open shells.
//   class      the LCA of the piece's surface classes (walls + roof + ground -> BuildingPart).
//   material   the CityModel appearance of the piece's building (its largest feature by area): each wall
//              surface counts by its material, or by its texture when it has no material, and the one
//              covering the largest wall area wins; none (-1) without either. Walls, not roofs or glass,
//              because they are what one building's shell is mostly made of and what tells row
//              houses of one style (one facade material) from their neighbours of another; textures and
//              materials both count because generated districts and textured LoD2 carry one or the other.
//              Untextured data without materials (Zurich LoD2) is one material: everything may merge.
//   grid       the morphology operator's step t/2 by default, coarsened per group of nearby components
//              until it fits the cell budget (coarse nodes over large blocks): E(t) is then approximated.

#include "generalize/SemanticOperator.h"
#include "generalize/SemanticPieces.h"

#include "citylod/preprocess/Simplify.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <sstream>

namespace citylod {
namespace {

using generalize::boundsSolids;
using generalize::edgeConnectedPieces;
using generalize::subMesh;

constexpr const char* kDefaultTaxonomy = R"({"parents": {
  "GroundSurface": "BuildingPart", "WallSurface": "BuildingPart", "RoofSurface": "BuildingPart",
  "ClosureSurface": "BuildingPart", "OuterFloorSurface": "BuildingPart", "OuterCeilingSurface": "BuildingPart",
  "Window": "Opening", "Door": "Opening", "Opening": "WallSurface",
  "InteriorWallSurface": "Room", "FloorSurface": "Room", "CeilingSurface": "Room", "Room": "Building",
  "BuildingInstallation": "Building", "BuildingPart": "Building",
  "Building": "CityObject", "TINRelief": "CityObject", "Road": "CityObject", "Other": "CityObject"}})";


struct Component {
    NodeMesh mesh;
    int material = -1;
    std::string semantic;
    Box3 box;
};

Component describe(NodeMesh mesh, const std::function<int(std::uint32_t)>& materialOf, const Taxonomy& taxonomy) {
    Component c;
    std::map<std::uint32_t, double> area;
    std::set<SemanticClass> classes;
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t v = mesh.indices[t];
        const glm::dvec3 a = mesh.positions[v];
        area[v < mesh.features.size() ? mesh.features[v] : 0u] +=
            0.5 * glm::length(glm::cross(mesh.positions[mesh.indices[t + 1]] - a, mesh.positions[mesh.indices[t + 2]] - a));
        classes.insert(v < mesh.semantics.size() ? mesh.semantics[v] : SemanticClass::Other);
    }
    const auto largest = std::max_element(area.begin(), area.end(), [](const auto& l, const auto& r) { return l.second < r.second; });
    c.material = largest == area.end() || !materialOf ? -1 : materialOf(largest->first);
    std::vector<std::string> names;
    for (SemanticClass s : classes) names.push_back(taxonomyName(s));
    c.semantic = taxonomy.lowestCommonAncestor(names);
    c.box = mesh.bounds();
    c.mesh = std::move(mesh);
    return c;
}

// QEM to `budget` (at least 12 triangles); meshoptimizer's collapses do not promise a closed result, so the
// target doubles until the result is closed, up to the unsimplified mesh (the morphology operator's rule).
NodeMesh simplifyClosed(NodeMesh mesh, std::size_t budget, double maxError) {
    for (std::size_t target = std::max<std::size_t>(budget, 12); target < mesh.triangleCount(); target *= 2) {
        SimplifyOptions so;
        so.targetTriangles = target;
        so.maxRelativeError = maxError;
        so.lockBorders = true;
        so.perFeature = false;
        NodeMesh simplified = simplifyMesh(mesh, so).mesh;
        if (checkMesh(simplified).closedAndOriented()) return simplified;
    }
    return mesh;
}

// Grid step for a group: `base`, coarsened by 1.25x until cells x members fits `maxCells` (the rotated
// frame's horizontal extent is bounded by the box's diagonal).
double groupStep(const Box3& box, std::size_t members, double t, double base, std::size_t maxCells) {
    const glm::dvec3 d = box.max - box.min;
    const double horizontal = std::hypot(d.x, d.y);
    double step = base;
    for (int i = 0; i < 200; ++i, step *= 1.25) {
        const int r = std::max(1, int(std::lround(t / (2.0 * step))));
        const double pad = 2.0 * (2 * r + 1) + 2.0;
        const double h = horizontal / step + pad, z = d.z / step + pad;
        if (h * h * z * double(members) <= double(maxCells)) break;
    }
    return step;
}

} // namespace

const Taxonomy& defaultTaxonomy() {
    static const Taxonomy t = [] {
        auto parsed = parseTaxonomy(kDefaultTaxonomy, "the default taxonomy");
        return parsed ? *parsed : Taxonomy{};  // a constant that parses (SemanticOperator.DefaultTaxonomyJoins...)
    }();
    return t;
}

std::string taxonomyName(SemanticClass c) {
    switch (c) {
    case SemanticClass::Ground: return "GroundSurface";
    case SemanticClass::Wall: return "WallSurface";
    case SemanticClass::Roof: return "RoofSurface";
    case SemanticClass::Closure: return "ClosureSurface";
    case SemanticClass::Window: return "Window";
    case SemanticClass::Door: return "Door";
    case SemanticClass::Room: return "Room";
    case SemanticClass::InteriorWall: return "InteriorWallSurface";
    case SemanticClass::Floor: return "FloorSurface";
    case SemanticClass::Ceiling: return "CeilingSurface";
    case SemanticClass::Installation: return "BuildingInstallation";
    case SemanticClass::Terrain: return "TINRelief";
    case SemanticClass::Road: return "Road";
    case SemanticClass::OuterFloor: return "OuterFloorSurface";
    case SemanticClass::OuterCeiling: return "OuterCeilingSurface";
    case SemanticClass::Other: break;
    }
    return "Other";
}

Result<SemanticGeneralization> semanticGeneralize(const NodeMesh& mesh, const std::function<int(std::uint32_t)>& materialOf,
                                                  const Taxonomy& taxonomy, const SemanticGeneralizeOptions& options) {
    if (!(options.t > 0.0) || !std::isfinite(options.t))
        return makeError(ErrorCode::InvalidInput, "semantic generalization: t must be a positive number of metres");
    SemanticGeneralization out;
    NodeMesh kept;
    std::vector<Component> components;
    // Pieces that bound no solid alone are tried again together with the other such pieces of their feature
    // (parts of one building glued only through T-junctions share no edge).
    std::map<std::uint32_t, std::vector<std::size_t>> openByFeature;
    for (const auto& triangles : edgeConnectedPieces(mesh)) {
        NodeMesh piece = subMesh(mesh, triangles);
        if (boundsSolids(piece)) components.push_back(describe(std::move(piece), materialOf, taxonomy));
        else {
            const std::uint32_t v = mesh.indices[3 * triangles.front()];
            auto& list = openByFeature[v < mesh.features.size() ? mesh.features[v] : 0u];
            list.insert(list.end(), triangles.begin(), triangles.end());
        }
    }
    for (auto& [feature, triangles] : openByFeature) {
        std::sort(triangles.begin(), triangles.end());
        NodeMesh piece = subMesh(mesh, triangles);
        if (boundsSolids(piece)) components.push_back(describe(std::move(piece), materialOf, taxonomy));
        else {
            kept.append(piece);
            ++out.keptOpen;
        }
    }
    out.components = components.size();

    // Candidate groups: same material and boxes closer than t (two parts dilated by E(t) then overlap), so
    // components in different groups can never be connected in the graph of §4.2.
    std::vector<std::size_t> order(components.size()), parent(components.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = parent[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t l, std::size_t r) {
        return std::pair(components[l].material, components[l].box.min.x) < std::pair(components[r].material, components[r].box.min.x);
    });
    const auto find = [&](std::size_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    for (std::size_t a = 0; a < order.size(); ++a) {
        const Component& p = components[order[a]];
        for (std::size_t b = a + 1; b < order.size(); ++b) {
            const Component& q = components[order[b]];
            if (q.material != p.material || q.box.min.x > p.box.max.x + options.t) break;
            if (q.box.min.y <= p.box.max.y + options.t && p.box.min.y <= q.box.max.y + options.t &&
                q.box.min.z <= p.box.max.z + options.t && p.box.min.z <= q.box.max.z + options.t)
                parent[find(order[a])] = find(order[b]);
        }
    }
    std::map<std::size_t, std::vector<std::size_t>> groups;  // ordered by root: deterministic
    for (std::size_t i = 0; i < components.size(); ++i) groups[find(i)].push_back(i);

    const double base = options.gridStep > 0.0 ? options.gridStep : options.t / 2.0;
    for (const auto& [root, members] : groups) {
        std::vector<SemanticComponent> input;
        Box3 box = components[members.front()].box;
        for (std::size_t m : members) {
            input.push_back({components[m].mesh, components[m].material, components[m].semantic});
            box.min = glm::min(box.min, components[m].box.min);
            box.max = glm::max(box.max, components[m].box.max);
        }
        SemanticMergeOptions mo;
        mo.t = options.t;
        mo.gridStep = groupStep(box, members.size(), options.t, base, options.maxCells);
        mo.closeSingles = true;
        mo.maxCells = options.maxCells;
        auto merged = semanticMerge(input, taxonomy, mo);
        const auto keepInput = [&](const std::vector<int>& which) {
            for (int i : which) kept.append(input[std::size_t(i)].mesh);
            ++out.fallbackGroups;
        };
        if (!merged) {
            std::vector<int> all(input.size());
            for (std::size_t i = 0; i < all.size(); ++i) all[i] = int(i);
            keepInput(all);
            continue;
        }
        for (MergedComponent& part : *merged) {
            std::size_t inputTriangles = 0;
            for (int i : part.members) inputTriangles += input[std::size_t(i)].mesh.triangleCount();
            NodeMesh simplified =
                simplifyClosed(std::move(part.mesh), std::size_t(std::floor(options.budgetRatio * double(inputTriangles))), options.maxSimplifyError);
            if (simplified.empty() || !checkMesh(simplified).closedAndOriented()) {
                keepInput(part.members);
                continue;
            }
            bool unchanged = false;
            if (part.members.size() == 1 && simplified.triangleCount() >= inputTriangles) {
                // Nothing merged and the closing removed no detail worth its voxel staircase (pitched roofs
                // on the grid cost more triangles than QEM can take back while staying closed): the part
                // keeps its input, which is closed and simpler, and gets the same QEM post-processing.
                simplified = simplifyClosed(input[std::size_t(part.members.front())].mesh,
                                            std::size_t(std::floor(options.budgetRatio * double(inputTriangles))), options.maxSimplifyError);
                ++out.unchangedSingles;
                unchanged = true;
            }
            // §4.4 on the tile's per-vertex classes: a surface-level ancestor names every triangle of a
            // generalized part (an input kept as it was keeps its classes and its own appearance).
            if (!unchanged) {
                if (const auto cls = semanticClassFromName(part.semantic))
                    std::fill(simplified.semantics.begin(), simplified.semantics.end(), *cls);
                applyClassColours(simplified);
            }
            SemanticPart sp;
            sp.semantic = part.semantic;
            sp.material = part.material;
            sp.members = part.members.size();
            sp.firstTriangle = out.mesh.triangleCount();
            sp.triangleCount = simplified.triangleCount();
            out.mesh.append(simplified);
            out.parts.push_back(std::move(sp));
        }
    }
    out.mesh.append(kept);
    return out;
}

namespace generalize {

Operator semanticOperator(double t, const Taxonomy& taxonomy, const HlodOptions& options) {
    Operator op;
    std::ostringstream label;
    label << "semantic:" << t;
    op.name = label.str();
    const auto shared = std::make_shared<const Taxonomy>(taxonomy);
    op.apply = [t, shared, options](const OperatorInput& in) -> Result<NodeMesh> {
        NodeMesh all;
        for (const NodeMesh* c : in.children)
            if (c) all.append(*c);
        const CityModel* model = in.model;
        std::map<std::uint32_t, int> cache;
        const auto materialOf = [model, &cache](std::uint32_t feature) {
            if (!model || feature >= model->buildings.size()) return -1;
            const auto [it, added] = cache.emplace(feature, -1);
            if (!added) return it->second;
            // Largest wall area per material (>= 0) and per texture (encoded -2 - texture).
            std::map<int, double> byKey;
            for (const Surface& s : model->buildings[feature].surfaces) {
                if (s.semantic != SemanticClass::Wall || s.rings.empty() || (s.material < 0 && s.texture < 0)) continue;
                glm::dvec3 normal(0.0);  // Newell: twice the outer ring's vector area
                const auto& ring = s.rings[0];
                for (std::size_t i = 0; i < ring.size(); ++i) normal += glm::cross(ring[i], ring[(i + 1) % ring.size()]);
                byKey[s.material >= 0 ? s.material : -2 - s.texture] += 0.5 * glm::length(normal);
            }
            double best = 0.0;
            for (const auto& [key, area] : byKey)
                if (area > best) best = area, it->second = key;
            return it->second;
        };
        SemanticGeneralizeOptions so;
        so.t = t;
        so.budgetRatio = options.budgetRatio;
        so.maxSimplifyError = options.maxSimplifyError;
        auto result = semanticGeneralize(all, materialOf, *shared, so);
        if (!result) return result.error();
        std::size_t merged = 0;
        for (const SemanticPart& p : result->parts) merged += p.members > 1 ? p.members : 0;
        spdlog::debug("semantic:{} level {}: {} closed components -> {} parts ({} components merged), {} open pieces kept, "
                      "{} groups kept as input, {} singles unchanged, {} -> {} triangles",
                      t, in.level, result->components, result->parts.size(), merged, result->keptOpen, result->fallbackGroups,
                      result->unchangedSingles,
                      all.triangleCount(), result->mesh.triangleCount());
        optimizeForRendering(result->mesh);
        return std::move(result->mesh);
    };
    return op;
}

} // namespace generalize
} // namespace citylod
