#pragma once
// CrossFade: which nodes are drawn how opaque while the selection switches between a node and its
// relatives, for the dithered (screen-door) cross-fade of issue 7. No GL; TilesetView asks it each frame
// and draws with DrawOptions::coverage.
//
// When the selection refines a node P into its children (or coarsens children back into P), the nodes
// that left are drawn for a few more frames beside the ones that replaced them. Each draw keeps only
// the pixels whose 4x4 Bayer threshold b (in (0, 1), mesh.frag) lies on its side: a node fading in
// with coverage c keeps b < c, a node fading out with coverage c keeps b >= 1 - c. Both sides of one
// switch move by 1/frames per frame and always sum to 1, so on every pixel exactly one of them is kept:
// the image dissolves from one to the other instead of popping, and no pixel is left empty where the
// two cover the same ground.
//
// Rules (each one keeps that sum):
//  - A node entering the draw set fades in only when a relative (an ancestor or descendant) left it in
//    the same frame: it starts at 1 - (the smallest coverage among those relatives), so a switch that
//    reverses or chains mid-fade carries on from where it was. A node entering with no relative leaving
//    (it came into view, or its parent had additive refinement) is opaque at once.
//  - A node leaving the draw set fades out only when a relative entered in the same frame and the node
//    is still resident; otherwise it is dropped at once (it left the view, or it was evicted).
//  - Fading-out nodes must stay resident: TilesetView passes them to the streamer as drawn.
// frames = 0 turns all of it off: every drawn node has coverage 1 and nothing fades out.

#include "citylod/engine/LodSelector.h"

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace citylod {

struct FadingNode {
    std::uint32_t node = 0;
    float coverage = 0.0f;  // share of the Bayer thresholds it keeps: b >= 1 - coverage
};

class CrossFade {
public:
    explicit CrossFade(std::uint32_t frames = 0) : frames_(frames) {}

    // Frames a switch takes (0: off). Changing it ends every fade in progress (all drawn nodes opaque).
    void setFrames(std::uint32_t frames);
    std::uint32_t frames() const { return frames_; }

    // Once per frame, after selection. drawn: the selector's draw set (node indices of tree, no
    // duplicates). resident(node): whether a node that left the draw set can still be drawn.
    void update(const LodTree& tree, std::span<const std::uint32_t> drawn,
                const std::function<bool(std::uint32_t)>& resident);

    // For a node of this frame's draw set: 1 when opaque, in (0, 1) while it fades in.
    float coverage(std::uint32_t node) const { return node < coverage_.size() && coverage_[node] > 0.0f ? coverage_[node] : 1.0f; }
    // Nodes that left the draw set and are drawn this frame with the complementary pattern.
    std::span<const FadingNode> fadingOut() const { return fadingOut_; }
    // Nodes of this frame's draw set with coverage below 1.
    std::uint32_t fadingIn() const { return fadingIn_; }

private:
    void resize(std::size_t nodes);

    std::uint32_t frames_ = 0;
    std::vector<float> coverage_;           // per node; 0 for nodes neither drawn nor fading out
    std::vector<std::uint64_t> drawnMark_;  // frame a node was last in the draw set
    std::vector<std::uint64_t> leftMark_, enteredMark_;
    std::vector<float> relativeFloor_;      // per entering node: smallest coverage of a relative that left
    std::vector<std::uint8_t> linked_;      // per leaving node: a relative entered
    std::vector<std::uint32_t> previous_;   // last frame's draw set
    std::vector<std::uint32_t> entering_, leaving_;
    std::vector<FadingNode> fadingOut_;
    std::uint32_t fadingIn_ = 0;
    std::uint64_t frame_ = 1;  // marks start at 0, which is never the frame before a real one
};

} // namespace citylod
