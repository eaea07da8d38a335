#pragma once
/// @file
/// From the test episodes of several policies on several scenarios to the evaluation
/// report: per-episode metrics, per (scenario, policy) aggregates with the paper's ratios
/// to a reference policy, `episodes.csv`, `summary.json` and a printable table. Layouts:
/// docs/evaluation.md.
///
/// Typical use, after the rollouts:
///   std::vector<eval::EpisodeSet> sets = ...;  // one per (policy, scenario), BC first
///   const eval::Evaluation ev = eval::evaluate(sets, eval::MetricsConfig::for_sim(spec.sim));
///   eval::write_report(out_folder, ev);        // episodes.csv, summary.json
///   logger->info("\n{}", eval::summary_table(ev));

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "socnav/eval/metrics.h"
#include "socnav/eval/statistics.h"

namespace socnav::eval {

/// The test episodes of one policy on one scenario.
struct EpisodeSet {
  std::string policy;
  std::string scenario;
  std::vector<sim::Trajectory> trajectories;
};

/// Aggregates of one policy on one scenario.
struct PolicySummary {
  std::string scenario;
  std::string policy;
  int episodes = 0;
  /// Episodes per outcome.
  int reached_goal = 0, pedestrian_collisions = 0, wall_collisions = 0, obstacle_collisions = 0, timeouts = 0,
      numerical_errors = 0;
  /// Fractions of `episodes`; collision_rate counts pedestrian and wall collisions,
  /// obstacle_collision_rate those with static obstacles.
  double success_rate = 0.0, collision_rate = 0.0, obstacle_collision_rate = 0.0, timeout_rate = 0.0;
  /// Over episodes that reached the goal only.
  Stats travel_time_s, path_length_m;
  /// Over all episodes (min-dist over those with a pedestrian).
  Stats min_dist_m, intimate_time_s, personal_time_s, angular_accel_rps2, social_impulse_mps;
  /// The paper's ratios: this policy's mean over the reference policy's mean on the same
  /// scenario (1 for the reference itself); absent when either mean is absent or the
  /// reference mean is 0.
  std::optional<double> min_dist_ratio, travel_time_ratio;
};

struct Evaluation {
  /// The thresholds and force model the metrics used.
  MetricsConfig config;
  /// In the order first given; policies.front() is the reference of the ratios.
  std::vector<std::string> policies;
  /// In the order first given.
  std::vector<std::string> scenarios;
  /// Per policy name, what it was made from (a checkpoint's path as given, or a baseline's
  /// name); empty when the caller does not say.
  std::map<std::string, std::string> sources;
  /// Per scenario, the robot platforms its episodes ran on (one, unless the sets differ).
  std::map<std::string, std::vector<std::string>> platforms;
  /// What renders the episodes again (`socnav view`): the sensor config's YAML and each
  /// platform's (sim::platform_yaml) by name; empty when the caller does not say.
  std::string sensor_config;
  std::map<std::string, std::string> platform_specs;
  /// Every episode, in the order given.
  std::vector<EpisodeMetrics> episodes;
  /// One per (scenario, policy) that has episodes, scenario-major in the orders above.
  std::vector<PolicySummary> summaries;

  /// The summary of `policy` on `scenario`, or nullptr.
  const PolicySummary* find(const std::string& scenario, const std::string& policy) const;
};

/// Metrics of every trajectory and the aggregates. The reference policy is the first set's
/// (normally behavior cloning). Throws socnav::Error for an empty input, a set with no
/// trajectory, two sets with the same (policy, scenario), a trajectory whose scenario
/// differs from its set's, or a trajectory `compute_metrics` refuses.
Evaluation evaluate(const std::vector<EpisodeSet>& sets, const MetricsConfig& config);

/// The aggregates of already computed episodes, with `reference_policy` as the ratios'
/// reference; `policies` and `scenarios` fix the order of the summaries (every episode's
/// policy and scenario must be listed).
std::vector<PolicySummary> summarise(const std::vector<EpisodeMetrics>& episodes,
                                     const std::vector<std::string>& policies,
                                     const std::vector<std::string>& scenarios, const std::string& reference_policy);

/// One header line and one row per episode; empty fields for absent values.
std::string episodes_csv(const std::vector<EpisodeMetrics>& episodes);

/// The aggregates as JSON (format "socnav-evaluation-summary", version 1).
std::string summary_json(const Evaluation& evaluation);

/// A fixed-width text table: one row per (scenario, policy) with the rates and the
/// means +- 95% half-widths of the main metrics and the ratios.
std::string summary_table(const Evaluation& evaluation);

/// Writes `<folder>/episodes.csv` and `<folder>/summary.json`, each atomically. The
/// caller checks and locks the folder (core/output.h) before the rollouts.
void write_report(const std::string& folder, const Evaluation& evaluation);

}  // namespace socnav::eval
