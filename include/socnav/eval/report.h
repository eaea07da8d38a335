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

/// One method trained with several seeds of its whole chain: a checkpoint per training
/// seed, each evaluated as a policy of its own (`members`, in the order given; `labels`
/// name their training seeds, e.g. "1" for runs/paper/seed_1/...).
struct Method {
  std::string name;
  std::vector<std::string> members, labels;
};

/// A paired comparison with the reference policy on one scenario: the mean of the
/// differences (this minus the reference) over pairs with its 95% t-interval. A pair is
/// two episodes on the same seed (`unit` "episode seed"), or, when either side is a
/// method with several training seeds, two checkpoints of the same training seed, each
/// side's mean over the seeds both ran (`unit` "training seed"); a method of one training
/// seed then stands against each of the other's. Travel time pairs only episodes where
/// both reached the goal; success is 1 or 0 per episode.
struct PairedComparison {
  std::string reference;
  std::string unit;
  Stats min_dist_m, travel_time_s, success, expert_gap;
};

/// A method's value over its training seeds: each Stats holds one number per training
/// seed, that checkpoint's mean (or rate) on the scenario.
struct TrainingSeedSpread {
  Stats success_rate, collision_rate, min_dist_m, travel_time_s, expert_gap;
};

/// Aggregates of one policy (or one method, over all its checkpoints' episodes) on one scenario.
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
  /// Over episodes that recorded actions (EpisodeMetrics::expert_gap).
  Stats expert_gap;
  /// The guidelines' metrics over all episodes; min_ttc_s over those ever on a collision
  /// course, the path efficiencies over those that reached the goal (where present).
  Stats near_miss_time_s, close_pass_time_s, social_zone_time_s, min_ttc_s, path_efficiency, path_efficiency_obstacles,
      path_irregularity_rad, time_not_moving_s, jerk_mps3, group_intrusion_time_s, group_intrusions,
      robot_caused_collisions, pedestrian_caused_collisions;
  /// The effect on the pedestrians, over the episodes that had a run without the robot.
  Stats ped_deviation_mean_m, ped_deviation_max_m, ped_delay_s, ped_extra_work_jpkg;
  /// The paper's ratios: this policy's mean over the reference policy's mean on the same
  /// scenario (1 for the reference itself); absent when either mean is absent or the
  /// reference mean is 0. A method's mean is over all its checkpoints' episodes.
  std::optional<double> min_dist_ratio, travel_time_ratio;
  /// Present for a method: its spread over training seeds.
  std::optional<TrainingSeedSpread> training_seeds;
  /// Against the reference policy; absent for the reference and its own checkpoints.
  std::optional<PairedComparison> paired;
};

struct Evaluation {
  /// The thresholds and force model the metrics used.
  MetricsConfig config;
  /// The policies that ran, in the order first given; `reference` is the reference of
  /// the ratios and paired comparisons: policies.front(), or the method it belongs to.
  std::vector<std::string> policies;
  std::string reference;
  /// The policies that are checkpoints of one method, by method.
  std::vector<Method> methods;
  /// In the order first given.
  std::vector<std::string> scenarios;
  /// Per policy name, what it was made from (a checkpoint's path as given, or a baseline's
  /// name); empty when the caller does not say.
  std::map<std::string, std::string> sources;
  /// Which seeds the episodes ran: "test", "randomized", a final set's name, or empty
  /// when the caller does not say (rollout/seed_sets.h).
  std::string seed_set;
  /// Per scenario, the robot platforms its episodes ran on (one, unless the sets differ).
  std::map<std::string, std::vector<std::string>> platforms;
  /// What renders the episodes again (`socnav view`): the sensor config's YAML and each
  /// platform's (sim::platform_yaml) by name; empty when the caller does not say.
  std::string sensor_config;
  std::map<std::string, std::string> platform_specs;
  /// Every episode, in the order given.
  std::vector<EpisodeMetrics> episodes;
  /// One per (scenario, row) that has episodes, scenario-major, rows in the order of `rows()`.
  std::vector<PolicySummary> summaries;

  /// The summary of `policy` (or method) on `scenario`, or nullptr.
  const PolicySummary* find(const std::string& scenario, const std::string& policy) const;
  /// What the tables show, in order: each policy that belongs to no method, and each
  /// method followed by its checkpoints, where its first checkpoint stands.
  std::vector<std::string> rows() const;
};

/// Metrics of every trajectory and the aggregates. The reference is the first set's policy
/// (normally behavior cloning), or the method it belongs to. `without_robot` holds runs of
/// the same scenarios and seeds with the robot taken out (`sim::run_without_robot`, one per
/// scenario and seed, shared by all policies): every episode with one gets the effect on the
/// pedestrians. Throws socnav::Error for an empty input, a set with no trajectory, two sets
/// with the same (policy, scenario), a trajectory whose scenario differs from its set's, a
/// trajectory `compute_metrics` refuses, two runs without the robot of one scenario and
/// seed, or a method whose name is a policy's or whose member ran no episode or belongs to
/// another method too.
Evaluation evaluate(const std::vector<EpisodeSet>& sets, const MetricsConfig& config,
                    const std::vector<Method>& methods = {}, const std::vector<sim::Trajectory>& without_robot = {});

/// The aggregates of already computed episodes, with `reference` (a policy or a method)
/// as the ratios' and the paired comparisons' reference; `policies` and `scenarios` fix
/// the order of the summaries (every episode's policy and scenario must be listed).
std::vector<PolicySummary> summarise(const std::vector<EpisodeMetrics>& episodes,
                                     const std::vector<std::string>& policies,
                                     const std::vector<std::string>& scenarios, const std::string& reference,
                                     const std::vector<Method>& methods = {});

/// Per row (Evaluation::rows) other than the reference, how many scenarios its paired
/// difference in `metric` ("min_dist_m", "travel_time_s", "success" or "expert_gap")
/// reads more, less and tie; a scenario without pairs counts in none.
struct VerdictCount {
  std::string policy;
  int more = 0, less = 0, tie = 0;
};
std::vector<VerdictCount> count_verdicts(const Evaluation& evaluation, const std::string& metric);

/// One header line and one row per episode; empty fields for absent values.
std::string episodes_csv(const std::vector<EpisodeMetrics>& episodes);

/// The aggregates as JSON (format "socnav-evaluation-summary", version 2: version 1 with
/// `expert_gap`, `paired`, `training_seeds` and `methods` added).
std::string summary_json(const Evaluation& evaluation);

/// A fixed-width text table: one row per (scenario, row) with the rates, the means +- 95%
/// half-widths of the main metrics (over training seeds for a method), the ratios and the
/// paired differences with their intervals; then per policy the scenarios where it keeps
/// more, less or tied distance and time.
std::string summary_table(const Evaluation& evaluation);

/// Writes `<folder>/episodes.csv` and `<folder>/summary.json`, each atomically. The
/// caller checks and locks the folder (core/output.h) before the rollouts.
void write_report(const std::string& folder, const Evaluation& evaluation);

}  // namespace socnav::eval
