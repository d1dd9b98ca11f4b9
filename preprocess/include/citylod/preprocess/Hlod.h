#pragma once
// HLOD node meshes: what every node of the cluster tree draws (seed 002 §3.6–3.7).
//
//   leaf (level 0)   the building's triangulated surfaces, vertices split per surface (flat, sharp normals)
//   parent           an Operator chosen by level applied to the children's meshes; the default one is
//                    "conflate+qem": union, small-triangle conflation (Conflate.h), then QEM simplification
//                    to the level's triangle budget (Simplify.h)
//   every node       bounds (box + sphere) and a geometric error: the sampled two-sided Hausdorff distance
//                    between its mesh and the union of its leaves' meshes, made monotonic up the tree.
//
// Frames: positions are doubles in the CityModel's local frame (x east, y north, z up). The tile writer
// makes them float relative to the node centre and turns them y-up.

#include "citylod/core/Bounds.h"
#include "citylod/core/Result.h"
#include "citylod/core/Semantics.h"
#include "citylod/preprocess/CityModel.h"
#include "citylod/preprocess/Clustering.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace citylod {

// The appearance a group of vertices shares: one source texture (with the vertices' UVs) or a flat colour.
struct MeshPatch {
    int texture = -1;            // index into CityModel::textures, -1: flat colour
    glm::vec3 color{0.8f};       // linear RGB, used when untextured or when the image is missing
    // Drawn flat in the texture's mean colour: set where simplification joined corners of different source
    // surfaces into one triangle, whose UVs then come from unrelated parametrisations (stretched garbage).
    bool flatMean = false;
    // The volumetric feature of the source surface within its building (sectionFeatureOf: an index into
    // Building::volumes for rooms, wall elements, slabs, furniture; -1 for the building body). Tiles give
    // each volume its own feature id (assignTileFeatures, TileWriter.h) so caps and profiles see it alone.
    int volume = -1;
};

// An indexed triangle mesh with per-vertex attributes; every attribute vector has positions.size() entries.
struct NodeMesh {
    std::vector<glm::dvec3> positions;      // local frame, metres
    std::vector<glm::vec3> normals;         // unit, flat per face group
    std::vector<glm::vec2> uvs;             // source texture coordinates, (0,0) = image bottom-left
    std::vector<std::uint32_t> features;    // building index in CityModel::buildings
    std::vector<SemanticClass> semantics;
    std::vector<std::uint32_t> patches;     // index into patchTable
    std::vector<MeshPatch> patchTable;
    std::vector<std::uint32_t> indices;     // triangle list

    std::size_t triangleCount() const { return indices.size() / 3; }
    std::size_t vertexCount() const { return positions.size(); }
    bool empty() const { return indices.empty(); }
    Box3 bounds() const;
    // Appends `other` (indices and patches renumbered).
    void append(const NodeMesh& other);
    // Drops vertices no triangle uses, keeping order.
    void compact();
};

// The leaf mesh of one building: one vertex per ring vertex of each triangulated surface, the surface's
// Newell normal, its UVs and texture (or its material's colour; a default colour per semantic class without
// one), feature id = buildingIndex. Surfaces without triangles are skipped.
NodeMesh buildingMesh(const CityModel& model, std::size_t buildingIndex);

// Undirected edges (between vertices welded by exact position) used by exactly one triangle: 0 for a closed
// mesh. Used to compare conflation modes (cross-section caps need closed volumes).
std::size_t boundaryEdgeCount(const NodeMesh& mesh);

// Bounding sphere: centre of the box, radius = farthest vertex (tighter than the box's corner radius).
Sphere boundingSphere(const NodeMesh& mesh);

// Sampled two-sided Hausdorff distance between the triangle sets of a and b, in metres: up to `samples`
// area-weighted points on each (plus their vertices) against the nearest point of the other, found through
// a uniform grid. Deterministic in `seed`. An empty mesh against a non-empty one gives the other's box
// diagonal; two empty meshes give 0.
double sampledHausdorff(const NodeMesh& a, const NodeMesh& b, std::size_t samples = 2048, std::uint64_t seed = 1);

// ---------------------------------------------------------------------------------------------------
// Operators: the hook generalization operators (morphology, cell blocks, hulls, ...) plug into by level.

struct OperatorInput {
    int level = 0;                                  // the node's level
    std::span<const NodeMesh* const> children;      // children's meshes (already built)
    const CityModel* model = nullptr;
    std::vector<int> buildings;                     // every building below the node
};

struct Operator {
    std::string name;  // written to the tile's extras.citylod.operator
    std::function<Result<NodeMesh>(const OperatorInput&)> apply;
};

struct HlodOptions {
    double conflationDelta = 0.2;      // Δs = δ · mean triangle area (seed 002 eq. 6)
    bool crackFreeConflation = true;   // false: the paper's plain removal (leaves cracks)
    // A parent keeps at most budgetRatio × (its children's triangles); QEM simplification runs when the
    // conflation alone does not get there.
    double budgetRatio = 0.5;
    // Largest QEM error, relative to the node's extent (meshoptimizer's target_error).
    double maxSimplifyError = 0.02;
    bool lockBorders = true;           // meshopt_SimplifyLockBorder: open borders stay where they are
    std::size_t errorSamples = 2048;   // Hausdorff sample points per side
    // Most triangles a parent keeps (0: no bound); beyond it the default operator leaves out its smallest
    // buildings (FeatureBudget.h). `citylod build` sets it from tau: nodeTriangleCap(tau).
    std::size_t maxNodeTriangles = 0;
    // Operators by level; levels not listed use defaultOperator(options).
    std::map<int, Operator> operators;
};

// The default parent operator "conflate+qem" with the given options.
Operator defaultOperator(const HlodOptions& options);

} // namespace citylod
