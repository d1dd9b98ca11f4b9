#pragma once
// Generalization operators for the upper HLOD levels (issue 6): mathematical morphology with a cube
// structuring element (seed 000 §4.1), convex hulls (seed 001 §21.3.2), and the checks every operator's
// output must pass (closed, consistently oriented).
//
// Frames and units: NodeMesh positions in metres (local frame, z up). Every operator takes closed
// 2-manifold input where the contract says so and returns closed, consistently outward-oriented triangle
// meshes with flat per-face normals and flat per-class colour patches (texture -1), which the atlas code
// draws as flat colours. Semantics and feature ids are copied from the nearest input triangle.

#include "citylod/core/Result.h"
#include "citylod/preprocess/BuildingFacts.h"
#include "citylod/preprocess/Clustering.h"
#include "citylod/preprocess/Hlod.h"

#include <cstddef>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace citylod {

// ---------------------------------------------------------------------------------------------------
// Mesh checks

struct MeshCheck {
    std::size_t boundaryEdges = 0;      // undirected edges (welded by exact position) with one triangle
    std::size_t nonManifoldEdges = 0;   // edges with more than two triangles
    std::size_t inconsistentEdges = 0;  // edges whose two triangles traverse them in the same direction
    std::size_t degenerateTriangles = 0;  // triangles with two equal (welded) corners
    bool closedAndOriented() const {
        return boundaryEdges == 0 && nonManifoldEdges == 0 && inconsistentEdges == 0 && degenerateTriangles == 0;
    }
};

// Topology of `mesh` with vertices welded by exact position.
MeshCheck checkMesh(const NodeMesh& mesh);

// Signed volume (divergence theorem), cubic metres; positive for a closed outward-oriented mesh.
double signedVolume(const NodeMesh& mesh);

// Volume intersection over union of the solids bounded by a and b, estimated on a common axis-aligned grid
// of cell size `step` (cells are counted by their centres, inside = non-zero winding number from above).
// 1 for two empty meshes. Fails when step <= 0 or the grid would exceed 200 million cells.
Result<double> volumeIoU(const NodeMesh& a, const NodeMesh& b, double step);

// ---------------------------------------------------------------------------------------------------
// Morphology (seed 000 §4.1): dilation A ⊕ E(t), erosion A ⊖ E(t), opening (A ⊖ E) ⊕ E and closing
// (A ⊕ E) ⊖ E with E(t) the axis-aligned cube of edge length t centred at the origin.

enum class MorphologyOp { Dilate, Erode, Open, Close };
enum class MorphologyBackend {
    Fast,   // dense voxel grids (one per group of nearby features) on the main horizontal axes (default)
    Exact,  // CGAL Nef polyhedra over exact rationals: the reference
};

struct MorphologyOptions {
    double t = 1.0;                        // cube edge length, metres (> 0)
    MorphologyBackend backend = MorphologyBackend::Fast;
    // Fast backend only:
    double gridStep = 0.0;                 // voxel size in metres; 0: t / 8
    bool alignToMainAxes = true;           // rotate the grid about z onto the dominant wall direction
    // Largest grid: the step coarsens until it fits (exact E(t) while step <= t/2; beyond, E is 2·step wide).
    std::size_t maxCells = 48u << 20;
};

const char* morphologyOpName(MorphologyOp op);
Result<MorphologyOp> parseMorphologyOp(const std::string& name);

// Applies `op` to the solid bounded by `mesh` (possibly several closed components, overlapping ones
// united). Fast: any mesh whose vertical rays see a consistent inside (a missing ground surface is
// tolerated); the result is the boundary of a union of voxels, coplanar voxel faces merged into polygons
// and triangulated, so right angles stay right angles in the main-axes frame. Exact: the input must pass
// checkMesh().closedAndOriented(), else InvalidInput. An operation that removes everything (erosion of a
// part thinner than t) returns an empty mesh.
Result<NodeMesh> morphology(const NodeMesh& mesh, MorphologyOp op, const MorphologyOptions& options);

// The two backends directly (morphology() dispatches on options.backend).
Result<NodeMesh> fastMorphology(const NodeMesh& mesh, MorphologyOp op, const MorphologyOptions& options);
Result<NodeMesh> exactMorphology(const NodeMesh& mesh, MorphologyOp op, double t);

// Dominant horizontal wall direction of `mesh` in radians in [0, pi/2): the area-weighted peak of the
// wall normals' azimuth modulo 90°. 0 when the mesh has no walls.
double mainAxisAngle(const NodeMesh& mesh);

// ---------------------------------------------------------------------------------------------------
// Voxel generalization (seed 001 §21.3.3): voxelize (main-axes grid, as the fast morphology), closing then
// opening by E(t), Gaussian blur of the occupancy, iso-surface at 0.5 by marching tetrahedra (closed by
// construction; see VoxelGeneralize.cpp), smooth per-vertex normals, flat class colours. No
// simplification here: the "voxel" operator QEM-simplifies to the level's budget.

struct VoxelGeneralizeOptions {
    double t = 2.0;             // cube edge, metres
    double gridStep = 0.0;      // metres; 0: t / 4
    double sigma = 1.0;         // Gaussian σ in cells (0: no blur: a voxel-faceted surface)
    std::size_t maxCells = 16u << 20;  // the step coarsens until the grid fits
};
Result<NodeMesh> voxelGeneralize(const NodeMesh& mesh, const VoxelGeneralizeOptions& options = {});

// ---------------------------------------------------------------------------------------------------
// Semantic merging (seed 000 §4.2–4.4): components of one building (walls, roof tiles, boards, ...) are
// connected when they are of one material and either touch after dilation by E(t) (masonry: dilate(A) meets
// B) or one sits in the other's concavity (mortise-and-tenon: close(A) meets B); connected groups are
// united (the union of the dilated parts eroded again, i.e. a closing of the group) and named by the lowest
// common ancestor of their members' classes in a taxonomy. Computed on one main-axes voxel grid of step
// t/8 shared by all components (simplified: the paper uses Minkowski sums and Boolean unions).

struct SemanticComponent {
    NodeMesh mesh;          // closed
    int material = -1;      // components of different materials never merge
    std::string semantic;   // class name in the taxonomy, e.g. "Tile", "WallSurface"
};

// Taxonomy: child class -> parent class. Read from JSON {"parents": {"Tile": "RoofSurface", ...}}.
struct Taxonomy {
    std::map<std::string, std::string> parent;
    // The deepest class that is an ancestor-or-self of every name; "" when they share none.
    std::string lowestCommonAncestor(const std::vector<std::string>& names) const;
};
// Errors name the file and the JSON pointer of a bad entry; a cycle is an error.
Result<Taxonomy> readTaxonomy(const std::filesystem::path& file);
Result<Taxonomy> parseTaxonomy(const std::string& json, const std::string& sourceName);

struct MergedComponent {
    NodeMesh mesh;                 // closed, consistently oriented
    std::vector<int> members;      // indices into the input components
    std::string semantic;          // lowest common ancestor of the members' classes
    int material = -1;
};

struct SemanticMergeOptions {
    double t = 0.1;                    // structuring element, metres (the joint size)
    std::size_t maxCells = 32u << 20;  // of the shared grid; larger inputs are an error
};
Result<std::vector<MergedComponent>> semanticMerge(const std::vector<SemanticComponent>& components, const Taxonomy& taxonomy,
                                                   const SemanticMergeOptions& options = {});

// ---------------------------------------------------------------------------------------------------
// Convex hull (seed 001 §21.3.2): one hull per feature id (building), or one for the whole mesh.

struct ConvexHullOptions {
    bool perFeature = true;
};
// Fails with InvalidInput when a group has fewer than 4 affinely independent points (a flat or empty
// building), naming the feature.
Result<NodeMesh> convexHulls(const NodeMesh& mesh, const ConvexHullOptions& options = {});

// ---------------------------------------------------------------------------------------------------
// Cell blocks (seed 001 §21.3.1): the road cell minus the buffered streets, extruded to the area-weighted
// mean height of its buildings; outliers (h > mean + k·σ, area-weighted σ) and landmarks stay apart.

struct CellBlockBuilding {
    int building = -1;          // caller's id (returned in CellBlockResult::apart)
    double footprintArea = 0.0; // m²
    double groundZ = 0.0;
    double height = 0.0;        // metres above groundZ
    bool landmark = false;
};

struct CellBlockOptions {
    double outlierK = 2.0;        // k of §21.3.1.4
    // Below this share of built area in the cell the block would misrepresent the cell (§21.3.1.2): no
    // block, every building stays apart.
    double minBuiltShare = 0.1;
    // When set, the block is also cut to this box (x, y): a node that holds only part of a cell.
    bool clip = false;
    glm::dvec2 clipMin{0.0}, clipMax{0.0};
};

struct CellBlockResult {
    NodeMesh block;               // closed prism(s) of the shrunken cell, flat class colours; may be empty
    std::vector<int> apart;       // buildings kept as their own meshes (outliers, landmarks, or all)
    double height = 0.0;          // block height: area-weighted mean over the aggregated buildings
    double meanAll = 0.0, sigma = 0.0;  // area-weighted mean and σ over all non-landmark buildings
    double builtShare = 0.0;      // Σ footprint area / cell area
};

// `cell`: outer ring counter-clockwise, holes clockwise (RoadCell::boundary). Roads are buffered by half
// their width (square ends) and subtracted with Clipper (integer millimetres). The block stands on the
// area-weighted mean ground of the aggregated buildings. InvalidInput for a cell without area.
Result<CellBlockResult> cellBlock(const FootprintPolygon& cell, std::span<const Road> roads,
                                  std::span<const CellBlockBuilding> buildings, const CellBlockOptions& options = {});

// ---------------------------------------------------------------------------------------------------
// Named HLOD operators (HlodOptions::operators, `citylod build --operator`). A spec is `name[:parameter]`:
//   conflate+qem      the default: union, small-triangle conflation, QEM to the budget (Operators.cpp)
//   morphology[:t]    closing of the children's union by E(t) (fast backend, grid step t/2), then QEM
//                     (post-processing of seed 000 §5) when over the level's budget; t in metres, default
//                     2^(level-1) m (1 m at level 1, 2 m at level 2, ...)
//   hull              convex hull per building (seed 001 §21.3.2)
//   voxel[:t]         voxelGeneralize (t default 2^(level-1) m, grid step t/4, σ = 1 cell), then QEM like
//                     morphology
// Every generalizing operator returns a closed, consistently oriented mesh with flat per-class colours.
//   cellblock         the node's road cell as a block (cellBlock), outliers and landmarks apart as their own
//                     QEM-simplified meshes; needs the clustering (context), and falls back to conflate+qem
//                     where a node has no road cell (the root, unbounded face, trees built without roads)
struct GeneralizeContext {
    const ClusteringResult* clustering = nullptr;  // must outlive the operators
};
Result<Operator> makeNamedOperator(const std::string& spec, int level, const HlodOptions& options,
                                   const GeneralizeContext& context = {});

// Parses a level policy "level2=morphology,level3=hull:..." (also "2=morphology") into operators by level.
// Errors name the entry and the reason (InvalidInput).
Result<std::map<int, Operator>> parseOperatorPolicy(const std::string& policy, const HlodOptions& options,
                                                    const GeneralizeContext& context = {});

// ---------------------------------------------------------------------------------------------------
// Appearance of generalized meshes: flat colours per semantic class (the choice of issue 6, documented in
// docs/architecture.md): roof, wall, ground and other. Assigns normals, patches and patchTable of `mesh`
// from its semantics; positions and indices stay.
void applyClassColours(NodeMesh& mesh);

} // namespace citylod
