#include "socnav/deploy/policy_file.h"

#include <torch/torch.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <thread>

#include "socnav/core/config.h"
#include "socnav/core/error.h"
#include "socnav/core/io.h"
#include "socnav/core/output.h"
#include "socnav/core/sectioned_file.h"
#include "socnav/core/text.h"
#include "socnav/learn/checkpoint.h"
#include "socnav/learn/chunked_gradient.h"
#include "socnav/learn/generator.h"

namespace socnav::deploy {
namespace {

constexpr const char* kMagic = "socnav-policy";

/// A YAML double-quoted scalar.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string indented(const std::string& yaml, const std::string& indent) {
  std::string out;
  std::istringstream lines(yaml);
  for (std::string line; std::getline(lines, line);) out += indent + line + "\n";
  return out;
}

const char* const kNormalisation =
    "depth: float32 metres, row 0 at the top, 0 = no return, divided by model.max_depth_m inside the network; "
    "desired_force: unit vector to the goal in the robot frame (x forward, y left); "
    "action: velocity in the robot frame divided by platform.max_speed_mps";

std::string meta_yaml(const PolicyInfo& info) {
  const auto n = exact_number;
  std::ostringstream y;
  const learn::GeneratorConfig& m = info.model;
  const DepthPreprocessorConfig& p = info.preprocessing;
  y << "software: " << quoted(info.software) << "\n"
    << "source_checkpoint: " << quoted(info.source_checkpoint) << "\n"
    << "trained_by: " << quoted(info.trained_by) << "\n"
    << "epoch: " << info.epoch << "\n"
    << "model:\n"
    << "  width_px: " << m.width_px << "\n"
    << "  height_px: " << m.height_px << "\n"
    << "  stem_channels: " << m.stem_channels << "\n"
    << "  stream_channels: " << m.stream_channels << "\n"
    << "  hidden: " << m.hidden << "\n"
    << "  max_depth_m: " << n(m.max_depth_m) << "\n"
    << "  initial_log_std: " << n(m.initial_log_std) << "\n"
    << "preprocessing:\n"
    << "  crop: {width_px: " << p.crop.width_px << ", height_px: " << p.crop.height_px << ", x_px: " << p.crop.x_px
    << ", y_px: " << p.crop.y_px << "}\n"
    << "  near_m: " << n(p.near_m) << "\n"
    << "  far_m: " << n(p.far_m) << "\n"
    << "  min_valid_fraction: " << n(p.min_valid_fraction) << "\n"
    << "camera:\n"
    << "  hfov_deg: " << n(info.hfov_deg) << "\n"
    << "platform:\n"
    << indented(sim::platform_yaml(info.platform), "  ") << "normalisation: " << quoted(info.normalisation) << "\n";
  return y.str();
}

PolicyInfo parse_meta(const std::string& text, const std::string& origin) {
  const ConfigNode root = ConfigNode::parse(text, origin);
  PolicyInfo info;
  info.software = root.text("software");
  info.source_checkpoint = root.text("source_checkpoint");
  info.trained_by = root.text("trained_by");
  info.epoch = root.integer("epoch", 0, std::int64_t(1) << 40);
  const ConfigNode m = root.child("model");
  info.model.width_px = int(m.integer("width_px", 1, 4096));
  info.model.height_px = int(m.integer("height_px", 1, 4096));
  info.model.stem_channels = int(m.integer("stem_channels", 1, 512));
  info.model.stream_channels = int(m.integer("stream_channels", 1, 512));
  info.model.hidden = int(m.integer("hidden", 2, 4096));
  info.model.max_depth_m = m.number("max_depth_m", 0.01, 100.0);
  info.model.initial_log_std = m.number("initial_log_std", -10.0, 2.0);
  m.reject_unknown_keys();
  const ConfigNode p = root.child("preprocessing");
  const ConfigNode crop = p.child("crop");
  DepthPreprocessorConfig& pre = info.preprocessing;
  pre.crop.width_px = int(crop.integer("width_px", 1, 1 << 16));
  pre.crop.height_px = int(crop.integer("height_px", 1, 1 << 16));
  pre.crop.x_px = int(crop.integer("x_px", -1, 1 << 16));
  pre.crop.y_px = int(crop.integer("y_px", -1, 1 << 16));
  crop.reject_unknown_keys();
  pre.near_m = p.number("near_m", 0.0, 100.0);
  pre.far_m = p.number("far_m", 0.0, 100.0);
  pre.min_valid_fraction = p.number("min_valid_fraction", 0.0, 1.0);
  p.reject_unknown_keys();
  pre.output_width_px = info.model.width_px;
  pre.output_height_px = info.model.height_px;
  // the loader's check, so that Python, the navigator and evaluate refuse the same files
  try {
    pre.validate();
  } catch (const Error& e) {
    throw Error(origin + ": " + e.what());
  }
  const ConfigNode camera = root.child("camera");
  info.hfov_deg = camera.number("hfov_deg", 1.0, 179.0);
  camera.reject_unknown_keys();
  info.platform = sim::parse_platform(root.child("platform"));
  info.normalisation = root.text("normalisation");
  root.reject_unknown_keys();
  return info;
}

const SectionedFileKind& policy_file_kind() {
  static const SectionedFileKind kind{kMagic, kPolicyFormatVersion, {"meta", "weights"}, "policy file",
                                      "not a socnav policy file (socnav export writes them)",
                                      "export it again with this socnav"};
  return kind;
}

}  // namespace

PolicyInfo export_policy(const ExportRequest& r) {
  check_input_file(r.checkpoint, "checkpoint");
  check_output_file(r.out);
  learn::Generator model = learn::load_generator(r.checkpoint);
  const learn::CheckpointMeta meta = learn::read_checkpoint_meta(r.checkpoint);
  PolicyInfo info;
  info.software = r.software;
  info.source_checkpoint = r.checkpoint;
  info.trained_by = meta.kind;
  info.epoch = meta.epoch;
  info.model = model->config();
  info.preprocessing.crop = r.crop;
  info.preprocessing.output_width_px = info.model.width_px;
  info.preprocessing.output_height_px = info.model.height_px;
  info.preprocessing.near_m = r.near_m;
  info.preprocessing.far_m = r.far_m;
  info.preprocessing.validate();
  info.hfov_deg = r.hfov_deg;
  info.platform = r.platform;
  info.normalisation = kNormalisation;

  std::ostringstream weights;
  try {
    torch::serialize::OutputArchive archive;
    model->save(archive);
    archive.save_to(weights);
  } catch (const c10::Error& e) {
    throw Error(r.checkpoint + ": cannot serialise the generator: " + e.what_without_backtrace());
  }
  const std::string file =
      sectioned_file(kMagic, kPolicyFormatVersion, {{"meta", meta_yaml(info)}, {"weights", weights.str()}});
  write_file_atomically(r.out, file);
  return info;
}

struct DeployedPolicy::Impl {
  PolicyInfo info;
  learn::Generator model{nullptr};
  std::thread::id prepared;
};

DeployedPolicy::DeployedPolicy(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DeployedPolicy::~DeployedPolicy() = default;
DeployedPolicy::DeployedPolicy(DeployedPolicy&&) noexcept = default;
DeployedPolicy& DeployedPolicy::operator=(DeployedPolicy&&) noexcept = default;

const PolicyInfo& DeployedPolicy::info() const { return impl_->info; }

DeployedPolicy DeployedPolicy::load(const std::string& path, const PolicyExpectations& expect) {
  check_input_file(path, "policy file");
  const std::vector<std::string> sections = read_sectioned_file(read_file(path), policy_file_kind(), path);
  const std::string& meta_text = sections[0];
  const std::string& weight_bytes = sections[1];

  auto impl = std::make_unique<Impl>();
  impl->info = parse_meta(meta_text, path + " (metadata)");
  const PolicyInfo& info = impl->info;
  if (expect.camera_height_m &&
      std::abs(info.platform.camera.height_m - *expect.camera_height_m) > expect.camera_height_tolerance_m) {
    char message[256];
    std::snprintf(message, sizeof message,
                  ": policy was trained for a camera %.3f m above the floor (platform %s), but this robot's is %.3f m; "
                  "train and export for this robot's platform",
                  info.platform.camera.height_m, info.platform.name.c_str(), *expect.camera_height_m);
    throw Error(path + message);
  }
  learn::use_single_threaded_kernels();
  impl->model = learn::Generator(info.model);
  try {
    std::istringstream in(weight_bytes);
    torch::serialize::InputArchive archive;
    archive.load_from(in);
    learn::load_module(*impl->model, archive, path);
  } catch (const c10::Error& e) {
    throw Error(path + ": policy weights are not LibTorch's: " + e.what_without_backtrace());
  }
  impl->model->eval();
  return DeployedPolicy(std::move(impl));
}

std::array<float, 2> DeployedPolicy::act(const float* depth, const std::array<float, 2>& desired_force) {
  Impl& d = *impl_;
  if (d.prepared != std::this_thread::get_id()) {
    // OpenMP's thread count is per thread: one intra-op thread on this one too
    learn::use_single_threaded_kernels();
    at::init_num_threads();
    d.prepared = std::this_thread::get_id();
  }
  torch::NoGradGuard no_grad;
  const int h = d.info.model.height_px, w = d.info.model.width_px;
  // from_blob reads the caller's buffers without a copy; forward does not keep them
  const torch::Tensor depth_t = torch::from_blob(const_cast<float*>(depth), {1, 1, h, w}, torch::kFloat32);
  const torch::Tensor desired_t =
      torch::from_blob(const_cast<float*>(desired_force.data()), {1, 2}, torch::kFloat32);
  const torch::Tensor mean = d.model->forward(depth_t, desired_t).action_mean.contiguous();
  const float* m = mean.data_ptr<float>();
  return {m[0], m[1]};
}

}  // namespace socnav::deploy
