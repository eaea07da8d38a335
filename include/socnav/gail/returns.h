#pragma once
/// @file
/// What each step of GAIL's sampled episodes is worth: the cost the critic gives it and
/// the advantages TRPO follows.
///
/// Why reaching the goal is never worse than lingering: every episode is seen over a
/// fixed horizon (the scenario's time limit). One that ends by its own rule (the goal, or
/// a collision) before the horizon stays in an absorbing state for the rest of it, which
/// costs 0 per step, and every other step costs more than 0: the critic's score enters as
/// softplus((score - expert mean) / scale), measured against the critic's own scores of
/// held-out expert pairs. A step as expert-like as the expert's average costs log 2, a
/// step more expert-like costs less but never nothing, a policy-like one costs about its
/// score. So ending sooner always saves cost, whatever the critic thinks of the states
/// the policy could linger in; a WGAN score's offset and scale mean nothing, and centring
/// it per batch (as socnav did first) paid a reward for every step spent in states that
/// score below the batch mean, which taught the policy to circle near its goal.
///
/// The other side of that: crashing also ends the episode, so a collision must cost more
/// than the rest of the horizon could: `CostConfig::collision` is of the horizon's size.
/// The absorbing state's value is 0, so advantages bootstrap 0 after every episode's last
/// step; the value network is told the time fraction of the horizon, which the horizon
/// makes part of the state.

#include <vector>

namespace socnav::gail {

/// What a step costs besides the critic's word.
struct CostConfig {
  /// The weight of the critic's softplus cost (1: GAIL; 0 leaves plain RL on the costs below).
  double critic_weight = 1.0;
  /// Added on a step that touches a pedestrian or a wall (the paper's collision cost).
  double collision = 200.0;
  /// A dense cost per metre that the robot's centre comes closer than `proximity_range_m`
  /// to a pedestrian's centre (0: none, as the paper).
  double proximity_weight = 0.0;
  double proximity_range_m = 1.0;
  /// A cost of every step before the episode ends (0: none): finishing sooner pays it less.
  double time = 0.0;
  /// Potential-based shaping (Ng et al. 1999): minus this times the metres a step brings
  /// the robot closer to its goal (0: none). The sum over an episode is fixed by its start
  /// and end, so it changes no policy's ranking by where it ends, but it tells every step
  /// at once what finishing sooner is worth, which the time cost alone tells only through
  /// the value network (which cannot see the goal).
  double progress = 0.0;
  double gamma = 0.995;
  double lambda = 0.97;
  /// `critic_gate: auc`: the critic's deviation from the expert mean is weighed by how
  /// well it tells the iteration's policy pairs from held-out expert pairs (critic_gain of
  /// its AUC), so that a critic that cannot tell them apart costs a constant log 2 instead
  /// of its noise divided by the noise's own spread. Off (the frozen recipes): weight 1.
  bool critic_gate = false;
};

/// Where the critic's scores stand: the mean score of held-out expert pairs, and the
/// spread of all scores of the iteration (policy and expert pooled).
struct ScoreReference {
  double expert_mean = 0.0;
  double scale = 1.0;
  /// The weight of the standardised deviation (CostConfig::critic_gate; 1 without it).
  double gain = 1.0;
};

/// How much of the critic's word to take from its AUC (policy pairs against held-out
/// expert pairs): 0 while |AUC - 0.5| <= 0.05, rising linearly to 1 at |AUC - 0.5| = 0.10
/// and beyond. Over about 1,000 policy and 100 expert pairs a blind critic's AUC lies
/// within 0.5 +- 0.03 (its standard error), and the critics of the recipes that learn
/// reach 0.6-0.7 within their first iterations. 0 for a NaN AUC.
double critic_gain(double auc);

/// The reference of an iteration's scores; a spread at rounding level counts as 1.
ScoreReference score_reference(const std::vector<double>& policy_scores, const std::vector<double>& expert_scores);

/// Per-step costs: critic_weight * softplus(gain * (score - expert_mean) / scale), plus `collision` on each step
/// with a collision, plus proximity_weight * max(0, proximity_range_m - min_dist_m), plus
/// `time`, minus progress * progress_m.
std::vector<double> step_costs(const std::vector<double>& critic_scores, const ScoreReference& reference,
                               const std::vector<bool>& collision, const std::vector<double>& min_dist_m,
                               const std::vector<double>& progress_m, const CostConfig& config);

struct Advantages {
  std::vector<double> advantages;  ///< GAE(gamma, lambda)
  std::vector<double> returns;     ///< advantages + values: the value network's targets
};

/// Generalised advantage estimation (Schulman et al. 2016) over episodes laid end to end:
/// `episode_end[i]` marks an episode's last step, after which the value is 0 (above).
Advantages generalized_advantages(const std::vector<double>& rewards, const std::vector<double>& values,
                                  const std::vector<bool>& episode_end, double gamma, double lambda);

/// (v - mean) / standard deviation; all zeros when v does not vary.
std::vector<double> standardized(const std::vector<double>& v);
/// standardized() within each group: `group[i]` is v[i]'s (GAIL's scenario of the step).
std::vector<double> standardized_per_group(const std::vector<double>& v, const std::vector<std::size_t>& group);

}  // namespace socnav::gail
