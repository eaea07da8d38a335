#pragma once
/// @file
/// A policy run on observations the caller holds (numpy arrays in module.cpp): a
/// generator checkpoint (`.pt`, its Gaussian's mean, all rows in one forward pass), a
/// policy file (`.socnav`, as the robot runs it, row by row) or `untrained` (a generator
/// with seeded weights, the baseline). No LibTorch in this header.

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "socnav/sensors/camera.h"
#include "socnav/sim/config.h"

namespace socnav::python {

class LoadedPolicy {
 public:
  /// Throws socnav::Error (one line naming `spec`) for an unknown name or a missing,
  /// foreign or corrupt file.
  static LoadedPolicy load(const std::string& spec, int untrained_width_px, int untrained_height_px,
                           unsigned untrained_seed);
  ~LoadedPolicy();
  LoadedPolicy(LoadedPolicy&&) noexcept;
  LoadedPolicy& operator=(LoadedPolicy&&) noexcept;

  /// "checkpoint", "policy_file" or "untrained".
  const std::string& kind() const;
  int width_px() const;
  int height_px() const;
  /// The robot it was trained for, as its checkpoint or policy file records it (none for
  /// `untrained` and for checkpoints from before platforms were recorded).
  const std::optional<sim::PlatformSpec>& platform() const;
  /// The camera it was trained with: a checkpoint's recorded sensor config, or a policy
  /// file's frame size, field of view and depth range (none for `untrained` and for
  /// checkpoints from before cameras were recorded).
  const std::optional<sensors::CameraConfig>& camera() const;

  /// Actions (rows x 2) for `rows` depth frames (height x width metres each, row-major)
  /// and desired forces (rows x 2).
  void act(const float* depth, const float* desired_force, std::size_t rows, float* actions);

 private:
  struct Impl;
  explicit LoadedPolicy(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace socnav::python
