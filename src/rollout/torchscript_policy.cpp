#include <torch/script.h>

#include <cmath>
#include <filesystem>

#include "block_inputs.h"
#include "socnav/core/error.h"
#include "socnav/learn/torchscript.h"
#include "socnav/rollout/generator_policy.h"

namespace socnav::rollout {
namespace {

/// A TorchScript module (learn/torchscript.h) deciding a block of frames in one call; its
/// output is checked: [N, 2], finite.
class TorchScriptPolicy : public Policy {
 public:
  TorchScriptPolicy(torch::jit::script::Module module, std::string path, std::string name, int width_px, int height_px)
      : module_(std::move(module)), path_(std::move(path)), name_(std::move(name)), width_(width_px), height_(height_px) {
    module_.eval();
  }

  std::string name() const override { return name_; }
  // Every worker's copy shares the one module: Module::clone registers a new class type in
  // the shared compilation unit, which two workers cloning at once corrupted (heap errors in
  // about 1 of 12 evaluations beside a generator); TorchScript runs a module's forward from
  // several threads at once.
  std::unique_ptr<Policy> clone() const override {
    return std::make_unique<TorchScriptPolicy>(module_, path_, name_, width_, height_);
  }
  void prepare_thread() override { single_torch_thread(); }
  int input_width() const override { return width_; }
  int input_height() const override { return height_; }

  Decision act(const sensors::Observation& observation, const sim::World& world) override {
    std::vector<Decision> out;
    act_batch({0}, {&observation}, {&world}, out);
    return out.front();
  }

  bool batches() const override { return true; }
  void begin_slot(std::size_t, std::uint64_t) override {}

  void act_batch(const std::vector<std::size_t>& slots, const std::vector<const sensors::Observation*>& observations,
                 const std::vector<const sim::World*>& worlds, std::vector<Decision>& out) override {
    const std::int64_t n = std::int64_t(slots.size()), pixels = std::int64_t(width_) * height_;
    out.resize(slots.size());
    if (n == 0) return;
    inputs_.pack(observations, pixels);
    torch::NoGradGuard no_grad;
    torch::Tensor actions;
    try {
      const torch::jit::IValue result =
          module_.forward({torch::from_blob(inputs_.depth.data(), {n, height_, width_}, torch::kFloat32),
                           torch::from_blob(inputs_.desired.data(), {n, 2}, torch::kFloat32)});
      if (!result.isTensor()) throw Error(path_ + ": forward returned no tensor (socnav needs the actions, N x 2)");
      actions = result.toTensor().to(torch::kFloat32).contiguous();
    } catch (const c10::Error& e) {
      throw Error(path_ + ": forward failed on " + std::to_string(n) + " frames of " + std::to_string(height_) + " x " +
                  std::to_string(width_) + ": " + std::string(e.what_without_backtrace()));
    }
    if (actions.dim() != 2 || actions.size(0) != n || actions.size(1) != 2) {
      throw Error(path_ + ": forward returned a tensor of shape " + shape_text(actions) + " for " + std::to_string(n) +
                  " frames (socnav needs N x 2: forward and lateral velocity over the top speed)");
    }
    const float* a = actions.data_ptr<float>();
    for (std::int64_t i = 0; i < n; ++i) {
      if (!std::isfinite(a[2 * i]) || !std::isfinite(a[2 * i + 1])) {
        throw Error(path_ + ": forward returned a non-finite action (" + std::to_string(a[2 * i]) + ", " +
                    std::to_string(a[2 * i + 1]) + ")");
      }
      out[std::size_t(i)] = {{a[2 * i], a[2 * i + 1]}, 0.0f, to_command({a[2 * i], a[2 * i + 1]}, worlds[i]->spec().platform)};
    }
  }

 private:
  static std::string shape_text(const torch::Tensor& t) {
    std::string s;
    for (std::int64_t d = 0; d < t.dim(); ++d) s += (d ? " x " : "") + std::to_string(t.size(d));
    return s.empty() ? "(a scalar)" : s;
  }

  torch::jit::script::Module module_;
  std::string path_, name_;
  int width_, height_;
  BlockInputs inputs_;
};

}  // namespace

std::unique_ptr<Policy> make_torchscript_policy(const std::string& path, const PolicyOptions& options) {
  if (options.stochastic) {
    throw Error("--policy " + path + ": a TorchScript policy gives one action per frame: drop --stochastic");
  }
  const learn::CheckpointMeta meta = learn::read_torchscript_meta(path);
  single_torch_thread();
  torch::jit::script::Module module;
  try {
    module = torch::jit::load(path);
  } catch (const c10::Error&) {
    throw Error(path + ": not a TorchScript module socnav can read");
  }
  return std::make_unique<TorchScriptPolicy>(std::move(module), path, std::filesystem::path(path).stem().string(),
                                             meta.model.width_px, meta.model.height_px);
}

}  // namespace socnav::rollout
