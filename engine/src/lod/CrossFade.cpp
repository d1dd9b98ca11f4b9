// CrossFade: the contract and the rules are in citylod/engine/CrossFade.h. The screen-door idea (two
// LoDs drawn with complementary dither masks instead of alpha blending, so depth testing stays exact and
// nothing needs sorting) is the one used for LoD transitions in game engines (e.g. Unity's "dither"
// crossfade); here it is driven by the selector's switches.
#include "citylod/engine/CrossFade.h"

#include <algorithm>

namespace citylod {

namespace {
// Coverages within this of 0 or 1 count as done (steps of 1/frames do not sum exactly in float).
constexpr float kDone = 1e-4f;
} // namespace

void CrossFade::setFrames(std::uint32_t frames) {
    if (frames == frames_) return;
    frames_ = frames;
    std::fill(coverage_.begin(), coverage_.end(), 0.0f);
    std::fill(drawnMark_.begin(), drawnMark_.end(), 0);  // the next frame's nodes all enter, opaque
    previous_.clear();
    fadingOut_.clear();
    fadingIn_ = 0;
}

void CrossFade::resize(std::size_t nodes) {
    if (coverage_.size() == nodes) return;
    coverage_.assign(nodes, 0.0f);
    drawnMark_.assign(nodes, 0);
    leftMark_.assign(nodes, 0);
    enteredMark_.assign(nodes, 0);
    relativeFloor_.assign(nodes, 2.0f);
    linked_.assign(nodes, 0);
    previous_.clear();
    fadingOut_.clear();
}

void CrossFade::update(const LodTree& tree, std::span<const std::uint32_t> drawn,
                       const std::function<bool(std::uint32_t)>& resident) {
    fadingIn_ = 0;
    if (frames_ == 0) {
        fadingOut_.clear();
        return;
    }
    resize(tree.nodes.size());
    ++frame_;
    entering_.clear();
    leaving_.clear();
    for (std::uint32_t n : drawn)
        if (drawnMark_[n] != frame_ - 1) entering_.push_back(n);
    for (std::uint32_t n : drawn) drawnMark_[n] = frame_;
    for (std::uint32_t n : previous_)
        if (drawnMark_[n] != frame_) leaving_.push_back(n);
    // A node both drawn last frame and now is neither: it keeps its coverage and goes on fading in.
    for (std::uint32_t n : leaving_) {
        leftMark_[n] = frame_;
        linked_[n] = 0;
    }
    for (std::uint32_t n : entering_) {
        enteredMark_[n] = frame_;
        relativeFloor_[n] = 2.0f;  // no relative left
    }
    const auto pair = [&](std::uint32_t entered, std::uint32_t left) {
        relativeFloor_[entered] = std::min(relativeFloor_[entered], coverage_[left]);
        linked_[left] = 1;
    };
    // Refinement: an ancestor of an entering node left. Coarsening: an ancestor of a leaving node entered.
    for (std::uint32_t e : entering_)
        for (std::int32_t a = tree.nodes[e].parent; a >= 0; a = tree.nodes[std::size_t(a)].parent)
            if (leftMark_[std::size_t(a)] == frame_) pair(e, std::uint32_t(a));
    for (std::uint32_t l : leaving_)
        for (std::int32_t a = tree.nodes[l].parent; a >= 0; a = tree.nodes[std::size_t(a)].parent)
            if (enteredMark_[std::size_t(a)] == frame_) pair(std::uint32_t(a), l);

    for (std::uint32_t e : entering_)
        coverage_[e] = relativeFloor_[e] <= 1.0f ? std::max(0.0f, 1.0f - relativeFloor_[e]) : 1.0f;
    // Last frame's fading-out nodes, then the ones that start now; re-entered ones were handled above.
    for (std::uint32_t l : leaving_) {
        if (linked_[l] && coverage_[l] > 0.0f && resident(l)) fadingOut_.push_back({l, coverage_[l]});
        else coverage_[l] = 0.0f;
    }

    const float step = 1.0f / float(frames_);
    for (std::uint32_t n : drawn) {
        if (coverage_[n] >= 1.0f) continue;
        coverage_[n] = coverage_[n] + step >= 1.0f - kDone ? 1.0f : coverage_[n] + step;
        if (coverage_[n] < 1.0f) ++fadingIn_;
    }
    std::size_t kept = 0;
    for (FadingNode f : fadingOut_) {
        if (drawnMark_[f.node] == frame_) continue;  // selected again: it fades in from where it was
        const float c = coverage_[f.node] - step;
        if (c <= kDone || !resident(f.node)) {
            coverage_[f.node] = 0.0f;
            continue;
        }
        coverage_[f.node] = c;
        fadingOut_[kept++] = {f.node, c};
    }
    fadingOut_.resize(kept);
    previous_.assign(drawn.begin(), drawn.end());
}

} // namespace citylod
