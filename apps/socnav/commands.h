#pragma once
// One function per subcommand registers its flags; flags live only in apps/.

#include <CLI/CLI.hpp>
#include <string>

namespace socnav::app {

/// A seed is a non-negative integer: CLI11 would read "-1" into an unsigned as 2^64 - 1.
inline const CLI::Validator kSeed(
    [](std::string& value) {
      return value.find_first_not_of("0123456789") == std::string::npos && !value.empty()
                 ? std::string()
                 : "a seed is a non-negative integer, not '" + value + "'";
    },
    "SEED");

struct GlobalOptions {
  std::string configs_dir;
};

/// What `socnav collect` is asked to do (the demo asks it too).
struct CollectRequest {
  std::string config;  ///< preset name or YAML file
  std::string out;
  bool resume = false;
  bool force = false;
  int threads = 0;  ///< 0: the config's
};

/// The work behind `socnav collect` and `socnav train-bc`, which the demo runs too.
void collect_dataset(const GlobalOptions& global, const CollectRequest& request);
void train_behavior_cloning(const std::string& config_path, const std::string& data, const std::string& out,
                            bool resume);

void add_scenarios_command(CLI::App& app, const GlobalOptions& global);
void add_simulate_command(CLI::App& app, const GlobalOptions& global);
void add_demo_command(CLI::App& app, const GlobalOptions& global);
void add_render_command(CLI::App& app, const GlobalOptions& global);
void add_collect_command(CLI::App& app, const GlobalOptions& global);
void add_dataset_command(CLI::App& app, const GlobalOptions& global);
void add_train_bc_command(CLI::App& app, const GlobalOptions& global);
void add_model_command(CLI::App& app, const GlobalOptions& global);

}  // namespace socnav::app
