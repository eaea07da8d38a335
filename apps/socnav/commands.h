#pragma once
// One function per subcommand registers its flags; flags live only in apps/.

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "socnav/core/error.h"
#include "socnav/dist/communicator.h"

namespace socnav::app {

/// A seed as the user typed it: a whole number in [0, 2^64 - 1]. CLI11 would read "-1" into
/// an unsigned as 18446744073709551615 without a word, a different episode from the one meant.
inline std::uint64_t parse_seed(const std::string& text) {
  const auto npos = std::string::npos;
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == npos;
  const bool negative = text.size() > 1 && text[0] == '-' && text.find_first_not_of("0123456789", 1) == npos;
  errno = 0;
  const unsigned long long v = digits ? std::strtoull(text.c_str(), nullptr, 10) : 0;
  if (negative || (digits && errno == ERANGE)) {
    throw Error("--seed " + text + " is outside the allowed range [0, 18446744073709551615]");
  }
  if (!digits) throw Error("--seed '" + text + "' is not a whole number in [0, 18446744073709551615]");
  return v;
}

/// A --threads value, checked against [1, 256].
inline int checked_threads(int threads) {
  if (threads < 1 || threads > 256) {
    throw Error("--threads " + std::to_string(threads) + " is outside the allowed range [1, 256]");
  }
  return threads;
}

struct GlobalOptions {
  std::string configs_dir;
  /// The MPI ranks running this command (collect, evaluate, train-gail), or this process alone.
  dist::Communicator ranks;
};

/// What `socnav collect` is asked to do (the tour asks it too).
struct CollectRequest {
  std::string config;  ///< preset name or YAML file
  std::string out;
  bool resume = false;
  bool force = false;
  int threads = 0;  ///< 0: the config's
  std::optional<std::uint64_t> seed;  ///< instead of the config's (written into the config the data set keeps)
};

/// The work behind `socnav collect` and `socnav train-bc`, which the tour runs too.
void collect_dataset(const GlobalOptions& global, const CollectRequest& request);
/// What every training command is given: its preset, the expert data set, the run folder
/// and what to do with a run already there.
struct TrainingRequest {
  std::string config_path, data, out;
  bool resume = false;         ///< continue the run in `out`
  bool force = false;          ///< remove the run files in `out` and start over
  std::optional<int> threads;  ///< instead of the config's
  /// Instead of the config's, written into the config the run keeps.
  std::optional<std::uint64_t> seed;
};

/// The text of the config at `path`, with `seed` in place of its own where given
/// (`socnav pipeline --seeds`: the chain seed's).
std::string config_text_with_seed(const std::string& path, const std::optional<std::uint64_t>& seed);
using TrainBcRequest = TrainingRequest;
void train_behavior_cloning(const TrainBcRequest& request);
struct TrainGailRequest : TrainingRequest {
  std::string bc;  ///< the behavior-cloning checkpoint GAIL starts from
};
void train_gail(const GlobalOptions& global, const TrainGailRequest& request);

/// What `socnav evaluate` is asked to do (the tour asks it too).
struct EvaluateRequest {
  std::vector<std::string> policies, scenarios;  ///< scenarios empty: all
  /// sensor_config and platform empty: the checkpoints' own (trained_platform.h)
  std::string out, sim_config = "paper", sensor_config, platform;
  /// "test": the test seeds, and `seeds` randomized ones in out/random; a final set's
  /// name (rollout/seed_sets.h): its first `seeds` (default 50) alone, in out.
  std::string seed_set = "test";
  int seeds = -1, threads = 2;  ///< seeds -1: 0 for test, 50 for a final set
  int block_episodes = 8;        ///< rollout::RolloutOptions::block_episodes
  bool force = false, stochastic = false;
};
void evaluate_policies(const GlobalOptions& global, const EvaluateRequest& request);

// the commands of socnav (main.cpp), which links no LibTorch
void add_scenarios_command(CLI::App& app, const GlobalOptions& global);
void add_simulate_command(CLI::App& app, const GlobalOptions& global);
void add_render_command(CLI::App& app, const GlobalOptions& global);
void add_collect_command(CLI::App& app, const GlobalOptions& global);
void add_dataset_command(CLI::App& app, const GlobalOptions& global);
void add_view_command(CLI::App& app, const GlobalOptions& global);
void add_crowds_command(CLI::App& app, const GlobalOptions& global);
/// `socnav crowds calibrate`, a subcommand of `crowds`.
void add_crowds_calibrate_command(CLI::App& crowds, const GlobalOptions& global);

// the commands of socnav-learn (main_learn.cpp), which socnav hands them to; a new one
// goes in learning_commands() (front_end.cpp) too
void add_tour_command(CLI::App& app, const GlobalOptions& global);
void add_train_bc_command(CLI::App& app, const GlobalOptions& global);
void add_train_gail_command(CLI::App& app, const GlobalOptions& global);
void add_model_command(CLI::App& app, const GlobalOptions& global);
/// `pipeline` and `report`.
void add_pipeline_command(CLI::App& app, const GlobalOptions& global);
void add_evaluate_command(CLI::App& app, const GlobalOptions& global);
void add_export_command(CLI::App& app, const GlobalOptions& global);

}  // namespace socnav::app
