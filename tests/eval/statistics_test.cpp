#include "socnav/eval/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace socnav::eval {
namespace {

TEST(Statistics, TQuantilesMatchTheTables) {
  // two-sided 95% critical values of Student's t (standard tables)
  EXPECT_NEAR(t_quantile_975(1), 12.7062, 1e-4);
  EXPECT_NEAR(t_quantile_975(4), 2.7764, 1e-4);
  EXPECT_NEAR(t_quantile_975(9), 2.2622, 1e-4);
  EXPECT_NEAR(t_quantile_975(30), 2.0423, 1e-4);
  EXPECT_NEAR(t_quantile_975(100000), 1.9600, 1e-4);
}

TEST(Statistics, MeanStdAndIntervalOfAKnownSample) {
  const Stats s = describe({1, 2, 3, 4, 5});
  EXPECT_EQ(s.n, 5);
  EXPECT_DOUBLE_EQ(*s.mean, 3.0);
  EXPECT_NEAR(*s.std, std::sqrt(2.5), 1e-12);
  // t(0.975, 4) * sqrt(2.5) / sqrt(5) = 2.776445 * 0.707107
  EXPECT_NEAR(*s.ci95_half, 1.963243, 1e-5);
  EXPECT_NEAR(*s.ci95_low(), 3.0 - 1.963243, 1e-5);
  EXPECT_NEAR(*s.ci95_high(), 3.0 + 1.963243, 1e-5);
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 5.0);
}

TEST(Statistics, SmallSamplesHaveNoSpreadOrInterval) {
  const Stats one = describe({4.0});
  EXPECT_EQ(*one.mean, 4.0);
  EXPECT_FALSE(one.std.has_value());
  EXPECT_FALSE(one.ci95_half.has_value());
  EXPECT_FALSE(one.ci95_low().has_value());
  const Stats none = describe({});
  EXPECT_EQ(none.n, 0);
  EXPECT_FALSE(none.mean.has_value());
}

TEST(Statistics, QuantilesInterpolateBetweenOrderStatistics) {
  const std::vector<double> v = {1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(v, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(quantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile(v, 1.0), 4.0);
}

}  // namespace
}  // namespace socnav::eval
