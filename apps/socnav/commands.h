#pragma once
// One function per subcommand registers its flags; flags live only in apps/.

#include <CLI/CLI.hpp>
#include <string>

namespace socnav::app {

struct GlobalOptions {
  std::string configs_dir;
};

void add_scenarios_command(CLI::App& app, const GlobalOptions& global);
void add_simulate_command(CLI::App& app, const GlobalOptions& global);
void add_demo_command(CLI::App& app, const GlobalOptions& global);
void add_render_command(CLI::App& app, const GlobalOptions& global);

}  // namespace socnav::app
