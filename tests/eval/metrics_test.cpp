#include "socnav/eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "socnav/core/error.h"
#include "socnav/eval/trajectory_io.h"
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

// the guidelines' metrics

// `corners` driven at the given times, the robot facing along each leg, reaching the goal
// at the last corner
sim::Trajectory polyline(const std::vector<Vec2>& corners, const std::vector<double>& times_s) {
  sim::Trajectory t = straight_lines({Mover{}}, int(corners.size()) - 1, 1.0, sim::EpisodeOutcome::ReachedGoal);
  for (std::size_t k = 0; k < corners.size(); ++k) {
    sim::AgentState& robot = t.frames[k][0];
    robot.position = corners[k];
    robot.goal = corners.back();
    const Vec2 leg = corners[std::min(k + 1, corners.size() - 1)] - corners[k == corners.size() - 1 ? k - 1 : k];
    robot.heading = std::atan2(leg.y(), leg.x());
    t.t_s[k] = times_s[k];
  }
  return t;
}

TEST(GuidelineMetrics, NearMissesAreTheTimeBelowEachBodyGap) {
  // centre distance below g + 0.5 for 2 * sqrt((g + 0.5)^2 - 0.6^2) s at 1 m/s
  const EpisodeMetrics m = compute_metrics(robot_pass({standing({5.0, 0.6})}), MetricsConfig{}, "bc");
  EXPECT_NEAR(m.near_miss_time_s, 2.0 * std::sqrt(0.75 * 0.75 - 0.36), 1e-9);
  EXPECT_NEAR(m.close_pass_time_s, 2.0 * std::sqrt(1.0 - 0.36), 1e-9);
  const EpisodeMetrics far = compute_metrics(robot_pass({standing({5.0, 1.0})}), MetricsConfig{}, "bc");
  EXPECT_EQ(far.near_miss_time_s, 0.0) << "a 0.5 m gap at the closest point";
  EXPECT_NEAR(far.close_pass_time_s, 0.0, 1e-9);
}

TEST(GuidelineMetrics, SocialZoneIsTheBandFromPersonalToSocialSpace) {
  // gap in [1.2, 3.6): centre distance in [1.7, 4.1) at lateral offset 1 m
  const EpisodeMetrics m = compute_metrics(robot_pass({standing({5.0, 1.0})}), MetricsConfig{}, "bc");
  EXPECT_NEAR(m.social_zone_time_s, 2.0 * std::sqrt(4.1 * 4.1 - 1.0) - 2.0 * std::sqrt(1.7 * 1.7 - 1.0), 1e-9);
  const EpisodeMetrics beyond = compute_metrics(robot_pass({standing({5.0, 4.2})}), MetricsConfig{}, "bc");
  EXPECT_EQ(beyond.social_zone_time_s, 0.0);
}

TEST(GuidelineMetrics, MinTimeToCollisionAtConstantVelocities) {
  // one 0.1 s step; closing at 2 m/s, contact at a centre distance of 0.5 m (head on) or
  // where the 0.4 m lateral offset leaves sqrt(0.5^2 - 0.4^2) = 0.3 m along x
  const Mover robot{Vec2(0, 0), Vec2(1, 0), 0.0};
  const auto ttc = [&](const Mover& pedestrian) {
    return compute_metrics(straight_lines({robot, pedestrian}, 1, 0.1, sim::EpisodeOutcome::Timeout), MetricsConfig{},
                           "bc")
        .min_ttc_s;
  };
  ASSERT_TRUE(ttc({Vec2(10, 0), Vec2(-1, 0), kPi}).has_value());
  EXPECT_NEAR(*ttc({Vec2(10, 0), Vec2(-1, 0), kPi}), (9.8 - 0.5) / 2.0, 1e-9) << "the later frame is closer";
  EXPECT_NEAR(*ttc({Vec2(10, 0.4), Vec2(-1, 0), kPi}), (9.8 - 0.3) / 2.0, 1e-9);
  EXPECT_FALSE(ttc({Vec2(10, 0.6), Vec2(-1, 0), kPi}).has_value()) << "passes 0.1 m clear";
  EXPECT_FALSE(ttc({Vec2(-3, 0), Vec2(-1, 0), kPi}).has_value()) << "moving apart";
  EXPECT_EQ(*ttc({Vec2(0.4, 0), Vec2(1, 0), 0.0}), 0.0) << "touching";
  EXPECT_FALSE(compute_metrics(robot_pass({}), MetricsConfig{}, "bc").min_ttc_s.has_value()) << "no pedestrian";
}

TEST(GuidelineMetrics, PathEfficiencyIsTheShortestPathOverTheDrivenOne) {
  EXPECT_EQ(*compute_metrics(robot_pass({}), MetricsConfig{}, "bc").path_efficiency, 1.0);
  // a dog-leg of 5 + 5 m between points 8 m apart
  sim::Trajectory t = polyline({{0, 0}, {4, 3}, {8, 0}}, {0, 5, 10});
  EXPECT_NEAR(*compute_metrics(t, MetricsConfig{}, "bc").path_efficiency, 0.8, 1e-12);
  EXPECT_FALSE(compute_metrics(t, MetricsConfig{}, "bc").path_efficiency_obstacles.has_value())
      << "no obstacle in the scenario";
  // around a 0.5 m pillar at (4, 0), grown by the robot's 0.25 m: two tangents and an arc
  sim::Obstacle pillar;
  pillar.centre = Vec2(4, 0);
  pillar.radius_m = 0.5;
  t.obstacles = {pillar};
  const double rho = 0.75, around = 2.0 * std::sqrt(16.0 - rho * rho) + rho * (kPi - 2.0 * std::acos(rho / 4.0));
  EXPECT_NEAR(*compute_metrics(t, MetricsConfig{}, "bc").path_efficiency_obstacles, around / 10.0, 1e-9);
  t.summary.outcome = sim::EpisodeOutcome::Timeout;
  EXPECT_FALSE(compute_metrics(t, MetricsConfig{}, "bc").path_efficiency.has_value()) << "only at the goal";
}

TEST(GuidelineMetrics, PathIrregularityIsTheTurningBeyondFacingTheGoal) {
  // starts facing +y with the goal along +x (pi/2 needed), then two 0.3 rad swerves
  sim::Trajectory t = robot_pass({});
  for (auto& frame : t.frames) frame[0].heading = 0.0;
  t.frames[0][0].heading = 0.5 * kPi;
  t.frames[50][0].heading = 0.3;
  t.frames[60][0].heading = -0.3;
  EXPECT_NEAR(compute_metrics(t, MetricsConfig{}, "bc").path_irregularity_rad, 4 * 0.3, 1e-12);
  for (auto& frame : t.frames) frame[0].heading = 0.5 * kPi;
  EXPECT_EQ(compute_metrics(t, MetricsConfig{}, "bc").path_irregularity_rad, 0.0) << "turning less is none";
}

TEST(GuidelineMetrics, TimeNotMovingCountsStepsBelowTheSpeedThreshold) {
  // 0.04 m/s for 2 s (still), 0.06 m/s for 2 s (moving), then 1 m/s
  sim::Trajectory t = robot_pass({});
  for (std::size_t k = 0; k < t.frames.size(); ++k) {
    const double s = t.t_s[k];
    t.frames[k][0].position.x() = s <= 2.0 ? 0.04 * s : s <= 4.0 ? 0.08 + 0.06 * (s - 2.0) : 0.2 + (s - 4.0);
  }
  EXPECT_NEAR(compute_metrics(t, MetricsConfig{}, "bc").time_not_moving_s, 2.0, 1e-9);
  EXPECT_EQ(compute_metrics(robot_pass({}), MetricsConfig{}, "bc").time_not_moving_s, 0.0);
}

TEST(GuidelineMetrics, JerkIsTheRateOfChangeOfTheAcceleration) {
  // v = c t^2 / 2 along x: the acceleration c t grows at c = 3 m/s^3; constant acceleration has none
  sim::Trajectory t = robot_pass({});
  for (std::size_t k = 0; k < t.frames.size(); ++k) t.frames[k][0].velocity = Vec2(1.5 * t.t_s[k] * t.t_s[k], 0.0);
  EXPECT_NEAR(compute_metrics(t, MetricsConfig{}, "bc").jerk_mps3, 3.0, 1e-9);
  for (std::size_t k = 0; k < t.frames.size(); ++k) t.frames[k][0].velocity = Vec2(0.0, 2.0 * t.t_s[k]);
  EXPECT_NEAR(compute_metrics(t, MetricsConfig{}, "bc").jerk_mps3, 0.0, 1e-9);
}

TEST(GuidelineMetrics, GroupIntrusionIsTimeInsideTheMembersHull) {
  const auto member = [](const Vec2& at) { return standing(at); };
  const auto intrusion = [](sim::Trajectory t, const std::vector<int>& groups) {
    for (auto& frame : t.frames) {
      for (std::size_t i = 1; i < frame.size(); ++i) frame[i].group = groups[i - 1];
    }
    return compute_metrics(t, MetricsConfig{}, "bc");
  };
  // between a pair at (5, +-1): inside the 0.25 m wide capsule for |x - 5| < 0.25
  const sim::Trajectory pair = robot_pass({member({5, -1}), member({5, 1})});
  EXPECT_NEAR(intrusion(pair, {0, 0}).group_intrusion_time_s, 0.5, 1e-9);
  EXPECT_EQ(intrusion(pair, {0, 0}).group_intrusions, 1);
  EXPECT_EQ(intrusion(pair, {-1, -1}).group_intrusion_time_s, 0.0) << "two people walking alone";
  EXPECT_EQ(intrusion(pair, {0, 1}).group_intrusion_time_s, 0.0) << "groups of one";
  // past a pair at (5, 1) and (5, 2): 1 m from its hull
  EXPECT_EQ(intrusion(robot_pass({member({5, 1}), member({5, 2})}), {0, 0}).group_intrusion_time_s, 0.0);
  // through a triangle (5, +-1), (7, 0): from x = 4.75 to 7.25
  const EpisodeMetrics triangle = intrusion(robot_pass({member({5, -1}), member({5, 1}), member({7, 0})}), {3, 3, 3});
  EXPECT_NEAR(triangle.group_intrusion_time_s, 2.5, 1e-9);
  EXPECT_EQ(triangle.group_intrusions, 1);
  // two groups around the same place count once in time, twice in entries
  const EpisodeMetrics two =
      intrusion(robot_pass({member({5, -1}), member({5, 1}), member({5, -2}), member({5, 2})}), {0, 0, 1, 1});
  EXPECT_NEAR(two.group_intrusion_time_s, 0.5, 1e-9);
  EXPECT_EQ(two.group_intrusions, 2);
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
  const auto message = [](MetricsConfig bad) {
    try {
      bad.validate();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  c = MetricsConfig{};
  c.near_miss_m = 0.6;
  EXPECT_NE(message(c).find("near_miss_m"), std::string::npos) << message(c);
  c = MetricsConfig{};
  c.close_pass_m = 0.0;
  EXPECT_NE(message(c).find("close_pass_m"), std::string::npos) << message(c);
  c = MetricsConfig{};
  c.social_m = 1.0;
  EXPECT_NE(message(c).find("social_m"), std::string::npos) << message(c);
  c = MetricsConfig{};
  c.still_speed_mps = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(c).find("still_speed_mps"), std::string::npos) << message(c);
}

TEST(MetricsConfig, ForSimTakesTheSocialForceAndItsFactor) {
  sim::SimConfig sim;
  sim.dynamics.k_soc = 3.5;
  sim.social_force.gamma = 0.5;
  const MetricsConfig c = MetricsConfig::for_sim(sim);
  EXPECT_EQ(c.k_soc, 3.5);
  EXPECT_EQ(c.social_force.gamma, 0.5);
}

// who hit whom: a contact at 1.6 s, where the bodies (0.25 m each) first overlap along a
// 0.1 s step; the episode ends there as the simulator ends it
EpisodeMetrics contact(const Vec2& robot_velocity, const Vec2& pedestrian_velocity, const Vec2& pedestrian_start) {
  sim::Trajectory t =
      straight_lines({Mover{Vec2::Zero(), robot_velocity, 0.0}, Mover{pedestrian_start, pedestrian_velocity, kPi}}, 16,
                     0.1, sim::EpisodeOutcome::Collision);
  t.summary.collisions = 1;
  return compute_metrics(t, MetricsConfig{}, "bc");
}

TEST(WhoHitWhom, SomeoneWalkingIntoAStandingRobotCausedTheCollision) {
  // 2 m apart, closing at 1 m/s: 0.5 m at 1.5 s, 0.4 m at 1.6 s
  const EpisodeMetrics m = contact(Vec2::Zero(), Vec2(-1, 0), Vec2(2, 0));
  EXPECT_EQ(m.outcome, Outcome::PedestrianCollision);
  EXPECT_EQ(m.pedestrian_caused_collisions, 1);
  EXPECT_EQ(m.robot_caused_collisions, 0);
}

TEST(WhoHitWhom, TheRobotDrivingIntoSomeoneCausedIt) {
  const EpisodeMetrics m = contact(Vec2(1, 0), Vec2::Zero(), Vec2(2, 0));
  EXPECT_EQ(m.robot_caused_collisions, 1);
  EXPECT_EQ(m.pedestrian_caused_collisions, 0);
  // creeping toward them at 0.05 m/s (under the 0.1 m/s threshold) while they walk in
  const EpisodeMetrics creeping = contact(Vec2(0.05, 0), Vec2(-0.95, 0), Vec2(2, 0));
  EXPECT_EQ(creeping.pedestrian_caused_collisions, 1);
  // at 0.2 m/s it is the robot's doing, whoever else moved
  const EpisodeMetrics driving = contact(Vec2(0.2, 0), Vec2(-0.8, 0), Vec2(2, 0));
  EXPECT_EQ(driving.robot_caused_collisions, 1);
}

TEST(WhoHitWhom, AWallContactIsTheRobots) {
  sim::Trajectory t = robot_pass({}, sim::EpisodeOutcome::Collision);
  t.walls = {Segment{Vec2(10.1, -5), Vec2(10.1, 5)}};
  t.summary.collisions = 1;
  const EpisodeMetrics m = compute_metrics(t, MetricsConfig{}, "bc");
  EXPECT_EQ(m.robot_caused_collisions, 1);
  EXPECT_EQ(m.pedestrian_caused_collisions, 0);
}

TEST(Offstage, SomeoneOutOfTheSceneCountsInNoDistanceAndTheirEntranceIsNoPath) {
  // someone stands at (5, 1) from 6 s on; the robot passes x = 5 at 5 s
  sim::Trajectory t = robot_pass({standing({5.0, 1.0})});
  for (std::size_t k = 0; k < 60; ++k) t.frames[k][1].position = sim::offstage_position(1);
  const EpisodeMetrics m = compute_metrics(t, MetricsConfig{}, "bc");
  ASSERT_TRUE(m.min_dist_m);
  EXPECT_NEAR(*m.min_dist_m, std::sqrt(2.0), 1e-9) << "at 6 s, 1 m ahead and 1 m aside";
  // body gap below 1.2 m: centre distance below 1.7 m, x - 5 below sqrt(1.7^2 - 1) = 1.375
  EXPECT_NEAR(m.personal_time_s, 1.375 - 1.0, 1e-3);
  // nobody ever on stage: no min-dist at all
  for (auto& frame : t.frames) frame[1].position = sim::offstage_position(1);
  EXPECT_FALSE(compute_metrics(t, MetricsConfig{}, "bc").min_dist_m);
}

TEST(Offstage, ATrajectoryFileKeepsSomeoneOffstageAndAnEpisodeWithNobodyNear) {
  sim::Trajectory t = robot_pass({standing({5.0, 1.0})});
  for (auto& frame : t.frames) frame[1].position = sim::offstage_position(1);
  t.summary.min_dist_m = std::numeric_limits<double>::infinity();
  const sim::Trajectory back = trajectory_from_json(trajectory_to_json(t), "t.json");
  EXPECT_EQ(back.frames[3][1].position, sim::offstage_position(1));
  EXPECT_EQ(back.summary.min_dist_m, std::numeric_limits<double>::infinity());
  // anywhere else that far is no place a world can have
  t.frames[3][1].position = sim::offstage_position(2);
  EXPECT_THROW(trajectory_from_json(trajectory_to_json(t), "t.json"), Error);
}

}  // namespace
}  // namespace socnav::eval
