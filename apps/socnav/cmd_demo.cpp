#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>

#include "commands.h"
#include "socnav/eval/trajectory_figure.h"
#include "socnav/eval/trajectory_io.h"
#include "socnav/expert/social_force_expert.h"
#include "socnav/sim/episode.h"

namespace socnav::app {
namespace {

struct ScenarioRow {
  std::string name;
  int episodes = 0, reached = 0, collisions = 0;
  double min_dist_sum = 0.0, min_dist_min = 1e9, time_sum = 0.0;
};

void print_table(const std::vector<ScenarioRow>& rows) {
  std::cout << fmt::format("\n{:<24} {:>8} {:>10} {:>10} {:>10} {:>9}\n", "scenario", "reached", "collisions",
                           "min-dist", "(worst)", "time");
  std::cout << fmt::format("{:<24} {:>8} {:>10} {:>10} {:>10} {:>9}\n", "", "", "", "mean m", "m", "mean s");
  for (const ScenarioRow& r : rows) {
    std::cout << fmt::format("{:<24} {:>5}/{:<2} {:>10} {:>10.2f} {:>10.2f} {:>9.2f}\n", r.name, r.reached, r.episodes,
                             r.collisions, r.min_dist_sum / r.episodes, r.min_dist_min, r.time_sum / r.episodes);
  }
  std::cout << "\n";
}

/// Stage 1: the expert on every scenario's test seeds: table, trajectory files, figure.
void expert_episodes(const sim::ConfigPaths& paths, const std::string& out, const std::string& sim_config) {
  const expert::SocialForceExpert expert;
  std::vector<ScenarioRow> rows;
  std::vector<std::vector<sim::Trajectory>> all;
  for (const std::string& name : paths.scenario_names()) {
    sim::World world(sim::load_world_spec(paths, name, sim_config));
    ScenarioRow row{name};
    all.emplace_back();
    for (const std::uint64_t seed : world.spec().scenario.test_seeds) {
      sim::Trajectory& t = all.back().emplace_back();
      const sim::EpisodeSummary s = sim::run_episode(
          world, seed, [&](const sim::World& w) { return expert.command(w); }, &t);
      eval::write_trajectory(fmt::format("{}/trajectories/{}_{}.json", out, name, seed), t);
      ++row.episodes;
      row.reached += s.outcome == sim::EpisodeOutcome::ReachedGoal;
      row.collisions += s.collisions;
      row.min_dist_sum += s.min_dist_m;
      row.min_dist_min = std::min(row.min_dist_min, s.min_dist_m);
      row.time_sum += s.travel_time_s;
    }
    rows.push_back(row);
  }
  std::vector<eval::FigurePanel> panels;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    eval::FigurePanel panel{rows[i].name + " (expert, test seeds)", {}};
    for (const sim::Trajectory& t : all[i]) panel.episodes.push_back(&t);
    panels.push_back(panel);
  }
  const std::string figure = out + "/expert_trajectories.png";
  eval::write_trajectory_figure(figure, panels, 3);
  print_table(rows);
  spdlog::info("demo: expert trajectories in {}/trajectories, figure {}", out, figure);
}

}  // namespace

void add_demo_command(CLI::App& app, const GlobalOptions& global) {
  struct Options {
    std::string out = "runs/demo", sim_config = "paper", collect = "paper", train = "bc_quick";
    bool expert_only = false;
  };
  auto opts = std::make_shared<Options>();
  auto* cmd =
      app.add_subcommand("demo", "the main job: the expert on every scenario, the expert data set, behavior cloning");
  cmd->add_option("--out", opts->out, "output folder; the demo's own outputs there are replaced on every run")
      ->capture_default_str();
  cmd->add_option("--sim-config", opts->sim_config, "pedestrian model preset or YAML file")->capture_default_str();
  cmd->add_option("--collect", opts->collect, "collection preset (configs/collect/)")->capture_default_str();
  cmd->add_option("--train", opts->train, "behavior cloning preset (configs/train/)")->capture_default_str();
  cmd->add_flag("--expert-only", opts->expert_only, "only the expert episodes (seconds)");
  cmd->callback([opts, &global] {
    const sim::ConfigPaths paths{global.configs_dir};
    // replace what an earlier demo left, and nothing else that may share the folder
    for (const char* item : {"trajectories", "expert_trajectories.png", "expert.h5", "expert.h5.partial", "bc"}) {
      std::filesystem::remove_all(std::filesystem::path(opts->out) / item);
    }
    expert_episodes(paths, opts->out, opts->sim_config);
    if (opts->expert_only) return;
    const std::string data = opts->out + "/expert.h5";
    collect_dataset(global, paths.resolve("collect", opts->collect), data, false, 0);
    train_behavior_cloning({paths.resolve("train", opts->train), data, opts->out + "/bc", false, false, std::nullopt});
  });
}

}  // namespace socnav::app
