#include "socnav/crowds/statistics.h"

#include <gtest/gtest.h>

#include "sim/small_recording.h"

namespace socnav::crowds {
namespace {

TEST(CrowdSummary, CountsPeopleAreaAndSpeedsOfTheSmallRecording) {
  const CrowdSummary s = summarize(sim::testing::small_recording());
  EXPECT_EQ(s.frames, 5u);
  EXPECT_EQ(s.pedestrians, 2u);
  EXPECT_DOUBLE_EQ(s.duration_s, 1.6);
  // x from 0 to 5, y from 0 to 4
  EXPECT_DOUBLE_EQ(s.area.width_m(), 5);
  EXPECT_DOUBLE_EQ(s.area.height_m(), 4);
  // 2, 2, 1, 2, 1 people
  EXPECT_DOUBLE_EQ(s.mean_people_in_view, 1.6);
  EXPECT_EQ(s.max_people_in_view, 2);
  // preferred speeds 1.0 and 1.25 m/s
  EXPECT_EQ(s.walkers, 2u);
  EXPECT_NEAR(s.walking_speed_mps.p10, 1.025, 1e-12);
  EXPECT_NEAR(s.walking_speed_mps.median, 1.125, 1e-12);
  EXPECT_NEAR(s.walking_speed_mps.p90, 1.225, 1e-12);
}

TEST(CrowdSummary, DensityIsTheMeanOverEachWindowsFrames) {
  // 0.8 s windows: frames at 0 and 0.4 s (2, 2 people), 0.8 and 1.2 s (1, 2), 1.6 s (1); 20 m^2
  const CrowdSummary s = summarize(sim::testing::small_recording(), 0.8);
  ASSERT_EQ(s.density.size(), 3u);
  EXPECT_DOUBLE_EQ(s.density[0].start_s, 0);
  EXPECT_NEAR(s.density[0].people_per_m2, 2.0 / 20, 1e-12);
  EXPECT_DOUBLE_EQ(s.density[1].start_s, 0.8);
  EXPECT_NEAR(s.density[1].people_per_m2, 1.5 / 20, 1e-12);
  EXPECT_DOUBLE_EQ(s.density[2].start_s, 1.6);
  EXPECT_NEAR(s.density[2].people_per_m2, 1.0 / 20, 1e-12);
}

TEST(Percentile, InterpolatesBetweenNeighbours) {
  EXPECT_DOUBLE_EQ(percentile({5, 1, 3, 2, 4}, 0.1), 1.4);
  EXPECT_DOUBLE_EQ(percentile({5, 1, 3, 2, 4}, 0.5), 3);
  EXPECT_DOUBLE_EQ(percentile({5, 1, 3, 2, 4}, 1.0), 5);
  EXPECT_DOUBLE_EQ(percentile({7}, 0.9), 7);
  EXPECT_DOUBLE_EQ(percentile({}, 0.5), 0);
}

}  // namespace
}  // namespace socnav::crowds
