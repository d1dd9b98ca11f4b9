// FrameBudgetGovernor (citylod/engine/FrameBudget.h): the threshold factor s a budget asks for. No GL.
// The "plant" below stands for a view whose frame time falls as the threshold rises: f(s) = 90 ms / sqrt(s).
// With a 60 ms budget, f(s) = 60 at s = (90 / 60)^2 = 2.25, and f(s) = 48 ms (the dead band's lower edge,
// 0.8 of the budget) at s = (90 / 48)^2 = 3.52. So a governor that raises while too slow and relaxes only
// below the band must settle with s in [2.25, 3.52] and its frames between 48 and 60 ms.
#include "citylod/engine/FrameBudget.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

using namespace citylod;

namespace {

double plant(double s) { return 90.0 / std::sqrt(s); }

FrameBudgetOptions budget(double ms) {
    FrameBudgetOptions o;
    o.budgetMs = ms;
    return o;
}

// Feeds frames for `seconds` of frame time: each frame takes frameMs(scale in force while it was drawn).
void run(FrameBudgetGovernor& g, double seconds, const std::function<double(double)>& frameMs) {
    for (double t = 0.0; t < seconds;) {
        const double f = frameMs(g.scale());
        g.update(f);
        t += f / 1000.0;
    }
}

} // namespace

TEST(FrameBudget, OffLeavesTheThresholdAlone) {
    FrameBudgetGovernor g;  // budget 0
    EXPECT_FALSE(g.enabled());
    for (int i = 0; i < 100; ++i) EXPECT_EQ(g.update(1000.0), 1.0);
}

TEST(FrameBudget, RaisesUntilTheFramesFitTheBudget) {
    FrameBudgetGovernor g(budget(60.0));
    run(g, 20.0, plant);
    EXPECT_GE(g.scale(), 2.25 * 0.98);
    EXPECT_LE(g.scale(), 3.52);
    EXPECT_LE(plant(g.scale()), 60.0 * 1.01);
    EXPECT_GE(plant(g.scale()), 48.0);
}

TEST(FrameBudget, RelaxesToTheConfiguredThresholdExactly) {
    FrameBudgetGovernor g(budget(60.0));
    run(g, 20.0, plant);
    ASSERT_GT(g.scale(), 2.0);
    // The view gets cheap (20 ms whatever s): ln s <= ln 3.52 = 1.26 falls at 0.5 per second, so it is
    // back to 0 within about 2.5 s after the average drops under 48 ms.
    run(g, 5.0, [](double) { return 20.0; });
    EXPECT_EQ(g.scale(), 1.0);
}

TEST(FrameBudget, HoldsInsideTheDeadBand) {
    FrameBudgetGovernor g(budget(60.0));
    run(g, 20.0, plant);
    const double held = g.scale();
    // 55 ms lies between 48 (0.8 of the budget) and 60: neither raise nor relax.
    run(g, 10.0, [](double) { return 55.0; });
    EXPECT_EQ(g.scale(), held);
}

TEST(FrameBudget, NeverPassesMaxScale) {
    FrameBudgetOptions o = budget(40.0);
    o.maxScale = 3.0;
    FrameBudgetGovernor g(o);
    run(g, 10.0, [](double) { return 80.0; });
    EXPECT_NEAR(g.scale(), 3.0, 1e-9);
    // A lower cap applies at once.
    o.maxScale = 2.0;
    g.setOptions(o);
    EXPECT_NEAR(g.scale(), 2.0, 1e-9);
}

TEST(FrameBudget, OneStallMovesTheScaleLittle) {
    FrameBudgetGovernor g(budget(45.0));
    run(g, 2.0, [](double) { return 20.0; });
    ASSERT_EQ(g.scale(), 1.0);
    // A 2 s frame counts as one 100 ms frame (twice the budget is 90 ms, less than the 0.1 s step): the
    // average rises from 20 to 20 + (1 - e^-0.5) * 80 = 51.5 ms, 14 % over the budget, for a few frames, so ln s grows by a few hundredths and then relaxes.
    g.update(2000.0);
    double highest = g.scale();
    run(g, 3.0, [&](double s) {
        highest = std::max(highest, s);
        return 20.0;
    });
    EXPECT_LE(highest, 1.1);
    EXPECT_EQ(g.scale(), 1.0);
}

TEST(FrameBudget, BudgetsLongerThanTheStepStillSeeTheirFrames) {
    // A 150 ms budget (under 7 FPS) with 300 ms frames: each counts as a 0.1 s step but enters the average
    // as itself (up to twice the budget, 300 ms), so the governor sees 100 % over and raises; frames at
    // 100 ms (under 0.8 of 150 = 120) let it relax again.
    FrameBudgetGovernor g(budget(150.0));
    for (int i = 0; i < 20; ++i) g.update(300.0);
    EXPECT_GT(g.scale(), 2.0);
    EXPECT_NEAR(g.smoothedMs(), 300.0, 1e-6);
    for (int i = 0; i < 100; ++i) g.update(100.0);
    EXPECT_EQ(g.scale(), 1.0);
}

TEST(FrameBudget, NonsenseOptionsFallBackToSafeOnes) {
    FrameBudgetOptions o = budget(40.0);
    o.raisePerSecond = -3.0;      // would lower s while too slow
    o.maxStepSeconds = -1.0;      // would run time backwards
    o.maxScale = std::nan("");   // would remove the cap
    FrameBudgetGovernor g(o);
    for (int i = 0; i < 50; ++i) EXPECT_EQ(g.update(200.0), 1.0);
    EXPECT_EQ(g.options().maxScale, 1.0);
    EXPECT_EQ(g.options().raisePerSecond, 0.0);
    o = budget(40.0);
    o.relaxBelow = 3.0;           // a dead band above the budget
    g.setOptions(o);
    EXPECT_EQ(g.options().relaxBelow, 1.0);
}

TEST(FrameBudget, RatesArePerSecondOfFramesNotPerFrame) {
    // Twice the budget or more: ln s grows by raisePerSecond each second, however the second is cut.
    FrameBudgetOptions o = budget(20.0);
    o.raisePerSecond = 1.0;
    o.maxScale = 100.0;
    o.smoothingSeconds = 0.0;  // the average is the last frame
    FrameBudgetGovernor tenFrames(o), twentyFrames(o);
    for (int i = 0; i < 10; ++i) tenFrames.update(100.0);     // 1 s in 100 ms frames (5x the budget)
    for (int i = 0; i < 20; ++i) twentyFrames.update(50.0);   // 1 s in 50 ms frames (2.5x the budget)
    EXPECT_NEAR(std::log(tenFrames.scale()), 1.0, 1e-9);
    EXPECT_NEAR(std::log(twentyFrames.scale()), 1.0, 1e-9);
}

TEST(FrameBudget, SettlesWithoutSwingingOnNoisyFrames) {
    // The machines this runs on vary by a quarter from frame to frame at a held camera; the average and
    // the dead band must keep s from following that.
    FrameBudgetGovernor g(budget(60.0));
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> noise(-0.25, 0.25);
    const auto noisy = [&](double s) { return plant(s) * (1.0 + noise(rng)); };
    run(g, 15.0, noisy);
    double lo = g.scale(), hi = g.scale();
    run(g, 15.0, [&](double s) {
        lo = std::min(lo, s);
        hi = std::max(hi, s);
        return noisy(s);
    });
    EXPECT_LE(hi / lo, 1.25);
    EXPECT_GE(lo, 2.0);
    EXPECT_LE(hi, 3.6);
}

TEST(FrameBudget, IgnoresNonsenseAndTurningOffResets) {
    FrameBudgetGovernor g(budget(30.0));
    run(g, 3.0, [](double) { return 90.0; });
    const double raised = g.scale();
    ASSERT_GT(raised, 1.5);
    EXPECT_EQ(g.update(std::nan("")), raised);
    EXPECT_EQ(g.update(-5.0), raised);
    EXPECT_EQ(g.update(INFINITY), raised);
    g.setOptions(budget(0.0));
    EXPECT_EQ(g.scale(), 1.0);
    EXPECT_EQ(g.smoothedMs(), 0.0);
}
