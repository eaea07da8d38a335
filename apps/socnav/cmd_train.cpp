#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <iostream>

#include "commands.h"
#include "front_end.h"
#include "interrupt.h"
#include "socnav/core/error.h"
#include "socnav/eval/line_plot.h"
#include "socnav/learn/behavior_cloning.h"
#include "socnav/learn/model_info.h"
#include "socnav/sim/config.h"
#include "trained_platform.h"

namespace socnav::app {
namespace {

std::string loss_text(double v) { return std::isnan(v) ? "n/a" : fmt::format("{:.5f}", v); }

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

/// The paper's Fig. 6: mean +- one standard deviation over batches, per task and split
/// (the held-out curves only when something is held out).
void write_loss_plot(const std::string& path, const std::vector<learn::EpochMetrics>& h) {
  using M = learn::EpochMetrics;
  const bool held_out = !std::isnan(h.back().eval_total.mean);
  eval::PlotPanel action{
      "action loss (MSE)", "epoch", "loss", true, {series("train", 0.1, 0.45, 0.8, h, &M::train_action)}};
  eval::PlotPanel force{
      "social force loss (MSE)", "epoch", "loss", true, {series("train", 0.1, 0.45, 0.8, h, &M::train_social_force)}};
  if (held_out) {
    action.series.push_back(series("held out", 0.9, 0.4, 0.1, h, &M::eval_action));
    force.series.push_back(series("held out", 0.9, 0.4, 0.1, h, &M::eval_social_force));
  }
  eval::write_line_plot(path, {action, force});
}

/// Prints where training stands at most every `every_s` seconds.
class ProgressLine {
 public:
  explicit ProgressLine(double every_s) : every_s_(every_s) {}
  void batch(const learn::BcProgress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_).count() < every_s_ || p.batch == p.batches) return;
    last_ = now;
    spdlog::info("train-bc: epoch {:>3}/{}  batch {}/{}  {:.0f} samples/s  {:.0f} s left", p.epoch, p.epochs, p.batch,
                 p.batches, p.samples_per_s, p.seconds_left);
  }
  void epoch_done() { last_ = std::chrono::steady_clock::now(); }

 private:
  double every_s_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

void report_start(const learn::BcStart& s, const learn::BcConfig& config) {
  if (s.epochs_done > 0 || s.batches_done > 0) {
    spdlog::info("train-bc: resuming after epoch {}, batch {}", s.epochs_done, s.batches_done);
  }
  spdlog::info("train-bc: {} train / {} held-out pairs, {} epochs, {} thread{}", s.train_pairs, s.eval_pairs,
               config.epochs, config.threads, config.threads == 1 ? "" : "s");
  if (s.eval_pairs == 0) {
    spdlog::warn(
        "train-bc: the data set holds no held-out pairs: held-out losses are n/a and best.pt follows the training "
        "loss");
  }
}

}  // namespace

void train_behavior_cloning(const TrainBcRequest& r) {
  learn::BcConfig config = r.seed ? learn::parse_bc_config(config_text_with_seed(r.config_path, r.seed), r.config_path)
                                  : learn::load_bc_config(r.config_path);
  if (r.threads) config.threads = checked_threads(*r.threads);
  const InterruptGuard stop("train-bc: stopping after the current batch (Ctrl-C again to quit at once)");
  ProgressLine progress(2.0);
  learn::BcOptions options;
  options.resume = r.resume;
  options.force = r.force;
  options.should_stop = [&] { return stop.requested(); };
  options.on_start = [&](const learn::BcStart& s) { report_start(s, config); };
  options.on_batch = [&](const learn::BcProgress& p) { progress.batch(p); };
  options.on_epoch = [&](const std::vector<learn::EpochMetrics>& h, const learn::BcProgress& p) {
    const learn::EpochMetrics& m = h.back();
    spdlog::info(
        "train-bc: epoch {:>3}/{}  lr {:.2e}  action {} / {}  social force {} / {} (train / held out)  {:.1f} s/epoch, "
        "{:.0f} s left",
        m.epoch, config.epochs, m.learning_rate, loss_text(m.train_action.mean), loss_text(m.eval_action.mean),
        loss_text(m.train_social_force.mean), loss_text(m.eval_social_force.mean), m.seconds, p.seconds_left);
    write_loss_plot(r.out + "/losses.png", h);
    progress.epoch_done();
  };
  const learn::BcSummary s = learn::train_bc(config, r.data, r.out, options);
  if (!s.complete) {
    const std::string where = s.stopped_batch == 0 ? fmt::format("after epoch {}", s.stopped_epochs)
                                                   : fmt::format("in epoch {} after batch {}/{}", s.stopped_epochs + 1,
                                                                 s.stopped_batch, s.batches_per_epoch);
    throw Interrupted("train-bc: stopped " + where + " (" + r.out + "/last.pt); add --resume to continue");
  }
  const learn::EpochMetrics& last = s.history.back();
  const std::string best = s.eval_pairs > 0 ? fmt::format("held-out total {:.5f}", s.best_eval_total)
                                            : fmt::format("training total {:.5f}; nothing held out", s.best_eval_total);
  spdlog::info(
      "train-bc: done, {} train / {} held-out pairs, {:.0f} samples/s; final held-out action {}, "
      "social force {}; best epoch {} ({}) -> {}/best.pt, {}/losses.png",
      s.train_pairs, s.eval_pairs, s.train_samples_per_s, loss_text(last.eval_action.mean),
      loss_text(last.eval_social_force.mean), s.best_epoch, best, r.out, r.out);
}

void add_train_bc_command(CLI::App& app, const GlobalOptions& global) {
  auto request = std::make_shared<TrainBcRequest>();
  auto* cmd = app.add_subcommand("train-bc", learning_command_description("train-bc"));
  add_training_options(*cmd, *request, "expert data set (.h5)", "run folder: metrics.csv, losses.png, checkpoints",
                       "epochs");
  cmd->callback([request, &global] {
    TrainBcRequest r = *request;
    r.config_path = sim::ConfigPaths{global.configs_dir}.resolve("train", r.config_path);
    train_behavior_cloning(r);
  });
}

void add_model_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("model", learning_command_description("model"));
  cmd->require_subcommand(1);
  struct Options {
    std::string config, checkpoint;
    int width = 80, height = 50, threads = 1;
  };
  auto opts = std::make_shared<Options>();
  auto* info = cmd->add_subcommand("info", "parameters, FLOPs and single-sample latency of the generator");
  info->add_option("--config", opts->config,
                   "training preset name (configs/train/) or YAML file whose model to describe");
  info->add_option("--checkpoint", opts->checkpoint, "or a checkpoint's model (its own input size)");
  auto* width = info->add_option("--width", opts->width, "input width in pixels")->capture_default_str();
  auto* height = info->add_option("--height", opts->height, "input height in pixels")->capture_default_str();
  info->add_option("--threads", opts->threads, "threads for the latency measurement, 1 to 256")->capture_default_str();
  info->callback([opts, width, height, &global] {
    const int threads = checked_threads(opts->threads);
    if (!opts->checkpoint.empty() && (!opts->config.empty() || width->count() > 0 || height->count() > 0)) {
      throw Error("--checkpoint " + opts->checkpoint +
                  ": a checkpoint has its own model and input size; leave out --config, --width and --height");
    }
    learn::GeneratorConfig g;
    if (!opts->config.empty()) {
      g = learn::load_bc_config(sim::ConfigPaths{global.configs_dir}.resolve("train", opts->config)).model;
    }
    g.width_px = opts->width;
    g.height_px = opts->height;
    g.validate();
    const learn::ModelInfo m =
        opts->checkpoint.empty() ? learn::describe(g, threads) : learn::describe_checkpoint(opts->checkpoint, threads);
    std::cout << fmt::format("generator for {} x {} depth + desired force\n", m.config.width_px, m.config.height_px);
    for (const auto& [name, count] : m.parameters_by_layer) std::cout << fmt::format("  {:<16} {:>8}\n", name, count);
    std::cout << fmt::format("parameters      {:>10}\nFLOPs/forward   {:>10}  ({:.1f} MFLOPs)\n", m.parameters, m.flops,
                             m.flops / 1e6);
    std::cout << fmt::format("latency         {:>10.3f} ms per decision (median of {}, batch 1, {} thread{})\n",
                             m.latency_ms, m.latency_runs, threads, threads == 1 ? "" : "s");
    if (!opts->checkpoint.empty()) {
      const std::optional<sim::PlatformSpec> p = recorded_platform(opts->checkpoint);
      std::cout << fmt::format("trained for     {}\n", p ? "platform " + sim::platform_summary(*p)
                                                         : "a platform it does not record (an older socnav made it)");
    }
  });
}

}  // namespace socnav::app
