#include "socnav/gail/returns.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "socnav/core/error.h"

namespace socnav::gail {
namespace {

std::pair<double, double> mean_and_std(const std::vector<double>& v) {
  if (v.empty()) return {0.0, 0.0};
  double sum = 0;
  for (const double x : v) sum += x;
  const double mean = sum / double(v.size());
  double sq = 0;
  for (const double x : v) sq += (x - mean) * (x - mean);
  return {mean, std::sqrt(sq / double(v.size()))};
}

/// A spread at rounding level is no spread: dividing by it would blow rounding up to units.
bool varies(double mean, double sd) { return sd > 1e-12 * std::max(1.0, std::abs(mean)); }

}  // namespace

std::vector<double> standardized(const std::vector<double>& v) {
  const auto [mean, sd] = mean_and_std(v);
  std::vector<double> out(v.size(), 0.0);
  if (!varies(mean, sd)) return out;
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = (v[i] - mean) / sd;
  return out;
}

std::vector<double> standardized_per_group(const std::vector<double>& v, const std::vector<std::size_t>& group) {
  std::map<std::size_t, std::vector<std::size_t>> members;
  for (std::size_t i = 0; i < v.size(); ++i) members[group.at(i)].push_back(i);
  std::vector<double> out(v.size(), 0.0);
  for (const auto& [g, rows] : members) {
    std::vector<double> part;
    for (const std::size_t i : rows) part.push_back(v[i]);
    const std::vector<double> scaled = standardized(part);
    for (std::size_t k = 0; k < rows.size(); ++k) out[rows[k]] = scaled[k];
  }
  return out;
}

ScoreReference score_reference(const std::vector<double>& policy_scores, const std::vector<double>& expert_scores) {
  std::vector<double> all = policy_scores;
  all.insert(all.end(), expert_scores.begin(), expert_scores.end());
  const double expert_mean = mean_and_std(expert_scores).first;
  const auto [mean, sd] = mean_and_std(all);
  return {expert_mean, varies(mean, sd) ? sd : 1.0, 1.0};
}

double critic_gain(double auc) {
  if (!std::isfinite(auc)) return 0.0;
  return std::clamp((std::abs(auc - 0.5) - 0.05) / 0.05, 0.0, 1.0);
}

std::vector<double> step_costs(const std::vector<double>& critic_scores, const ScoreReference& reference,
                               const std::vector<bool>& collision, const std::vector<double>& min_dist_m,
                               const std::vector<double>& progress_m, const CostConfig& config) {
  const std::size_t n = critic_scores.size();
  if (collision.size() != n || min_dist_m.size() != n || progress_m.size() != n) {
    throw Error("step_costs: one collision flag, distance and progress per score are needed");
  }
  std::vector<double> cost(critic_scores.size());
  for (std::size_t i = 0; i < cost.size(); ++i) {
    const double z = reference.gain * (critic_scores[i] - reference.expert_mean) / reference.scale;
    // softplus, without overflow for large z
    cost[i] = config.critic_weight * (z > 30 ? z : std::log1p(std::exp(z))) + config.time -
              config.progress * progress_m[i];
    if (collision[i]) cost[i] += config.collision;
    if (std::isfinite(min_dist_m[i])) {
      cost[i] += config.proximity_weight * std::max(0.0, config.proximity_range_m - min_dist_m[i]);
    }
  }
  return cost;
}

Advantages generalized_advantages(const std::vector<double>& rewards, const std::vector<double>& values,
                                  const std::vector<bool>& episode_end, double gamma, double lambda) {
  const std::size_t n = rewards.size();
  if (values.size() != n || episode_end.size() != n) {
    throw Error("generalized_advantages: rewards, values and episode ends differ in length");
  }
  if (n > 0 && !episode_end.back()) throw Error("generalized_advantages: the last step must end an episode");
  Advantages a{std::vector<double>(n), std::vector<double>(n)};
  double next_advantage = 0.0, next_value = 0.0;
  for (std::size_t k = n; k-- > 0;) {
    if (episode_end[k]) next_advantage = 0.0, next_value = 0.0;
    const double delta = rewards[k] + gamma * next_value - values[k];
    a.advantages[k] = delta + gamma * lambda * next_advantage;
    a.returns[k] = a.advantages[k] + values[k];
    next_advantage = a.advantages[k];
    next_value = values[k];
  }
  return a;
}

}  // namespace socnav::gail
