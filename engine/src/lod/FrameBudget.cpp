// FrameBudgetGovernor: the contract is in citylod/engine/FrameBudget.h.
#include "citylod/engine/FrameBudget.h"

#include <algorithm>
#include <cmath>

namespace citylod {

void FrameBudgetGovernor::setOptions(const FrameBudgetOptions& options) {
    options_ = options;
    // Settings that would break the rules below fall back to their safe edge: no negative rates or steps,
    // relaxBelow within [0, 1] (the band never reaches above the budget), a cap of at least 1 (NaN: 1).
    const auto atLeastZero = [](double v) { return std::isfinite(v) ? std::max(v, 0.0) : 0.0; };
    options_.raisePerSecond = atLeastZero(options_.raisePerSecond);
    options_.relaxPerSecond = atLeastZero(options_.relaxPerSecond);
    options_.maxStepSeconds = atLeastZero(options_.maxStepSeconds);
    options_.smoothingSeconds = atLeastZero(options_.smoothingSeconds);
    options_.relaxBelow = std::isfinite(options_.relaxBelow) ? std::clamp(options_.relaxBelow, 0.0, 1.0) : 0.8;
    options_.maxScale = std::isfinite(options_.maxScale) ? std::max(options_.maxScale, 1.0) : 1.0;
    if (!std::isfinite(options_.budgetMs)) options_.budgetMs = 0.0;
    if (!enabled()) reset();
    // A lower cap applies at once.
    const double cap = std::log(std::max(options_.maxScale, 1.0));
    logScale_ = std::min(logScale_, cap);
    scale_ = std::exp(logScale_);
}

void FrameBudgetGovernor::reset() {
    scale_ = 1.0;
    logScale_ = 0.0;
    smoothedMs_ = 0.0;
    primed_ = false;
}

double FrameBudgetGovernor::update(double frameMs) {
    if (!enabled() || !std::isfinite(frameMs) || frameMs < 0.0) return scale_;
    // A stall (a long load, the window being dragged) counts as one frame of maxStepSeconds, and enters
    // the average as no more than twice the budget (where the raise saturates) or the step, whichever is
    // longer, so it moves the threshold little; budgets past the step still see their frames.
    const double dt = std::min(frameMs / 1000.0, options_.maxStepSeconds);
    frameMs = std::min(frameMs, std::max(1000.0 * options_.maxStepSeconds, 2.0 * options_.budgetMs));
    if (!primed_) {
        smoothedMs_ = frameMs;
        primed_ = true;
    } else {
        // Exponential moving average with time constant T over a step of dt: weight 1 - exp(-dt / T).
        const double w = options_.smoothingSeconds > 0.0 ? 1.0 - std::exp(-dt / options_.smoothingSeconds) : 1.0;
        smoothedMs_ += w * (frameMs - smoothedMs_);
    }
    const double budget = options_.budgetMs;
    const double cap = std::log(std::max(options_.maxScale, 1.0));
    if (smoothedMs_ > budget) {
        const double over = std::min(smoothedMs_ / budget - 1.0, 1.0);
        logScale_ = std::min(logScale_ + options_.raisePerSecond * over * dt, cap);
    } else if (smoothedMs_ < options_.relaxBelow * budget) {
        logScale_ = std::max(logScale_ - options_.relaxPerSecond * dt, 0.0);
    }
    scale_ = logScale_ > 0.0 ? std::exp(logScale_) : 1.0;
    return scale_;
}

} // namespace citylod
