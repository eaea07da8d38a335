#pragma once
// One function per subcommand registers its flags; flags live only in apps/.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

namespace socnav::app {

struct GlobalOptions {
  std::string configs_dir;
};

/// The work behind `socnav collect` and `socnav train-bc`, which the demo runs too.
void collect_dataset(const GlobalOptions& global, const std::string& config_path, const std::string& out, bool resume,
                     int threads);
struct TrainBcRequest {
  std::string config_path, data, out;
  bool resume = false;         ///< continue the run in `out`
  bool force = false;          ///< remove the run files in `out` and start over
  std::optional<int> threads;  ///< instead of the config's
};
void train_behavior_cloning(const TrainBcRequest& request);

void add_scenarios_command(CLI::App& app, const GlobalOptions& global);
void add_simulate_command(CLI::App& app, const GlobalOptions& global);
void add_demo_command(CLI::App& app, const GlobalOptions& global);
void add_render_command(CLI::App& app, const GlobalOptions& global);
void add_collect_command(CLI::App& app, const GlobalOptions& global);
void add_dataset_command(CLI::App& app, const GlobalOptions& global);
void add_train_bc_command(CLI::App& app, const GlobalOptions& global);
void add_model_command(CLI::App& app, const GlobalOptions& global);

}  // namespace socnav::app
