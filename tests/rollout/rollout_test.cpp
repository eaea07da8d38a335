// The closed loop: observations identical to the data set's, results independent of the
// thread count, the expert reproducing `simulate`, and clear errors for bad policies.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "error_of.h"
#include "socnav/collect/collector.h"
#include "socnav/core/error.h"
#include "socnav/core/rng.h"
#include "socnav/data/dataset.h"
#include "socnav/expert/social_force_expert.h"
#include "socnav/rollout/engine.h"

namespace socnav::rollout {
namespace {

namespace fs = std::filesystem;

const sim::ConfigPaths kPaths{SOCNAV_CONFIGS_DIR};

sensors::SensorConfig paper_sensors() { return sensors::load_sensor_config(kPaths.resolve("sensors", "paper")); }

/// The expert, but asking for its camera frame, so that the engine renders it.
class SeeingExpert : public Policy {
 public:
  std::string name() const override { return "seeing_expert"; }
  std::unique_ptr<Policy> clone() const override { return std::make_unique<SeeingExpert>(); }
  Decision act(const sensors::Observation&, const sim::World& world) override {
    const sim::VelocityCommand c = expert::SocialForceExpert().command(world);
    const double top = world.spec().platform.max_speed_mps;
    return {{float(c.forward_mps / top), float(c.left_mps / top)}, 0.0f, c};
  }
};

TEST(Rollout, ObservationsAreTheDataSetsRowsBitForBit) {
  collect::CollectConfig c;
  c.scenarios = {"passing", "crossing"};
  c.pairs = 200;
  c.eval_pairs = 40;
  c.record_every_steps = 1;
  c.pedestrian_perspectives = 0;
  c.threads = 2;
  c.source = "rollout test";
  const std::string path = (fs::temp_directory_path() / "socnav_rollout_rows.h5").string();
  fs::remove(path);
  collect::collect(c, kPaths, path);
  const data::DatasetReader reader(path);
  std::vector<data::Sample> rows;
  reader.read_range(0, reader.size(), rows);

  std::vector<sim::WorldSpec> worlds;
  for (const std::string& name : c.scenarios) worlds.push_back(sim::load_world_spec(kPaths, name));
  std::vector<EpisodeRequest> requests;
  for (const data::Sample& s : rows) {
    if (requests.empty() || requests.back().seed != Rng::derive(c.seed, std::uint64_t(s.episode))) {
      requests.push_back({std::size_t(s.scenario), Rng::derive(c.seed, std::uint64_t(s.episode))});
    }
  }
  RolloutOptions options;
  options.keep_steps = true;
  const std::vector<EpisodeResult> episodes = run_rollouts(worlds, paper_sensors(), SeeingExpert(), requests, options);
  std::size_t e = 0, compared = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i > 0 && rows[i].episode != rows[i - 1].episode) ++e;
    const StepRecord& step = episodes[e].steps.at(std::size_t(rows[i].step));
    ASSERT_EQ(step.observation.depth, rows[i].depth) << "row " << i;
    ASSERT_EQ(step.observation.desired_force, rows[i].desired_force) << "row " << i;
    // the expert's decision is the data set's action label
    EXPECT_NEAR(step.decision.action[0], rows[i].action[0], 1e-6) << "row " << i;
    EXPECT_NEAR(step.decision.action[1], rows[i].action[1], 1e-6) << "row " << i;
    ++compared;
  }
  EXPECT_EQ(compared, 200u);
}

std::vector<sim::WorldSpec> every_scenario() {
  std::vector<sim::WorldSpec> worlds;
  for (const std::string& name : kPaths.scenario_names()) worlds.push_back(sim::load_world_spec(kPaths, name));
  return worlds;
}

std::vector<EpisodeRequest> test_seeds(const std::vector<sim::WorldSpec>& worlds) {
  std::vector<EpisodeRequest> requests;
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    for (const std::uint64_t seed : worlds[w].scenario.test_seeds) requests.push_back({w, seed});
  }
  return requests;
}

TEST(Rollout, TheExpertInClosedLoopReproducesSimulateOnEveryTestSeed) {
  const std::vector<sim::WorldSpec> worlds = every_scenario();
  RolloutOptions options;
  options.threads = 2;
  const std::vector<EpisodeResult> results =
      run_rollouts(worlds, paper_sensors(), *make_policy("expert"), test_seeds(worlds), options);
  ASSERT_EQ(results.size(), 170u);  // seventeen scenarios, ten test seeds each
  const expert::SocialForceExpert expert;
  for (const EpisodeResult& r : results) {
    sim::World world(worlds[r.request.world]);
    const sim::EpisodeSummary s =
        sim::run_episode(world, r.request.seed, [&](const sim::World& w) { return expert.command(w); });
    const sim::EpisodeSummary& got = r.trajectory.summary;
    EXPECT_EQ(got.outcome, s.outcome) << r.trajectory.scenario << " " << r.request.seed;
    EXPECT_EQ(got.steps, s.steps);
    EXPECT_EQ(got.min_dist_m, s.min_dist_m);
    EXPECT_EQ(got.travel_time_s, s.travel_time_s);
  }
}

TEST(Rollout, ResultsDoNotDependOnTheThreadCount) {
  const std::vector<sim::WorldSpec> worlds = every_scenario();
  std::vector<EpisodeRequest> requests;
  for (std::size_t w = 0; w < worlds.size(); ++w) requests.push_back({w, worlds[w].scenario.test_seeds[0]});
  PolicyOptions stochastic;
  stochastic.stochastic = true;
  const std::unique_ptr<Policy> policy = make_policy("untrained", stochastic);
  RolloutOptions one, two;
  one.keep_steps = two.keep_steps = true;
  two.threads = 2;
  const auto a = run_rollouts(worlds, paper_sensors(), *policy, requests, one);
  const auto b = run_rollouts(worlds, paper_sensors(), *policy, requests, two);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].steps.size(), b[i].steps.size());
    for (std::size_t k = 0; k < a[i].steps.size(); ++k) {
      ASSERT_EQ(a[i].steps[k].decision.action, b[i].steps[k].decision.action) << i << " step " << k;
      ASSERT_EQ(a[i].steps[k].decision.log_prob, b[i].steps[k].decision.log_prob);
    }
    const auto& fa = a[i].trajectory.frames.back();
    const auto& fb = b[i].trajectory.frames.back();
    EXPECT_EQ(fa[0].position, fb[0].position);
  }
}

TEST(Rollout, StepsKnowHowTheEpisodeEnded) {
  // the expert reaches the goal: the last step is done and absorbing, earlier ones neither
  std::vector<sim::WorldSpec> worlds{sim::load_world_spec(kPaths, "passing")};
  RolloutOptions options;
  options.keep_steps = true;
  const auto reached = run_rollouts(worlds, paper_sensors(), *make_policy("expert"), {{0, 1001}}, options);
  ASSERT_EQ(reached[0].trajectory.summary.outcome, sim::EpisodeOutcome::ReachedGoal);
  const auto& steps = reached[0].steps;
  ASSERT_EQ(int(steps.size()), reached[0].trajectory.summary.steps);
  EXPECT_TRUE(steps.back().done && steps.back().absorbing);
  for (std::size_t k = 0; k + 1 < steps.size(); ++k) ASSERT_FALSE(steps[k].done || steps[k].absorbing) << k;
  // the steps' progress adds up to the distance to the goal the episode covered
  const auto& frames = reached[0].trajectory.frames;
  const auto goal_distance = [](const sim::AgentState& robot) { return (robot.goal - robot.position).norm(); };
  double progress = 0;
  for (const StepRecord& step : steps) progress += step.progress_m;
  EXPECT_NEAR(progress, goal_distance(frames.front().front()) - goal_distance(frames.back().front()), 1e-9);
  EXPECT_GT(steps[steps.size() / 2].progress_m, 0.05);  // about 0.12 m a step at full speed
  // cut off by the timeout: done, but not an absorbing state
  worlds[0].scenario.timeout_s = 2.0;
  const auto cut = run_rollouts(worlds, paper_sensors(), *make_policy("expert"), {{0, 1001}}, options);
  EXPECT_EQ(cut[0].trajectory.summary.outcome, sim::EpisodeOutcome::Timeout);
  EXPECT_TRUE(cut[0].steps.back().done);
  EXPECT_FALSE(cut[0].steps.back().absorbing);
  // straight ahead into the slow walker it should overtake, who cannot see it coming: a
  // collision, absorbing
  worlds[0] = sim::load_world_spec(kPaths, "overtaking");
  const auto crash =
      run_rollouts(worlds, paper_sensors(), *make_policy("straight"), {{0, worlds[0].scenario.test_seeds[0]}}, options);
  EXPECT_EQ(crash[0].trajectory.summary.outcome, sim::EpisodeOutcome::Collision);
  EXPECT_TRUE(crash[0].steps.back().collision && crash[0].steps.back().absorbing);
}

TEST(Rollout, ARobotExecutesTheActionWithinItsTopSpeed) {
  // within the unit disc an action is executed as it is; beyond it, scaled onto the edge
  // in the same direction (3, 4) -> (0.6, 0.8); not finite, nothing
  EXPECT_EQ(executed_action({0.3f, -0.4f}), (Action{0.3f, -0.4f}));
  const Action far = executed_action({3.0f, 4.0f});
  EXPECT_FLOAT_EQ(far[0], 0.6f);
  EXPECT_FLOAT_EQ(far[1], 0.8f);
  EXPECT_EQ(executed_action({std::nanf(""), 0.5f}), (Action{0.0f, 0.0f}));
  sim::PlatformSpec p;
  p.max_speed_mps = 0.26;
  const sim::VelocityCommand c = to_command({3.0f, 4.0f}, p);
  EXPECT_NEAR(c.forward_mps, 0.6 * 0.26, 1e-7);
  EXPECT_NEAR(c.left_mps, 0.8 * 0.26, 1e-7);
}

TEST(Rollout, BadPoliciesAreOneLineErrors) {
  using socnav::testing::error_of;
  EXPECT_EQ(error_of([] { make_policy("expret"); }), "--policy expret: no such policy (did you mean expert?)");
  EXPECT_NE(error_of([] { make_policy("robot"); }).find("neither a policy name"), std::string::npos);
  EXPECT_EQ(error_of([] { make_policy("runs/none/best.pt"); }), "--policy runs/none/best.pt: no such file");
  EXPECT_EQ(error_of([] { make_policy("gone.pt"); }), "--policy gone.pt: no such file");
  const std::string truncated = (fs::temp_directory_path() / "socnav_truncated.pt").string();
  std::ofstream(truncated) << "PK\x03\x04 not really a checkpoint";
  EXPECT_NE(error_of([&] { make_policy(truncated); }).find(truncated), std::string::npos);
  PolicyOptions small;
  small.width_px = 40;
  small.height_px = 25;
  const std::unique_ptr<Policy> policy = make_policy("untrained", small);
  std::vector<sim::WorldSpec> worlds{sim::load_world_spec(kPaths, "passing")};
  EXPECT_NE(error_of([&] {
              run_rollouts(worlds, paper_sensors(), *policy, {{0, 1}}, {});
            }).find("was built for 40 x 25 depth frames but the camera renders 80 x 50"),
            std::string::npos);
}

}  // namespace
}  // namespace socnav::rollout
