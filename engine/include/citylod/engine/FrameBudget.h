#pragma once
// FrameBudgetGovernor: holds the frame time near a budget by raising the LoD threshold (τ, or the SSE
// threshold) while frames are too slow and lowering it back to the configured value while they are fast.
// It plays the part dynamic resolution plays in game engines, on the knob an HLOD engine has: a raised
// threshold draws coarser nodes of the same tree (LodSelector.h rule 4 with threshold·s). Those are the
// ancestors of the draw set, which the selector keeps preloaded, so coarsening needs no new loads and
// takes effect on the next frame; refining again streams as any refinement does.
//
// Why: on a software rasterizer a view of the whole district (every building a box a few pixels wide)
// costs about three times a street view at τ = 120, because the rasterizer pays per visible triangle
// (docs/benchmarks.md, "Frame budget"). The governor trades those views' detail for an even frame rate,
// and only while the frames do not fit the budget: where they do (on a GPU, say) it never engages. With
// vsync a frame never takes less than the refresh period, so a budget below it raises s to maxScale.
//
// Contract:
//  - update(frameMs) is called once per shown frame with that frame's wall time in milliseconds (the
//    time since the previous frame began); it returns s >= 1, the factor for the next frame's threshold.
//    With budgetMs <= 0 the governor is off and s stays 1.
//  - The smoothed time e is an exponential moving average with a time constant of smoothingSeconds, so
//    a single slow frame (a stall, a burst of uploads) moves it little.
//  - While e > budget, ln s grows by raisePerSecond·min(e/budget − 1, 1) per second of frames, to at most
//    ln maxScale. While e < relaxBelow·budget, ln s falls by relaxPerSecond per second, to 0 (the
//    configured threshold exactly). In between it holds: the dead band keeps a view whose frames sit
//    just under the budget from switching nodes back and forth.
//  - Time is the frames' own (frameMs), so the rates hold at any frame rate and nothing here reads a
//    clock. A frame longer than maxStepSeconds counts as that long in the time step, and enters the
//    average as at most max(maxStepSeconds, 2·budget): one stall moves s little.
//  - setOptions clamps nonsense: negative or non-finite rates and steps to 0, relaxBelow into [0, 1],
//    maxScale to at least 1 (non-finite: 1).
//  - Non-finite or negative frame times are ignored.

namespace citylod {

struct FrameBudgetOptions {
    double budgetMs = 0.0;          // the frame time to hold; <= 0: off
    double maxScale = 4.0;          // the threshold is raised to at most maxScale times its setting
    double raisePerSecond = 3.0;    // ln s per second at twice the budget (proportionally less nearer it)
    double relaxPerSecond = 0.5;    // ln s per second while under relaxBelow·budget
    double relaxBelow = 0.8;        // lower edge of the dead band, as a fraction of the budget
    double smoothingSeconds = 0.2;  // time constant of the moving average
    double maxStepSeconds = 0.1;    // a longer frame counts as this long (one stall cannot jump s)
};

class FrameBudgetGovernor {
public:
    explicit FrameBudgetGovernor(const FrameBudgetOptions& options = {}) { setOptions(options); }

    // Keeps the state (a budget slider does not restart from the configured threshold); a budget <= 0
    // resets it.
    void setOptions(const FrameBudgetOptions& options);
    const FrameBudgetOptions& options() const { return options_; }
    bool enabled() const { return options_.budgetMs > 0.0; }

    // See the contract above. Returns scale().
    double update(double frameMs);
    double scale() const { return scale_; }
    double smoothedMs() const { return smoothedMs_; }  // 0 before the first frame
    void reset();

private:
    FrameBudgetOptions options_;
    double scale_ = 1.0;
    double logScale_ = 0.0;
    double smoothedMs_ = 0.0;
    bool primed_ = false;
};

} // namespace citylod
