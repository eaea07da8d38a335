// The closed loop with rendering and inference: a generator (the paper's size, untrained
// weights cost the same as trained ones) driving the robot from its own 80 x 50 depth
// frames on every scenario's test seeds, on 1 and 2 worker threads, one episode at a time
// and in blocks of 4, 8 and 16 decided in one forward pass. Targets: at least 2,500
// closed-loop steps per second on the 2-core machine (issue 8), 10,000 batched (issue 38);
// and the expert (no rendering, no network) for the simulator's share. The model-based
// baselines orca and dwa, which read the true state and render nothing either, against the
// expert on one thread: target at most 2x the expert's time per step (issue 40). The
// generator among real people: the UNIV crowd (crowd_univ, up to 75 people at once) on its
// test windows, one thread, against real time (issue 39: faster than 50x).

#include <benchmark/benchmark.h>

#include "socnav/rollout/engine.h"

namespace {

using namespace socnav;

// the paper's six and the three with obstacles, as this benchmark measured them before the
// real-crowd scenarios came
const std::vector<std::string> kDesignedScenarios{
    "passing",        "overtaking",      "crossing", "group_passing_out", "group_passing_between",
    "group_crossing", "pillar_corridor", "doorway",  "hall_boxes"};

void run(benchmark::State& state, const std::string& policy_name,
         const std::vector<std::string>& scenarios = kDesignedScenarios) {
  const sim::ConfigPaths paths{SOCNAV_CONFIGS_DIR};
  std::vector<sim::WorldSpec> worlds;
  std::vector<rollout::EpisodeRequest> requests;
  for (const std::string& name : scenarios) {
    worlds.push_back(sim::load_world_spec(paths, name));
    for (const std::uint64_t seed : worlds.back().scenario.test_seeds) requests.push_back({worlds.size() - 1, seed});
  }
  const sensors::SensorConfig sensors = sensors::load_sensor_config(paths.resolve("sensors", "paper"));
  rollout::PolicyOptions policy_options;
  policy_options.configs_dir = SOCNAV_CONFIGS_DIR;
  const std::unique_ptr<rollout::Policy> policy = rollout::make_policy(policy_name, policy_options);
  rollout::RolloutOptions options;
  options.threads = int(state.range(0));
  options.block_episodes = int(state.range(1));
  std::int64_t steps = 0;
  double simulated_s = 0.0;
  for (auto _ : state) {
    for (const rollout::EpisodeResult& r : rollout::run_rollouts(worlds, sensors, *policy, requests, options)) {
      steps += r.trajectory.summary.steps;
      simulated_s += r.trajectory.t_s.back();
    }
  }
  state.counters["x_real_time"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] = benchmark::Counter(double(steps), benchmark::Counter::kIsRate);
  state.counters["us_per_step"] =
      benchmark::Counter(double(steps) / 1e6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_ClosedLoopGenerator(benchmark::State& state) { run(state, "untrained"); }
void BM_ClosedLoopExpert(benchmark::State& state) { run(state, "expert"); }
void BM_ClosedLoopOrca(benchmark::State& state) { run(state, "orca"); }
void BM_ClosedLoopDwa(benchmark::State& state) { run(state, "dwa"); }
void BM_ClosedLoopGeneratorUniv(benchmark::State& state) { run(state, "untrained", {"crowd_univ"}); }

}  // namespace

// (threads, episodes per block): one at a time as before batching, and the block sizes
BENCHMARK(BM_ClosedLoopGenerator)
    ->ArgsProduct({{1, 2}, {1, 4, 8, 16}})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(BM_ClosedLoopExpert)->ArgsProduct({{1, 2}, {1, 8}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ClosedLoopOrca)->Args({1, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ClosedLoopDwa)->Args({1, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ClosedLoopGeneratorUniv)
    ->Args({1, 1})
    ->Args({1, 8})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK_MAIN();
