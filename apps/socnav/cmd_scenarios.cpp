#include <iomanip>
#include <iostream>

#include "commands.h"
#include "socnav/sim/config.h"

namespace socnav::app {

void add_scenarios_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("scenarios", "list the scenarios with a one-line description each");
  cmd->callback([&global] {
    const sim::ConfigPaths paths{global.configs_dir};
    for (const std::string& name : paths.scenario_names()) {
      const sim::ScenarioSpec spec = sim::load_scenario(paths.scenario(name));
      std::cout << std::left << std::setw(24) << name << spec.description << "\n";
    }
  });
}

}  // namespace socnav::app
