#pragma once
/// @file
/// GAIL's Wasserstein critic (WGAN, Arjovsky et al. 2017): a ScoreNetwork on (state,
/// desired force, action) that ascends E_policy[D(s, a)] - E_expert[D(s, a)]. A high score
/// means "looks like the policy", so GAIL uses the score as the policy's cost.
///
/// Two ways to keep it Lipschitz (CriticConfig::lipschitz): the paper's (and InfoGAIL's)
/// weight clipping to [-clip, clip] after every step, or a gradient penalty (WGAN-GP,
/// Gulrajani et al. 2017) on random interpolates of a policy and an expert pair. Clipping
/// every layer of a deep critic to 0.01 shrinks the path from the depth image to the score
/// far below the action's (docs/gail.md has the measurement), so a clipped critic judges
/// actions only; the penalty constrains the gradient without shrinking what it sees.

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


/// State-action pairs: the image (depth N x 1 x H x W in metres, or N x F image features),
/// desired force N x 2, action N x 2.
struct PairTensors {
  torch::Tensor image, desired_force, action;
  std::int64_t size() const { return action.defined() ? action.size(0) : 0; }
  PairTensors rows(const torch::Tensor& index) const;
};

/// The training split of an expert data set (robot and pedestrian perspectives), in memory.
struct ExpertPairs {
  PairTensors pairs;
  /// Each pair's scenario: an index into `scenario_names` (the data set's), or -1 where the
  /// data set names none.
  std::vector<std::int32_t> scenario;
  std::vector<std::string> scenario_names;
  std::string fingerprint;  ///< of the whole data set, to tie a run to it
  /// What it was recorded with (the platform file and the sensor config, YAML), "" where
  /// the data set does not say.
  std::string platform, sensor_config;
  int height_px = 0, width_px = 0;
};
/// Refuses an unfinished collection or a data set without pairs of the split.
ExpertPairs load_expert_pairs(const std::string& path, bool held_out = false);

class WassersteinCritic {
 public:
  /// Randomly initialised from `seed` (weights clipped when clipping).
  /// With `ranks`, each step's chunks are shared among the ranks (every rank must take
  /// the same steps on the same rows, and keeps the same weights).
  WassersteinCritic(const CriticConfig& config, int threads, std::uint64_t seed,
                    const dist::Communicator* ranks = nullptr);
  ~WassersteinCritic();
  WassersteinCritic(const WassersteinCritic&) = delete;
  WassersteinCritic& operator=(const WassersteinCritic&) = delete;

  /// One step on as many policy as expert pairs; returns the Wasserstein estimate
  /// E_policy[D] - E_expert[D] on them before the step. `mix` (one value in [0, 1] per
  /// pair, drawn by the caller so that runs repeat) places the gradient penalty's
  /// interpolates: mix * expert + (1 - mix) * policy; unused when clipping.
  double step(const PairTensors& policy, const PairTensors& expert, const torch::Tensor& mix = {});
  /// Scores of every pair, in chunks, without gradients.
  torch::Tensor score(const PairTensors& pairs);

  ScoreNetwork& network() { return network_; }
  torch::optim::Optimizer& optimizer() { return *optimizer_; }
  const CriticConfig& config() const { return config_; }
  /// The largest |weight| or |bias| (at most `clip` after every step when clipping).
  double max_abs_parameter() const;

 private:
  CriticConfig config_;
  ScoreNetwork network_;
  std::unique_ptr<torch::optim::Optimizer> optimizer_;
  ChunkedGradient gradient_;
};

/// Per-feature standardisation with statistics fitted once: what a critic reads of the BC
/// trunk's features, so that its gradient penalty measures every feature in its own spread
/// over the expert's frames (raw trunk features differ in scale by orders of magnitude).
/// A feature that does not vary there reads 0.
///
/// With groups (GAIL's scenarios), each row is standardised by its own group's statistics
/// (G x F): a group whose frames vary more (obstacles close to the camera) then does not
/// shrink what the features of the others' frames change by. A group with fewer than two
/// rows takes the statistics of all rows.
struct FeatureScaler {
  torch::Tensor mean, inverse_std;  ///< 1 x F, or G x F with groups
  static FeatureScaler fit(const torch::Tensor& features);
  /// `group`: each row's group, an index in [0, groups) (N, int64).
  static FeatureScaler fit(const torch::Tensor& features, const torch::Tensor& group, std::int64_t groups);
  /// Every row by the first group's statistics (the only one when fitted without groups).
  torch::Tensor operator()(const torch::Tensor& features) const;
  /// Each row by its group's statistics.
  torch::Tensor operator()(const torch::Tensor& features, const torch::Tensor& group) const;
};

/// The area under the ROC curve of `positive` scores against `negative` ones: the chance
/// that a random positive scores above a random negative (ties count half).
double roc_auc(const torch::Tensor& positive, const torch::Tensor& negative);

}  // namespace socnav::learn
