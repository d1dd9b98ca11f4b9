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
