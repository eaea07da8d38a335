// The effect on the pedestrians: an episode against the same seed without the robot.

#include <gtest/gtest.h>

#include <cmath>

#include "socnav/core/error.h"
#include "socnav/eval/metrics.h"
#include "socnav/eval/report.h"
#include "socnav/sim/episode.h"
#include "test_trajectories.h"

namespace socnav::eval {
namespace {

using testing::Mover;
using testing::straight_lines;

Interval fixed(double v) { return {v, v}; }

// an open floor with the robot standing at `robot_at` and one pedestrian walking from
// (-6, 0.3) to (6, 0.3), past the robot's start at the origin if it stands there
sim::WorldSpec one_walker(const Vec2& robot_at) {
  sim::WorldSpec spec;
  spec.scenario.name = "one_walker";
  spec.scenario.timeout_s = 12.0;
  spec.scenario.robot.start = {fixed(robot_at.x()), fixed(robot_at.y()), fixed(0)};
  spec.scenario.robot.goal = {fixed(robot_at.x() + 100), fixed(robot_at.y())};
  sim::PedestrianSpawn p;
  p.start = {fixed(-6), fixed(0.3), fixed(0)};
  p.goal = {fixed(6), fixed(0.3)};
  spec.scenario.pedestrians = {p};
  return spec;
}

// the robot stands still for the episode; the same seed without it
EpisodeMetrics standing_robot(const Vec2& robot_at) {
  sim::World world(one_walker(robot_at));
  sim::Trajectory episode;
  sim::run_episode(
      world, 1, [](const sim::World&) { return sim::VelocityCommand{}; }, &episode);
  const sim::Trajectory without = sim::run_without_robot(world, 1);
  return compute_metrics(episode, MetricsConfig::for_sim(world.spec().sim), "still", &without);
}

TEST(CrowdEffect, ARobotInTheWayMovesThePedestrianAndOneFarAwayDoesNot) {
  const EpisodeMetrics in_the_way = standing_robot(Vec2(0, 0));
  ASSERT_TRUE(in_the_way.ped_deviation_max_m.has_value());
  EXPECT_GT(*in_the_way.ped_deviation_max_m, 0.1) << "it walks around the robot";
  EXPECT_GT(*in_the_way.ped_deviation_mean_m, 0.0);
  EXPECT_GT(*in_the_way.ped_extra_work_jpkg, 0.0);
  EXPECT_GT(*in_the_way.ped_delay_s, 0.0) << "the detour takes time";
  const EpisodeMetrics far = standing_robot(Vec2(0, 50));
  EXPECT_EQ(*far.ped_deviation_mean_m, 0.0);
  EXPECT_EQ(*far.ped_deviation_max_m, 0.0);
  EXPECT_EQ(*far.ped_delay_s, 0.0);
  EXPECT_EQ(*far.ped_extra_work_jpkg, 0.0);
}

// hand-built: the pedestrian drifts 0.1 m/s sideways from where it walks without the
// robot, and each run's goal and arrival are set by hand
TEST(CrowdEffect, DeviationAndDelayOfAHandBuiltPair) {
  const Mover robot{Vec2(0, -50), Vec2::Zero(), 0.0};
  sim::Trajectory without =
      straight_lines({robot, Mover{Vec2(0, 1), Vec2(1, 0), 0.0}}, 100, 0.1, sim::EpisodeOutcome::Timeout);
  sim::Trajectory episode =
      straight_lines({robot, Mover{Vec2(0, 1), Vec2(1, 0.1), 0.0}}, 100, 0.1, sim::EpisodeOutcome::Timeout);
  for (sim::Trajectory* t : {&without, &episode}) {
    for (auto& frame : t->frames) frame[1].goal = Vec2(20, 1);
  }
  EpisodeMetrics m = compute_metrics(episode, MetricsConfig{}, "bc", &without);
  // 0.1 t at t = 0, 0.1, ..., 10: mean 0.5 m, largest 1 m
  EXPECT_NEAR(*m.ped_deviation_mean_m, 0.5, 1e-12);
  EXPECT_NEAR(*m.ped_deviation_max_m, 1.0, 1e-12);
  // neither arrives: the rest of the way to 0.7 m from the goal at 1.2 m/s, from (10, 2) and (10, 1)
  EXPECT_NEAR(*m.ped_delay_s, ((std::sqrt(101.0) - 0.7) - (10.0 - 0.7)) / 1.2, 1e-12);
  // turned back at its goal after 3 s without the robot, not at all with it, or after 5 s
  for (std::size_t k = 30; k < without.frames.size(); ++k) without.frames[k][1].goal = Vec2(0, 1);
  m = compute_metrics(episode, MetricsConfig{}, "bc", &without);
  EXPECT_NEAR(*m.ped_delay_s, 10.0 + (std::sqrt(101.0) - 0.7) / 1.2 - 3.0, 1e-12);
  for (std::size_t k = 50; k < episode.frames.size(); ++k) episode.frames[k][1].goal = Vec2(0, 1);
  m = compute_metrics(episode, MetricsConfig{}, "bc", &without);
  EXPECT_NEAR(*m.ped_delay_s, 2.0, 1e-12);
  EXPECT_FALSE(compute_metrics(episode, MetricsConfig{}, "bc").ped_deviation_mean_m.has_value())
      << "no run without the robot, no effect";
}

// recorded people: one enters at 2 s and leaves at 8 s in both runs, 0.1 t off their path
// with the robot; a second never comes on stage
TEST(CrowdEffect, ARecordedPersonCountsWhileOnStageInBothRunsAndSomeoneNeverThereNotAtAll) {
  const Mover robot{Vec2(0, -50), Vec2::Zero(), 0.0};
  const Mover unused{Vec2::Zero(), Vec2::Zero(), 0.0};
  sim::Trajectory without =
      straight_lines({robot, Mover{Vec2(0, 1), Vec2(1, 0), 0.0}, unused}, 100, 0.1, sim::EpisodeOutcome::Timeout);
  sim::Trajectory episode =
      straight_lines({robot, Mover{Vec2(0, 1), Vec2(1, 0.1), 0.0}, unused}, 100, 0.1, sim::EpisodeOutcome::Timeout);
  for (sim::Trajectory* t : {&without, &episode}) {
    for (std::size_t k = 0; k < t->frames.size(); ++k) {
      if (k < 20 || k >= 80) t->frames[k][1].position = sim::offstage_position(1);
      t->frames[k][1].goal = Vec2(20, 1);
      t->frames[k][2].position = sim::offstage_position(2);
    }
  }
  const EpisodeMetrics m = compute_metrics(episode, MetricsConfig{}, "bc", &without);
  // 0.1 t at t = 2.0, 2.1, ..., 7.9: mean 0.495 m, largest 0.79 m, over the one who was there
  EXPECT_NEAR(*m.ped_deviation_mean_m, 0.495, 1e-12);
  EXPECT_NEAR(*m.ped_deviation_max_m, 0.79, 1e-12);
  EXPECT_NEAR(*m.ped_delay_s, 0.0, 1e-12) << "left at 8 s in both runs";
}

// the pedestrian backs away (0.01 m a step) from a robot standing 1 m ahead of it, both
// recorded still: the pair force is exp(-d / gamma) along the line between them (pedsim's
// form with |D| = 1, theta = 0), so its work over a step is k_soc exp(-d / gamma) 0.01 m
TEST(CrowdEffect, ExtraWorkOfTheSocialForce) {
  sim::Trajectory episode =
      straight_lines({Mover{Vec2(0, 0), Vec2::Zero(), 0.0}, Mover{Vec2(0, 1), Vec2(0, 0.1), -0.5 * kPi}}, 20, 0.1,
                     sim::EpisodeOutcome::Timeout);
  for (auto& frame : episode.frames) frame[1].velocity = Vec2::Zero();
  sim::Trajectory without = episode;
  for (auto& frame : without.frames) frame[0].position = Vec2(1e7, 1e7);
  double expected = 0.0;
  for (int k = 0; k < 20; ++k) expected += 6.0 * std::exp(-(1.0 + 0.01 * k) / 0.35) * 0.01;
  const EpisodeMetrics m = compute_metrics(episode, MetricsConfig{}, "bc", &without);
  EXPECT_NEAR(*m.ped_extra_work_jpkg, expected, 1e-12);
  EXPECT_EQ(*m.ped_deviation_max_m, 0.0);
}

TEST(CrowdEffect, AMismatchedRunWithoutTheRobotIsRefused) {
  const Mover robot{Vec2(0, 0), Vec2(1, 0), 0.0}, walker{Vec2(5, 1), Vec2::Zero(), 0.0};
  const sim::Trajectory episode = straight_lines({robot, walker}, 10, 0.1, sim::EpisodeOutcome::Timeout);
  sim::Trajectory other_seed = episode;
  other_seed.seed = 8;
  EXPECT_THROW(compute_metrics(episode, MetricsConfig{}, "bc", &other_seed), Error);
  const sim::Trajectory shorter = straight_lines({robot, walker}, 5, 0.1, sim::EpisodeOutcome::Timeout);
  EXPECT_THROW(compute_metrics(episode, MetricsConfig{}, "bc", &shorter), Error);
  const sim::Trajectory other_crowd = straight_lines({robot, walker, walker}, 10, 0.1, sim::EpisodeOutcome::Timeout);
  EXPECT_THROW(compute_metrics(episode, MetricsConfig{}, "bc", &other_crowd), Error);
  const sim::Trajectory slower = straight_lines({robot, walker}, 10, 0.2, sim::EpisodeOutcome::Timeout);
  EXPECT_THROW(compute_metrics(episode, MetricsConfig{}, "bc", &slower), Error);
  EXPECT_THROW(evaluate({{"bc", "passing", {episode}}}, MetricsConfig{}, {}, {episode, episode}), Error)
      << "two runs without the robot of one seed";
}

// one run without the robot per scenario and seed serves every policy's episode of that seed
TEST(CrowdEffect, EvaluateMatchesEachEpisodeWithItsSeedsRun) {
  const Mover walker{Vec2(5, 1), Vec2::Zero(), 0.0};
  sim::Trajectory episode =
      straight_lines({Mover{Vec2(0, 0), Vec2(1, 0), 0.0}, walker}, 10, 0.1, sim::EpisodeOutcome::Timeout);
  sim::Trajectory other = episode;
  other.seed = 9;
  sim::Trajectory without = episode;
  for (auto& frame : without.frames) frame[1].position += Vec2(0, 0.5);
  const Evaluation ev =
      evaluate({{"bc", "passing", {episode, other}}, {"gail", "passing", {episode}}}, MetricsConfig{}, {}, {without});
  ASSERT_EQ(ev.episodes.size(), 3u);
  EXPECT_NEAR(*ev.episodes[0].ped_deviation_mean_m, 0.5, 1e-12);
  EXPECT_FALSE(ev.episodes[1].ped_deviation_mean_m.has_value()) << "seed 9 has no run without the robot";
  EXPECT_NEAR(*ev.episodes[2].ped_deviation_mean_m, 0.5, 1e-12);
  EXPECT_EQ(ev.summaries.front().ped_deviation_mean_m.n, 1);
}

}  // namespace
}  // namespace socnav::eval
