// What one Fisher-vector product of TRPO costs on the paper's generator (80 x 50 depth, a
// batch of 200 samples, 1 thread), against one forward and backward pass of the same
// samples: the Gauss-Newton form socnav uses (J^T diag(1/sigma^2) J v on graphs built
// once per update, BM_FvpGaussNewton; building them, BM_FvpGraphs) and double
// backpropagation of the mean KL (BM_FvpDoubleBackprop), the textbook form.

#include <benchmark/benchmark.h>

#include "socnav/learn/chunked_gradient.h"
#include "socnav/learn/generator.h"
#include "socnav/learn/trpo.h"

namespace {

using namespace socnav::learn;

constexpr std::int64_t kSamples = 200;

struct Setup {
  Generator g{GeneratorConfig{}};
  torch::Tensor depth = torch::rand({kSamples, 1, 50, 80}) * 3.5, desired = torch::randn({kSamples, 2});
  torch::Tensor actions = torch::randn({kSamples, 2}), advantages = torch::randn({kSamples});

  Setup() {
    use_single_threaded_kernels();
    torch::manual_seed(1);
  }
  GaussianPolicy view() { return {g.ptr(), "log_std", {"force_hidden.", "force_out."}}; }
  TrpoBatch batch() {
    return {actions, advantages, [this](torch::nn::Module& m, const torch::Tensor& rows) {
              return dynamic_cast<GeneratorImpl&>(m)
                  .forward(depth.index_select(0, rows), desired.index_select(0, rows))
                  .action_mean;
            }};
  }
  TrpoConfig config() const {
    TrpoConfig c;
    c.fvp_every = 1;
    c.chunk_size = int(kSamples);
    return c;
  }
};

void BM_ForwardBackward(benchmark::State& state) {
  Setup s;
  for (auto _ : state) {
    s.g->zero_grad();
    s.g->forward(s.depth, s.desired).action_mean.sum().backward();
  }
  state.SetItemsProcessed(state.iterations() * kSamples);
}

void BM_FvpGraphs(benchmark::State& state) {
  Setup s;
  Trpo trpo(s.view(), s.config(), 1);
  for (auto _ : state) trpo.prepare(s.batch());
  state.SetItemsProcessed(state.iterations() * kSamples);
}

void BM_FvpGaussNewton(benchmark::State& state) {
  Setup s;
  Trpo trpo(s.view(), s.config(), 1);
  trpo.prepare(s.batch());
  const torch::Tensor v = torch::randn({trpo.flat_parameters().numel()});
  for (auto _ : state) benchmark::DoNotOptimize(trpo.fisher_vector_product(v).data_ptr<float>());
  state.SetItemsProcessed(state.iterations() * kSamples);
}

void BM_FvpDoubleBackprop(benchmark::State& state) {
  Setup s;
  std::vector<torch::Tensor> params;
  for (const auto& item : s.g->named_parameters()) {
    if (item.key().rfind("force_", 0) != 0) params.push_back(item.value());
  }
  torch::Tensor old_mean;
  {
    torch::NoGradGuard no_grad;
    old_mean = s.g->forward(s.depth, s.desired).action_mean.clone();
  }
  const torch::Tensor old_log_std = s.g->log_std().detach().clone();
  std::vector<torch::Tensor> v;
  for (const auto& p : params) v.push_back(torch::randn_like(p));
  for (auto _ : state) {
    const torch::Tensor mean = s.g->forward(s.depth, s.desired).action_mean, ls = s.g->log_std();
    const torch::Tensor kl =
        (ls - old_log_std + (torch::exp(2 * old_log_std) + (old_mean - mean).pow(2)) / (2 * torch::exp(2 * ls)) - 0.5)
            .sum(1)
            .mean();
    const auto g = torch::autograd::grad({kl}, params, {}, true, true, true);
    torch::Tensor gv = torch::zeros({});
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (g[i].defined()) gv = gv + (g[i] * v[i]).sum();
    }
    benchmark::DoNotOptimize(torch::autograd::grad({gv}, params, {}, false, false, true)[0].data_ptr<float>());
  }
  state.SetItemsProcessed(state.iterations() * kSamples);
}

BENCHMARK(BM_ForwardBackward)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FvpGraphs)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FvpGaussNewton)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FvpDoubleBackprop)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
