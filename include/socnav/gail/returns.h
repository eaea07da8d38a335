#pragma once
/// @file
/// What each step of GAIL's sampled episodes is worth: the cost the critic gives it and
/// the advantages TRPO follows.
///
/// Why early termination is neither rewarded nor punished by accident: every episode is
/// seen over a fixed horizon (the scenario's time limit). One that ends by its own rule
/// (the goal, or a collision) before the horizon stays in an absorbing state for the
/// rest of it, and that state costs 0 per step, which is exactly the batch mean of the
/// normalised critic cost. Ending early therefore changes the return only by what the
/// policy did before (and a collision's explicit cost), never by a per-step offset: a
/// WGAN score's sign means nothing, and with a raw score a policy would learn to crash
/// (all costs positive) or to dawdle (all negative). The absorbing state's value is 0, so
/// advantages bootstrap 0 after every episode's last step; the value network is told the
/// time fraction of the horizon, which the horizon makes part of the state.

#include <vector>

namespace socnav::gail {

/// Per-step costs: (score - batch mean) / batch standard deviation (0 for every step when
/// the scores do not vary), plus `collision_cost` on each step with `collision`.
std::vector<double> step_costs(const std::vector<double>& critic_scores, const std::vector<bool>& collision,
                               double collision_cost);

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

}  // namespace socnav::gail
