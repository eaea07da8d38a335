#include "loaded_policy.h"

#include <torch/torch.h>

#include <optional>

#include "socnav/core/config.h"
#include "socnav/core/error.h"
#include "socnav/deploy/policy_file.h"
#include "socnav/learn/checkpoint.h"
#include "socnav/learn/generator.h"

namespace socnav::python {
namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

struct LoadedPolicy::Impl {
  std::string kind;
  std::optional<learn::Generator> generator;
  std::optional<deploy::DeployedPolicy> file;
  int width_px = 0, height_px = 0;
  std::optional<sim::PlatformSpec> platform;
  std::optional<sensors::CameraConfig> camera;
};

LoadedPolicy LoadedPolicy::load(const std::string& spec, int untrained_width_px, int untrained_height_px,
                                unsigned untrained_seed) {
  auto impl = std::make_unique<Impl>();
  if (spec == "untrained") {
    learn::GeneratorConfig config;
    config.width_px = untrained_width_px;
    config.height_px = untrained_height_px;
    torch::manual_seed(untrained_seed);
    impl->generator.emplace(config);
    impl->kind = "untrained";
  } else if (ends_with(spec, ".socnav")) {
    impl->file.emplace(deploy::DeployedPolicy::load(spec));
    impl->kind = "policy_file";
    const deploy::PolicyInfo& info = impl->file->info();
    impl->platform = info.platform;
    sensors::CameraConfig camera;
    camera.width_px = info.model.width_px;
    camera.height_px = info.model.height_px;
    camera.hfov_deg = info.hfov_deg;
    camera.near_m = info.preprocessing.near_m;
    camera.far_m = info.preprocessing.far_m;
    impl->camera = camera;
  } else if (ends_with(spec, ".pt")) {
    impl->generator.emplace(learn::load_generator(spec));
    impl->kind = "checkpoint";
    const learn::CheckpointMeta meta = learn::read_checkpoint_meta(spec);
    if (!meta.platform.empty()) {
      impl->platform = sim::parse_platform(ConfigNode::parse(meta.platform, spec + " (the platform it was trained for)"));
    }
    if (!meta.sensor_config.empty()) {
      impl->camera =
          sensors::parse_sensor_config(ConfigNode::parse(meta.sensor_config, spec + " (the sensor config it was trained with)"))
              .camera;
    }
  } else {
    throw Error("load_policy " + spec + ": neither 'untrained', a checkpoint (.pt) nor a policy file (.socnav)");
  }
  if (impl->generator) {
    (*impl->generator)->eval();
    impl->width_px = (*impl->generator)->config().width_px;
    impl->height_px = (*impl->generator)->config().height_px;
  } else {
    impl->width_px = impl->file->info().model.width_px;
    impl->height_px = impl->file->info().model.height_px;
  }
  return LoadedPolicy(std::move(impl));
}

LoadedPolicy::LoadedPolicy(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LoadedPolicy::~LoadedPolicy() = default;
LoadedPolicy::LoadedPolicy(LoadedPolicy&&) noexcept = default;
LoadedPolicy& LoadedPolicy::operator=(LoadedPolicy&&) noexcept = default;

const std::string& LoadedPolicy::kind() const { return impl_->kind; }
int LoadedPolicy::width_px() const { return impl_->width_px; }
int LoadedPolicy::height_px() const { return impl_->height_px; }
const std::optional<sim::PlatformSpec>& LoadedPolicy::platform() const { return impl_->platform; }
const std::optional<sensors::CameraConfig>& LoadedPolicy::camera() const { return impl_->camera; }

void LoadedPolicy::act(const float* depth, const float* desired_force, std::size_t rows, float* actions) {
  const std::size_t pixels = std::size_t(impl_->width_px) * std::size_t(impl_->height_px);
  if (impl_->file) {
    for (std::size_t r = 0; r < rows; ++r) {
      const std::array<float, 2> a =
          impl_->file->act(depth + r * pixels, {desired_force[2 * r], desired_force[2 * r + 1]});
      actions[2 * r] = a[0];
      actions[2 * r + 1] = a[1];
    }
    return;
  }
  torch::NoGradGuard no_grad;
  // from_blob reads the caller's arrays without a copy; forward does not keep them
  const std::int64_t n = std::int64_t(rows);
  const torch::Tensor d = torch::from_blob(const_cast<float*>(depth), {n, 1, impl_->height_px, impl_->width_px});
  const torch::Tensor f = torch::from_blob(const_cast<float*>(desired_force), {n, 2});
  const torch::Tensor mean = (*impl_->generator)->forward(d, f).action_mean.contiguous();
  std::copy(mean.data_ptr<float>(), mean.data_ptr<float>() + 2 * n, actions);
}

}  // namespace socnav::python
