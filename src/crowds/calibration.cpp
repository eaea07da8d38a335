#include "socnav/crowds/calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlopt.hpp>

#include "socnav/core/clock.h"
#include "socnav/core/error.h"
#include "socnav/core/text.h"
#include "socnav/crowds/social_force_predictor.h"

namespace socnav::crowds {

using sim::SimConfig;

const std::vector<FittedParameter>& fittable_parameters() {
  // the bounds: docs/crowds.md, "Calibration"
  static const std::vector<FittedParameter> parameters = {
      {"social_force.lambda", 0.0, 10.0, [](SimConfig& c) { return &c.social_force.lambda; }},
      {"social_force.gamma", 0.05, 1.0, [](SimConfig& c) { return &c.social_force.gamma; }},
      {"social_force.n", 0.1, 10.0, [](SimConfig& c) { return &c.social_force.n; }},
      {"social_force.n_prime", 0.1, 10.0, [](SimConfig& c) { return &c.social_force.n_prime; }},
      {"dynamics.k_soc", 0.0, 30.0, [](SimConfig& c) { return &c.dynamics.k_soc; }},
      {"dynamics.k_des", 0.2, 10.0, [](SimConfig& c) { return &c.dynamics.k_des; }},
      {"dynamics.velocity_retention", 0.5, 1.0, [](SimConfig& c) { return &c.dynamics.velocity_retention; }},
  };
  return parameters;
}

std::vector<std::string> fittable_parameter_keys() {
  std::vector<std::string> keys;
  for (const FittedParameter& p : fittable_parameters()) keys.emplace_back(p.key);
  return keys;
}

namespace {

const FittedParameter* find_parameter(const std::string& key) {
  for (const FittedParameter& p : fittable_parameters()) {
    if (key == p.key) return &p;
  }
  return nullptr;
}

/// `v` rounded to `digits` significant digits, as the nearest double to that decimal.
double round_to_significant(double v, int digits) {
  if (v == 0 || !std::isfinite(v)) return v;
  const int exponent = digits - 1 - static_cast<int>(std::floor(std::log10(std::abs(v))));
  // divide by a power of ten rather than multiply by its inexact inverse
  if (exponent >= 0) {
    const double scale = std::pow(10.0, exponent);
    return std::round(v * scale) / scale;
  }
  const double scale = std::pow(10.0, -exponent);
  return std::round(v / scale) * scale;
}

/// What NLopt's objective reads: the fit's inputs.
struct FitProblem {
  const std::vector<const sim::Recording*>& training;
  const PredictionTest& test;
  const CalibrationConfig& config;
  const std::function<void(const CalibrationProgress&)>& on_progress;
  std::vector<const FittedParameter*> parameters;
  SimConfig start;
};

/// What it updates: the evaluations so far and the best of them.
struct FitState {
  SteadyClock::time_point started = SteadyClock::now();
  int evaluations = 0;
  double best_ade_m = std::numeric_limits<double>::infinity();
  std::vector<double> best_values;
};

struct Fit {
  FitProblem problem;
  FitState state;
};

SimConfig with_values(const FitProblem& fit, const std::vector<double>& values) {
  SimConfig c = fit.start;
  for (std::size_t i = 0; i < values.size(); ++i) *fit.parameters[i]->field(c) = values[i];
  return c;
}

double training_ade_m(const FitProblem& fit, const SimConfig& sim) {
  return mean_scene_ade_m(fit.training, social_force_predictor(sim), fit.test, fit.config.threads);
}

// derivative-free: NLopt passes no gradient to fill
double objective(const std::vector<double>& values, std::vector<double>& /*gradient*/, void* data) {
  const FitProblem& problem = static_cast<Fit*>(data)->problem;
  FitState& state = static_cast<Fit*>(data)->state;
  const double ade_m = training_ade_m(problem, with_values(problem, values));
  ++state.evaluations;
  if (ade_m < state.best_ade_m) state.best_ade_m = ade_m, state.best_values = values;
  if (problem.on_progress && state.evaluations % problem.config.progress_every == 0) {
    problem.on_progress({state.evaluations, ade_m, state.best_ade_m, seconds_since(state.started)});
  }
  return ade_m;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

std::string stop_reason(nlopt::result result, const CalibrationConfig& c) {
  switch (result) {
    case nlopt::MAXEVAL_REACHED:
      return "the budget of " + std::to_string(c.max_evaluations) + " evaluations is spent";
    case nlopt::XTOL_REACHED:
      return "a step moved every parameter by less than " + number(c.parameter_tolerance) + " of its value";
    case nlopt::ROUNDOFF_LIMITED:
      return "round-off limited the progress";
    case nlopt::FTOL_REACHED:
      return "a step changed the training ADE by less than " + number(c.ade_tolerance_m) + " m";
    default:
      return "NLopt stopped with result " + std::to_string(static_cast<int>(result));
  }
}

/// The parameters to fit, checked: each start value must lie within its bounds.
std::vector<const FittedParameter*> chosen_parameters(const CalibrationConfig& c, const SimConfig& start) {
  std::vector<const FittedParameter*> chosen;
  for (const std::string& key : c.parameters) {
    const FittedParameter* p = find_parameter(key);
    const double v = p->value_in(start);
    if (v < p->lo || v > p->hi) {
      throw Error("calibration: the start's " + key + " = " + exact_number(v) + " is outside the bounds [" +
                  exact_number(p->lo) + ", " + exact_number(p->hi) + "]");
    }
    chosen.push_back(p);
  }
  return chosen;
}

void require_windows(const std::vector<const sim::Recording*>& training, const PredictionTest& test) {
  if (training.empty()) throw Error("calibration: no training scene");
  for (const sim::Recording* r : training) {
    if (full_windows(*r, test).empty()) {
      throw Error(r->source + ": no person is seen for " + std::to_string(test.frames()) +
                  " consecutive frames: nothing to calibrate on");
    }
  }
}

/// LN_SBPLX over the problem's parameters within their bounds, from their start values.
nlopt::result run_subplex(Fit& fit) {
  const FitProblem& problem = fit.problem;
  const CalibrationConfig& config = problem.config;
  nlopt::opt optimiser(nlopt::LN_SBPLX, static_cast<unsigned>(problem.parameters.size()));
  std::vector<double> lo, hi, step, values;
  for (const FittedParameter* p : problem.parameters) {
    lo.push_back(p->lo);
    hi.push_back(p->hi);
    step.push_back(config.initial_step_fraction * (p->hi - p->lo));
    values.push_back(p->value_in(problem.start));
  }
  optimiser.set_lower_bounds(lo);
  optimiser.set_upper_bounds(hi);
  optimiser.set_initial_step(step);
  optimiser.set_maxeval(config.max_evaluations);
  optimiser.set_xtol_rel(config.parameter_tolerance);
  optimiser.set_ftol_abs(config.ade_tolerance_m);
  optimiser.set_min_objective(objective, &fit);
  double ade_m = 0;
  try {
    return optimiser.optimize(values, ade_m);
  } catch (const nlopt::roundoff_limited&) {
    // the best point so far stands: rounding, not the model, ended the progress
    return nlopt::ROUNDOFF_LIMITED;
  }
}

}  // namespace

void CalibrationConfig::validate() const {
  const auto fail = [](const std::string& what) { throw Error("calibration: " + what); };
  if (parameters.empty()) fail("no parameter to fit");
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const std::string& key = parameters[i];
    if (!find_parameter(key)) {
      const std::string near = nearest_word(key, fittable_parameter_keys());
      fail("unknown parameter " + key + (near.empty() ? "" : " (did you mean " + near + "?)"));
    }
    if (std::find(parameters.begin(), parameters.begin() + i, key) != parameters.begin() + i) {
      fail("parameter " + key + " is named twice");
    }
  }
  if (max_evaluations < 1) fail("max_evaluations must be at least 1");
  if (!(parameter_tolerance >= 0) || !(ade_tolerance_m >= 0)) fail("the tolerances must be 0 or more");
  if (!(initial_step_fraction > 0 && initial_step_fraction <= 0.5)) fail("initial_step_fraction must be in (0, 0.5]");
  if (significant_digits < 1 || significant_digits > 17) fail("significant_digits must be in [1, 17]");
  if (threads < 1) fail("threads must be at least 1");
  if (progress_every < 1) fail("progress_every must be at least 1");
}

double mean_scene_ade_m(const std::vector<const sim::Recording*>& scenes, const Predictor& predictor,
                        const PredictionTest& test, int threads) {
  double sum_m = 0;
  for (const sim::Recording* r : scenes) sum_m += score_predictor(*r, predictor, test, threads).ade_m;
  return scenes.empty() ? 0 : sum_m / static_cast<double>(scenes.size());
}

CalibrationResult calibrate(const std::vector<const sim::Recording*>& training, const SimConfig& start,
                            const CalibrationConfig& config,
                            const std::function<void(const CalibrationProgress&)>& on_progress,
                            const PredictionTest& test) {
  config.validate();
  require_windows(training, test);
  Fit fit{{training, test, config, on_progress, chosen_parameters(config, start), start}, {}};
  CalibrationResult result;
  result.start_ade_m = training_ade_m(fit.problem, start);

  // the fit
  const nlopt::result stopped = run_subplex(fit);
  result.evaluations = fit.state.evaluations;
  result.stopped_because = stop_reason(stopped, config);

  // the best point, rounded for the preset, scored again
  std::vector<double> rounded = fit.state.best_values;
  for (double& v : rounded) v = round_to_significant(v, config.significant_digits);
  result.fitted = with_values(fit.problem, rounded);
  result.fitted_ade_m = training_ade_m(fit.problem, result.fitted);
  result.wall_s = seconds_since(fit.state.started);
  return result;
}

}  // namespace socnav::crowds
