#include "socnav/learn/score_network.h"

#include "convolve.h"
#include "socnav/core/error.h"

namespace socnav::learn {

void ScoreNetworkConfig::validate(const std::string& prefix) const {
  auto bad = [&](const std::string& key, const std::string& why) { throw Error(prefix + key + " " + why); };
  if (height_px < 8 || width_px < 8) bad("height_px/width_px", "must be at least 8 pixels");
  if (channels < 1 || channels > 512) bad("channels", "must be in [1, 512]");
  if (hidden < 2 || hidden > 4096) bad("hidden", "must be in [2, 4096]");
  if (merged_inputs < 1) bad("merged_inputs", "must be at least 1");
  if (feature_size < 0) bad("feature_size", "must not be negative");
  if (!(max_depth_m > 0)) bad("max_depth_m", "must be positive");
}

ScoreNetworkConfig parse_score_network_config(const ConfigNode& n, ScoreNetworkConfig c) {
  c.channels = int(n.integer("channels", 1, 512, c.channels));
  c.hidden = int(n.integer("hidden", 2, 4096, c.hidden));
  return c;
}

ScoreNetwork make_score_network(const ScoreNetworkConfig& config, std::uint64_t seed) {
  torch::manual_seed(seed);
  return ScoreNetwork(config);
}

ScoreNetworkImpl::ScoreNetworkImpl(const ScoreNetworkConfig& config) : config_(config) {
  config_.validate("");
  reset();
}

void ScoreNetworkImpl::reset() {
  const ScoreNetworkConfig& c = config_;
  int image_inputs = c.feature_size;
  if (c.feature_size == 0) {
    const int h = conv_out(conv_out(conv_out(c.height_px, 5, 2), 3, 2), 3, 2);
    const int w = conv_out(conv_out(conv_out(c.width_px, 5, 2), 3, 2), 3, 2);
    conv1_ = register_module("conv1", conv(1, c.channels, 5, 2));
    conv2_ = register_module("conv2", conv(c.channels, c.channels, 3, 2));
    conv3_ = register_module("conv3", conv(c.channels, c.channels, 3, 2));
    image_inputs = c.channels * h * w;
  }
  image_fc_ = register_module("image_fc", torch::nn::Linear(image_inputs, c.hidden));
  state_fc_ = register_module("state_fc", torch::nn::Linear(c.hidden + 2, c.hidden));
  merged_fc_ = register_module("merged_fc", torch::nn::Linear(c.hidden + c.merged_inputs, c.hidden));
  out_ = register_module("out", torch::nn::Linear(c.hidden, 1));
}

torch::Tensor ScoreNetworkImpl::forward(const torch::Tensor& image_input, const torch::Tensor& desired_force,
                                        const torch::Tensor& merged) {
  torch::Tensor x = image_input;
  if (config_.feature_size == 0) {
    x = torch::relu(convolve(conv1_, image_input / config_.max_depth_m));
    x = torch::relu(convolve(conv3_, torch::relu(convolve(conv2_, x)))).flatten(1);
  }
  const torch::Tensor image = torch::relu(image_fc_(x));
  const torch::Tensor state = torch::relu(state_fc_(torch::cat({image, desired_force}, 1)));
  return out_(torch::relu(merged_fc_(torch::cat({state, merged}, 1)))).squeeze(1);
}

}  // namespace socnav::learn
