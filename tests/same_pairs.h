#pragma once
// Two data sets hold the same pairs, in the same order (files may differ in layout).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "socnav/data/dataset.h"

namespace socnav::testing {

inline void expect_same_pairs(const std::string& a_path, const std::string& b_path) {
  const data::DatasetReader a(a_path), b(b_path);
  ASSERT_EQ(a.size(), b.size());
  std::vector<data::Sample> sa, sb;
  a.read_range(0, a.size(), sa);
  b.read_range(0, b.size(), sb);
  for (std::int64_t i = 0; i < a.size(); ++i) {
    const data::Sample &x = sa[std::size_t(i)], &y = sb[std::size_t(i)];
    ASSERT_EQ(x.depth, y.depth) << i;
    ASSERT_EQ(x.rgb, y.rgb) << i;
    ASSERT_EQ(x.action, y.action) << i;
    ASSERT_EQ(x.social_force, y.social_force) << i;
    ASSERT_EQ(x.desired_force, y.desired_force) << i;
    ASSERT_EQ(x.velocity, y.velocity) << i;
    ASSERT_EQ(x.episode, y.episode) << i;
    ASSERT_EQ(x.step, y.step) << i;
    ASSERT_EQ(x.split, y.split) << i;
    ASSERT_EQ(x.perspective, y.perspective) << i;
  }
}

}  // namespace socnav::testing
