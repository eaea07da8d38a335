#include "socnav/rollout/generator_policy.h"

#include <torch/torch.h>

#include <cmath>
#include <filesystem>

#include "block_inputs.h"
#include "socnav/core/rng.h"
#include "socnav/learn/checkpoint.h"
#include "socnav/learn/generator.h"

namespace socnav::rollout {
namespace {

/// A generator deciding one frame at a time: the Gaussian's mean, or a draw from it.
/// With `keep_features` it keeps the trunk's features of act_batch's frames.
class GeneratorPolicy : public Policy {
 public:
  GeneratorPolicy(learn::Generator model, std::string name, bool stochastic, bool keep_features = false)
      : model_(std::move(model)), name_(std::move(name)), stochastic_(stochastic), keep_features_(keep_features) {
    model_->eval();
  }

  std::string name() const override { return name_; }
  std::unique_ptr<Policy> clone() const override {
    torch::NoGradGuard no_grad;
    learn::Generator copy(std::dynamic_pointer_cast<learn::GeneratorImpl>(model_->clone()));
    return std::make_unique<GeneratorPolicy>(copy, name_, stochastic_, keep_features_);
  }
  void prepare_thread() override { single_torch_thread(); }
  void begin_episode(std::uint64_t seed) override { rng_ = Rng(Rng::derive(seed, 0x5eed)); }
  int input_width() const override { return model_->config().width_px; }
  int input_height() const override { return model_->config().height_px; }

  Decision act(const sensors::Observation& observation, const sim::World& world) override {
    torch::NoGradGuard no_grad;
    const int h = input_height(), w = input_width();
    // from_blob reads the caller's buffers without a copy; forward does not keep them
    const torch::Tensor depth =
        torch::from_blob(const_cast<float*>(observation.depth.data()), {1, 1, h, w}, torch::kFloat32);
    const torch::Tensor desired =
        torch::from_blob(const_cast<float*>(observation.desired_force.data()), {1, 2}, torch::kFloat32);
    const torch::Tensor mean = model_->forward(depth, desired).action_mean.contiguous();
    const torch::Tensor log_std = model_->log_std().contiguous();
    return decide(mean.data_ptr<float>(), log_std.data_ptr<float>(), rng_, world);
  }

  bool batches() const override { return true; }

  void begin_slot(std::size_t slot, std::uint64_t seed) override {
    if (slot >= slot_rngs_.size()) slot_rngs_.resize(slot + 1, Rng(0));
    slot_rngs_[slot] = Rng(Rng::derive(seed, 0x5eed));
  }

  void act_batch(const std::vector<std::size_t>& slots, const std::vector<const sensors::Observation*>& observations,
                 const std::vector<const sim::World*>& worlds, std::vector<Decision>& out) override {
    torch::NoGradGuard no_grad;
    const std::int64_t n = std::int64_t(slots.size()), pixels = std::int64_t(input_height()) * input_width();
    out.resize(slots.size());
    if (n == 0) return;
    inputs_.pack(observations, pixels);
    const torch::Tensor depth =
        torch::from_blob(inputs_.depth.data(), {n, 1, input_height(), input_width()}, torch::kFloat32);
    const torch::Tensor desired = torch::from_blob(inputs_.desired.data(), {n, 2}, torch::kFloat32);
    torch::Tensor mean;
    if (keep_features_) {
      features_ = model_->trunk(depth).contiguous();
      mean = model_->action_mean_of_trunk(features_, desired).contiguous();
    } else {
      mean = model_->forward(depth, desired).action_mean.contiguous();
    }
    const torch::Tensor log_std = model_->log_std().contiguous();
    const float* m = mean.data_ptr<float>();
    for (std::int64_t i = 0; i < n; ++i) {
      out[i] = decide(m + 2 * i, log_std.data_ptr<float>(), slot_rngs_.at(slots[i]), *worlds[i]);
    }
  }

  std::vector<float> image_features(std::size_t i) const override {
    if (!features_.defined() || std::int64_t(i) >= features_.size(0)) return {};
    const std::int64_t size = features_.size(1);
    const float* row = features_.data_ptr<float>() + std::int64_t(i) * size;
    return {row, row + size};
  }

 private:
  /// The decision of one frame from the Gaussian's mean `m` and log standard deviation
  /// `ls`: the mean, or a draw of `rng`.
  Decision decide(const float* m, const float* ls, Rng& rng, const sim::World& world) const {
    Decision d{{m[0], m[1]}, 0.0f, {}};
    if (stochastic_) {
      double log_prob = 0.0;
      for (int i = 0; i < 2; ++i) {
        const double z = rng.normal();
        d.action[i] = float(m[i] + std::exp(double(ls[i])) * z);
        log_prob += -0.5 * z * z - double(ls[i]) - 0.5 * std::log(2.0 * M_PI);
      }
      d.log_prob = float(log_prob);
    }
    d.command = to_command(d.action, world.spec().platform);
    return d;
  }

  learn::Generator model_;
  std::string name_;
  bool stochastic_, keep_features_;
  torch::Tensor features_;
  Rng rng_{0};
  std::vector<Rng> slot_rngs_;
  BlockInputs inputs_;
};

/// "bc" for runs/bc/best.pt, the file's stem for anything else.
std::string name_of(const std::string& checkpoint) {
  const std::filesystem::path p(checkpoint);
  const std::string stem = p.stem().string();
  const bool generic = stem == "best" || stem == "last" || stem.rfind("epoch_", 0) == 0;
  return generic && p.has_parent_path() ? p.parent_path().filename().string() : stem;
}

}  // namespace

std::unique_ptr<Policy> make_generator_policy(const std::string& checkpoint, const PolicyOptions& options) {
  single_torch_thread();
  return std::make_unique<GeneratorPolicy>(learn::load_generator(checkpoint), name_of(checkpoint), options.stochastic);
}

std::unique_ptr<Policy> make_generator_policy(const learn::Generator& model, const std::string& name, bool stochastic,
                                              bool keep_features) {
  single_torch_thread();
  torch::NoGradGuard no_grad;
  learn::Generator copy(std::dynamic_pointer_cast<learn::GeneratorImpl>(model->clone()));
  return std::make_unique<GeneratorPolicy>(copy, name, stochastic, keep_features);
}

std::unique_ptr<Policy> make_untrained_generator(const PolicyOptions& options) {
  single_torch_thread();
  torch::manual_seed(options.untrained_seed);
  learn::GeneratorConfig config;
  config.width_px = options.width_px;
  config.height_px = options.height_px;
  return std::make_unique<GeneratorPolicy>(learn::Generator(config), "untrained", options.stochastic);
}

}  // namespace socnav::rollout
