#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>

#include "commands.h"
#include "front_end.h"
#include "interrupt.h"
#include "socnav/core/error.h"
#include "socnav/eval/line_plot.h"
#include "socnav/gail/gail.h"
#include "socnav/sim/config.h"
#include "trained_platform.h"

namespace socnav::app {
namespace {

using gail::IterationMetrics;

eval::Series series(const std::string& name, double r, double g, double b, const std::vector<IterationMetrics>& h,
                    double IterationMetrics::*field) {
  eval::Series s{name, r, g, b, {}, {}, {}};
  for (const IterationMetrics& m : h) {
    if (!std::isfinite(m.*field)) continue;
    s.x.push_back(m.iteration);
    s.mean.push_back(m.*field);
  }
  return s;
}

/// GAIL's training curves: the critic (its estimate, what it tells apart, what it sees),
/// the episodes, the held-out ratios over the BC start, the step.
void write_curves(const std::string& path, const std::vector<IterationMetrics>& h) {
  using M = IterationMetrics;
  eval::PlotPanel critic{"critic",
                         "iteration",
                         "Wasserstein estimate",
                         false,
                         {series("E_policy D - E_expert D", 0.1, 0.45, 0.8, h, &M::wasserstein)}};
  eval::PlotPanel apart{"what the critic tells apart",
                        "iteration",
                        "ROC AUC",
                        false,
                        {series("policy vs held-out expert pairs", 0.1, 0.45, 0.8, h, &M::critic_auc),
                         series("the same, before its steps (pairs it never trained on)", 0.9, 0.4, 0.1, h,
                                &M::critic_auc_unseen)}};
  eval::PlotPanel sees{"what the critic sees (probe)",
                       "iteration",
                       "mean score change",
                       false,
                       {series("|a pedestrian added to the frame|", 0.9, 0.4, 0.1, h, &M::depth_sensitivity),
                        series("the action from full to half speed", 0.1, 0.45, 0.8, h, &M::action_sensitivity)}};
  eval::PlotPanel episodes{"sampled episodes",
                           "iteration",
                           "rate",
                           false,
                           {series("success", 0.1, 0.6, 0.2, h, &M::success_rate),
                            series("collision", 0.85, 0.15, 0.1, h, &M::collision_rate),
                            series("timeout", 0.6, 0.6, 0.6, h, &M::timeout_rate),
                            series("held-out success", 0.1, 0.3, 0.1, h, &M::eval_success_rate)}};
  eval::PlotPanel held_out{"held out, over the BC start (iteration 0)",
                           "iteration",
                           "mean ratio",
                           false,
                           {series("min-dist", 0.9, 0.4, 0.1, h, &M::eval_min_dist_ratio),
                            series("travel time", 0.1, 0.45, 0.8, h, &M::eval_travel_time_ratio)}};
  eval::PlotPanel step{
      "TRPO step",
      "iteration",
      "KL / entropy",
      false,
      {series("KL(old || new)", 0.1, 0.45, 0.8, h, &M::kl), series("entropy / 100", 0.9, 0.4, 0.1, h, &M::entropy)}};
  for (double& v : step.series[1].mean) v /= 100.0;
  // two a row: 1,120 px, the report page's width, where three were shrunk to unreadable text
  eval::write_line_plot(path, {critic, apart, sees, episodes, held_out, step}, 2);
}

std::string rate(double v) { return std::isfinite(v) ? fmt::format("{:.2f}", v) : "n/a"; }

void report(const IterationMetrics& m, int iterations, double seconds_left) {
  std::string eval;
  if (std::isfinite(m.eval_score)) {
    eval = fmt::format(
        "  held out: success {} collision {} min-dist {:.2f} m (x{:.2f} BC's), travel time x{:.2f} "
        "BC's, score {:.3f}",
        rate(m.eval_success_rate), rate(m.eval_collision_rate), m.eval_min_dist_m, m.eval_min_dist_ratio,
        m.eval_travel_time_ratio, m.eval_score);
  }
  const double mpi_s = m.sampling_communication_s + m.update_communication_s;
  const std::string communication = mpi_s > 0 ? fmt::format("; of all, MPI {:.1f}", mpi_s) : "";
  spdlog::info(
      "train-gail: iter {:>3}/{}  W {:+.5f}  AUC {}  cost {:+.3f}  KL {:.4f}{}  entropy {:+.2f}  success {} collision "
      "{} "
      "timeout {}  min-dist {:.2f} m  {:.1f} s (sampling {:.1f}, critic {:.1f}, TRPO {:.1f}, value {:.1f}{})  {:.0f} "
      "s left{}",
      m.iteration, iterations, m.wasserstein, rate(m.critic_auc), m.mean_cost, m.kl, m.accepted ? "" : " (rejected)",
      m.entropy, rate(m.success_rate), rate(m.collision_rate), rate(m.timeout_rate), m.mean_min_dist_m, m.total_s,
      m.sampling_s, m.critic_s, m.trpo_s, m.value_s, communication, seconds_left, eval);
}

}  // namespace

void train_gail(const GlobalOptions& global, const TrainGailRequest& r) {
  gail::GailConfig config = r.seed
                                ? gail::parse_gail_config(config_text_with_seed(r.config_path, r.seed), r.config_path)
                                : gail::load_gail_config(r.config_path);
  if (r.threads) config.threads = checked_threads(*r.threads);
  const sim::ConfigPaths paths{global.configs_dir};
  gail::GailInputs inputs;
  const std::vector<std::string> scenarios = config.scenarios.empty() ? paths.scenario_names() : config.scenarios;
  // sampled on the platform the BC start was trained for unless the config names one
  // (which train_gail refuses when it is another)
  const std::optional<sim::PlatformSpec> trained =
      config.platform.empty() && std::filesystem::is_regular_file(r.bc) ? recorded_platform(r.bc) : std::nullopt;
  for (const std::string& s : scenarios) {
    inputs.worlds.push_back(sim::load_world_spec(paths, s, config.sim_config, config.platform));
    if (trained) inputs.worlds.back().platform = *trained;
  }
  inputs.sensors = sensors::load_sensor_config(paths.resolve("sensors", config.sensor_config));
  inputs.bc_checkpoint = r.bc;
  inputs.data = r.data;

  const InterruptGuard stop("train-gail: stopping after the current iteration (Ctrl-C again to quit at once)");
  gail::GailOptions options;
  options.resume = r.resume;
  options.force = r.force;
  options.should_stop = [&] { return stop.requested(); };
  options.ranks = &global.ranks;
  const int ranks = global.ranks.size();
  warn_if_bound(global.ranks, config.threads, "train-gail");
  options.on_start = [&](const gail::GailStart& s) {
    if (s.iterations_done > 0) spdlog::info("train-gail: resuming after iteration {}", s.iterations_done);
    spdlog::info("train-gail: {} expert pairs ({}), {} scenarios, {} iterations of {} x {} episodes, {}{} thread{}",
                 s.expert_pairs, inputs.data, inputs.worlds.size(), config.iterations, config.draws, config.episodes_per_draw,
                 ranks > 1 ? fmt::format("{} ranks x ", ranks) : "", config.threads, config.threads == 1 ? "" : "s");
  };
  options.on_iteration = [&](const std::vector<IterationMetrics>& h, double seconds_left) {
    report(h.back(), config.iterations, seconds_left);
    if (global.ranks.is_root()) write_curves(r.out + "/curves.png", h);
  };
  const gail::GailSummary s = gail::train_gail(config, inputs, r.out, options);
  if (!s.complete) {
    throw Interrupted(fmt::format("train-gail: stopped after iteration {} ({}/last.pt); add --resume to continue",
                                  s.iterations_done, r.out));
  }
  spdlog::info(
      "train-gail: done; best held-out iteration {} (score {:.3f}{}) -> {}/best.pt, {}/metrics.csv, "
      "{}/curves.png",
      s.best_iteration, s.best_score, s.best_iteration == 0 ? ", the BC start" : "", r.out, r.out, r.out);
}

void add_train_gail_command(CLI::App& app, const GlobalOptions& global) {
  auto request = std::make_shared<TrainGailRequest>();
  auto* cmd = app.add_subcommand("train-gail", learning_command_description("train-gail"));
  add_training_options(*cmd, *request, "expert data set (.h5) the critic learns from",
                       "run folder: metrics.csv, curves.png, best.pt, last.pt", "iterations");
  cmd->add_option("--bc", request->bc, "behavior-cloning checkpoint to start from (e.g. runs/bc/best.pt)")->required();
  cmd->callback([request, &global] {
    TrainGailRequest r = *request;
    r.config_path = sim::ConfigPaths{global.configs_dir}.resolve("train", r.config_path);
    train_gail(global, r);
  });
}

}  // namespace socnav::app
