#pragma once
/// @file
/// Optimal Reciprocal Collision Avoidance (van den Berg, Guy, Lin and Manocha 2011) for the
/// robot: the half-planes of permitted velocities each neighbour imposes and the linear
/// program that finds the velocity nearest the preferred one inside all of them (RVO2's
/// construction, written here). Walls and obstacles enter as static points: the nearest
/// point of each, with full responsibility.

#include <string>
#include <vector>

#include "socnav/core/geometry.h"

namespace socnav::rollout {

struct OrcaConfig {
  double neighbour_range_m = 10.0;
  double time_horizon_s = 5.0;
  double obstacle_time_horizon_s = 5.0;
  double safety_margin_m = 0.05;
  double responsibility = 0.5;
  double slow_down_m = 0.5;
};

/// configs/baselines/orca.yaml's layout; throws naming the file and key.
OrcaConfig load_orca_config(const std::string& path);

/// A disc in the plane with its velocity (a person; a static point has radius 0 and none).
struct OrcaBody {
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  double radius_m = 0.0;
};

/// The velocity ORCA picks for `self` (its radius grown by the margin): nearest `preferred`
/// within `max_speed_mps`, outside every velocity obstacle of `moving` for time_horizon_s
/// (taking `responsibility` of each avoidance) and of `fixed` for obstacle_time_horizon_s
/// (all of it). When no velocity satisfies every constraint, the one that violates the
/// worst of them least (RVO2's third program). `dt_s` is the control step (a contact
/// already under way is resolved within it).
Vec2 orca_velocity(const OrcaBody& self, const std::vector<OrcaBody>& moving, const std::vector<OrcaBody>& fixed,
                   const Vec2& preferred, double max_speed_mps, const OrcaConfig& config, double dt_s);

}  // namespace socnav::rollout
