#pragma once
/// @file
/// Calibrating the social-force predictor on recorded crowds: some of the SimConfig's
/// parameters fitted by NLopt's derivative-free Subplex (LN_SBPLX) so that the prediction test's ADE on
/// the training scenes is as low as it gets (`socnav crowds calibrate`).

#include <functional>
#include <string>
#include <vector>

#include "socnav/crowds/prediction.h"
#include "socnav/sim/config.h"

namespace socnav::crowds {

/// A number of the SimConfig that the calibration may fit, with bounds that keep the model
/// physical (docs/crowds.md says why each one and each bound).
struct FittedParameter {
  const char* key;  ///< as the sim preset names it: "social_force.lambda"
  double lo, hi;
  double* (*field)(sim::SimConfig&);

  double value_in(sim::SimConfig config) const { return *field(config); }
};

/// Every parameter a calibration can fit, in the order of the preset's keys:
/// social_force.lambda, gamma, n, n_prime; dynamics.k_soc, k_des, velocity_retention.
const std::vector<FittedParameter>& fittable_parameters();
/// Their keys, in the same order.
std::vector<std::string> fittable_parameter_keys();

struct CalibrationConfig {
  /// Keys of fittable_parameters() to fit (all by default); the others keep the start's values.
  std::vector<std::string> parameters = fittable_parameter_keys();
  /// NLopt stops after this many evaluations of the training ADE.
  int max_evaluations = 500;
  /// ... or when a step moves every parameter by less than this fraction of its value ...
  double parameter_tolerance = 1e-4;
  /// ... or when a step changes the training ADE by less than this, metres.
  double ade_tolerance_m = 1e-6;
  /// The first step of each parameter, as a fraction of its bounds' width.
  double initial_step_fraction = 0.1;
  /// The fitted values are rounded to this many significant digits: a preset people read.
  int significant_digits = 4;
  /// Threads that score the windows (score_predictor); the result is the same for any count.
  int threads = 1;
  /// `on_progress` is called after every this many evaluations.
  int progress_every = 10;

  /// Throws socnav::Error naming the first bad field (an unknown parameter with the nearest key).
  void validate() const;
};

struct CalibrationProgress {
  int evaluations = 0;
  double ade_m = 0;       ///< the last evaluation's training ADE
  double best_ade_m = 0;  ///< the lowest so far
  double elapsed_s = 0;
};

struct CalibrationResult {
  /// The start with the fitted parameters at their best values, rounded.
  sim::SimConfig fitted;
  double start_ade_m = 0;   ///< training ADE of the start
  double fitted_ade_m = 0;  ///< training ADE of `fitted` (its rounded values, one more evaluation)
  int evaluations = 0;      ///< NLopt's evaluations
  double wall_s = 0;
  std::string stopped_because;  ///< NLopt's reason, in words
};

/// The training objective: `predictor`'s ADE on each scene, averaged with the same weight for
/// every scene (not for every window: students001 has 14,295 of the four scenes' 20,320, and
/// would otherwise decide the parameters for the three sparser scenes).
double mean_scene_ade_m(const std::vector<const sim::Recording*>& scenes, const Predictor& predictor,
                        const PredictionTest& test = {}, int threads = 1);

/// Fits `config.parameters` of `start` so that mean_scene_ade_m of social_force_predictor
/// over `training` is lowest: LN_SBPLX from `start`'s values, within each parameter's
/// bounds, stopped by the budget or the tolerances. No randomness: the same inputs give the
/// same result. `on_progress` (may be empty) is called every `config.progress_every`
/// evaluations. Throws socnav::Error for an invalid config, no training scene, a training
/// scene without a full window, or a start value outside its parameter's bounds.
CalibrationResult calibrate(const std::vector<const sim::Recording*>& training, const sim::SimConfig& start,
                            const CalibrationConfig& config,
                            const std::function<void(const CalibrationProgress&)>& on_progress = {},
                            const PredictionTest& test = {});

}  // namespace socnav::crowds
