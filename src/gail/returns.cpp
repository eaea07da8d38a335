#include "socnav/gail/returns.h"

#include <cmath>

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

}  // namespace

std::vector<double> standardized(const std::vector<double>& v) {
  const auto [mean, sd] = mean_and_std(v);
  std::vector<double> out(v.size(), 0.0);
  // a spread at rounding level is no spread: dividing by it would blow rounding up to units
  if (!(sd > 1e-12 * std::max(1.0, std::abs(mean)))) return out;
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = (v[i] - mean) / sd;
  return out;
}

std::vector<double> step_costs(const std::vector<double>& critic_scores, const std::vector<bool>& collision,
                               double collision_cost) {
  if (collision.size() != critic_scores.size()) throw Error("step_costs: one collision flag per score is needed");
  std::vector<double> cost = standardized(critic_scores);
  for (std::size_t i = 0; i < cost.size(); ++i) {
    if (collision[i]) cost[i] += collision_cost;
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
