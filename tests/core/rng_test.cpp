#include "socnav/core/rng.h"

#include <gtest/gtest.h>

#include <cmath>

namespace socnav {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differs = differs || x != c.next_u64();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, UniformAndNormalHaveTheRightMoments) {
  Rng rng(7);
  const int n = 200000;
  double sum = 0, sum_n = 0, sum_n2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform(2.0, 4.0);
    ASSERT_GE(u, 2.0);
    ASSERT_LT(u, 4.0);
    sum += u;
    const double z = rng.normal();
    sum_n += z;
    sum_n2 += z * z;
  }
  // standard errors: uniform mean 0.0013, normal mean 0.0022, variance 0.0032
  EXPECT_NEAR(sum / n, 3.0, 0.006);
  EXPECT_NEAR(sum_n / n, 0.0, 0.01);
  EXPECT_NEAR(sum_n2 / n, 1.0, 0.015);
}

TEST(Rng, BelowIsUnbiased) {
  Rng rng(1);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 30000; ++i) ++counts[rng.below(3)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 300);  // 3.7 standard deviations
}

TEST(Rng, DerivedStreamsDiffer) {
  EXPECT_NE(Rng::derive(5, 0), Rng::derive(5, 1));
  EXPECT_EQ(Rng::derive(5, 1), Rng::derive(5, 1));
}

}  // namespace
}  // namespace socnav
