// LodSelector: the rules are documented in citylod/engine/LodSelector.h; the numbers there refer to them.
#include "citylod/engine/LodSelector.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace citylod {

double projectedDiameterPixels(double radius, double distance, double fovyRadians, double viewportHeight) {
    // 2n/(t-b) = 1/tan(fovy/2): the sphere's radius r at depth d covers r/(d tan) of half the viewport
    // height, so its diameter covers r/(d tan) * H pixels.
    return radius / (distance * std::tan(0.5 * fovyRadians)) * viewportHeight;
}

double screenSpaceError(double geometricError, double distance, double fovyRadians, double viewportHeight) {
    return geometricError * viewportHeight / (2.0 * distance * std::tan(0.5 * fovyRadians));
}

double viewDistance(const ViewState& view, const glm::dvec3& center, double radius, DistanceMode mode) {
    const glm::dvec3 rel = center - view.eye;
    const double d = mode == DistanceMode::ViewDepth ? glm::dot(rel, glm::normalize(view.forward))
                                                     : glm::length(rel) - radius;
    return std::max(d, view.nearPlane);
}

double maxPixelsPerMetre(const LodNode& node, const LodOptions& options, double focalPixels) {
    constexpr double kUnbounded = std::numeric_limits<double>::infinity();
    if (node.childCount == 0 || node.refine == Refine::Add || !(node.radius > 0.0) || !(focalPixels > 0.0))
        return kUnbounded;
    const double grow = 1.0 + options.hysteresis;
    // The projected diameter at the switch (pixels) and the pixels per metre at the sphere's centre.
    double diameter = 0.0, centre = 0.0;
    if (options.metric == LodMetric::ScreenPixels) {
        diameter = options.pixelThreshold * grow;
        centre = diameter / (2.0 * node.radius);
    } else {
        if (!(node.geometricError > 0.0)) return kUnbounded;
        centre = options.sseThreshold * grow / node.geometricError;
        diameter = centre * 2.0 * node.radius;
    }
    // (d - r) / d = 1 - D / (2 f).
    const double nearSide = 1.0 - diameter / (2.0 * focalPixels);
    if (!(nearSide > 0.25) || !std::isfinite(centre)) return kUnbounded;
    return centre / nearSide;
}

LodSelector::LodSelector(const LodTree& tree, const LodOptions& options)
    : tree_(&tree), options_(options), refinedFrame_(tree.nodes.size(), 0) {}

void LodSelector::resetHysteresis() {
    std::fill(refinedFrame_.begin(), refinedFrame_.end(), 0u);
    frame_ = 1;
}

double LodSelector::nodeMetric(const ViewState& view, std::uint32_t node) const {
    const LodNode& n = tree_->nodes[node];
    const double d = viewDistance(view, n.center, n.radius, options_.distance);
    const double h = static_cast<double>(view.viewportHeight);
    return options_.metric == LodMetric::ScreenPixels ? projectedDiameterPixels(n.radius, d, view.fovyRadians, h)
                                                      : screenSpaceError(n.geometricError, d, view.fovyRadians, h);
}

bool LodSelector::isResident(std::uint32_t index) const {
    if (!tree_->nodes[index].hasContent) return true;
    return index < residency_.size() && residency_[index] == TileState::Resident;
}

void LodSelector::request(std::uint32_t index, LoadReason reason, double pixels, double distance) {
    const TileState s = index < residency_.size() ? residency_[index] : TileState::Unloaded;
    if (s != TileState::Unloaded || !tree_->nodes[index].hasContent) return;
    if (reason == LoadReason::Ancestor && !options_.preloadAncestors) return;
    out_->loads.push_back({index, reason, pixels, distance});
}

bool LodSelector::visit(std::uint32_t index) {
    const LodNode& n = tree_->nodes[index];
    LodSelection& out = *out_;
    ++out.visited;
    if (options_.cull &&  // rule 1
        (!frustum_.intersects(Sphere{n.center, n.radius}) || (n.hasBox && !frustum_.intersects(n.box)))) {
        ++out.culled;
        return true;  // nothing visible to cover
    }
    for (const Plane& p : options_.sectionPlanes) {  // rule 1, section planes
        const double extent = n.hasBox ? std::abs(glm::dot(p.normal, n.box.halfAxes[0])) +
                                             std::abs(glm::dot(p.normal, n.box.halfAxes[1])) +
                                             std::abs(glm::dot(p.normal, n.box.halfAxes[2]))
                                       : n.radius;
        const double centerDistance = p.signedDistance(n.hasBox ? n.box.center : n.center);
        if (centerDistance < -extent || p.signedDistance(n.center) < -n.radius) {
            ++out.culled;
            ++out.sectionCulled;
            return true;  // clipped away entirely
        }
    }
    const double d = viewDistance(*view_, n.center, n.radius, options_.distance);  // rule 2
    const double px = n.radius / d * pixelScale_;                                  // rule 3
    const double metric = options_.metric == LodMetric::ScreenPixels
                              ? px
                              : n.geometricError / (2.0 * d) * pixelScale_;  // e·H / (2·d·tan)
    const bool wasRefined = refinedFrame_[index] + 1 == frame_;  // rule 4
    const double threshold = (options_.metric == LodMetric::ScreenPixels ? options_.pixelThreshold : options_.sseThreshold) *
                             (wasRefined ? 1.0 - options_.hysteresis : 1.0 + options_.hysteresis);
    const bool resident = isResident(index);
    // maxDrawLevel: a node above it is refined whatever its size (the benchmark baselines).
    if (n.childCount == 0 || (!(metric > threshold) && n.level <= options_.maxDrawLevel)) {  // rule 5, unrefined
        if (resident) {
            if (n.hasContent) out.draw.push_back(index);
            return true;
        }
        request(index, LoadReason::Wanted, px, d);
        return false;
    }
    refinedFrame_[index] = frame_;
    ++out.refined;
    const std::size_t mark = out.draw.size();
    if (n.refine == Refine::Add) {
        if (resident && n.hasContent) out.draw.push_back(index);
        if (!resident) request(index, LoadReason::Wanted, px, d);
        for (std::uint32_t k = 0; k < n.childCount; ++k) visit(tree_->children[n.firstChild + k]);
        return resident;
    }
    bool allChildren = true;
    for (std::uint32_t k = 0; k < n.childCount; ++k)  // every child is visited so that all queue loads
        allChildren = visit(tree_->children[n.firstChild + k]) && allChildren;
    if (allChildren) {
        if (!resident) request(index, LoadReason::Ancestor, px, d);
        return true;
    }
    if (!n.hasContent) return false;  // nothing to fall back to: keep what of the children is ready
    if (resident) {
        out.draw.resize(mark);
        out.draw.push_back(index);
        ++out.fallbacks;
        return true;
    }
    request(index, LoadReason::Fallback, px, d);
    return false;
}

void LodSelector::select(const ViewState& view, std::span<const TileState> residency, std::uint32_t loadsInFlight,
                         LodSelection& out) {
    out.draw.clear();
    out.loads.clear();
    out.visited = out.culled = out.refined = out.fallbacks = out.loadCandidates = out.sectionCulled = 0;
    out.triangles = 0;
    if (tree_->nodes.empty() || !view.valid()) return;
    if (refinedFrame_.size() != tree_->nodes.size()) refinedFrame_.assign(tree_->nodes.size(), 0);
    ++frame_;
    if (frame_ == 0) {  // wrapped after 2^32 frames: restart the memory rather than misread it
        resetHysteresis();
        ++frame_;
    }
    view_ = &view;
    frustum_ = makeFrustum(view);
    pixelScale_ = static_cast<double>(view.viewportHeight) / std::tan(0.5 * view.fovyRadians);
    residency_ = residency;
    out_ = &out;
    visit(tree_->root);

    // Rule 6: Wanted/Fallback before Ancestor, then larger on screen, then nearer.
    out.loadCandidates = static_cast<std::uint32_t>(out.loads.size());
    const std::size_t budget = options_.maxLoadsInFlight > loadsInFlight ? options_.maxLoadsInFlight - loadsInFlight : 0;
    const auto better = [](const LoadRequest& a, const LoadRequest& b) {
        const bool aa = a.reason == LoadReason::Ancestor, ba = b.reason == LoadReason::Ancestor;
        if (aa != ba) return !aa;
        if (a.pixels != b.pixels) return a.pixels > b.pixels;
        if (a.distance != b.distance) return a.distance < b.distance;
        return a.node < b.node;
    };
    const std::size_t keep = std::min(budget, out.loads.size());
    std::partial_sort(out.loads.begin(), out.loads.begin() + static_cast<std::ptrdiff_t>(keep), out.loads.end(), better);
    out.loads.resize(keep);
    for (std::uint32_t i : out.draw) out.triangles += tree_->nodes[i].triangles;
    view_ = nullptr;
    out_ = nullptr;
}

} // namespace citylod
