#include "socnav/eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "socnav/core/error.h"
#include "test_trajectories.h"

namespace socnav::eval {
namespace {

using testing::Mover;
using testing::robot_pass;
using testing::straight_lines;

// a pedestrian standing still at `at`, facing -y (away from a robot passing below it)
Mover standing(const Vec2& at, double heading = -0.5 * kPi) { return Mover{at, Vec2::Zero(), heading}; }

TEST(EpisodeMetrics, StraightPathHasItsLengthAndTravelTime) {
  const EpisodeMetrics m = compute_metrics(robot_pass({}), MetricsConfig{}, "bc");
  EXPECT_EQ(m.outcome, Outcome::ReachedGoal);
  EXPECT_EQ(m.policy, "bc");
  EXPECT_EQ(m.scenario, "passing");
  EXPECT_EQ(m.steps, 100);
  EXPECT_NEAR(m.path_length_m, 10.0, 1e-9);
  ASSERT_TRUE(m.travel_time_s.has_value());
  EXPECT_NEAR(*m.travel_time_s, 10.0, 1e-9);
  EXPECT_FALSE(m.min_dist_m.has_value()) << "no pedestrian, no min-dist";
  EXPECT_NEAR(m.angular_accel_rps2, 0.0, 1e-12);
  EXPECT_EQ(m.intimate_time_s, 0.0);
}

TEST(EpisodeMetrics, MinDistIsTheClosestApproachEvenBetweenFrames) {
  // the robot passes x = 5.05 between the frames at x = 5.0 and 5.1
  const EpisodeMetrics m = compute_metrics(robot_pass({standing({5.05, 1.0})}), MetricsConfig{}, "bc");
  ASSERT_TRUE(m.min_dist_m.has_value());
  EXPECT_NEAR(*m.min_dist_m, 1.0, 1e-9);
}

TEST(EpisodeMetrics, TimeInPersonalAndIntimateSpaceOfAPassedPedestrian) {
  // body gap below g means centre distance below g + 0.5 (two 0.25 m radii); at lateral
  // offset y and 1 m/s that lasts 2 * sqrt((g + 0.5)^2 - y^2) seconds
  const MetricsConfig config;
  const EpisodeMetrics far = compute_metrics(robot_pass({standing({5.0, 1.0})}), config, "bc");
  EXPECT_NEAR(far.intimate_time_s, 0.0, 1e-12) << "0.5 m gap at the closest point is outside 0.45 m";
  EXPECT_NEAR(far.personal_time_s, 2.0 * std::sqrt(1.7 * 1.7 - 1.0), 1e-9);

  const EpisodeMetrics near = compute_metrics(robot_pass({standing({5.0, 0.6})}), config, "bc");
  EXPECT_NEAR(near.intimate_time_s, 2.0 * std::sqrt(0.95 * 0.95 - 0.36), 1e-9);
  EXPECT_NEAR(near.personal_time_s, 2.0 * std::sqrt(1.7 * 1.7 - 0.36), 1e-9);
}

TEST(EpisodeMetrics, TimeNearTwoPedestriansAtOnceCountsOnce) {
  const EpisodeMetrics m =
      compute_metrics(robot_pass({standing({5.0, 1.0}), standing({5.0, -1.0}, 0.5 * kPi)}), MetricsConfig{}, "bc");
  EXPECT_NEAR(m.personal_time_s, 2.0 * std::sqrt(1.7 * 1.7 - 1.0), 1e-9);
}

TEST(EpisodeMetrics, TimeoutHasNoTravelTime) {
  const EpisodeMetrics m =
      compute_metrics(robot_pass({standing({5.0, 1.0})}, sim::EpisodeOutcome::Timeout), MetricsConfig{}, "bc");
  EXPECT_EQ(m.outcome, Outcome::Timeout);
  EXPECT_FALSE(m.travel_time_s.has_value());
  EXPECT_NEAR(m.duration_s, 10.0, 1e-9);
  EXPECT_NEAR(m.path_length_m, 10.0, 1e-9);
}

TEST(EpisodeMetrics, CollisionWithAPedestrianOrAWallIsToldApartByTheLastFrame) {
  // robot stops at x = 10: a pedestrian 0.45 m ahead (contact below 0.5 m), a wall 2 m away
  sim::Trajectory ped = robot_pass({standing({10.45, 0.0})}, sim::EpisodeOutcome::Collision);
  ped.walls = {Segment{{0, 2}, {20, 2}}};
  EXPECT_EQ(classify_outcome(ped), Outcome::PedestrianCollision);

  // a wall 0.2 m beside the robot (contact below its 0.25 m radius), the pedestrian 3 m away
  sim::Trajectory wall = robot_pass({standing({13.0, 0.0})}, sim::EpisodeOutcome::Collision);
  wall.walls = {Segment{{9, 0.2}, {11, 0.2}}};
  EXPECT_EQ(classify_outcome(wall), Outcome::WallCollision);
  const EpisodeMetrics m = compute_metrics(wall, MetricsConfig{}, "bc");
  EXPECT_EQ(m.outcome, Outcome::WallCollision);
  EXPECT_FALSE(m.travel_time_s.has_value());
}

TEST(EpisodeMetrics, ConstantAngularAccelerationIsMeasured) {
  // heading = alpha t^2 / 2 with alpha = 2 rad/s^2 over 1 s
  sim::Trajectory t = robot_pass({}, sim::EpisodeOutcome::ReachedGoal);
  t.frames.resize(11);
  t.t_s.resize(11);
  for (std::size_t k = 0; k < t.frames.size(); ++k) t.frames[k][0].heading = 0.5 * 2.0 * t.t_s[k] * t.t_s[k];
  EXPECT_NEAR(compute_metrics(t, MetricsConfig{}, "bc").angular_accel_rps2, 2.0, 1e-9);
}

TEST(EpisodeMetrics, SocialImpulseOfAStillRobotInFrontOfPedestrians) {
  // both still, the robot 1 m straight ahead: the pair force is exp(-d / gamma) along the
  // line between them (pedsim's form with |D| = 1, theta = 0), here for 2 s
  const Mover robot{Vec2(0, 0), Vec2::Zero(), 0.0};
  const Mover facing_robot{Vec2(0, 1), Vec2::Zero(), -0.5 * kPi};
  const Mover facing_away{Vec2(0, -1), Vec2::Zero(), -0.5 * kPi};
  MetricsConfig config;
  config.k_soc = 6.0;
  const double expected = 6.0 * 2.0 * std::exp(-1.0 / 0.35);
  const auto impulse = [&](const std::vector<Mover>& agents) {
    return compute_metrics(straight_lines(agents, 20, 0.1, sim::EpisodeOutcome::Timeout), config, "bc")
        .social_impulse_mps;
  };
  EXPECT_NEAR(impulse({robot, facing_robot}), expected, 1e-9);
  EXPECT_NEAR(impulse({robot, facing_away}), 0.0, 1e-12) << "a robot behind a pedestrian is not perceived";
  const Mover second{Vec2(1, 0), Vec2::Zero(), kPi};
  EXPECT_NEAR(impulse({robot, facing_robot, second}), 2.0 * expected, 1e-9) << "summed over pedestrians";
}

TEST(EpisodeMetrics, NumericalErrorFramesAreLeftOut) {
  sim::Trajectory t = robot_pass({standing({5.0, 1.0})}, sim::EpisodeOutcome::NumericalError);
  t.frames.back()[0].position = Vec2(std::numeric_limits<double>::quiet_NaN(), 0.0);
  const EpisodeMetrics m = compute_metrics(t, MetricsConfig{}, "bc");
  EXPECT_EQ(m.outcome, Outcome::NumericalError);
  EXPECT_NEAR(m.path_length_m, 9.9, 1e-9);
  ASSERT_TRUE(m.min_dist_m.has_value());
  EXPECT_NEAR(*m.min_dist_m, 1.0, 1e-9);
}

TEST(EpisodeMetrics, UnfinishedOrMalformedTrajectoriesAreRefused) {
  EXPECT_THROW(compute_metrics(robot_pass({}, sim::EpisodeOutcome::Running), MetricsConfig{}, "bc"), Error);
  sim::Trajectory t = robot_pass({});
  t.t_s.pop_back();
  EXPECT_THROW(compute_metrics(t, MetricsConfig{}, "bc"), Error);
  EXPECT_THROW(compute_metrics(sim::Trajectory{}, MetricsConfig{}, "bc"), Error);
}

TEST(MetricsConfig, ValidateNamesTheBadField) {
  MetricsConfig c;
  c.intimate_m = 2.0;
  try {
    c.validate();
    FAIL() << "intimate space beyond personal space was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("intimate_m"), std::string::npos) << e.what();
  }
  c = MetricsConfig{};
  c.personal_m = -1.0;
  EXPECT_THROW(c.validate(), Error);
}

TEST(MetricsConfig, ForSimTakesTheSocialForceAndItsFactor) {
  sim::SimConfig sim;
  sim.dynamics.k_soc = 3.5;
  sim.social_force.gamma = 0.5;
  const MetricsConfig c = MetricsConfig::for_sim(sim);
  EXPECT_EQ(c.k_soc, 3.5);
  EXPECT_EQ(c.social_force.gamma, 0.5);
}

}  // namespace
}  // namespace socnav::eval
