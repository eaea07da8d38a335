// Deployment latency on one thread: a 640 x 480 16UC1 frame (a rendering of the passing
// scenario, in millimetres as a RealSense driver publishes it) preprocessed, then one
// decision of the generator, as the navigator runs them. 1,000 frames each; the median
// and 99th percentile per frame are the counters p50_ms and p99_ms (target p99 < 5 ms for
// preprocessing + inference). Pin it to one core: `taskset -c 0 build/bench/deploy_bench`.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <vector>

#include "deploy_fixtures.h"
#include "socnav/deploy/navigator.h"

namespace {

using namespace socnav;
using Clock = std::chrono::steady_clock;

deploy::DeployedPolicy policy() {
  const std::string path = (std::filesystem::temp_directory_path() / "socnav_deploy_bench.socnav").string();
  bench::write_untrained_policy(path);
  return deploy::DeployedPolicy::load(path);
}

/// Times `work` once per iteration and reports the median and 99th percentile.
template <typename Work>
void timed(benchmark::State& state, Work&& work) {
  std::vector<double> ms;
  ms.reserve(1000);
  for (auto _ : state) {
    const auto t0 = Clock::now();
    work();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  state.counters["p50_ms"] = ms[ms.size() / 2];
  state.counters["p99_ms"] = ms[std::min(ms.size() - 1, std::size_t(std::ceil(0.99 * double(ms.size()))) - 1)];
  state.counters["max_ms"] = ms.back();
}

const std::vector<std::uint16_t>& frame() {
  static const std::vector<std::uint16_t> f = bench::real_frame().millimetres;
  return f;
}

deploy::DepthFrameView view() { return {frame().data(), 640, 480, 0, deploy::DepthEncoding::Millimetres16, false}; }

void BM_Preprocess(benchmark::State& state) {
  deploy::DepthPreprocessor pre(deploy::DepthPreprocessorConfig{});
  std::vector<float> out;
  timed(state, [&] { benchmark::DoNotOptimize(pre.process(view(), out)); });
}

void BM_Inference(benchmark::State& state) {
  deploy::DeployedPolicy p = policy();
  deploy::DepthPreprocessor pre(deploy::DepthPreprocessorConfig{});
  std::vector<float> depth;
  pre.process(view(), depth);
  timed(state, [&] { benchmark::DoNotOptimize(p.act(depth.data(), {1.0f, 0.0f})); });
}

/// What the navigator does per frame on one thread: submit (preprocess) and decide (infer).
void BM_PreprocessAndInference(benchmark::State& state) {
  deploy::Navigator nav(policy(), deploy::NavigatorConfig{});
  nav.set_goal_in_robot_frame({3.0, 0.0});
  timed(state, [&] {
    nav.submit_depth(view(), 0.0);
    benchmark::DoNotOptimize(nav.decide(0.0));
  });
}

BENCHMARK(BM_Preprocess)->Iterations(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Inference)->Iterations(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PreprocessAndInference)->Iterations(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
