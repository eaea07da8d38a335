// `socnav view`'s frame route: the cost of one depth frame rendered again from a recorded
// episode (in process), and of a request for it over loopback with the connection kept
// open, as the page makes them. Target (issue 20): a frame request answered in under 5 ms
// at the 80 x 50 camera. The evaluation it serves (the expert and `straight` on
// group_crossing, 4 agents) is made first with the socnav binary.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "socnav/view/server.h"
// last: it brings <resolv.h>, whose _res macro breaks Eigen's headers
#include <httplib.h>

namespace {

using namespace socnav;
namespace fs = std::filesystem;

const view::EvaluatedRun& evaluated_run() {
  static const view::EvaluatedRun* run = [] {
    const std::string dir = (fs::temp_directory_path() / ("socnav_view_bench_" + std::to_string(getpid()))).string();
    const std::string command = std::string(SOCNAV_BINARY) +
                                " evaluate --policy expert --policy straight --scenario group_crossing --out " + dir +
                                " > /dev/null 2>&1";
    if (std::system(command.c_str()) != 0) std::abort();
    return new view::EvaluatedRun(dir, SOCNAV_CONFIGS_DIR);
  }();
  return *run;
}

const std::string kEpisode = "test/expert/group_crossing/6001";

void FrameRendered(benchmark::State& state) {
  const view::EvaluatedRun& run = evaluated_run();
  const int steps = run.episode(kEpisode).steps;
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(run.frame(kEpisode, k, view::FrameKind::Depth));
    k = (k + 1) % (steps + 1);
  }
}
BENCHMARK(FrameRendered)->Unit(benchmark::kMicrosecond);

void FrameRequestedOverLoopback(benchmark::State& state) {
  const view::EvaluatedRun& run = evaluated_run();
  const int steps = run.episode(kEpisode).steps;
  std::atomic<int> port{0};
  std::atomic<bool> stop{false};
  std::thread server([&] {
    view::serve(
        run, {"127.0.0.1", 0}, [&](int p) { port = p; }, [&] { return stop.load(); });
  });
  while (port == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  httplib::Client client("127.0.0.1", port);
  client.set_keep_alive(true);
  client.set_tcp_nodelay(true);
  int k = 0;
  for (auto _ : state) {
    const auto r = client.Get(("/api/frame?id=" + kEpisode + "&step=" + std::to_string(k) + "&kind=depth").c_str());
    if (!r || r->status != 200) state.SkipWithError("the frame request failed");
    k = (k + 1) % (steps + 1);
  }
  stop = true;
  server.join();
}
BENCHMARK(FrameRequestedOverLoopback)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
