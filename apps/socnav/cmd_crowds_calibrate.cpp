// socnav crowds calibrate: the social force model's parameters fitted on recorded crowds,
// one set of training scenes or every leave-one-scene-out fold, each written as a sim preset.

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "socnav/core/io.h"
#include "socnav/core/output.h"
#include "socnav/core/text.h"
#include "socnav/crowds/calibration.h"
#include "socnav/crowds/sim_preset.h"
#include "socnav/crowds/social_force_predictor.h"
#include "socnav/sim/recording.h"

namespace socnav::app {
namespace {

namespace fs = std::filesystem;

struct CalibrateOptions {
  std::vector<std::string> train, leave_one_out;
  std::string test, out, out_dir, sim_config = "paper";
  int max_evaluations = crowds::CalibrationConfig{}.max_evaluations;
  int threads = 2;
  bool force = false;
};

/// One calibration: what it fits on, what it is tested on (may be empty) and where it writes.
struct Fold {
  std::vector<std::string> train;
  std::string test, out;
};

std::string scene_name(const std::string& path) { return fs::path(path).stem().string(); }

std::string joined(const std::vector<std::string>& words, const std::string& separator) {
  std::string text;
  for (const std::string& w : words) text += (text.empty() ? "" : separator) + w;
  return text;
}

/// The command that fits `fold` alone, as its preset's header names it.
std::string fitting_command(const Fold& fold, const CalibrateOptions& o) {
  std::string command = "socnav crowds calibrate --train " + joined(fold.train, " ");
  if (!fold.test.empty()) command += " --test " + fold.test;
  if (o.sim_config != CalibrateOptions{}.sim_config) command += " --sim-config " + o.sim_config;
  if (o.max_evaluations != CalibrateOptions{}.max_evaluations) {
    command += " --max-evaluations " + std::to_string(o.max_evaluations);
  }
  return command + " --out " + fold.out;
}

/// The folds asked for: one (--train), or one per scene of --leave-one-out, each fitted on
/// the others and written as `<out-dir>/eth_ucy_no_<scene>.yaml`.
std::vector<Fold> folds_of(const CalibrateOptions& o) {
  if (o.leave_one_out.empty()) return {{o.train, o.test, o.out}};
  if (o.leave_one_out.size() < 2)
    throw Error("--leave-one-out needs two scenes or more, one to fit on and one to test");
  std::vector<Fold> folds;
  for (std::size_t held_out = 0; held_out < o.leave_one_out.size(); ++held_out) {
    Fold f{{},
           o.leave_one_out[held_out],
           (fs::path(o.out_dir) / ("eth_ucy_no_" + scene_name(o.leave_one_out[held_out]) + ".yaml")).string()};
    for (std::size_t k = 0; k < o.leave_one_out.size(); ++k) {
      if (k != held_out) f.train.push_back(o.leave_one_out[k]);
    }
    for (const Fold& earlier : folds) {
      if (earlier.out == f.out) {
        throw Error("--leave-one-out names two scenes called " + scene_name(f.test) + " (" + earlier.test + ", " +
                    f.test + "): their presets would have one name");
      }
    }
    folds.push_back(f);
  }
  return folds;
}

/// Every input readable, no scene given twice, the test scene not among the training ones,
/// every output writable and not replaced without --force: all checked before any work.
void check_fold(const Fold& fold, bool force) {
  std::vector<std::string> seen;
  for (const std::string& path : fold.train) {
    check_input_file(path, "a recording");
    const std::string same = fs::weakly_canonical(path).string();
    if (std::find(seen.begin(), seen.end(), same) != seen.end()) throw Error("--train names " + path + " twice");
    seen.push_back(same);
  }
  if (!fold.test.empty()) {
    check_input_file(fold.test, "a recording");
    if (std::find(seen.begin(), seen.end(), fs::weakly_canonical(fold.test).string()) != seen.end()) {
      throw Error("--test " + fold.test + " is also a training scene: a held-out scene must not be fitted on");
    }
  }
  check_output_file(fold.out);
  refuse_to_replace(fold.out, "a sim preset", force);
}

/// Constant velocity, the start preset and the calibrated preset on the held-out scene.
struct FoldRow {
  std::string scene;
  std::size_t windows = 0;
  crowds::PredictionScore constant_velocity, start, calibrated;
  crowds::CalibrationResult fit;
};

std::vector<std::string> preset_header(const Fold& fold, const CalibrateOptions& o,
                                       const crowds::CalibrationConfig& config, const crowds::CalibrationResult& fit) {
  std::vector<std::string> names;
  for (const std::string& path : fold.train) names.push_back(scene_name(path));
  return {
      "The social force model calibrated on real crowds (ETH/UCY; docs/crowds.md, \"Calibration\").",
      "Fitted on " + joined(names, ", ") + (fold.test.empty() ? "" : "; held out: " + scene_name(fold.test)) +
          ". Fitted by:",
      "  " + fitting_command(fold, o),
      "Fitted parameters (NLopt's LN_SBPLX from " + o.sim_config + "'s values):",
      "  " + joined(config.parameters, ", "),
      "Stopped after " + std::to_string(fit.evaluations) + " evaluations: " + fit.stopped_because + ".",
      fmt::format("Training ADE (the mean of the scenes' ADE): {:.4f} m with {}, {:.4f} m fitted.", fit.start_ade_m,
                  o.sim_config, fit.fitted_ade_m),
      "Every other value is " + o.sim_config + "'s.",
  };
}

void log_progress(const crowds::CalibrationProgress& p) {
  spdlog::info("crowds calibrate: {:>4} evaluations, training ADE {:.4f} m (best {:.4f}), {:.0f} s", p.evaluations,
               p.ade_m, p.best_ade_m, p.elapsed_s);
}

FoldRow run_fold(const Fold& fold, const CalibrateOptions& o, const sim::SimConfig& start) {
  std::vector<sim::Recording> recordings;
  for (const std::string& path : fold.train) recordings.push_back(sim::load_recording(path));
  std::vector<const sim::Recording*> training;
  for (const sim::Recording& r : recordings) training.push_back(&r);

  crowds::CalibrationConfig config;
  config.max_evaluations = o.max_evaluations;
  config.threads = o.threads;
  // a line every half minute or so on the real scenes
  config.progress_every = 25;
  spdlog::info("crowds calibrate: fitting {} parameters on {} -> {}", config.parameters.size(),
               joined(fold.train, ", "), fold.out);
  FoldRow row;
  row.fit = crowds::calibrate(training, start, config, log_progress);
  write_file_atomically(fold.out, crowds::sim_preset_yaml(row.fit.fitted, preset_header(fold, o, config, row.fit)));
  spdlog::info("crowds calibrate: training ADE {:.4f} -> {:.4f} m in {} evaluations, {:.0f} s ({}) -> {}",
               row.fit.start_ade_m, row.fit.fitted_ade_m, row.fit.evaluations, row.fit.wall_s, row.fit.stopped_because,
               fold.out);
  if (fold.test.empty()) return row;

  // the held-out scene
  const sim::Recording held_out = sim::load_recording(fold.test);
  row.scene = scene_name(fold.test);
  row.constant_velocity = crowds::score_predictor(held_out, crowds::predict_constant_velocity, {}, o.threads);
  row.start = crowds::score_predictor(held_out, crowds::social_force_predictor(start), {}, o.threads);
  row.calibrated = crowds::score_predictor(held_out, crowds::social_force_predictor(row.fit.fitted), {}, o.threads);
  row.windows = row.constant_velocity.windows;
  return row;
}

std::string ade_fde(const crowds::PredictionScore& s) { return fmt::format("{:.3f} / {:.3f}", s.ade_m, s.fde_m); }

void print_test_table(const std::vector<FoldRow>& rows, const std::string& start_name) {
  std::cout << fmt::format("{:<16} {:>8}  {:<17}  {:<17}  {}\n", "held-out scene", "windows", "constant velocity",
                           start_name + " SFM", "calibrated SFM");
  crowds::PredictionScore mean[3];
  for (const FoldRow& r : rows) {
    std::cout << fmt::format("{:<16} {:>8}  {:<17}  {:<17}  {}\n", r.scene, r.windows, ade_fde(r.constant_velocity),
                             ade_fde(r.start), ade_fde(r.calibrated));
    const crowds::PredictionScore* scores[3] = {&r.constant_velocity, &r.start, &r.calibrated};
    for (int k = 0; k < 3; ++k) {
      mean[k].ade_m += scores[k]->ade_m / static_cast<double>(rows.size());
      mean[k].fde_m += scores[k]->fde_m / static_cast<double>(rows.size());
    }
  }
  if (rows.size() > 1) {
    std::cout << fmt::format("{:<16} {:>8}  {:<17}  {:<17}  {}\n", "mean of scenes", "", ade_fde(mean[0]),
                             ade_fde(mean[1]), ade_fde(mean[2]));
  }
  std::cout << "(ADE / FDE in metres, observe 8 frames, predict 12)\n";
}

void print_fitted_table(const std::vector<Fold>& folds, const std::vector<FoldRow>& rows) {
  // a column per parameter, as wide as its key without the block
  std::vector<std::string> names;
  std::string head = fmt::format("{:<30}", "preset");
  for (const crowds::FittedParameter& p : crowds::fittable_parameters()) {
    names.push_back(std::string(p.key).substr(std::string(p.key).find('.') + 1));
    head += fmt::format(" {:>9}", names.back());
  }
  std::cout << head << fmt::format(" {:>9} {:>6} {:>7}\n", "train ADE", "evals", "time s");
  for (std::size_t k = 0; k < rows.size(); ++k) {
    std::string line = fmt::format("{:<30}", fs::path(folds[k].out).filename().string());
    for (std::size_t i = 0; i < names.size(); ++i) {
      const double v = crowds::fittable_parameters()[i].value_in(rows[k].fit.fitted);
      line += fmt::format(" {:>{}}", exact_number(v), std::max<std::size_t>(9, names[i].size()));
    }
    std::cout << line
              << fmt::format(" {:>9.4f} {:>6} {:>7.0f}\n", rows[k].fit.fitted_ade_m, rows[k].fit.evaluations,
                             rows[k].fit.wall_s);
  }
}

void calibrate(const CalibrateOptions& o, const GlobalOptions& global) {
  checked_threads(o.threads);
  const std::vector<Fold> folds = folds_of(o);
  std::vector<OutputLock> locks;
  for (const Fold& f : folds) {
    check_fold(f, o.force);
    locks.emplace_back(f.out, OutputLock::Target::File);
  }
  const sim::SimConfig start = sim::load_sim_config(sim::ConfigPaths{global.configs_dir}.sim(o.sim_config));
  std::vector<FoldRow> rows;
  for (const Fold& f : folds) rows.push_back(run_fold(f, o, start));
  print_fitted_table(folds, rows);
  if (!folds.front().test.empty()) print_test_table(rows, o.sim_config);
}

}  // namespace

void add_crowds_calibrate_command(CLI::App& crowds, const GlobalOptions& global) {
  auto o = std::make_shared<CalibrateOptions>();
  auto* cmd = crowds.add_subcommand(
      "calibrate", "fit the social force model's parameters to recorded crowds (ADE), write them as a sim preset");
  auto* train = cmd->add_option("--train", o->train, "recordings to fit on (rows 'frame id x y')");
  auto* loo = cmd->add_option("--leave-one-out", o->leave_one_out,
                              "recordings: fit on all but one, test on that one, for each in turn");
  train->excludes(loo);
  cmd->add_option("--test", o->test, "a held-out recording to score the fitted preset on")->needs(train);
  auto* out = cmd->add_option("--out", o->out, "the sim preset to write (YAML)")->needs(train);
  auto* out_dir =
      cmd->add_option("--out-dir", o->out_dir, "folder for the folds' presets, eth_ucy_no_<scene>.yaml")->needs(loo);
  train->needs(out);
  loo->needs(out_dir);
  cmd->add_option("--sim-config", o->sim_config, "the preset the fit starts from; it keeps the others' values")
      ->capture_default_str();
  cmd->add_option("--max-evaluations", o->max_evaluations, "evaluation budget of each fit")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--threads", o->threads, "threads that score the windows (the result is the same for any count)")
      ->capture_default_str();
  cmd->add_flag("--force", o->force, "replace existing presets");
  cmd->callback([o, &global] {
    if (o->train.empty() && o->leave_one_out.empty()) throw Error("crowds calibrate: give --train or --leave-one-out");
    calibrate(*o, global);
  });
}

}  // namespace socnav::app
