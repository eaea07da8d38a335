#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <optional>

#include "commands.h"
#include "front_end.h"
#include "interrupt.h"
#include "socnav/collect/collector.h"
#include "socnav/core/error.h"
#include "socnav/core/output.h"
#include "socnav/data/dataset.h"

namespace socnav::app {
namespace {

namespace fs = std::filesystem;

/// What an existing output file is, for the message that refuses to replace it.
std::string describe_dataset(const std::string& path) {
  try {
    const data::DatasetReader reader(path);
    return fmt::format("a {}data set of {} pairs", reader.complete() ? "" : "partial ", reader.size());
  } catch (const Error&) {
    return "a file that is not a readable socnav data set";
  }
}

/// Settles what to do with what is already at `out`, before any work starts.
void prepare_output(const CollectRequest& r) {
  const std::string partial = r.out + ".partial";
  if (r.resume && r.force) throw Error("--resume and --force contradict each other: choose one");
  std::error_code ec;
  if (r.resume) {
    if (fs::exists(partial, ec)) return;
    if (fs::exists(r.out, ec)) throw Error(r.out + " is complete (" + describe_dataset(r.out) + "): nothing to resume");
    throw Error(partial + ": no such file: nothing to resume (run without --resume to start)");
  }
  if (fs::exists(partial, ec)) {
    if (!r.force) {
      throw Error(partial + " is left from an interrupted run: add --resume to continue it, or --force to start over");
    }
    fs::remove(partial, ec);
    fs::remove(r.out + ".journal", ec);
  }
  refuse_to_replace(r.out, describe_dataset(r.out), r.force);
}

/// "2 worker threads", or "2 ranks x 2 worker threads" under mpirun.
std::string workers(int ranks, int threads) {
  return fmt::format("{}{} worker thread{}", ranks == 1 ? "" : fmt::format("{} ranks x ", ranks), threads,
                     threads == 1 ? "" : "s");
}

}  // namespace

void collect_dataset(const GlobalOptions& global, const CollectRequest& r) {
  const std::string config_path = sim::ConfigPaths{global.configs_dir}.resolve("collect", r.config);
  collect::CollectConfig config =
      r.seed ? collect::parse_collect_config(config_text_with_seed(config_path, r.seed), config_path)
             : collect::load_collect_config(config_path);
  if (r.threads > 0) config.threads = r.threads;
  const dist::Communicator& ranks = global.ranks;
  // only rank 0 touches the output
  std::optional<OutputLock> lock;
  if (ranks.is_root()) {
    check_output_file(r.out);
    check_output_file(r.out + ".partial");
    // held for the whole run: a second writer of the same file is told so at once
    lock.emplace(r.out, OutputLock::Target::File);
    prepare_output(r);
  }
  const InterruptGuard interrupt(ranks.size() == 1
                                     ? "collect: stopping after the episode being written (Ctrl-C again to quit at once)"
                                     : "collect: stopping after the round of episodes being written (Ctrl-C again to "
                                       "quit at once)");
  warn_if_bound(ranks, collect::worker_threads(config), "collect");
  spdlog::info("collect: {}, {} pairs -> {}", workers(ranks.size(), collect::worker_threads(config)), config.pairs,
               r.out);
  auto last = std::chrono::steady_clock::now() - std::chrono::seconds(10);
  collect::CollectOptions options;
  options.resume = r.resume;
  options.ranks = &ranks;
  options.should_stop = [&] { return interrupt.requested(); };
  options.on_progress = [&](const collect::Progress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last < std::chrono::seconds(2) && p.pairs < p.target) return;
    last = now;
    const double rate = p.pairs / std::max(p.elapsed_s, 1e-9);
    spdlog::info("collect: {:>6}/{} pairs, {} episodes, {:.0f} pairs/s, {:.0f} s left", p.pairs, p.target, p.episodes,
                 rate, (p.target - p.pairs) / std::max(rate, 1e-9));
  };
  const collect::CollectSummary s = collect::collect(config, {global.configs_dir}, r.out, options);
  // rank 0 reports the outcome, and its exit code ends every rank
  if (!ranks.is_root()) return;
  if (!s.complete) {
    throw Interrupted(
        fmt::format("collect stopped after {} pairs; `socnav collect --config {} --out {} --resume` "
                    "continues it",
                    s.pairs, r.config, r.out));
  }
  std::string split;
  for (std::size_t i = 0; i < config.scenarios.size(); ++i) {
    split += fmt::format("\n  {:<24} train {:>5}  eval {:>5}", config.scenarios[i], s.train_pairs[i], s.eval_pairs[i]);
  }
  const std::string resumed = r.resume ? fmt::format(" ({} of them found in the .partial file)", s.resumed_pairs) : "";
  spdlog::info("collect: {} pairs{} from {} episodes in {:.1f} s ({:.0f} pairs/s, {}) -> {}{}", s.pairs, resumed,
               s.episodes, s.seconds, s.pairs / s.seconds, workers(s.ranks, s.threads), r.out, split);
}

void add_collect_command(CLI::App& app, const GlobalOptions& global) {
  auto r = std::make_shared<CollectRequest>();
  auto* cmd = app.add_subcommand("collect", "record the expert data set (HDF5) from randomized episodes");
  cmd->add_option("--config", r->config, "collection preset name (configs/collect/) or YAML file")->required();
  cmd->add_option("--out", r->out, "data set file to write (.h5)")->required();
  cmd->add_flag("--resume", r->resume, "continue the .partial file an interrupted run left");
  cmd->add_flag("--force", r->force, "replace an existing data set (or the .partial of an interrupted run)");
  cmd->add_option("--threads", r->threads, "worker threads, 1 to 256 (default: the config's; at most one per core)")
      ->check(CLI::Range(1, 256));
  cmd->callback([r, &global] { collect_dataset(global, *r); });
}

}  // namespace socnav::app
