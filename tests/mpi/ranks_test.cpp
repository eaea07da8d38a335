// Across MPI ranks (ctest runs this program under `mpirun -np 2`): what the ranks
// exchange arrives whole and in rank order, TRPO and a whole GAIL run on two ranks of one
// thread equal one process of two threads bit for bit, and rollouts shared among the
// ranks come back on rank 0 as one process runs them.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <tuple>

#include "small_walk.h"
#include "socnav/dist/bytes.h"
#include "socnav/dist/communicator.h"
#include "socnav/gail/gail.h"
#include "socnav/learn/checkpoint.h"
#include "socnav/learn/trpo.h"
#include "socnav/rollout/engine.h"
#include "socnav/rollout/policy.h"

namespace socnav {
namespace {

namespace fs = std::filesystem;

// the session of this test program, opened in main() (a test fixture cannot take arguments)
const dist::Communicator* the_ranks = nullptr;
const dist::Communicator& ranks() { return *the_ranks; }

TEST(Ranks, TheTestRunsOnTwoRanks) { EXPECT_EQ(ranks().size(), 2) << "run it under mpirun -np 2"; }

TEST(Ranks, BlocksArriveWholeAndInRankOrder) {
  // rank r sends r + 1 bytes of value 10 r
  const dist::Bytes mine(std::size_t(ranks().rank() + 1), std::uint8_t(10 * ranks().rank()));
  const std::vector<dist::Bytes> all = ranks().all_gather(mine);
  ASSERT_EQ(all.size(), std::size_t(ranks().size()));
  for (int q = 0; q < ranks().size(); ++q)
    EXPECT_EQ(all[std::size_t(q)], dist::Bytes(std::size_t(q + 1), std::uint8_t(10 * q)));
  const std::vector<dist::Bytes> at_root = ranks().gather(mine);
  EXPECT_EQ(at_root.size(), ranks().is_root() ? std::size_t(ranks().size()) : 0u);
  if (ranks().is_root()) {
    EXPECT_EQ(at_root, all);
  }
  EXPECT_EQ(ranks().broadcast(mine), dist::Bytes(1, 0));
  EXPECT_TRUE(ranks().any(ranks().rank() == 1));
  EXPECT_FALSE(ranks().any(false));
}

/// A small Gaussian policy on fixed observations.
struct TinyPolicyImpl : torch::nn::Cloneable<TinyPolicyImpl> {
  TinyPolicyImpl() { reset(); }
  void reset() override {
    fc1 = register_module("fc1", torch::nn::Linear(3, 16));
    fc2 = register_module("fc2", torch::nn::Linear(16, 2));
    log_std = register_parameter("log_std", torch::full({2}, -0.5));
  }
  torch::Tensor mean(const torch::Tensor& obs) { return fc2(torch::tanh(fc1(obs))); }
  torch::nn::Linear fc1{nullptr}, fc2{nullptr};
  torch::Tensor log_std;
};
TORCH_MODULE(TinyPolicy);

std::vector<float> flat(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().contiguous();
  return {c.data_ptr<float>(), c.data_ptr<float>() + c.numel()};
}

TEST(Ranks, ATrpoStepOnTwoRanksEqualsOneProcess) {
  // the same policy and batch on every rank, as GAIL holds them
  torch::manual_seed(5);
  const torch::Tensor obs = torch::randn({730, 3}), actions = torch::randn({730, 2}), adv = torch::randn({730});
  learn::TrpoConfig config;
  config.chunk_size = 50;  // 15 chunks: both ranks own several, the last a short one
  config.fvp_every = 3;
  std::vector<std::vector<float>> after;
  for (const bool shared : {false, true}) {
    torch::manual_seed(7);
    TinyPolicy p;
    learn::Trpo trpo(learn::GaussianPolicy{p.ptr(), "log_std", {}}, config, shared ? 1 : 2,
                     shared ? &ranks() : nullptr);
    const learn::TrpoStats s = trpo.step({actions, adv, [&](torch::nn::Module& m, const torch::Tensor& rows) {
                                            return dynamic_cast<TinyPolicyImpl&>(m).mean(obs.index_select(0, rows));
                                          }});
    EXPECT_TRUE(s.accepted);
    after.push_back(flat(trpo.flat_parameters()));
  }
  EXPECT_EQ(after[0], after[1]);
}

/// A walk to a goal on an open floor, 16 x 10 depth frames: one folder, made by rank 0.
struct SmallTask {
  fs::path root;
  sim::ConfigPaths paths;
  std::string data, bc;

  explicit SmallTask(const fs::path& folder) : root(folder), paths{folder.string()} {
    data = (root / "expert.h5").string();
    bc = (root / "bc" / "best.pt").string();
    if (ranks().is_root()) {
      testing::write_small_walk(root);
      testing::make_small_walk_start(root, data, (root / "bc").string());
    }
    ranks().any(false);  // the others wait for it
  }
  gail::GailInputs inputs() const {
    return {{sim::load_world_spec(paths, "walk")},
            sensors::load_sensor_config(paths.resolve("sensors", "small")),
            bc,
            data};
  }
};

/// The folder rank 0 chose, on every rank (one host: the ranks share the disk).
fs::path shared_folder(const std::string& name) {
  const std::string mine = (fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()))).string();
  const dist::Bytes b = ranks().broadcast(dist::Bytes(mine.begin(), mine.end()));
  return std::string(b.begin(), b.end());
}

std::vector<float> parameters_of(const std::string& checkpoint) {
  learn::Generator g = learn::load_generator(checkpoint);
  std::vector<float> v;
  for (const auto& p : g->parameters()) {
    const std::vector<float> f = flat(p.reshape({-1}));
    v.insert(v.end(), f.begin(), f.end());
  }
  return v;
}

class GailRecipe : public ::testing::TestWithParam<std::string> {};

TEST_P(GailRecipe, ARunOnTwoRanksEqualsOneProcessOfAsManyThreads) {
  const SmallTask task(shared_folder("socnav_ranks_test_" + GetParam()));
  gail::GailConfig config = gail::parse_gail_config(R"(iterations: 3
seed: 3
threads: 2
sampling: {draws: 3, episodes_per_draw: 2}
evaluation: {every: 3, episodes_per_scenario: 3}
checkpoint_every: 3
)" + socnav::testing::small_gail_recipe(GetParam(), "max_kl: 0.05, fvp_every: 2, chunk_size: 40"),
                                                    "ranks test " + GetParam());
  gail::GailOptions force;
  force.force = true;
  // one process of two threads, on every rank at once (nothing shared)
  const std::string alone = (task.root / ("alone_" + std::to_string(ranks().rank()))).string();
  const gail::GailSummary a = gail::train_gail(config, task.inputs(), alone, force);
  // two ranks of one thread
  config.threads = 1;
  gail::GailOptions shared = force;
  shared.ranks = &ranks();
  const std::string together = (task.root / "ranks").string();
  const gail::GailSummary b = gail::train_gail(config, task.inputs(), together, shared);
  ASSERT_TRUE(a.complete && b.complete);
  ASSERT_EQ(a.history.size(), b.history.size());
  ASSERT_EQ(a.history.size(), 4u);  // the BC start's evaluation and three iterations
  for (std::size_t i = 1; i < a.history.size(); ++i) {
    const gail::IterationMetrics &x = a.history[i], &y = b.history[i];
    EXPECT_EQ(x.samples, y.samples);
    EXPECT_GT(x.samples, 100);
    EXPECT_GT(x.kl, 0.0) << "iteration " << x.iteration << " did not move the policy: the comparison would be empty";
    for (const auto& [name, u, v] : {std::tuple{"wasserstein", x.wasserstein, y.wasserstein},
                                     {"mean_cost", x.mean_cost, y.mean_cost},
                                     {"kl", x.kl, y.kl},
                                     {"surrogate_gain", x.surrogate_gain, y.surrogate_gain},
                                     {"success_rate", x.success_rate, y.success_rate},
                                     {"mean_min_dist_m", x.mean_min_dist_m, y.mean_min_dist_m},
                                     {"critic_auc", x.critic_auc, y.critic_auc},
                                     {"eval_score", x.eval_score, y.eval_score}}) {
      EXPECT_TRUE(u == v || (std::isnan(u) && std::isnan(v)))
          << name << " of iteration " << x.iteration << ": " << u << " alone, " << v << " on two ranks";
    }
    EXPECT_EQ(y.sampling_communication_s > 0, ranks().size() > 1);
  }
  EXPECT_EQ(a.best_iteration, b.best_iteration);
  if (ranks().is_root()) {
    // only rank 0 writes the run; its policy is the lone process's, bit for bit
    EXPECT_EQ(parameters_of(alone + "/last.pt"), parameters_of(together + "/last.pt"));
    EXPECT_EQ(parameters_of(alone + "/best.pt"), parameters_of(together + "/best.pt"));
    EXPECT_TRUE(fs::exists(together + "/metrics.csv"));
  }
  ranks().any(false);
  if (ranks().is_root()) fs::remove_all(task.root);
}

INSTANTIATE_TEST_SUITE_P(Ranks, GailRecipe, ::testing::Values("paper", "socnav"),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

TEST(Ranks, SharedRolloutsComeBackOnRankZeroInRequestOrder) {
  const fs::path scenarios = fs::path(SOCNAV_CONFIGS_DIR);
  const sim::ConfigPaths paths{scenarios.string()};
  const std::vector<sim::WorldSpec> worlds{sim::load_world_spec(paths, "passing"),
                                           sim::load_world_spec(paths, "crossing")};
  const sensors::SensorConfig sensors = sensors::load_sensor_config(paths.resolve("sensors", "paper"));
  std::vector<rollout::EpisodeRequest> requests;
  for (std::uint64_t s = 0; s < 5; ++s) requests.push_back({std::size_t(s % 2), 40 + s});
  const auto expert = rollout::make_policy("expert");
  rollout::RolloutOptions o;
  o.keep_steps = true;
  const auto alone = rollout::run_rollouts(worlds, sensors, *expert, requests, o);
  o.ranks = &ranks();
  o.results_on_every_rank = false;
  const auto shared = rollout::run_rollouts(worlds, sensors, *expert, requests, o);
  if (!ranks().is_root()) {
    EXPECT_TRUE(shared.empty());
    return;
  }
  ASSERT_EQ(shared.size(), alone.size());
  for (std::size_t i = 0; i < alone.size(); ++i) {
    const sim::Trajectory &x = alone[i].trajectory, &y = shared[i].trajectory;
    EXPECT_EQ(shared[i].request.seed, requests[i].seed);
    EXPECT_EQ(x.scenario, y.scenario);
    EXPECT_EQ(x.t_s, y.t_s);
    ASSERT_EQ(x.frames.size(), y.frames.size());
    EXPECT_GT(x.frames.size(), 20u) << "an episode of a few steps compares little";
    EXPECT_EQ(x.frames.back().front().position, y.frames.back().front().position);
    EXPECT_EQ(x.summary.min_dist_m, y.summary.min_dist_m);
    EXPECT_EQ(x.summary.outcome, y.summary.outcome);
    // every field GAIL reads of a step crosses the ranks
    ASSERT_EQ(alone[i].steps.size(), shared[i].steps.size());
    for (std::size_t t = 0; t < alone[i].steps.size(); ++t) {
      const rollout::StepRecord &a = alone[i].steps[t], &b = shared[i].steps[t];
      EXPECT_EQ(a.observation.depth, b.observation.depth);
      EXPECT_EQ(a.observation.desired_force, b.observation.desired_force);
      EXPECT_EQ(a.decision.action, b.decision.action);
      EXPECT_EQ(a.decision.log_prob, b.decision.log_prob);
      EXPECT_EQ(a.min_dist_m, b.min_dist_m);
      EXPECT_EQ(a.goal_distance_m, b.goal_distance_m) << "step " << t;
      EXPECT_EQ(a.progress_m, b.progress_m) << "step " << t;
      EXPECT_EQ(a.done, b.done);
      EXPECT_EQ(a.collision, b.collision);
      EXPECT_EQ(a.absorbing, b.absorbing);
    }
  }
}

}  // namespace
}  // namespace socnav

int main(int argc, char** argv) {
  const socnav::dist::Session session(&argc, &argv);
  socnav::the_ranks = &session.world();
  ::testing::InitGoogleTest(&argc, argv);
  // every rank runs every test (they are collective); rank 0 reports
  if (!session.world().is_root()) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int failed = RUN_ALL_TESTS();
  return session.world().any(failed != 0) ? 1 : 0;
}
