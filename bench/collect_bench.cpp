// Collecting the expert data set end to end (simulation, depth + RGB rendering, labels,
// compression, HDF5 writing) with the paper preset's settings, on 1 and 2 worker threads.
// Target (issue 4): the 10,000-pair paper data set in under 60 s on the 2-core machine.

#include <benchmark/benchmark.h>

#include <filesystem>

#include "socnav/collect/collector.h"

namespace {

using namespace socnav;

void BM_CollectPaperPreset(benchmark::State& state) {
  const sim::ConfigPaths paths{SOCNAV_CONFIGS_DIR};
  collect::CollectConfig config = collect::load_collect_config(paths.root + "/collect/paper.yaml");
  config.pairs = state.range(0);
  config.eval_pairs = config.pairs / 5;
  config.threads = int(state.range(1));
  const std::string out = (std::filesystem::temp_directory_path() / "socnav_collect_bench.h5").string();
  std::int64_t pairs = 0;
  std::uintmax_t bytes = 0;
  for (auto _ : state) {
    std::filesystem::remove(out);
    pairs += collect::collect(config, paths, out).pairs;
    bytes = std::filesystem::file_size(out);
  }
  std::filesystem::remove(out);
  state.SetItemsProcessed(pairs);
  state.counters["bytes_per_pair"] = double(bytes) / double(config.pairs);
  state.counters["s_per_10k_pairs"] =
      benchmark::Counter(double(pairs) / 1e4, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_CollectPaperPreset)->Args({10000, 1})->Args({10000, 2})->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_MAIN();
