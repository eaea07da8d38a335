// The Wasserstein critic: weight clipping after every step, and separating expert pairs
// from clearly different ones.

#include <gtest/gtest.h>

#include "socnav/learn/critic.h"

namespace socnav::learn {
namespace {

CriticConfig small_critic(double learning_rate) {
  CriticConfig c;
  c.network.height_px = 8;
  c.network.width_px = 12;
  c.network.channels = 4;
  c.network.hidden = 16;
  c.learning_rate = learning_rate;
  c.chunk_size = 16;
  return c;
}

/// Pairs whose depth and desired force come from one distribution, the action from `action`.
PairTensors pairs(std::int64_t n, float ax, float ay) {
  PairTensors p;
  p.image = 3.5 * torch::rand({n, 1, 8, 12});
  p.desired_force = torch::nn::functional::normalize(torch::randn({n, 2}), torch::nn::functional::NormalizeFuncOptions().dim(1));
  p.action = torch::tensor({ax, ay}).repeat({n, 1}) + 0.05 * torch::randn({n, 2});
  return p;
}

TEST(Critic, EveryWeightAndBiasStaysWithinTheClipRangeAfterEveryStep) {
  torch::manual_seed(1);
  WassersteinCritic critic(small_critic(1e-2), 2, 1);  // a large rate: unclipped weights would leave the range
  EXPECT_LE(critic.max_abs_parameter(), 0.01);
  for (int step = 0; step < 20; ++step) {
    critic.step(pairs(32, -1.f, 0.5f), pairs(32, 1.f, 0.f));
    ASSERT_LE(critic.max_abs_parameter(), 0.01) << "after step " << step;
  }
  // and the clip binds: some weights sit at the bound
  bool at_bound = false;
  for (const auto& p : critic.network()->parameters()) at_bound = at_bound || p.abs().max().item<double>() == 0.01f;
  EXPECT_TRUE(at_bound);
}

TEST(Critic, SeparatesExpertPairsFromClearlyDifferentOnes) {
  torch::manual_seed(2);
  WassersteinCritic critic(small_critic(1e-3), 2, 2);
  // the expert drives forward; the "policy" backs off to the left
  for (int step = 0; step < 150; ++step) critic.step(pairs(64, -1.f, 0.5f), pairs(64, 1.f, 0.f));
  const torch::Tensor dp = critic.score(pairs(200, -1.f, 0.5f)), de = critic.score(pairs(200, 1.f, 0.f));
  // fresh pairs: the policy's score higher than the expert's for (almost) every pair of pairs
  const double ranked = (dp.unsqueeze(1) > de.unsqueeze(0)).to(torch::kDouble).mean().item<double>();
  EXPECT_GT(ranked, 0.95);
  EXPECT_GT(critic.step(pairs(64, -1.f, 0.5f), pairs(64, 1.f, 0.f)), 0.0);  // a positive Wasserstein estimate
}

}  // namespace
}  // namespace socnav::learn
