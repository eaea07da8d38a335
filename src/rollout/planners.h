#pragma once
// The model-based baselines (ORCA, DWA), which read the true state around the robot instead of
// its depth frame: privileged information the learned policies do not have.

#include <memory>
#include <string>

#include "socnav/rollout/policy.h"

namespace socnav::rollout {

/// What the robot's camera covers: a planner sees the people within it.
struct CameraView {
  double hfov_deg = 70.0;
  double far_m = 3.5;
};

/// ORCA with the parameters of `config_path` (configs/baselines/orca.yaml's layout).
std::unique_ptr<Policy> make_orca_policy(const std::string& config_path, const CameraView& camera);
/// DWA with the parameters of `config_path` (configs/baselines/dwa.yaml's layout).
std::unique_ptr<Policy> make_dwa_policy(const std::string& config_path, const CameraView& camera);

}  // namespace socnav::rollout
