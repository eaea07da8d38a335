#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>
#include <iostream>

#include "commands.h"
#include "socnav/core/error.h"
#include "socnav/eval/line_plot.h"
#include "socnav/learn/behavior_cloning.h"
#include "socnav/learn/model_info.h"

namespace socnav::app {
namespace {

std::atomic<bool> g_stop{false};  // set by SIGINT/SIGTERM; polled between epochs
void on_signal(int) { g_stop = true; }

eval::Series series(const std::string& name, double r, double g, double b, const std::vector<learn::EpochMetrics>& h,
                    learn::LossStats learn::EpochMetrics::*field) {
  eval::Series s{name, r, g, b, {}, {}, {}};
  for (const learn::EpochMetrics& m : h) {
    s.x.push_back(m.epoch);
    s.mean.push_back((m.*field).mean);
    s.std.push_back((m.*field).std);
  }
  return s;
}

/// The paper's Fig. 6: mean +- one standard deviation over batches, per task and split.
void write_loss_plot(const std::string& path, const std::vector<learn::EpochMetrics>& h) {
  using M = learn::EpochMetrics;
  eval::PlotPanel action{
      "action loss (MSE)",
      "epoch",
      "loss",
      true,
      {series("train", 0.1, 0.45, 0.8, h, &M::train_action), series("held out", 0.9, 0.4, 0.1, h, &M::eval_action)}};
  eval::PlotPanel force{"social force loss (MSE)",
                        "epoch",
                        "loss",
                        true,
                        {series("train", 0.1, 0.45, 0.8, h, &M::train_social_force),
                         series("held out", 0.9, 0.4, 0.1, h, &M::eval_social_force)}};
  eval::write_line_plot(path, {action, force});
}

}  // namespace

void train_behavior_cloning(const std::string& config_path, const std::string& data, const std::string& out,
                            bool resume) {
  const learn::BcConfig config = learn::load_bc_config(config_path);
  g_stop = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  learn::BcOptions options;
  options.resume = resume;
  options.should_stop = [] { return g_stop.load(); };
  options.on_epoch = [&](const std::vector<learn::EpochMetrics>& h) {
    const learn::EpochMetrics& m = h.back();
    double seconds = 0;
    for (const auto& e : h) seconds += e.seconds;
    const double left = seconds / double(h.size()) * (config.epochs - m.epoch);
    spdlog::info(
        "train-bc: epoch {:>3}/{}  lr {:.2e}  action {:.5f} / {:.5f}  social force {:.5f} / {:.5f} "
        "(train / held out)  {:.1f} s/epoch, {:.0f} s left",
        m.epoch, config.epochs, m.learning_rate, m.train_action.mean, m.eval_action.mean, m.train_social_force.mean,
        m.eval_social_force.mean, m.seconds, left);
    write_loss_plot(out + "/losses.png", h);
  };
  const learn::BcSummary s = learn::train_bc(config, data, out, options);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!s.complete) {
    spdlog::warn("train-bc: stopped after epoch {}; add --resume to continue", s.history.back().epoch);
    throw Error("training interrupted");
  }
  const learn::EpochMetrics& last = s.history.back();
  spdlog::info(
      "train-bc: done, {} train / {} held-out pairs, {:.0f} samples/s; final held-out action {:.5f}, "
      "social force {:.5f}; best epoch {} (held-out total {:.5f}) -> {}/best.pt, {}/losses.png",
      s.train_pairs, s.eval_pairs, s.train_samples_per_s, last.eval_action.mean, last.eval_social_force.mean,
      s.best_epoch, s.best_eval_total, out, out);
}

void add_train_bc_command(CLI::App& app, const GlobalOptions&) {
  struct Options {
    std::string config, data, out;
    bool resume = false;
  };
  auto opts = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("train-bc", "behavior cloning of the generator from the expert data set");
  cmd->add_option("--config", opts->config, "training preset (configs/train/bc_*.yaml)")->required();
  cmd->add_option("--data", opts->data, "expert data set (.h5)")->required();
  cmd->add_option("--out", opts->out, "run folder: metrics.csv, losses.png, checkpoints")->required();
  cmd->add_flag("--resume", opts->resume, "continue the interrupted run in --out");
  cmd->callback([opts] { train_behavior_cloning(opts->config, opts->data, opts->out, opts->resume); });
}

void add_model_command(CLI::App& app, const GlobalOptions&) {
  auto* cmd = app.add_subcommand("model", "the generator network");
  cmd->require_subcommand(1);
  struct Options {
    std::string config, checkpoint;
    int width = 80, height = 50, threads = 1;
  };
  auto opts = std::make_shared<Options>();
  auto* info = cmd->add_subcommand("info", "parameters, FLOPs and single-sample latency of the generator");
  info->add_option("--config", opts->config, "training preset whose model to describe");
  info->add_option("--checkpoint", opts->checkpoint, "or a checkpoint's model");
  info->add_option("--width", opts->width, "input width in pixels")->capture_default_str();
  info->add_option("--height", opts->height, "input height in pixels")->capture_default_str();
  info->add_option("--threads", opts->threads, "threads for the latency measurement")->capture_default_str();
  info->callback([opts] {
    learn::GeneratorConfig g;
    if (!opts->config.empty()) g = learn::load_bc_config(opts->config).model;
    g.width_px = opts->width;
    g.height_px = opts->height;
    const learn::ModelInfo m = opts->checkpoint.empty() ? learn::describe(g, opts->threads)
                                                        : learn::describe_checkpoint(opts->checkpoint, opts->threads);
    std::cout << fmt::format("generator for {} x {} depth + desired force\n", m.config.width_px, m.config.height_px);
    for (const auto& [name, count] : m.parameters_by_layer) std::cout << fmt::format("  {:<16} {:>8}\n", name, count);
    std::cout << fmt::format("parameters      {:>10}\nFLOPs/forward   {:>10}  ({:.1f} MFLOPs)\n", m.parameters, m.flops,
                             m.flops / 1e6);
    std::cout << fmt::format("latency         {:>10.3f} ms per decision (median of {}, batch 1, {} thread{})\n",
                             m.latency_ms, m.latency_runs, opts->threads, opts->threads == 1 ? "" : "s");
  });
}

}  // namespace socnav::app
