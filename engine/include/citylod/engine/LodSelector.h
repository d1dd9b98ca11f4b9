#pragma once
// GPU-free level-of-detail selection over a tile tree (the cesium-native Cesium3DTilesSelection idea):
// given a view and which tiles are resident, decide what to draw this frame and what to load next.
// Nothing here touches GL or files, so every rule below is unit-tested with fake trees.
//
// Rules, per frame (LodSelector::select):
//  1. Culling. A node whose world bounding sphere, or (when it has one) world box, lies entirely outside
//     one frustum plane is invisible: it is neither drawn nor loaded, and nothing below it is visited.
//     Section planes (LodOptions::sectionPlanes, kept side n·x + d >= 0): a node whose sphere, or box,
//     lies entirely on the cut side of one of them is culled the same way (counted in sectionCulled),
//     since the renderer's clip distances would discard every fragment of it anyway.
//  2. Distance d. ViewDepth (default): the depth of the sphere centre along the view direction, as in
//     seed 002 eq. 7. SphereDistance: the distance from the eye to the sphere. Both clamped to >= near.
//  3. Metric. ScreenPixels (default): the projected diameter of the bounding sphere,
//     px = (2n/(t-b)) * r / d * H = r / (d * tan(fovy/2)) * H. ScreenSpaceError (3D Tiles):
//     sse = e * H / (2 * d * tan(fovy/2)) with e the geometric error.
//  4. Refinement with hysteresis h: a node with children is refined when its metric exceeds the
//     threshold (pixelThreshold, default 120, or sseThreshold, default 16) times (1 + h) if it was not
//     refined in the previous select() call, or times (1 - h) if it was. A still camera therefore gives
//     the same answer every frame, and a camera oscillating within ±h around a switch point never flips.
//  5. REPLACE without holes. An unrefined visible node is drawn if resident, else requested and reported
//     as not renderable. A refined node is replaced by its children only when every visible child is
//     renderable; otherwise the node itself is drawn instead (its children's draws are withdrawn) if it is
//     resident, else it is requested and reported as not renderable to its own parent. So on every root
//     path to a visible leaf exactly one node is drawn whenever the root is resident, and every drawn node
//     is resident. Nodes without content count as resident and draw nothing. ADD nodes are drawn (when
//     resident) together with whatever of their children is renderable.
//  6. Loads. Every visited node that is Unloaded is a candidate: Wanted (it would be drawn), Fallback (it
//     is needed because its children are not all ready) or Ancestor (a refined node whose children are all
//     drawn, preloaded so zooming out never shows a hole; off with preloadAncestors = false). Loading and
//     Failed nodes are never requested (a failed tile keeps its parent drawn). Candidates are ordered
//     Wanted/Fallback before Ancestor, then larger on screen (px) first, then nearer first, and at most
//     maxLoadsInFlight - loadsInFlight of them are returned.

#include "citylod/core/Bounds.h"
#include "citylod/core/Result.h"
#include "citylod/core/Tileset.h"
#include "citylod/engine/ViewState.h"

#include <cstdint>
#include <span>
#include <vector>

namespace citylod {

enum class LodMetric : std::uint8_t { ScreenPixels, ScreenSpaceError };
enum class DistanceMode : std::uint8_t { ViewDepth, SphereDistance };
// Residency of one node, filled by the caller (the streamer) before each select().
enum class TileState : std::uint8_t { Unloaded, Loading, Resident, Failed };

// One node as selection sees it: world-frame bounds, error, topology. Children of node i are
// LodTree::children[firstChild .. firstChild + childCount).
struct LodNode {
    glm::dvec3 center{0.0};
    double radius = 0.0;
    double geometricError = 0.0;
    std::int32_t parent = -1;
    std::uint32_t firstChild = 0;
    std::uint32_t childCount = 0;
    Refine refine = Refine::Replace;
    bool hasContent = true;
    bool hasBox = false;
    OrientedBox box;               // world frame; used for culling when hasBox
    std::uint64_t triangles = 0;   // for statistics only
    std::uint16_t level = 0;       // citylod level (0 = buildings) for statistics and debug colours
};

struct LodTree {
    std::vector<LodNode> nodes;
    std::vector<std::uint32_t> children;
    std::uint32_t root = 0;
};

// The selection view of a tile tree: world spheres (worldBoundingSphere), world boxes for box volumes.
LodTree makeLodTree(const TileTree& tree);
// Checks that the tree is a tree: indices in range, every node reached exactly once from the root, parent
// indices consistent, finite bounds, radius and error >= 0. select() assumes a tree that passes.
Result<void> validateLodTree(const LodTree& tree);

struct LodOptions {
    LodMetric metric = LodMetric::ScreenPixels;
    DistanceMode distance = DistanceMode::ViewDepth;
    double pixelThreshold = 120.0;  // tau of seed 002; larger renders coarser
    double sseThreshold = 16.0;     // 3D Tiles maximum screen-space error
    double hysteresis = 0.1;        // fraction of the threshold, in [0, 1)
    std::uint32_t maxLoadsInFlight = 8;
    bool preloadAncestors = true;
    bool cull = true;
    // Nodes of a higher level (LodNode::level) are always refined, so nothing coarser than this is drawn.
    // The benchmark's baselines: 0 draws only leaves (full detail), 1 stops at the conflated groups.
    std::uint16_t maxDrawLevel = 65535;
    // Section planes (Section.h convention): nodes entirely on a cut side are culled (rule 1).
    std::vector<Plane> sectionPlanes;
};

enum class LoadReason : std::uint8_t { Wanted, Fallback, Ancestor };

struct LoadRequest {
    std::uint32_t node = 0;
    LoadReason reason = LoadReason::Wanted;
    double pixels = 0.0;    // projected diameter (whatever the metric), the first priority key
    double distance = 0.0;  // d as used by the metric, the second key
};

struct LodSelection {
    std::vector<std::uint32_t> draw;   // nodes to draw, each resident and with content
    std::vector<LoadRequest> loads;    // best first, at most maxLoadsInFlight - loadsInFlight
    std::uint32_t visited = 0, culled = 0, refined = 0, fallbacks = 0;
    std::uint32_t sectionCulled = 0;   // of culled: by a section plane
    std::uint32_t loadCandidates = 0;  // requests before the in-flight bound was applied
    std::uint64_t triangles = 0;       // sum over draw
};

// Projected diameter in pixels of a sphere of radius r at distance d (seed 002 eq. 7, DESIGN.md).
double projectedDiameterPixels(double radius, double distance, double fovyRadians, double viewportHeight);
// 3D Tiles screen-space error in pixels of geometric error e at distance d.
double screenSpaceError(double geometricError, double distance, double fovyRadians, double viewportHeight);
// The most screen pixels per metre of surface at which the selector draws `node` unless it is a fallback
// (a parent kept while its children stream): a replace-refined inner node is refined once its metric
// passes the threshold (with hysteresis), so its projected diameter D stays below tau (1 + h) (pixel
// metric) or its pixels per metre at the centre below T (1 + h) / e (SSE metric). focalPixels:
// H / (2 tan(fovy / 2)) of the view. The sphere's near side sits at depth d - r with d = 2 r f / D, so the
// bound is D / (2 r) * d / (d - r). Infinity for leaves, additive nodes, nodes without radius or error,
// and nodes that may come near the whole view (d - r < d / 4). Streaming leaves out the texture levels
// so small a node never samples (TextureLevels.h).
double maxPixelsPerMetre(const LodNode& node, const LodOptions& options, double focalPixels);
// d of rule 2 for a sphere (centre, radius).
double viewDistance(const ViewState& view, const glm::dvec3& center, double radius, DistanceMode mode);

class LodSelector {
public:
    // The tree must outlive the selector and pass validateLodTree.
    explicit LodSelector(const LodTree& tree, const LodOptions& options = {});

    // Changing options keeps the hysteresis memory (a τ slider does not reset the view).
    void setOptions(const LodOptions& options) { options_ = options; }
    const LodOptions& options() const { return options_; }
    // Forgets which nodes were refined last frame (the next frame applies the plain +h thresholds).
    void resetHysteresis();

    // residency[i] is node i's state; a span shorter than the tree counts the missing nodes as Unloaded.
    // An invalid view (ViewState::valid() false) yields an empty selection.
    void select(const ViewState& view, std::span<const TileState> residency, std::uint32_t loadsInFlight,
                LodSelection& out);

    // The metric of rule 3 for one node (px or sse), no culling: for tests and debug overlays.
    double nodeMetric(const ViewState& view, std::uint32_t node) const;

private:
    bool visit(std::uint32_t index);
    bool isResident(std::uint32_t index) const;
    void request(std::uint32_t index, LoadReason reason, double pixels, double distance);

    const LodTree* tree_;
    LodOptions options_;
    std::vector<std::uint32_t> refinedFrame_;  // frame in which a node was last refined
    std::uint32_t frame_ = 1;
    // Per-call state.
    const ViewState* view_ = nullptr;
    Frustum frustum_;
    double pixelScale_ = 0.0;  // H / tan(fovy/2)
    std::span<const TileState> residency_;
    LodSelection* out_ = nullptr;
};

} // namespace citylod
