// Behavior cloning costs at the paper's input size (80 x 50): one RMSprop training step
// on a batch (samples per second; 2 threads as the paper preset) and one decision of the
// trained policy (batch 1, 1 thread, as on the robot). Targets (issue 5): 200 epochs on
// 8,000 pairs in under 30 minutes, i.e. at least 890 samples/s; under 2 ms per decision.
// BM_TrainBcShared: `train_bc` itself with 1 and 2 threads, on an idle machine and
// beside a busy process (a forked child spinning on one core), as on a shared computer.
// BM_IntraOpShared: the same steps the old way, whole batches on LibTorch's own threads,
// for comparison on the same machine at the same time.

#include <benchmark/benchmark.h>
#include <malloc.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>

#include "socnav/core/rng.h"
#include "socnav/data/dataset.h"
#include "socnav/learn/behavior_cloning.h"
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

/// One forward pass deciding for `range(0)` frames at once, on one thread: the cost per
/// decision against the block size of a batched closed loop.
void BM_Decision(benchmark::State& state) {
  torch::set_num_threads(1);
  Generator g(GeneratorConfig{});
  g->eval();
  torch::NoGradGuard no_grad;
  const int batch = int(state.range(0));
  const torch::Tensor depth = torch::rand({batch, 1, 50, 80}) * 3.5, desired = torch::rand({batch, 2});
  for (auto _ : state) benchmark::DoNotOptimize(g->forward(depth, desired).action_mean.data_ptr<float>());
  state.SetItemsProcessed(state.iterations() * batch);
  state.counters["us_per_decision"] = benchmark::Counter(double(state.iterations() * batch) / 1e6,
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

namespace fs = std::filesystem;

/// `pairs` training pairs of random 80 x 50 depth (the labels' values do not matter here).
std::string write_bench_dataset(int pairs) {
  const std::string path = (fs::temp_directory_path() / "socnav_learn_bench.h5").string();
  fs::remove(path);
  fs::remove(path + ".partial");
  socnav::data::DatasetWriter writer(path, {50, 80}, {{"purpose", "benchmark"}});
  socnav::Rng rng(5);
  socnav::data::Sample s;
  s.depth.resize(50 * 80);
  s.rgb.assign(50 * 80 * 3, 0);
  for (int i = 0; i < pairs; ++i) {
    for (float& d : s.depth) d = float(rng.uniform(0.0, 3.5));
    s.desired_force = {float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1))};
    s.social_force = {float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1))};
    s.action = {float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1))};
    s.episode = i / 50;
    writer.append(s);
    if (i % 50 == 49) writer.end_episode();
  }
  writer.finish({{"complete", "true"}});
  return path;
}

/// One epoch of `train_bc` on `data`; returns its training samples per second.
double bc_samples_per_s(const std::string& data, int threads, int chunk_size) {
  BcConfig c;
  c.epochs = 1;
  c.threads = threads;
  c.chunk_size = chunk_size;
  c.checkpoint_every_epochs = 1000;
  const std::string out = (fs::temp_directory_path() / "socnav_learn_bench_run").string();
  fs::remove_all(out);
  return train_bc(c, data, out).train_samples_per_s;
}

/// A child process that keeps one core busy until the object goes away.
class BusyProcess {
 public:
  BusyProcess() : pid_(fork()) {
    if (pid_ == 0) {
      for (volatile unsigned long i = 0;; i = i + 1) {
      }
    }
  }
  ~BusyProcess() {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  BusyProcess(const BusyProcess&) = delete;
  BusyProcess& operator=(const BusyProcess&) = delete;

 private:
  pid_t pid_;
};

void BM_TrainBcShared(benchmark::State& state) {
  const int threads = int(state.range(0)), chunk = int(state.range(1));
  static const std::string data = write_bench_dataset(1000);
  bc_samples_per_s(data, threads, chunk);  // warm-up: oneDNN builds its kernels, the data set is cached
  double idle = 0, busy = 0;
  for (auto _ : state) {
    idle = bc_samples_per_s(data, threads, chunk);
    const BusyProcess competitor;
    busy = bc_samples_per_s(data, threads, chunk);
  }
  state.counters["threads"] = threads;
  state.counters["chunk_size"] = chunk;
  state.counters["idle_samples_per_s"] = idle;
  state.counters["busy_samples_per_s"] = busy;
  state.counters["busy_over_idle"] = busy / idle;
}

/// Samples per second of 16 training steps of 64 on LibTorch's `threads` intra-op threads.
double intra_op_samples_per_s(int threads) {
  torch::set_num_threads(threads);
  torch::manual_seed(1);
  Generator g(GeneratorConfig{});
  torch::optim::RMSprop opt(g->parameters(), torch::optim::RMSpropOptions(1e-4));
  const torch::Tensor depth = torch::rand({64, 1, 50, 80}) * 3.5, desired = torch::rand({64, 2});
  const torch::Tensor action = torch::rand({64, 2}), force = torch::rand({64, 2});
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 16; ++i) {
    const GeneratorOutput out = g->forward(depth, desired);
    const torch::Tensor loss = torch::mse_loss(out.action_mean, action) + torch::mse_loss(out.social_force, force);
    opt.zero_grad();
    loss.backward();
    opt.step();
  }
  return 16 * 64 / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void BM_IntraOpShared(benchmark::State& state) {
  const int threads = int(state.range(0));
  intra_op_samples_per_s(threads);  // warm-up
  double idle = 0, busy = 0;
  for (auto _ : state) {
    idle = intra_op_samples_per_s(threads);
    const BusyProcess competitor;
    busy = intra_op_samples_per_s(threads);
  }
  state.counters["threads"] = threads;
  state.counters["idle_samples_per_s"] = idle;
  state.counters["busy_samples_per_s"] = busy;
  state.counters["busy_over_idle"] = busy / idle;
}

}  // namespace

BENCHMARK(BM_IntraOpShared)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_TrainBcShared)
    ->Args({1, 32})
    ->Args({2, 32})
    ->Args({2, 16})
    ->Args({2, 8})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK(BM_TrainStep)
    ->Args({64, 2, 24})
    ->Args({64, 1, 24})
    ->Args({128, 2, 24})
    ->Args({64, 2, 16})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Decision)->Arg(1)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);
int main(int argc, char** argv) {
  // as the socnav binary does: keep freed activation buffers instead of returning them
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
