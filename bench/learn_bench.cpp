// Behavior cloning costs at the paper's input size (80 x 50): one RMSprop training step
// on a batch (samples per second; 2 threads as the paper preset) and one decision of the
// trained policy (batch 1, 1 thread, as on the robot). Targets (issue 5): 200 epochs on
// 8,000 pairs in under 30 minutes, i.e. at least 890 samples/s; under 2 ms per decision.

#include <benchmark/benchmark.h>
#include <malloc.h>

#include "socnav/learn/generator.h"

namespace {

using namespace socnav::learn;

void BM_TrainStep(benchmark::State& state) {
  torch::set_num_threads(int(state.range(1)));
  torch::manual_seed(1);
  GeneratorConfig config;
  config.stream_channels = int(state.range(2));
  Generator g(config);
  torch::optim::RMSprop opt(g->parameters(), torch::optim::RMSpropOptions(1e-4));
  const std::int64_t b = state.range(0);
  const torch::Tensor depth = torch::rand({b, 1, 50, 80}) * 3.5, desired = torch::rand({b, 2});
  const torch::Tensor action = torch::rand({b, 2}), force = torch::rand({b, 2});
  for (auto _ : state) {
    const GeneratorOutput out = g->forward(depth, desired);
    const torch::Tensor loss = torch::mse_loss(out.action_mean, action) + torch::mse_loss(out.social_force, force);
    opt.zero_grad();
    loss.backward();
    opt.step();
  }
  state.SetItemsProcessed(state.iterations() * b);
  state.counters["threads"] = double(state.range(1));
  state.counters["stream_channels"] = double(state.range(2));
  state.counters["paper_run_min"] = benchmark::Counter(double(state.iterations() * b) / (200.0 * 8000.0 / 60.0),
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Decision(benchmark::State& state) {
  torch::set_num_threads(1);
  Generator g(GeneratorConfig{});
  g->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor depth = torch::rand({1, 1, 50, 80}) * 3.5, desired = torch::rand({1, 2});
  for (auto _ : state) benchmark::DoNotOptimize(g->forward(depth, desired).action_mean.data_ptr<float>());
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

BENCHMARK(BM_TrainStep)
    ->Args({64, 2, 24})
    ->Args({64, 1, 24})
    ->Args({128, 2, 24})
    ->Args({64, 2, 16})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Decision)->Unit(benchmark::kMillisecond);
int main(int argc, char** argv) {
  // as the socnav binary does: keep freed activation buffers instead of returning them
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
