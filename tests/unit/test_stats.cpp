#include "citylod/engine/Stats.h"

#include <gtest/gtest.h>

#include <vector>

using citylod::summarize;

TEST(Stats, EmptyGivesZeroCount) {
    const auto s = summarize({});
    EXPECT_EQ(s.count, 0u);
}

TEST(Stats, HandComputedSummary) {
    // 1..20 ms: mean 10.5, median (10+11)/2, nearest-rank p95 = ceil(0.95*20)=19th value = 19.
    std::vector<double> v;
    for (int i = 20; i >= 1; --i) v.push_back(i);
    const auto s = summarize(v);
    EXPECT_EQ(s.count, 20u);
    EXPECT_DOUBLE_EQ(s.mean, 10.5);
    EXPECT_DOUBLE_EQ(s.median, 10.5);
    EXPECT_DOUBLE_EQ(s.p95, 19.0);
    EXPECT_DOUBLE_EQ(s.p99, 20.0);  // ceil(19.8) = 20th value
    EXPECT_DOUBLE_EQ(s.min, 1.0);
    EXPECT_DOUBLE_EQ(s.max, 20.0);
}

TEST(Stats, OddCountMedianIsMiddle) {
    const std::vector<double> v{5.0, 1.0, 3.0};
    EXPECT_DOUBLE_EQ(summarize(v).median, 3.0);
}

using citylod::framePacing;

TEST(FramePacing, CountsFramesOverThreeTimesTheMedianAfterWarmup) {
    // One frame per second of path. All ten sorted: 10 x7, 40, 90, 100, so the median is 10 and the limit
    // 30. The two slow frames at 0 and 1 s are warm-up; of the eight after it only 40 ms (at 9 s) is over.
    const std::vector<double> ms{100, 90, 10, 10, 10, 10, 10, 10, 10, 40};
    const std::vector<double> at{0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
    const auto p = framePacing(ms, at, 2.0);
    EXPECT_DOUBLE_EQ(p.medianMs, 10.0);
    EXPECT_DOUBLE_EQ(p.limitMs, 30.0);
    EXPECT_EQ(p.framesAfterWarmup, 8u);
    EXPECT_EQ(p.framesOver, 1u);
    EXPECT_DOUBLE_EQ(p.worstMs, 40.0);
    EXPECT_DOUBLE_EQ(p.worstAtSeconds, 9.0);
    EXPECT_DOUBLE_EQ(p.firstOverSeconds, 9.0);
    EXPECT_DOUBLE_EQ(p.lastOverSeconds, 9.0);
}

TEST(FramePacing, MedianIncludesTheWarmupFrames) {
    // Median of all six is (5 + 10) / 2 = 7.5, limit 22.5, so 25 ms is over. Had the warm-up frames been
    // left out of the median (10, limit 30) it would not be.
    const std::vector<double> ms{5, 5, 5, 10, 10, 25};
    const std::vector<double> at{0.0, 0.5, 1.0, 10.0, 11.0, 12.0};
    const auto p = framePacing(ms, at, 10.0);
    EXPECT_DOUBLE_EQ(p.medianMs, 7.5);
    EXPECT_EQ(p.framesAfterWarmup, 3u);
    EXPECT_EQ(p.framesOver, 1u);
    EXPECT_DOUBLE_EQ(p.firstOverSeconds, 12.0);
}

TEST(FramePacing, AFrameAtTheLimitIsNotOverAndOtherFactorsWork) {
    // Median 10: 30 ms is exactly 3x (not over); with factor 2 the limit is 20 and both 30 and 25 are.
    const std::vector<double> ms{10, 10, 10, 30, 25};
    const std::vector<double> at{0, 1, 2, 3, 4};
    EXPECT_EQ(framePacing(ms, at, 0.0).framesOver, 0u);
    const auto two = framePacing(ms, at, 0.0, 2.0);
    EXPECT_DOUBLE_EQ(two.limitMs, 20.0);
    EXPECT_EQ(two.framesOver, 2u);
    EXPECT_DOUBLE_EQ(two.firstOverSeconds, 3.0);
    EXPECT_DOUBLE_EQ(two.lastOverSeconds, 4.0);
    EXPECT_DOUBLE_EQ(two.worstMs, 30.0);
}

TEST(FramePacing, WarmupLongerThanThePathAndUnequalSpans) {
    const std::vector<double> ms{10, 50, 10};
    const std::vector<double> at{0, 1};  // the third frame has no position and is ignored
    const auto p = framePacing(ms, at, 5.0);
    EXPECT_DOUBLE_EQ(p.medianMs, 30.0);  // of the two frames with a position
    EXPECT_EQ(p.framesAfterWarmup, 0u);
    EXPECT_EQ(p.framesOver, 0u);
    EXPECT_DOUBLE_EQ(p.worstMs, 0.0);
    EXPECT_EQ(framePacing({}, {}, 0.0).framesAfterWarmup, 0u);
}
