#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>

#include "commands.h"
#include "front_end.h"
#include "socnav/core/error.h"
#include "socnav/core/names.h"
#include "socnav/core/output.h"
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
      eval::write_trajectory(path_inside(out, fmt::format("trajectories/{}_{}.json", name, seed)), t);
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
  spdlog::info("tour: expert trajectories in {}/trajectories, figure {}", out, figure);
}

}  // namespace

namespace {

// the tour's own outputs in its folder; nothing else there is touched
const char* const kTourOutputs[] = {"trajectories", "expert_trajectories.png", "expert.h5", "expert.h5.partial",
                                    "expert.h5.journal", "bc", "eval"};

struct TourOptions {
  std::string out = "runs/tour", sim_config = "paper", collect = "dart", train = "bc_quick";
  bool expert_only = false, force = false, resume = false;
};

/// Settles what an earlier tour left in the folder: refused, replaced (--force) or continued (--resume).
void prepare_folder(const TourOptions& o) {
  namespace fs = std::filesystem;
  if (o.force && o.resume) throw Error("--resume and --force contradict each other: choose one");
  std::string found;
  for (const char* item : kTourOutputs) {
    if (fs::exists(fs::path(o.out) / item)) found += (found.empty() ? "" : ", ") + std::string(item);
  }
  if (found.empty() || o.resume) return;
  if (!o.force) {
    throw Error(o.out + " already holds a tour's outputs (" + found +
                "): add --force to replace them, or --resume to continue an interrupted tour");
  }
  for (const char* item : kTourOutputs) fs::remove_all(fs::path(o.out) / item);
}

void run_tour(const GlobalOptions& global, const TourOptions& o) {
  namespace fs = std::filesystem;
  const sim::ConfigPaths paths{global.configs_dir};
  check_output_folder(o.out);
  const OutputLock lock(o.out, OutputLock::Target::Folder);
  prepare_folder(o);
  expert_episodes(paths, o.out, o.sim_config);
  if (o.expert_only) return;
  const std::string data = o.out + "/expert.h5";
  try {
    // on --resume a finished data set is kept and an interrupted one continued
    if (!(o.resume && fs::exists(data))) {
      collect_dataset(global, {o.collect, data, o.resume && fs::exists(data + ".partial"), false, 0, std::nullopt});
    }
    const std::string bc = o.out + "/bc";
    train_behavior_cloning(
        {paths.resolve("train", o.train), data, bc, o.resume && fs::exists(bc + "/last.pt"), false, std::nullopt,
         std::nullopt});
    // the measure that counts: how the learned policy walks among people, beside the
    // expert and the blind straight line
    EvaluateRequest evaluation;
    evaluation.policies = {bc + "/best.pt", "expert", "straight"};
    evaluation.out = o.out + "/eval";
    evaluation.sim_config = o.sim_config;
    evaluation.force = true;
    evaluate_policies(global, evaluation);
  } catch (const Interrupted&) {
    throw Interrupted("tour stopped; `socnav tour --out " + o.out + " --resume` continues it");
  }
}

}  // namespace

void add_tour_command(CLI::App& app, const GlobalOptions& global) {
  auto opts = std::make_shared<TourOptions>();
  auto* cmd = app.add_subcommand("tour", learning_command_description("tour"));
  cmd->add_option("--out", opts->out, "output folder")->capture_default_str();
  cmd->add_option("--sim-config", opts->sim_config, "pedestrian model preset or YAML file")->capture_default_str();
  cmd->add_option("--collect", opts->collect, "collection preset (configs/collect/) or YAML file")
      ->capture_default_str();
  cmd->add_option("--train", opts->train, "behavior cloning preset (configs/train/) or YAML file")
      ->capture_default_str();
  cmd->add_flag("--expert-only", opts->expert_only, "only the expert episodes (seconds)");
  cmd->add_flag("--force", opts->force, "replace the outputs an earlier tour left in --out");
  cmd->add_flag("--resume", opts->resume, "continue an interrupted tour in --out");
  cmd->callback([opts, &global] { run_tour(global, *opts); });
}

}  // namespace socnav::app
