#include "socnav/learn/generator.h"

#include "convolve.h"
#include "socnav/core/error.h"

namespace socnav::learn {
namespace {

using torch::nn::Conv2d;
using torch::nn::Conv2dOptions;

struct Sizes {
  int stem_h, stem_w, stream_h, stream_w, merge_h, merge_w;
};

// stem stride 2; the streams reduce by 4; the merge convolution by 2 more
Sizes sizes_of(const GeneratorConfig& c) {
  Sizes s;
  s.stem_h = conv_out(c.height_px, 5, 2);
  s.stem_w = conv_out(c.width_px, 5, 2);
  s.stream_h = conv_out(conv_out(s.stem_h, 3, 2), 3, 2);
  s.stream_w = conv_out(conv_out(s.stem_w, 3, 2), 3, 2);
  s.merge_h = conv_out(s.stream_h, 3, 2);
  s.merge_w = conv_out(s.stream_w, 3, 2);
  return s;
}

}  // namespace

void GeneratorConfig::validate() const {
  auto bad = [](const std::string& key, const std::string& why) { throw Error("model." + key + " " + why); };
  if (height_px < 8 || width_px < 8) bad("height_px/width_px", "must be at least 8 pixels");
  if (stem_channels < 1 || stem_channels > 512) bad("stem_channels", "must be in [1, 512]");
  if (stream_channels < 1 || stream_channels > 512) bad("stream_channels", "must be in [1, 512]");
  if (hidden < 2 || hidden > 4096) bad("hidden", "must be in [2, 4096]");
  if (!(max_depth_m > 0)) bad("max_depth_m", "must be positive");
}

GeneratorConfig parse_generator_config(const ConfigNode& n) {
  GeneratorConfig c;
  c.stem_channels = int(n.integer("stem_channels", 1, 512));
  c.stream_channels = int(n.integer("stream_channels", 1, 512));
  c.hidden = int(n.integer("hidden", 2, 4096));
  c.initial_log_std = n.number("initial_log_std", -10.0, 2.0, c.initial_log_std);
  n.reject_unknown_keys();
  return c;
}

GeneratorImpl::GeneratorImpl(const GeneratorConfig& config) : config_(config) {
  config_.validate();
  reset();
}

void GeneratorImpl::reset() {
  const GeneratorConfig& c = config_;
  const Sizes s = sizes_of(c);
  const int k = c.stream_channels;
  stem_ = register_module("stem", conv(1, c.stem_channels, 5, 2));
  deep1_ = register_module("deep1", conv(c.stem_channels, k, 3, 2));
  deep2_ = register_module("deep2", conv(k, k, 3, 1));
  deep3_ = register_module("deep3", conv(k, k, 3, 2));
  shallow1_ = register_module("shallow1", conv(c.stem_channels, k, 3, 2));
  shallow2_ = register_module("shallow2", conv(k, k, 3, 2));
  // a strided 1 x 1 projection, ResNet's shortcut: ceil(size / 4) like the two strided streams
  skip_ = register_module("skip", Conv2d(Conv2dOptions(c.stem_channels, k, 1).stride(4)));
  merge_ = register_module("merge", conv(k, k, 3, 2));
  image_fc_ = register_module("image_fc", torch::nn::Linear(k * s.merge_h * s.merge_w, c.hidden));
  joint_fc_ = register_module("joint_fc", torch::nn::Linear(c.hidden + 2, c.hidden));
  action_hidden_ = register_module("action_hidden", torch::nn::Linear(c.hidden, c.hidden / 2));
  action_out_ = register_module("action_out", torch::nn::Linear(c.hidden / 2, 2));
  force_hidden_ = register_module("force_hidden", torch::nn::Linear(c.hidden, c.hidden / 2));
  force_out_ = register_module("force_out", torch::nn::Linear(c.hidden / 2, 2));
  log_std_ = register_parameter("log_std", torch::full({2}, c.initial_log_std));
}

torch::Tensor GeneratorImpl::trunk(const torch::Tensor& depth) {
  const torch::Tensor x = torch::relu(convolve(stem_, depth / config_.max_depth_m));
  const torch::Tensor deep = convolve(deep3_, torch::relu(convolve(deep2_, torch::relu(convolve(deep1_, x)))));
  const torch::Tensor shallow = convolve(shallow2_, torch::relu(convolve(shallow1_, x)));
  return torch::relu(convolve(merge_, torch::relu(deep + shallow + convolve(skip_, x)))).flatten(1);
}

int GeneratorImpl::trunk_size() const {
  const Sizes s = sizes_of(config_);
  return config_.stream_channels * s.merge_h * s.merge_w;
}

std::vector<std::string> GeneratorImpl::trunk_prefixes() {
  return {"stem.", "deep1.", "deep2.", "deep3.", "shallow1.", "shallow2.", "skip.", "merge."};
}

namespace {
torch::Tensor joint_features(torch::nn::Linear& image_fc, torch::nn::Linear& joint_fc, const torch::Tensor& trunk,
                             const torch::Tensor& desired_force) {
  return torch::relu(joint_fc(torch::cat({torch::relu(image_fc(trunk)), desired_force}, 1)));
}
}  // namespace

torch::Tensor GeneratorImpl::action_mean_of_trunk(const torch::Tensor& trunk_features, const torch::Tensor& desired_force) {
  return action_out_(torch::relu(action_hidden_(joint_features(image_fc_, joint_fc_, trunk_features, desired_force))));
}

GeneratorOutput GeneratorImpl::forward(const torch::Tensor& depth, const torch::Tensor& desired_force) {
  const torch::Tensor joint = joint_features(image_fc_, joint_fc_, trunk(depth), desired_force);
  return {action_out_(torch::relu(action_hidden_(joint))), force_out_(torch::relu(force_hidden_(joint)))};
}

std::vector<torch::Tensor> GeneratorImpl::stream_parameters(const std::string& stream) const {
  std::vector<torch::Tensor> out;
  auto add = [&](const torch::nn::Module& m) {
    for (const auto& p : m.parameters()) out.push_back(p);
  };
  if (stream == "deep") {
    add(*deep1_), add(*deep2_), add(*deep3_);
  } else if (stream == "shallow") {
    add(*shallow1_), add(*shallow2_);
  } else if (stream == "skip") {
    add(*skip_);
  } else {
    throw Error("no stream '" + stream + "'");
  }
  return out;
}

std::int64_t GeneratorImpl::flops() const {
  const GeneratorConfig& c = config_;
  const Sizes s = sizes_of(c);
  const std::int64_t k = c.stream_channels, stem = c.stem_channels;
  // 2 * inputs * kernel area * outputs per output pixel, bias and activations ignored
  auto conv_flops = [](std::int64_t in, std::int64_t out, std::int64_t kernel, std::int64_t h, std::int64_t w) {
    return 2 * in * kernel * kernel * out * h * w;
  };
  const int deep1_h = conv_out(s.stem_h, 3, 2), deep1_w = conv_out(s.stem_w, 3, 2);
  std::int64_t f = conv_flops(1, stem, 5, s.stem_h, s.stem_w);
  f += conv_flops(stem, k, 3, deep1_h, deep1_w) + conv_flops(k, k, 3, deep1_h, deep1_w) +
       conv_flops(k, k, 3, s.stream_h, s.stream_w);
  f += conv_flops(stem, k, 3, deep1_h, deep1_w) + conv_flops(k, k, 3, s.stream_h, s.stream_w);
  f += conv_flops(stem, k, 1, s.stream_h, s.stream_w);
  f += conv_flops(k, k, 3, s.merge_h, s.merge_w);
  const std::int64_t h = c.hidden;
  f += 2 * (k * s.merge_h * s.merge_w) * h + 2 * (h + 2) * h + 2 * 2 * (h * (h / 2) + (h / 2) * 2);
  return f;
}

std::int64_t parameter_count(const torch::nn::Module& module) {
  std::int64_t n = 0;
  for (const auto& p : module.parameters()) n += p.numel();
  return n;
}

}  // namespace socnav::learn
