#pragma once
/// @file
/// The generator (policy) network, shared by behavior cloning and GAIL (the paper's
/// Fig. 5a). Depth (N x 1 x H x W, raw metres, normalised inside) passes a stem
/// convolution, then three streams whose outputs are summed, as in ResNet: a deep stream
/// (three convolutions), a shallow one (two) and a projection skip (one 1 x 1); one more
/// convolution, a fully connected layer, the desired force (N x 2) concatenated, a second
/// fully connected layer, then two heads: the action (the mean of a diagonal Gaussian,
/// with a learned state-independent log standard deviation for GAIL) and the social force
/// (the auxiliary task).

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

#include "socnav/learn/generator_config.h"

namespace socnav::learn {

/// Outputs of one forward pass.
struct GeneratorOutput {
  torch::Tensor action_mean;   ///< N x 2
  torch::Tensor social_force;  ///< N x 2
};

class GeneratorImpl : public torch::nn::Cloneable<GeneratorImpl> {
 public:
  explicit GeneratorImpl(const GeneratorConfig& config);

  /// depth: N x 1 x H x W in metres (0 = no return); desired_force: N x 2.
  GeneratorOutput forward(const torch::Tensor& depth, const torch::Tensor& desired_force);

  /// The convolutional trunk alone: depth N x 1 x H x W -> N x trunk_size() image features
  /// (what the fully connected layers read). `forward` is the heads applied to it.
  torch::Tensor trunk(const torch::Tensor& depth);
  /// The action mean from trunk features (N x trunk_size()) and the desired force.
  torch::Tensor action_mean_of_trunk(const torch::Tensor& trunk_features, const torch::Tensor& desired_force);
  int trunk_size() const;
  /// Name prefixes of the trunk's parameters (to freeze it).
  static std::vector<std::string> trunk_prefixes();

  /// Learned log standard deviation of the action (2), state independent.
  torch::Tensor log_std() const { return log_std_; }
  const GeneratorConfig& config() const { return config_; }

  /// Floating-point operations (multiply and add counted apart) of one single-sample forward pass.
  std::int64_t flops() const;

  /// Names of the layers of each feature stream ("deep", "shallow", "skip").
  static std::vector<std::string> stream_names() { return {"deep", "shallow", "skip"}; }
  /// Parameters of one stream, for tests and diagnostics.
  std::vector<torch::Tensor> stream_parameters(const std::string& stream) const;

  void reset() override;

 private:
  GeneratorConfig config_;
  torch::nn::Conv2d stem_{nullptr}, deep1_{nullptr}, deep2_{nullptr}, deep3_{nullptr};
  torch::nn::Conv2d shallow1_{nullptr}, shallow2_{nullptr}, skip_{nullptr}, merge_{nullptr};
  torch::nn::Linear image_fc_{nullptr}, joint_fc_{nullptr};
  torch::nn::Linear action_hidden_{nullptr}, action_out_{nullptr};
  torch::nn::Linear force_hidden_{nullptr}, force_out_{nullptr};
  torch::Tensor log_std_;
};
TORCH_MODULE(Generator);

/// Parameter count of a module.
std::int64_t parameter_count(const torch::nn::Module& module);

}  // namespace socnav::learn
