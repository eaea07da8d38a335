#pragma once
/// @file
/// `policy.socnav`: one file with everything inference on a robot needs, written by
/// `socnav export` from a training checkpoint: the generator's weights and size, the depth
/// preprocessing (crop, network input size, valid range), the camera (field of view, mount)
/// and the platform the policy was trained for, the normalisation, and the software that
/// wrote it. Layout (text header, binary weights, checksum last):
///
///     socnav-policy
///     format_version 1
///     meta_bytes N        followed by N bytes of YAML (PolicyInfo)
///     weights_bytes M     followed by M bytes (a LibTorch archive of the generator)
///     checksum H          FNV-1a 64 of everything before this line, 16 hex digits
///
/// Loading refuses another format version, a truncated or corrupt file (checksum, sizes)
/// and a policy trained for another camera height than the robot's, each with one line
/// naming the file. No LibTorch in this header.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "socnav/deploy/depth_preprocessor.h"
#include "socnav/learn/generator_config.h"
#include "socnav/sim/config.h"

namespace socnav::deploy {

/// The format version this socnav writes and reads.
constexpr int kPolicyFormatVersion = 1;

/// What a policy file says besides its weights.
struct PolicyInfo {
  /// "socnav 0.1.0 (git ...)" of the program that exported it.
  std::string software;
  /// The checkpoint it came from, what trained it and until which epoch.
  std::string source_checkpoint;
  std::string trained_by = "bc";
  std::int64_t epoch = 0;
  learn::GeneratorConfig model;
  /// Crop, network input size (the model's), valid depth range.
  DepthPreprocessorConfig preprocessing;
  /// Horizontal field of view of the crop (the simulated camera's), degrees.
  double hfov_deg = 70.0;
  /// The platform (limits and camera mount) it was trained for; its commands are scaled
  /// and limited by it.
  sim::PlatformSpec platform;
  /// Normalisation, as the network expects it: depth in metres, divided by
  /// model.max_depth_m inside the network, 0 = no return; desired force the unit vector
  /// to the goal in the robot frame (x forward, y left); action = velocity in the robot
  /// frame / platform.max_speed_mps.
  std::string normalisation;
};

/// What `socnav export` is asked to write.
struct ExportRequest {
  std::string checkpoint;
  std::string out;
  sim::PlatformSpec platform;
  /// Crop, input size is taken from the checkpoint's model; near/far from the sensor.
  CropRegion crop;
  double hfov_deg = 70.0, near_m = 0.05, far_m = 3.5;
  std::string software;
};

/// Writes the policy file atomically (temporary file, then rename); returns what it wrote.
/// Throws socnav::Error for an unreadable checkpoint or a crop that does not fit the model.
PolicyInfo export_policy(const ExportRequest& request);

/// What the robot expects of a policy file.
struct PolicyExpectations {
  /// The robot's camera height above the floor, metres; a policy trained for another
  /// (more than `camera_height_tolerance_m` away) is refused.
  std::optional<double> camera_height_m;
  double camera_height_tolerance_m = 0.01;
};

/// A loaded policy: the generator's mean action for one observation. Not thread-safe;
/// one per thread.
class DeployedPolicy {
 public:
  /// Throws socnav::Error naming `path`: absent, foreign, another format version,
  /// truncated, corrupt, or trained for another camera height than `expect` says.
  static DeployedPolicy load(const std::string& path, const PolicyExpectations& expect = {});

  ~DeployedPolicy();
  DeployedPolicy(DeployedPolicy&&) noexcept;
  DeployedPolicy& operator=(DeployedPolicy&&) noexcept;

  const PolicyInfo& info() const;

  /// The action (velocity in the robot frame / platform.max_speed_mps) for `depth`
  /// (model.width_px * model.height_px metres, row-major, as DepthPreprocessor writes it)
  /// and the desired force. Runs LibTorch on the calling thread with one intra-op thread.
  std::array<float, 2> act(const float* depth, const std::array<float, 2>& desired_force);

 private:
  struct Impl;
  explicit DeployedPolicy(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace socnav::deploy
