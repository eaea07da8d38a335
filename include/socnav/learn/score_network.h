#pragma once
/// @file
/// A network that scores an observation with extra inputs, as GAIL's two helpers need it:
/// the Wasserstein critic (the paper's Fig. 5b: one feature stream on the depth image,
/// concatenated with the desired force, merged with the action, fully connected layers
/// to a scalar) and the value network of TRPO (the same with the episode's time fraction
/// in place of the action). Depth is N x 1 x H x W in metres (0 = no return), normalised
/// inside.

#include <torch/torch.h>

#include <cstdint>

#include "socnav/learn/adversarial_config.h"

namespace socnav::learn {


class ScoreNetworkImpl : public torch::nn::Cloneable<ScoreNetworkImpl> {
 public:
  explicit ScoreNetworkImpl(const ScoreNetworkConfig& config);

  /// image: depth N x 1 x H x W, or N x feature_size features; desired_force N x 2,
  /// merged N x merged_inputs -> N scores.
  torch::Tensor forward(const torch::Tensor& image, const torch::Tensor& desired_force, const torch::Tensor& merged);

  const ScoreNetworkConfig& config() const { return config_; }
  void reset() override;

 private:
  ScoreNetworkConfig config_;
  torch::nn::Conv2d conv1_{nullptr}, conv2_{nullptr}, conv3_{nullptr};
  torch::nn::Linear image_fc_{nullptr}, state_fc_{nullptr}, merged_fc_{nullptr}, out_{nullptr};
};
TORCH_MODULE(ScoreNetwork);

/// A network whose initial weights depend only on `seed` (LibTorch's generator is
/// seeded with it first).
ScoreNetwork make_score_network(const ScoreNetworkConfig& config, std::uint64_t seed);

}  // namespace socnav::learn
