// The navigator: it drives only on a fresh, valid frame toward a goal not yet reached, its
// commands stay within the platform's limits, bad frames give a zero command and one
// logged line, and a producer and a consumer thread may run at once.

#include "socnav/deploy/navigator.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "socnav/core/rng.h"
#include "test_policy.h"

namespace socnav::deploy {
namespace {

using testing::export_request;
using testing::make_checkpoint;
using testing::temp_path;

/// A Waffle policy file; `bias` pushes the action head far beyond the platform's limits.
DeployedPolicy waffle_policy(const std::string& name, float bias = 0.0f) {
  const std::string out = temp_path(name + ".socnav");
  export_policy(export_request(make_checkpoint(name, 3, bias), out));
  return DeployedPolicy::load(out, {0.104});
}

/// A 640 x 480 16UC1 frame: a wall 2 m ahead over the whole image.
std::vector<std::uint16_t> wall_frame() { return std::vector<std::uint16_t>(640 * 480, 2000); }
DepthFrameView view_of(const std::vector<std::uint16_t>& mm, int w = 640, int h = 480) {
  return {mm.data(), w, h, 0, DepthEncoding::Millimetres16, false};
}

bool is_zero(const NavigatorCommand& c) { return c.drive.speed_mps == 0.0 && c.drive.turn_rate_rps == 0.0; }

TEST(Navigator, DrivesOnAFreshFrameAndStopsWhenItIsStale) {
  std::vector<std::string> errors;
  NavigatorConfig config;
  config.on_error = [&](const std::string& e) { errors.push_back(e); };
  Navigator nav(waffle_policy("stale", 0.5f), config);
  EXPECT_EQ(nav.decide(0.0).stop, StopReason::NoGoal);
  nav.set_goal_in_robot_frame({3.0, 0.0});
  EXPECT_EQ(nav.decide(0.0).stop, StopReason::NoDepth);
  const auto frame = wall_frame();
  nav.submit_depth(view_of(frame), 10.0);
  const NavigatorCommand fresh = nav.decide(10.0 + config.depth_timeout_s - 0.01);
  EXPECT_EQ(fresh.stop, StopReason::None);
  EXPECT_GT(fresh.drive.speed_mps, 0.0);
  EXPECT_NEAR(fresh.depth_age_s, config.depth_timeout_s - 0.01, 1e-9);
  const NavigatorCommand stale = nav.decide(10.0 + config.depth_timeout_s + 0.01);
  EXPECT_EQ(stale.stop, StopReason::StaleDepth);
  EXPECT_TRUE(is_zero(stale));
  // a frame stamped in the future beyond the timeout: a clock problem, no driving
  nav.submit_depth(view_of(frame), 20.0);
  EXPECT_EQ(nav.decide(19.0).stop, StopReason::StaleDepth);
  EXPECT_TRUE(errors.empty());
}

TEST(Navigator, StopsAtTheGoalInEitherFrame) {
  Navigator nav(waffle_policy("goal", 0.5f), NavigatorConfig{});
  const auto frame = wall_frame();
  nav.submit_depth(view_of(frame), 0.0);
  nav.set_goal_in_robot_frame({0.29, 0.0});
  EXPECT_EQ(nav.decide(0.0).stop, StopReason::GoalReached);
  nav.set_goal_in_robot_frame({0.31, 0.0});
  EXPECT_EQ(nav.decide(0.0).stop, StopReason::None);

  nav.set_goal_in_world({5.0, 5.0});
  EXPECT_EQ(nav.decide(0.0).stop, StopReason::NoPose);
  nav.set_pose({4.8, 5.1}, 1.0, 0.0);  // 0.22 m away
  const NavigatorCommand at_goal = nav.decide(0.0);
  EXPECT_EQ(at_goal.stop, StopReason::GoalReached);
  EXPECT_TRUE(is_zero(at_goal));
  nav.set_pose({4.0, 5.0}, 0.0, 0.0);
  EXPECT_EQ(nav.decide(0.0).stop, StopReason::None);
  EXPECT_EQ(nav.decide(1.0).stop, StopReason::StalePose);
  nav.clear_goal();
  EXPECT_EQ(nav.decide(0.0).stop, StopReason::NoGoal);
}

TEST(Navigator, CommandsNeverExceedThePlatformsLimits) {
  // action heads biased to +-40 times the top speed, goals all around, random frames
  const sim::PlatformSpec waffle = testing::platform("turtlebot3_waffle");
  Rng rng(7);
  for (const float bias : {40.0f, -40.0f, 0.0f}) {
    Navigator nav(waffle_policy("limits" + std::to_string(int(bias)), bias), NavigatorConfig{});
    std::vector<std::uint16_t> frame(640 * 480);
    for (int k = 0; k < 40; ++k) {
      for (auto& p : frame) p = std::uint16_t(rng.uniform(0.0, 4000.0));
      nav.submit_depth(view_of(frame), 0.0);
      const double angle = rng.uniform(-M_PI, M_PI);
      nav.set_goal_in_robot_frame({3.0 * std::cos(angle), 3.0 * std::sin(angle)});
      const NavigatorCommand c = nav.decide(0.0);
      ASSERT_EQ(c.stop, StopReason::None);
      EXPECT_GE(c.drive.speed_mps, 0.0);
      EXPECT_LE(c.drive.speed_mps, waffle.max_speed_mps);
      EXPECT_LE(std::abs(c.drive.turn_rate_rps), waffle.max_turn_rate_rps);
    }
  }
  // tighter limits from the robot's own configuration
  NavigatorConfig tight;
  tight.max_speed_mps = 0.1;
  tight.max_turn_rate_rps = 0.5;
  Navigator nav(waffle_policy("limits_tight", 40.0f), tight);
  const auto frame = wall_frame();
  nav.submit_depth(view_of(frame), 0.0);
  nav.set_goal_in_robot_frame({3.0, 0.0});
  const NavigatorCommand c = nav.decide(0.0);
  EXPECT_DOUBLE_EQ(c.drive.speed_mps, 0.1);
  EXPECT_LE(std::abs(c.drive.turn_rate_rps), 0.5);
}

TEST(Navigator, NanFilledOrWronglySizedFramesGiveAZeroCommandAndOneLoggedError) {
  std::vector<std::string> errors;
  NavigatorConfig config;
  config.on_error = [&](const std::string& e) { errors.push_back(e); };
  Navigator nav(waffle_policy("invalid", 0.5f), config);
  nav.set_goal_in_robot_frame({3.0, 0.0});

  std::vector<float> nan_frame(640 * 480, std::numeric_limits<float>::quiet_NaN());
  nav.submit_depth({nan_frame.data(), 640, 480, 0, DepthEncoding::Metres32, false}, 0.0);
  for (int k = 0; k < 3; ++k) {
    const NavigatorCommand c = nav.decide(0.0);
    EXPECT_EQ(c.stop, StopReason::InvalidDepth);
    EXPECT_TRUE(is_zero(c));
  }
  ASSERT_EQ(errors.size(), 1u);  // once per frame, however often it is looked at
  EXPECT_NE(errors[0].find("0.000000% valid pixels"), std::string::npos) << errors[0];

  const std::vector<std::uint16_t> small(320 * 240, 1500);
  nav.submit_depth(view_of(small, 320, 240), 0.1);
  EXPECT_EQ(nav.decide(0.1).stop, StopReason::InvalidDepth);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[1], "depth frame 320 x 240 does not hold the crop 400 x 250 at (-40, -5)");
  nav.submit_depth({nullptr, 640, 480, 0, DepthEncoding::Millimetres16, false}, 0.2);
  EXPECT_EQ(nav.decide(0.2).stop, StopReason::InvalidDepth);
  EXPECT_EQ(errors.size(), 3u);

  // a good frame drives again
  const auto frame = wall_frame();
  nav.submit_depth(view_of(frame), 0.3);
  EXPECT_EQ(nav.decide(0.3).stop, StopReason::None);
  const NavigatorStats s = nav.stats();
  EXPECT_EQ(s.frames, 4u);
  EXPECT_EQ(s.refused, 3u);
  EXPECT_EQ(s.dropped, 0u);
  EXPECT_EQ(s.decisions, 1u);
}

TEST(Navigator, OneProducerAndOneConsumerThread) {
  Navigator nav(waffle_policy("threads", 0.5f), NavigatorConfig{});
  nav.set_goal_in_robot_frame({3.0, 0.0});
  std::atomic<bool> done{false};
  std::atomic<int> submitted{0};
  std::thread producer([&] {
    std::vector<std::uint16_t> frame(640 * 480);
    for (int k = 0; !done && k < 100000; ++k) {
      std::fill(frame.begin(), frame.end(), std::uint16_t(1000 + k % 2000));
      nav.submit_depth(view_of(frame), 0.0);
      ++submitted;
    }
  });
  int decisions = 0;
  while (submitted < 200) {
    const NavigatorCommand c = nav.decide(0.0);
    if (c.stop == StopReason::None) ++decisions;
  }
  done = true;
  producer.join();
  const NavigatorStats s = nav.stats();
  EXPECT_EQ(s.frames, std::uint64_t(submitted.load()));
  EXPECT_EQ(s.decisions, std::uint64_t(decisions));
  EXPECT_GT(s.decisions, 0u);
  // every frame is either used by a decision or dropped (the last one may still wait)
  EXPECT_LE(s.frames - s.dropped, s.decisions + 1);
}

}  // namespace
}  // namespace socnav::deploy
