// GAIL: what a step is worth (costs, advantages, the absorbing state), imitation of a
// known expert from a deliberately weak behavior-cloning start, and exact resumption.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "error_of.h"
#include "small_walk.h"
#include "socnav/collect/collector.h"
#include "socnav/core/io.h"
#include "socnav/gail/gail.h"
#include "socnav/gail/returns.h"
#include "socnav/learn/behavior_cloning.h"
#include "socnav/learn/checkpoint.h"
#include "socnav/rollout/engine.h"
#include "socnav/rollout/generator_policy.h"
#include "socnav/rollout/policy.h"

namespace socnav::gail {
namespace {

namespace fs = std::filesystem;
using socnav::testing::error_of;

TEST(Returns, CostsAreTheNormalisedScorePlusTheCollisionCost) {
  // scores 1, 2, 3: mean 2, population standard deviation sqrt(2/3)
  const std::vector<double> c = step_costs({1, 2, 3}, {false, false, true}, 10.0);
  const double sd = std::sqrt(2.0 / 3.0);
  EXPECT_NEAR(c[0], -1 / sd, 1e-12);
  EXPECT_NEAR(c[1], 0.0, 1e-12);
  EXPECT_NEAR(c[2], 1 / sd + 10.0, 1e-12);
  // a score's offset and scale mean nothing
  const std::vector<double> shifted = step_costs({-7.5, -5, -2.5}, {false, false, true}, 10.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(shifted[std::size_t(i)], c[std::size_t(i)], 1e-12);
  // scores that do not vary cost nothing, whatever their value
  for (const double v : step_costs({4, 4, 4}, {false, false, false}, 10.0)) EXPECT_EQ(v, 0.0);
}

TEST(Returns, AdvantagesAreHandComputedGae) {
  // one episode of three steps, then one of two; gamma 0.9, lambda 0.5
  const std::vector<double> r{1, 0, 2, -1, 3}, v{0.5, 0.2, 0.1, 1.0, 0.0};
  const std::vector<bool> end{false, false, true, false, true};
  const Advantages a = generalized_advantages(r, v, end, 0.9, 0.5);
  // deltas: r + 0.9 v' - v with v' = 0 after each episode's last step
  const double d2 = 2 - 0.1, d1 = 0 + 0.9 * 0.1 - 0.2, d0 = 1 + 0.9 * 0.2 - 0.5;
  const double d4 = 3 - 0.0, d3 = -1 + 0.9 * 0.0 - 1.0;
  EXPECT_NEAR(a.advantages[2], d2, 1e-12);
  EXPECT_NEAR(a.advantages[1], d1 + 0.45 * d2, 1e-12);
  EXPECT_NEAR(a.advantages[0], d0 + 0.45 * (d1 + 0.45 * d2), 1e-12);
  EXPECT_NEAR(a.advantages[4], d4, 1e-12);
  EXPECT_NEAR(a.advantages[3], d3 + 0.45 * d4, 1e-12);
  for (std::size_t i = 0; i < r.size(); ++i) EXPECT_NEAR(a.returns[i], a.advantages[i] + v[i], 1e-12);
}

TEST(Returns, EndingEarlyIsNeitherRewardedNorPunishedBeyondTheCollisionCost) {
  // every step scored alike: a 3-step episode that reaches its goal, a 6-step one that
  // times out, and a 2-step one that ends in a collision
  const std::vector<bool> collision{false, false, false, false, false, false, false, false, false, false, true};
  const std::vector<bool> end{false, false, true, false, false, false, false, false, true, false, true};
  const std::vector<double> cost = step_costs(std::vector<double>(11, 0.37), collision, 10.0);
  std::vector<double> reward(cost.size());
  for (std::size_t i = 0; i < cost.size(); ++i) reward[i] = -cost[i];
  // lambda = 1 and zero values: advantages are the discounted returns
  const Advantages a = generalized_advantages(reward, std::vector<double>(11, 0.0), end, 0.99, 1.0);
  EXPECT_EQ(a.returns[0], 0.0);  // the short episode at its goal
  EXPECT_EQ(a.returns[3], 0.0);  // the long one
  EXPECT_NEAR(a.returns[9], -10.0 * 0.99, 1e-12);  // the collision: its explicit cost, once
}

// ---- GAIL on a small task with a known expert ----

/// A config root with a tiny camera and an open-floor scenario: walk 4 m to a goal.
struct SmallWorld {
  // one folder per test process: ctest runs the tests of this file in parallel
  fs::path root = fs::temp_directory_path() / ("socnav_gail_test_" + std::to_string(::getpid()));
  sim::ConfigPaths paths{root.string()};

  SmallWorld() { socnav::testing::write_small_walk(root); }
  sim::WorldSpec world() const { return sim::load_world_spec(paths, "walk"); }
  sensors::SensorConfig sensors() const { return sensors::load_sensor_config(paths.resolve("sensors", "small")); }
};

const SmallWorld& small_world() {
  static const SmallWorld w;
  return w;
}

/// The expert's data set and a BC start trained so briefly that it barely moves.
struct Fixture {
  std::string data, bc;
  Fixture() {
    const SmallWorld& w = small_world();
    data = (w.root / "expert.h5").string();
    socnav::testing::make_small_walk_start(w.root, data, (w.root / "bc").string());
    bc = (w.root / "bc" / "best.pt").string();
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

GailConfig small_gail(int iterations) {
  const std::string yaml = "iterations: " + std::to_string(iterations) + R"(
seed: 3
threads: 2
sampling: {draws: 4, episodes_per_draw: 2}
cost: {collision: 10, gamma: 0.99, lambda: 0.95}
critic: {channels: 8, hidden: 32, learning_rate: 1.0e-3, batch_size: 64, steps: 5, warmup_iterations: 2, warmup_steps: 20}
trpo: {max_kl: 0.05, fvp_every: 2}
value: {channels: 8, hidden: 32, epochs: 3, batch_size: 64}
evaluation: {every: 5, episodes_per_scenario: 4}
checkpoint_every: 5
)";
  return parse_gail_config(yaml, "test");
}

GailOptions forced() {
  GailOptions o;
  o.force = true;
  return o;
}

GailInputs small_inputs() {
  return {{small_world().world()}, small_world().sensors(), fixture().bc, fixture().data};
}

/// Mean fraction of the start-to-goal distance a policy covers on fixed held-out seeds.
double progress(const rollout::Policy& policy) {
  const sim::WorldSpec w = small_world().world();
  std::vector<rollout::EpisodeRequest> requests;
  for (std::uint64_t s = 500; s < 516; ++s) requests.push_back({0, s});
  rollout::RolloutOptions o;
  o.threads = 2;
  double sum = 0;
  for (const auto& r : rollout::run_rollouts({w}, small_world().sensors(), policy, requests, o)) {
    const auto& first = r.trajectory.frames.front().front(), last = r.trajectory.frames.back().front();
    const double start = (first.goal - first.position).norm(), left = (last.goal - last.position).norm();
    sum += r.trajectory.summary.outcome == sim::EpisodeOutcome::ReachedGoal ? 1.0 : 1.0 - left / start;
  }
  return sum / double(requests.size());
}

TEST(Gail, ClosesMostOfTheGapBetweenAWeakBcStartAndTheExpert) {
  const std::string out = (small_world().root / "gail").string();
  const GailSummary s = train_gail(small_gail(20), small_inputs(), out, forced());
  ASSERT_TRUE(s.complete);
  const double bc = progress(*rollout::make_policy(fixture().bc));
  const double expert = progress(*rollout::make_policy("expert"));
  const double gail = progress(*rollout::make_policy(out + "/last.pt"));
  EXPECT_GT(expert - bc, 0.5) << "the BC start is meant to be weak: bc " << bc << ", expert " << expert;
  EXPECT_GT(gail - bc, 0.6 * (expert - bc)) << "bc " << bc << ", gail " << gail << ", expert " << expert;
  // every iteration's step stayed within the trust region
  for (const IterationMetrics& m : s.history) EXPECT_LE(m.kl, 0.05 + 1e-9) << "iteration " << m.iteration;
}

std::vector<double> parameters_of(const std::string& checkpoint) {
  learn::Generator g = learn::load_generator(checkpoint);
  std::vector<double> v;
  for (const auto& p : g->parameters()) {
    const torch::Tensor d = p.detach().to(torch::kDouble).reshape({-1}).contiguous();
    v.insert(v.end(), d.data_ptr<double>(), d.data_ptr<double>() + d.numel());
  }
  return v;
}

TEST(Gail, AResumedRunEqualsTheUninterruptedOneWhateverTheThreadCount) {
  const fs::path root = small_world().root;
  GailConfig whole = small_gail(4);
  train_gail(whole, small_inputs(), (root / "whole").string(), forced());

  GailConfig parts = small_gail(4);
  parts.threads = 1;
  GailOptions first;
  first.force = true;
  int seen = 0;
  first.on_iteration = [&](const std::vector<IterationMetrics>&, double) { ++seen; };
  first.should_stop = [&] { return seen >= 2; };  // a Ctrl-C during iteration 2
  const GailSummary stopped = train_gail(parts, small_inputs(), (root / "parts").string(), first);
  EXPECT_FALSE(stopped.complete);
  EXPECT_EQ(stopped.iterations_done, 2);
  // a second run without --resume refuses the folder
  EXPECT_NE(error_of([&] { train_gail(parts, small_inputs(), (root / "parts").string()); }).find("--resume"),
            std::string::npos);
  GailOptions resume;
  resume.resume = true;
  const GailSummary finished = train_gail(parts, small_inputs(), (root / "parts").string(), resume);
  ASSERT_TRUE(finished.complete);

  EXPECT_EQ(parameters_of((root / "whole" / "last.pt").string()), parameters_of((root / "parts" / "last.pt").string()));
  const learn::CheckpointMeta a = learn::read_checkpoint_meta((root / "whole" / "last.pt").string());
  const learn::CheckpointMeta b = learn::read_checkpoint_meta((root / "parts" / "last.pt").string());
  ASSERT_EQ(a.history.size(), 4u);
  ASSERT_EQ(b.history.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    // the learning columns (the first 15), not the seconds
    for (std::size_t k = 0; k < 15; ++k) {
      const double x = a.history[i][k], y = b.history[i][k];
      EXPECT_TRUE(x == y || (std::isnan(x) && std::isnan(y))) << "iteration " << i + 1 << " column " << k;
    }
  }
}

TEST(Gail, ResumingWithAnotherConfigOrDataIsRefused) {
  const fs::path root = small_world().root;
  train_gail(small_gail(1), small_inputs(), (root / "refuse").string(), forced());
  GailConfig other = small_gail(2);
  other.source.replace(other.source.find("collision: 10"), 13, "collision: 20");
  GailOptions resume;
  resume.resume = true;
  const std::string e = error_of([&] { train_gail(other, small_inputs(), (root / "refuse").string(), resume); });
  EXPECT_NE(e.find("cost.collision"), std::string::npos) << e;
}

}  // namespace
}  // namespace socnav::gail

namespace socnav::gail {
namespace {

TEST(Gail, StochasticSamplingIsTheSameForAnyThreadCount) {
  const auto policy = rollout::make_generator_policy(learn::load_generator(fixture().bc), "bc", true);
  std::vector<rollout::EpisodeRequest> requests;
  for (std::uint64_t s = 0; s < 6; ++s) requests.push_back({0, 900 + s});
  std::vector<std::vector<float>> actions;
  for (const int threads : {1, 2}) {
    rollout::RolloutOptions o;
    o.threads = threads;
    o.keep_steps = true;
    std::vector<float> a;
    for (const auto& r : rollout::run_rollouts({small_world().world()}, small_world().sensors(), *policy, requests, o)) {
      for (const auto& step : r.steps) a.insert(a.end(), step.decision.action.begin(), step.decision.action.end());
    }
    actions.push_back(a);
  }
  EXPECT_EQ(actions[0], actions[1]);
}

}  // namespace
}  // namespace socnav::gail
