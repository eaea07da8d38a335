// ORCA against geometry with a known answer: two agents head-on choose mirror-image
// velocities and pass without touching; a static point is never reached within the time
// horizon; alone, an agent takes its preferred velocity. Then the `orca` policy drives the
// robot through scenarios.

#include "socnav/rollout/orca.h"

#include <gtest/gtest.h>

#include "socnav/rollout/dwa.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "error_of.h"
#include "socnav/core/io.h"
#include "socnav/rollout/engine.h"
#include "socnav/sim/config.h"

namespace socnav::rollout {
namespace {

/// The closest `a` and `b` come within `horizon_s` moving at their velocities.
double closest_within(const OrcaBody& a, const OrcaBody& b, double horizon_s) {
  const Vec2 p = b.position - a.position, v = b.velocity - a.velocity;
  const double t = v.squaredNorm() > 0 ? std::clamp(-p.dot(v) / v.squaredNorm(), 0.0, horizon_s) : 0.0;
  return (p + t * v).norm();
}

TEST(Orca, AloneAnAgentTakesItsPreferredVelocityWithinItsTopSpeed) {
  OrcaConfig c;
  c.safety_margin_m = 0.0;
  const OrcaBody self{Vec2(0, 0), Vec2(0, 0), 0.3};
  EXPECT_TRUE(orca_velocity(self, {}, {}, Vec2(0.6, 0.2), 1.0, c, 0.1).isApprox(Vec2(0.6, 0.2)));
  EXPECT_TRUE(orca_velocity(self, {}, {}, Vec2(3.0, 4.0), 1.0, c, 0.1).isApprox(Vec2(0.6, 0.8)));
}

// Head-on, the same speed, a little off the axis so that the side to pass on is defined:
// reciprocity makes the two velocities each other's mirror image, and stepping both with
// what ORCA picks they pass without their discs ever overlapping.
TEST(Orca, TwoAgentsHeadOnPickMirrorImageVelocitiesAndPassWithoutTouching) {
  OrcaConfig c;
  c.safety_margin_m = 0.0;
  c.time_horizon_s = 2.0;
  OrcaBody a{Vec2(-3, 0.01), Vec2(1, 0), 0.3}, b{Vec2(3, -0.01), Vec2(-1, 0), 0.3};
  const Vec2 goal_a(3, 0.01), goal_b(-3, -0.01);
  const double dt = 0.1;
  double closest = INFINITY, sideways = 0.0;
  for (int step = 0; step < 120; ++step) {
    const auto preferred = [](const OrcaBody& x, const Vec2& goal) {
      const Vec2 d = goal - x.position;
      return d.norm() > 1.0 ? Vec2(d.normalized()) : d;
    };
    const Vec2 va = orca_velocity(a, {b}, {}, preferred(a, goal_a), 1.0, c, dt);
    const Vec2 vb = orca_velocity(b, {a}, {}, preferred(b, goal_b), 1.0, c, dt);
    // the configuration is point-symmetric about the origin, and stays so: so are the answers
    EXPECT_NEAR(va.x(), -vb.x(), 1e-9) << "step " << step;
    EXPECT_NEAR(va.y(), -vb.y(), 1e-9) << "step " << step;
    sideways = std::max(sideways, std::abs(va.y()));
    a.velocity = va, b.velocity = vb;
    a.position += dt * va, b.position += dt * vb;
    closest = std::min(closest, (a.position - b.position).norm());
  }
  EXPECT_GE(closest, 0.6 - 1e-6) << "the discs overlapped";
  EXPECT_GT(sideways, 0.1) << "each turned aside";
  EXPECT_LT((a.position - goal_a).norm(), 0.1);
  EXPECT_LT((b.position - goal_b).norm(), 0.1);
}

// A wall's nearest point ahead: the chosen velocity does not bring the body onto it within
// the obstacle horizon, whatever the preferred one asks.
TEST(Orca, AStaticPointIsNotReachedWithinTheObstacleHorizon) {
  OrcaConfig c;
  c.safety_margin_m = 0.0;
  c.obstacle_time_horizon_s = 3.0;
  const OrcaBody wall{Vec2(1.5, 0.0), Vec2::Zero(), 0.0};
  for (const Vec2& wanted : {Vec2(1, 0), Vec2(0.9, 0.3), Vec2(0.7, -0.7)}) {
    OrcaBody self{Vec2(0, 0), Vec2(0.5, 0), 0.3};
    self.velocity = orca_velocity(self, {}, {wall}, wanted, 1.0, c, 0.1);
    EXPECT_GE(closest_within(self, wall, 3.0), 0.3 - 1e-6) << wanted.transpose();
    EXPECT_LE(self.velocity.norm(), 1.0 + 1e-9);
  }
}

/// How many of the test episodes of passing and crossing `name` (a baseline) ends at the goal.
int goals_reached_in_passing_and_crossing(const std::string& name) {
  const sim::ConfigPaths paths{SOCNAV_CONFIGS_DIR};
  PolicyOptions options;
  options.configs_dir = SOCNAV_CONFIGS_DIR;
  const std::unique_ptr<Policy> policy = make_policy(name, options);
  EXPECT_FALSE(policy->needs_observation()) << "it reads the state, not the frame";
  const std::vector<sim::WorldSpec> worlds{sim::load_world_spec(paths, "passing"),
                                           sim::load_world_spec(paths, "crossing")};
  std::vector<EpisodeRequest> requests;
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    for (const std::uint64_t seed : worlds[w].scenario.test_seeds) requests.push_back({w, seed});
  }
  const sensors::SensorConfig sensors = sensors::load_sensor_config(paths.resolve("sensors", "paper"));
  int reached = 0;
  for (const EpisodeResult& r : run_rollouts(worlds, sensors, *policy, requests, {})) {
    reached += r.trajectory.summary.outcome == sim::EpisodeOutcome::ReachedGoal;
  }
  std::printf("%s reached the goal in %d of %zu test episodes of passing and crossing\n", name.c_str(), reached,
              requests.size());
  return reached;
}

// Closed loop: ORCA drives the robot (sim_agent) past the walker of passing and across the
// walker of crossing on their test seeds, reading the people its camera could see.
TEST(Orca, ThePolicyReachesTheGoalInPassingAndCrossing) { EXPECT_GE(goals_reached_in_passing_and_crossing("orca"), 18); }

TEST(Orca, ABadConfigNamesTheFileAndKey) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("socnav_orca_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "baselines");
  std::string yaml = read_file(std::string(SOCNAV_CONFIGS_DIR) + "/baselines/orca.yaml");
  yaml.replace(yaml.find("time_horizon_s: 5.0"), 19, "time_horizon_s: -1");
  write_file_atomically((dir / "baselines" / "orca.yaml").string(), yaml);
  PolicyOptions options;
  options.configs_dir = dir.string();
  EXPECT_EQ(socnav::testing::error_of([&] { make_policy("orca", options); }),
            (dir / "baselines" / "orca.yaml").string() +
                ": time_horizon_s = -1 is outside the allowed range [0.1, 100]");
  std::filesystem::remove_all(dir);
}

// The dynamic window is what the platform's accelerations reach in one window step, within
// its speed and turn limits: from 0.5 m/s and 1 rad/s with 2 m/s^2 and 10 rad/s^2 over
// 0.25 s, speeds [0, 1.0] (0.5 -+ 0.5) and turn rates [-1.5, 3.0] (1 -+ 2.5, cut at 3).
TEST(Dwa, TheWindowIsWhatTheAccelerationsReachWithinTheLimits) {
  sim::PlatformSpec p;
  p.max_speed_mps = 1.2, p.max_turn_rate_rps = 3.0, p.max_accel_mps2 = 2.0, p.max_angular_accel_rps2 = 10.0;
  DwaConfig c;
  const DynamicWindow w = dynamic_window(0.5, 1.0, p, c);
  EXPECT_DOUBLE_EQ(w.speed_lo_mps, 0.0);
  EXPECT_DOUBLE_EQ(w.speed_hi_mps, 1.0);
  EXPECT_DOUBLE_EQ(w.turn_lo_rps, -1.5);
  EXPECT_DOUBLE_EQ(w.turn_hi_rps, 3.0);
  // the choice lies in it, and in an empty plane it heads for the goal at speed
  const DwaChoice free = dwa_choose(Vec2(0, 0), 0.0, 0.5, 1.0, Vec2(10, 0), 0.3, p, c, [](const ArcPose&) { return 5.0; });
  EXPECT_TRUE(free.admissible);
  EXPECT_GE(free.speed_mps, w.speed_lo_mps);
  EXPECT_LE(free.speed_mps, w.speed_hi_mps);
  EXPECT_GE(free.turn_rate_rps, w.turn_lo_rps);
  EXPECT_LE(free.turn_rate_rps, w.turn_hi_rps);
  EXPECT_NEAR(free.speed_mps, 1.0, 1e-9);
  // a wall 0.4 m ahead: no arc that cannot brake before it (v <= sqrt(2 d a))
  const auto wall = [](const ArcPose& pose) { return 0.4 - pose.position.x(); };
  const DwaChoice braking = dwa_choose(Vec2(0, 0), 0.0, 0.5, 0.0, Vec2(10, 0), 0.3, p, c, wall);
  if (braking.admissible) {
    EXPECT_LE(braking.speed_mps, std::sqrt(2.0 * 0.4 * 2.0) + 1e-9);
  }
  EXPECT_LT(braking.speed_mps, 0.5) << "it slows down";
}

// Closed loop, as ORCA: DWA reaches the goal in passing and crossing's test seeds.
TEST(Dwa, ThePolicyReachesTheGoalInPassingAndCrossing) { EXPECT_GE(goals_reached_in_passing_and_crossing("dwa"), 18); }

}  // namespace
}  // namespace socnav::rollout
