#pragma once
/// @file
/// GAIL's Wasserstein critic (WGAN, Arjovsky et al. 2017, as the paper and InfoGAIL use
/// it): a ScoreNetwork on (depth, desired force, action) that ascends
/// E_policy[D(s, a)] - E_expert[D(s, a)] by RMSprop, every weight and bias clipped to
/// [-clip, clip] after every step (the Lipschitz constraint of the original WGAN). A high
/// score means "looks like the policy", so GAIL uses the score as the policy's cost.

#include <torch/torch.h>

#include <memory>
#include <string>

#include "socnav/learn/adversarial_config.h"
#include "socnav/learn/chunked_gradient.h"
#include "socnav/learn/score_network.h"

namespace socnav::dist {
class Communicator;
}

namespace socnav::learn {


/// State-action pairs: depth N x 1 x H x W (metres), desired force N x 2, action N x 2.
struct PairTensors {
  torch::Tensor depth, desired_force, action;
  std::int64_t size() const { return action.defined() ? action.size(0) : 0; }
  PairTensors rows(const torch::Tensor& index) const;
};

/// The training split of an expert data set (robot and pedestrian perspectives), in memory.
struct ExpertPairs {
  PairTensors pairs;
  std::string fingerprint;  ///< of the whole data set, to tie a run to it
  int height_px = 0, width_px = 0;
};
/// Refuses an unfinished collection or a data set without training pairs.
ExpertPairs load_expert_pairs(const std::string& path);

class WassersteinCritic {
 public:
  /// Randomly initialised from `seed`, weights clipped.
  /// With `ranks`, each step's chunks are shared among the ranks (every rank must take
  /// the same steps on the same rows, and keeps the same weights).
  WassersteinCritic(const CriticConfig& config, int threads, std::uint64_t seed,
                    const dist::Communicator* ranks = nullptr);

  /// One step on the given rows of both sides; returns the Wasserstein estimate
  /// E_policy[D] - E_expert[D] on them before the step.
  double step(const PairTensors& policy, const PairTensors& expert);
  /// Scores of every pair, in chunks, without gradients.
  torch::Tensor score(const PairTensors& pairs);

  ScoreNetwork& network() { return network_; }
  torch::optim::RMSprop& optimizer() { return optimizer_; }
  const CriticConfig& config() const { return config_; }
  /// The largest |weight| or |bias| (at most `clip` after every step).
  double max_abs_parameter() const;

 private:
  CriticConfig config_;
  ScoreNetwork network_;
  torch::optim::RMSprop optimizer_;
  ChunkedGradient gradient_;
};

}  // namespace socnav::learn
