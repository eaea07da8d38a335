#pragma once
// One function per subcommand registers its flags; flags live only in apps/.

#include <CLI/CLI.hpp>
#include <string>

namespace socnav::app {

struct GlobalOptions {
  std::string configs_dir;
};

/// The work behind `socnav collect` and `socnav train-bc`, which the demo runs too.
void collect_dataset(const GlobalOptions& global, const std::string& config_path, const std::string& out, bool resume,
                     int threads);
void train_behavior_cloning(const std::string& config_path, const std::string& data, const std::string& out,
                            bool resume);

// the commands of socnav (main.cpp), which links no LibTorch
void add_scenarios_command(CLI::App& app, const GlobalOptions& global);
void add_simulate_command(CLI::App& app, const GlobalOptions& global);
void add_render_command(CLI::App& app, const GlobalOptions& global);
void add_collect_command(CLI::App& app, const GlobalOptions& global);
void add_dataset_command(CLI::App& app, const GlobalOptions& global);

// the commands of socnav-learn (main_learn.cpp), which socnav hands them to; a new one
// goes in learning_commands() (front_end.cpp) too
void add_demo_command(CLI::App& app, const GlobalOptions& global);
void add_train_bc_command(CLI::App& app, const GlobalOptions& global);
void add_model_command(CLI::App& app, const GlobalOptions& global);

}  // namespace socnav::app
