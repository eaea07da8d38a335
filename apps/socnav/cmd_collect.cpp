#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>

#include "commands.h"
#include "socnav/collect/collector.h"
#include "socnav/core/error.h"

namespace socnav::app {
namespace {

std::atomic<bool> g_interrupted{false};  // set by SIGINT/SIGTERM only; read by the collection loop

void on_signal(int) { g_interrupted = true; }

}  // namespace

void collect_dataset(const GlobalOptions& global, const std::string& config_path, const std::string& out, bool resume,
                     int threads) {
  collect::CollectConfig config = collect::load_collect_config(config_path);
  if (threads > 0) config.threads = threads;
  if (!resume && std::filesystem::exists(out + ".partial")) {
    throw Error(out + ".partial exists from an interrupted run: add --resume to continue it, or delete it");
  }
  g_interrupted = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  auto last = std::chrono::steady_clock::now() - std::chrono::seconds(10);
  collect::CollectOptions options;
  options.resume = resume;
  options.should_stop = [] { return g_interrupted.load(); };
  options.on_progress = [&](const collect::Progress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last < std::chrono::seconds(2) && p.pairs < p.target) return;
    last = now;
    const double rate = p.pairs / std::max(p.elapsed_s, 1e-9);
    spdlog::info("collect: {:>6}/{} pairs, {} episodes, {:.0f} pairs/s, {:.0f} s left", p.pairs, p.target, p.episodes,
                 rate, (p.target - p.pairs) / std::max(rate, 1e-9));
  };
  const collect::CollectSummary s = collect::collect(config, {global.configs_dir}, out, options);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!s.complete) {
    spdlog::warn("collect: interrupted after {} pairs; `socnav collect --config {} --out {} --resume` continues",
                 s.pairs, config_path, out);
    throw Error("collection interrupted");
  }
  std::string split;
  for (std::size_t i = 0; i < config.scenarios.size(); ++i) {
    split += fmt::format("\n  {:<24} train {:>5}  eval {:>5}", config.scenarios[i], s.train_pairs[i], s.eval_pairs[i]);
  }
  spdlog::info("collect: {} pairs from {} episodes in {:.1f} s ({:.0f} pairs/s) -> {}{}", s.pairs, s.episodes,
               s.seconds, s.pairs / s.seconds, out, split);
}

void add_collect_command(CLI::App& app, const GlobalOptions& global) {
  struct Options {
    std::string config, out;
    bool resume = false;
    int threads = 0;
  };
  auto opts = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("collect", "record the expert data set (HDF5) from randomized episodes");
  cmd->add_option("--config", opts->config, "collection preset (configs/collect/*.yaml)")->required();
  cmd->add_option("--out", opts->out, "data set file to write (.h5)")->required();
  cmd->add_flag("--resume", opts->resume, "continue the .partial file an interrupted run left");
  cmd->add_option("--threads", opts->threads, "worker threads (default: the config's)");
  cmd->callback([opts, &global] { collect_dataset(global, opts->config, opts->out, opts->resume, opts->threads); });
}

}  // namespace socnav::app
