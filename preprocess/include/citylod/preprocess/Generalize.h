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
#include <cstdint>
#include <filesystem>
#include <functional>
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
    // Grid step in metres; 0: t / 8. A coarser step approximates E(t) by max(1, round(t / (2 step))) cells on
    // every side (the `semantic` operator coarsens large groups to fit maxCells).
    double gridStep = 0.0;
    // Also close components that merge with nothing (the feature elimination of §4.3 and the post-processing
    // closing of §4.3's last paragraph: grooves and holes narrower than t are filled in every part).
    bool closeSingles = false;
    std::size_t maxCells = 32u << 20;  // of the shared grid times the components; larger inputs are an error
};
Result<std::vector<MergedComponent>> semanticMerge(const std::vector<SemanticComponent>& components, const Taxonomy& taxonomy,
                                                   const SemanticMergeOptions& options = {});

// The taxonomy the `semantic` operator uses unless `citylod build --taxonomy FILE` gives one (CityGML
// classes): GroundSurface, WallSurface, RoofSurface, ClosureSurface, OuterFloorSurface, OuterCeilingSurface
// -> BuildingPart -> Building -> CityObject; Window, Door -> Opening -> WallSurface; InteriorWallSurface,
// FloorSurface, CeilingSurface -> Room -> Building; BuildingInstallation -> Building; TINRelief, Road, Other
// -> CityObject.
const Taxonomy& defaultTaxonomy();
// The taxonomy (CityGML) name of a surface class: "WallSurface", "Window", "BuildingInstallation", "Other", ...
std::string taxonomyName(SemanticClass c);

// Semantic generalization of one node's mesh (the `semantic` operator, seed 000 §4.2–4.4 plus the closing
// and QEM post-processing):
//   components  the mesh is cut into pieces joined by edges of exactly two triangles (corners welded by exact
//               position; at an edge of more triangles only triangles of one feature join, so touching
//               buildings stay apart); a piece that bounds solids (every edge traversed as often one way as
//               the other, or the unbalanced ones cancelling along their lines (T-junctions), positive
//               volume: a closed mesh, BuildingParts sharing wall faces) is a component (pieces that fail
//               are retried as the union of their feature's failing pieces), named by the lowest common ancestor of its triangles' classes (taxonomyName),
//               with the material materialOf(feature) of its largest feature (by area)
//   merging     same-material components whose boxes come closer than t are grouped; each group goes
//               through semanticMerge (closeSingles) on a grid of step gridStep, coarsened until cells x
//               components fit maxCells; every merged part is QEM-simplified to budgetRatio x its members'
//               triangles (the target doubled until the result is closed, as the morphology operator does)
//   classes     a part whose LCA is a surface class (semanticClassFromName) gets it on every vertex; above
//               the surface level (BuildingPart, Building, Opening) each triangle keeps the class of its
//               nearest input triangle, so roofs stay roofs in the tile's _SEMANTIC attribute
//   fallbacks   (counted) pieces that bound no solid are copied unchanged (keptOpen); a group whose merge
//               fails, or a part that comes out empty or not closed, keeps its input pieces
//               (fallbackGroups); a part of one component (nothing merged) whose closed result has at least
//               its input's triangles keeps its input, QEM-simplified the same way (unchangedSingles: voxel
//               staircases on pitched roofs would add detail, not remove it)
// So every merged part is closed, and the output is closed wherever the input was. InvalidInput when t <= 0.
struct SemanticGeneralizeOptions {
    double t = 1.0;                    // structuring element E(t), metres
    // Voxel size, metres; 0: t / 2, as the morphology operator (E(t) then reaches exactly one cell; finer
    // steps cost cells and staircase triangles on pitched roofs that QEM must remove again).
    double gridStep = 0.0;
    std::size_t maxCells = 16u << 20;  // per group: grid cells x components
    double budgetRatio = 0.5;          // QEM target per merged part, of its members' input triangles
    double maxSimplifyError = 0.02;    // meshoptimizer target_error (relative)
};
struct SemanticPart {
    std::string semantic;              // LCA of the members' classes ("" when the taxonomy joins none)
    int material = -1;
    std::size_t members = 0;           // input components merged into it
    std::size_t firstTriangle = 0, triangleCount = 0;  // its triangles in SemanticGeneralization::mesh
};
struct SemanticGeneralization {
    NodeMesh mesh;                     // the generalized parts first (in `parts` order), then the kept pieces
    std::vector<SemanticPart> parts;
    std::size_t components = 0;        // input pieces that bound solids
    std::size_t keptOpen = 0;          // input pieces copied unchanged because they bound none
    std::size_t fallbackGroups = 0;    // groups kept as their input
    std::size_t unchangedSingles = 0;  // parts of one component whose result was not simpler: input kept
};
Result<SemanticGeneralization> semanticGeneralize(const NodeMesh& mesh, const std::function<int(std::uint32_t feature)>& materialOf,
                                                  const Taxonomy& taxonomy, const SemanticGeneralizeOptions& options = {});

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
// Footprint aggregation: neighbouring buildings of similar height become one prism over the closing of
// their footprints, the 2D route to 3D building groups (He et al., ref. [21] of seed 002, which turns the
// 3D generalization of a group into one of its footprints; the grouping is seed 002 §3.5's Gestalt
// proximity and similarity, the height rule seed 001 §21.3.1.2's area-weighted mean). Where per-building
// simplification stops at a box per building, this goes below it: a row of ten 12-triangle boxes becomes
// one prism of a few dozen triangles.
//   1. pairs: two buildings are neighbours when their footprints are at most `distance` apart (exact
//      polygon distance, 0 when they overlap or touch), or the caller's pairs (the proximity graph)
//   2. groups: pairs in order of increasing gap join their groups (union-find) as long as the heights of
//      the joined group span at most max(distance, heightTolerance × its tallest height), so a tower never
//      joins the houses beside it, and a chain of small height steps cannot drift from 5 m to 20 m
//   3. outline: the union of the group's footprints closed by `distance` (offset by +distance/2, union,
//      offset by -distance/2, mitred corners): gaps and notches narrower than `distance` are filled,
//      nothing is removed; then every ring is simplified by Douglas–Peucker within `tolerance` (a ring
//      that would lose more than half its area stays as it was) and cleaned by a union
//   4. prism: from the group's lowest ground up to the area-weighted mean of its members' tops
// Landmarks and buildings without a footprint are returned in `apart` for the caller to keep.
struct AggregateBuilding {
    int building = -1;                       // caller's id (returned in groups and apart)
    std::vector<FootprintPolygon> footprint; // outers counter-clockwise, holes clockwise (BuildingFacts)
    double groundZ = 0.0;
    double height = 0.0;                     // metres above groundZ
    bool landmark = false;
};

// A neighbour pair given by the caller (indices into the buildings span, gap in metres), e.g. from the
// proximity graph (ProximityGraph.h), which already knows the gaps and never bridges a road.
struct AggregatePair {
    std::size_t a = 0, b = 0;
    double gap = 0.0;
};

struct AggregateOptions {
    double distance = 2.0;          // metres (> 0): gaps narrower than this are closed
    double tolerance = -1.0;        // metres: Douglas–Peucker tolerance of the outlines; < 0: distance / 2
    double heightTolerance = 0.25;  // share of a group's tallest height its heights may span (>= 0)
};

struct AggregateResult {
    // Closed, consistently oriented prisms with Roof / Wall / Ground semantics and flat class colours. Each
    // group's triangles carry the feature id of its member with the largest footprint.
    NodeMesh mesh;
    std::vector<std::vector<int>> groups;  // the members of each group that produced a prism, largest first
    std::vector<int> apart;                // landmarks and buildings without a usable footprint
};

// Step 1 finds the pairs itself: a sweep over the footprints' boxes, exact distances for boxes within
// `distance` (cost grows with the buildings each box meets within `distance`: fine for a block, not for a
// whole district at a large distance). With `pairs` it uses those instead (pairs with a gap above
// `distance`, out-of-range or self pairs are ignored). Then one Clipper offset and union per group.
// InvalidInput when distance is not a positive finite number or heightTolerance is negative.
Result<AggregateResult> aggregateFootprints(std::span<const AggregateBuilding> buildings, const AggregateOptions& options = {});
Result<AggregateResult> aggregateFootprints(std::span<const AggregateBuilding> buildings, std::span<const AggregatePair> pairs,
                                            const AggregateOptions& options = {});

// ---------------------------------------------------------------------------------------------------
// Roof primitives (seed 003, Kada: cell decomposition and primitive instancing) for single buildings:
//   1. facade planes (§4.3): wall elements (coplanar facade triangles) are merged greedily into buffers
//      no thicker than the generalisation distance g; each buffer gives the averaged plane of its parallel
//      members, weighted by area; planes whose importance (m² of parallel members) is below g² are dropped
//   2. snapping (§4.3): in order of importance, a plane within 30° of a more important one is made parallel
//      to it, within 10° of its normal plus 90° rectangular to it (rotated about its members' centroid);
//      a plane then parallel to and closer than g to a more important one is dropped
//   3. cell decomposition (§4.4): a box twice the footprint's box is cut by every plane into convex cells;
//      a cell is a building cell when at least 50 % of its area lies inside the ground plan
//   4. primitive matching (§6.2): per building cell, flat, shed (rising from any edge), gabled (quads: ridge
//      between two opposite edges) and hipped (equal slopes from every edge) are fitted to roof samples
//      (height and normal of the top surface on a grid); the shape with the highest share of samples whose
//      normal is within 10° of the primitive's wins; near ties (within 5 %) go to the lower RMS height error
//      and, within 5 cm of it, to the simpler shape
//   5. the union of the cells' prisms under their roofs as one closed, consistently oriented mesh; flat
//      neighbours closer in height than g/2 are levelled to their area-weighted mean, and four cells whose
//      roofs alternate high-low-high-low at a corner become flat at one height (else the two high cells
//      would touch along a vertical edge, which is not a 2-manifold)
// Simplified, stated: the parameters of a primitive (eave height, slope) are fitted by least squares, not
// searched exhaustively; buffers grow from the most important element one element at a time; the overlap
// is exact (Clipper), the roof comparison sampled.
//   4b. neighbour rules (§6.2-6.3, RoofNeighbours.cpp): a quadrilateral cell into which the ridges of two
//      or more similar wings enter (L corner, T, cross) is offered connecting pieces (every wing continued
//      into it, ending in a gable or a hip) and keeps one when it matches its samples better; chains of
//      wing cells along one ridge (same eave lines, eaves within g/2, pitch within 10°) become one roof
//      with one ridge, hipped or gabled at its free ends, open where it meets a connecting piece; each
//      connected roof then gets one eave height and slope (least squares over all its samples), so ridges
//      meet. Multiple primitive matching by joining cells (§6.3's exhaustive search) and typification
//      (§6.4) are not implemented; height steps between unrelated cells become walls.

struct RoofPrimitiveOptions {
    double distance = 2.0;            // generalisation distance g, metres (> 0)
    double parallelDegrees = 30.0;    // §4.3: snap to parallel below this angle
    double rightAngleDegrees = 10.0;  // §4.3: snap to a right angle within this of 90°
    double facadeTiltDegrees = 10.0;  // a triangle whose normal is within this of horizontal is a facade element
    double overlap = 0.5;             // §4.4: building cell when this share of it lies in the ground plan
    double slopeDegrees = 10.0;       // §6.2: a sample agrees with a primitive when the normals differ less
    double sampleSpacing = 0.0;       // roof samples, metres; 0: clamp(g / 4, 0.25 m, 1 m)
    bool neighbourRules = true;       // step 4b: connecting pieces, continued ridges, common heights
};

struct FacadePlane {
    glm::dvec2 normal{1.0, 0.0};  // unit, horizontal (the plane is vertical)
    double offset = 0.0;          // the plane: dot(normal, p) = offset, metres
    glm::dvec2 centroid{0.0};     // area-weighted centroid of the parallel facade elements in its buffer
    double importance = 0.0;      // m² of those elements
};

// Steps 1 (facadePlanes, most important first) and 2 (snapFacadePlanes, in place). Both need g > 0.
std::vector<FacadePlane> facadePlanes(const NodeMesh& building, const RoofPrimitiveOptions& options = {});
void snapFacadePlanes(std::vector<FacadePlane>& planes, const RoofPrimitiveOptions& options = {});

struct GroundCell {
    std::vector<glm::dvec2> polygon;  // convex, counter-clockwise seen from above, metres
    double overlap = 0.0;             // area(cell ∩ ground plan) / area(cell)
    bool building = false;            // overlap >= options.overlap
};

// Step 3. The ground plan is the union of the building's non-vertical triangles projected on z = 0.
// Empty when the building has no such triangles.
std::vector<GroundCell> decomposeGroundPlan(const NodeMesh& building, std::span<const FacadePlane> planes,
                                            const RoofPrimitiveOptions& options = {});

// Connecting: the junction piece of two or more gabled / hipped wings (seed 003 Fig. 11's connecting
// elements: L corner, T, cross), whose wings continue the neighbours' gable profiles into the cell.
enum class RoofPrimitive : std::uint8_t { Flat, Shed, Gabled, Hipped, Connecting };
const char* roofPrimitiveName(RoofPrimitive primitive);  // "flat", "shed", "gabled", "hipped", "connecting"

// A vertical eave plane of a roof: dot(n, p) = c, n unit and pointing under the roof, so eval(p) is the
// horizontal distance from the eave line, metres, positive on the roof's side.
struct RoofLine {
    glm::dvec2 n{1.0, 0.0};
    double c = 0.0;
    double eval(glm::dvec2 p) const { return n.x * p.x + n.y * p.y - c; }
};

struct RoofSample {
    glm::dvec2 position{0.0};
    double z = 0.0;                 // height of the top surface there
    glm::dvec3 normal{0, 0, 1};     // its unit normal, pointing up
};

// Top surface of `building` on a grid of `spacing` metres aligned with the cell's longest edge, at the
// grid points inside `cell` (convex, counter-clockwise) that some non-vertical triangle covers.
std::vector<RoofSample> sampleRoof(const NodeMesh& building, std::span<const glm::dvec2> cell, double spacing);

struct RoofMatch {
    RoofPrimitive type = RoofPrimitive::Flat;
    // The cell edges the roof rises from (edge i runs from polygon[i] to polygon[i+1]): none (flat), one
    // (shed), two opposite ones (gabled) or all (hipped); after the neighbour rules the cell edges that lie
    // on an eave line of `wings` (a connecting piece: the edges its wings run along).
    std::vector<int> eaveEdges;
    // The geometry: the roof height at p is eaveZ + slope · max(0, max over wings of min over the wing's
    // lines of line.eval(p)). A per-cell primitive has one wing, the lines of its eave edges; a wing
    // continued over neighbouring cells keeps the lines of the whole run (one ridge); a connecting piece has
    // one wing per neighbour whose ridge enters it. Flat: no wings.
    std::vector<std::vector<RoofLine>> wings;
    double eaveZ = 0.0;        // absolute height of the eaves, metres
    double slope = 0.0;        // rise per metre (tan of the pitch), >= 0
    double slopeScore = 0.0;   // share of samples within slopeDegrees of the primitive's normal
    double rmsHeight = 0.0;    // RMS height difference over the samples, metres
    bool flat() const { return wings.empty() || slope == 0.0; }
    double heightAt(glm::dvec2 p) const;
};

// Step 4 for one cell. Without samples the cell gets a flat roof at groundZ + 3 m (score 0). Eaves stay at
// least 0.5 m above groundZ.
RoofMatch matchRoofPrimitive(std::span<const glm::dvec2> cell, std::span<const RoofSample> samples, double groundZ,
                             const RoofPrimitiveOptions& options = {});

struct RoofGeneralization {
    NodeMesh mesh;                   // closed, consistently outward oriented; Wall / Roof / Ground classes
    std::vector<FacadePlane> planes; // after snapping
    std::vector<GroundCell> cells;   // the whole decomposition
    std::vector<int> buildingCells;  // indices into cells
    std::vector<RoofMatch> roofs;    // one per building cell
    double groundZ = 0.0;            // lowest vertex of the input
};

// Steps 1-5 for one building (every triangle of `building`; the output's feature id is its first
// vertex's). InvalidInput when g <= 0 or the building has no non-vertical triangle; a building whose
// decomposition keeps no cell falls back to one cell, its ground plan's bounding rectangle along its main
// axes.
Result<RoofGeneralization> roofPrimitiveGeneralize(const NodeMesh& building, const RoofPrimitiveOptions& options = {});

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
//   roof[:g]          roof primitives per building (roofPrimitiveGeneralize, feature ids split the children's
//                     union into buildings), g default 2^level m; a building whose result is not closed keeps
//                     its input triangles
//   aggregate[:p]     footprint aggregation (aggregateFootprints) of the node's buildings, closing distance
//                     p pixels at the node's largest display size: p · (diagonal of the buildings' box) /
//                     (tau · (1 + hysteresis)), p default 1, so only gaps below about a pixel close; needs
//                     the clustering (footprints, heights, landmarks); landmarks stay apart as their own
//                     QEM-simplified meshes; the pixel bound (maxNodeTriangles) applies as in conflate+qem
//   semantic[:t]      semantic merging (semanticGeneralize) of the children's union, t default 2^(level-1) m;
//                     material = the CityModel material of each building's walls (largest wall area; its wall
//                     texture when it has none), taxonomy GeneralizeContext::taxonomy or defaultTaxonomy()
struct GeneralizeContext {
    const ClusteringResult* clustering = nullptr;  // must outlive the operators
    // Appearance of the generalized meshes: true (the default, chosen by measurement in docs/benchmarks.md)
    // projects the children's textures onto every operator's output (projectAppearance); false keeps the flat
    // per-class colours (applyClassColours). `citylod build --generalized-appearance projected|class`.
    bool projectTextures = true;
    // Taxonomy of the `semantic` operator (copied into it); null: defaultTaxonomy().
    const Taxonomy* taxonomy = nullptr;
    // The runtime's pixel threshold the tree is built for (projected diameter, px) and its hysteresis: a
    // node is drawn at most tau·(1 + hysteresis) pixels across, which sets what a pixel is worth there
    // (the `aggregate` operator's closing distance). `citylod build --tau`.
    double tau = 120.0;
    double hysteresis = 0.1;
};
Result<Operator> makeNamedOperator(const std::string& spec, int level, const HlodOptions& options,
                                   const GeneralizeContext& context = {});

// Parses a level policy "level2=morphology,level3=hull:..." (also "2=morphology") into operators by level.
// One entry may be "levelN+=op": op on level N and every level above it up to the clustering's top level
// (up to 64 without a clustering), except levels the policy names alone. Errors name the entry and the
// reason (InvalidInput).
Result<std::map<int, Operator>> parseOperatorPolicy(const std::string& policy, const HlodOptions& options,
                                                    const GeneralizeContext& context = {});

// ---------------------------------------------------------------------------------------------------
// Appearance of generalized meshes without textures: flat colours per semantic class (every operator's
// own output; projectAppearance below then replaces them by default): roof, wall, ground and other. Assigns normals, patches and patchTable of `mesh`
// from its semantics; positions and indices stay.
void applyClassColours(NodeMesh& mesh);

// Textures projected from the source (the node's children) onto a generalized mesh, the default appearance
// of the named operators (GeneralizeContext::projectTextures). For every triangle of `target` whose corners
// are all untextured (class colours, flat input): each corner takes the UV of its closest point on its
// nearest source triangle (chosen from a point 0.1% inside the target triangle, by distance plus
// normalWeight × (1 − cos) / 2 for facing, so a corner on a source edge picks the face the triangle lies
// on) and that triangle's patch (copied into target.patchTable). When the three corners' patches differ the
// triangle is drawn flat: the flatMean variant of the patch nearest to its centroid, or that patch's own
// flat colour when untextured. Triangles already textured stay as they are. Vertices are split per triangle
// and welded again where all attributes agree (optimizeForRendering), so positions, normals, semantics and
// features per corner are kept. A source without triangles, patches or UVs leaves `target` unchanged.
// Cost: one uniform grid over the source, a few cells per query (about linear in the two meshes' sizes).
struct ProjectAppearanceOptions {
    double normalWeight = 0.25;  // metres of distance a perpendicular source face costs (a back face: twice)
};
void projectAppearance(const NodeMesh& source, NodeMesh& target, const ProjectAppearanceOptions& options = {});

} // namespace citylod
