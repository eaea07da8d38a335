#pragma once
/// @file
/// The social force model as the paper's Gazebo plugin (pedsim style, Moussaid et al.
/// 2009) computes it. Forces are returned before multiplication by their factors
/// (k_soc, k_des, k_obs); `PedestrianDynamics` applies those.

#include <vector>

#include "socnav/core/geometry.h"

namespace socnav::sim {

/// Parameters of the pairwise social force. Defaults are the paper's values.
struct SocialForceParams {
  /// Importance of the velocity difference against the direction to the neighbour.
  double lambda = 2.0;
  /// Scales the interaction range B = gamma * |D|.
  double gamma = 0.35;
  /// Angular width of the lateral (evasion) term.
  double n = 2.0;
  /// Angular width of the velocity (deceleration) term.
  double n_prime = 3.0;
  /// Neighbours farther than this feel no force, metres.
  double neighbour_range_m = 3.0;
  /// Full field of view, centred on the agent's heading, degrees.
  double fov_deg = 70.0;
  /// Pedestrians evade to their right (the paper's setting).
  bool dodge_right = true;
};

/// Position, velocity and heading: what the force needs of an agent.
struct Body {
  Body() = default;
  Body(const Vec2& p, const Vec2& v, double heading_rad)
      : position(p), velocity(v), heading(heading_rad), facing(unit_from_angle(heading_rad)) {}

  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  double heading = 0.0;
  /// Unit vector of the heading, computed once rather than per neighbour.
  Vec2 facing = Vec2(1.0, 0.0);
};

class SocialForceModel {
 public:
  explicit SocialForceModel(const SocialForceParams& params);

  const SocialForceParams& params() const { return params_; }

  /// True when `other_position` is within the neighbour range and inside the field of view.
  bool perceives(const Body& self, const Vec2& other_position) const;

  /// Corners of an axis-aligned box holding everything `self` can perceive (the cone of
  /// the field of view, cut at the neighbour range): where a neighbour search must look.
  void perception_box(const Body& self, Vec2& lo, Vec2& hi) const;

  /// Social force on `self` from one neighbour; zero outside range or field of view.
  Vec2 pair_force(const Body& self, const Body& other) const;

  /// Sum of `pair_force` over `others`.
  Vec2 social_force(const Body& self, const std::vector<Body>& others) const;

  /// Desired force: v0 times the unit vector to the target.
  static Vec2 desired_force(const Vec2& position, const Vec2& target, double preferred_speed_mps);

 private:
  SocialForceParams params_;
  double range2_;
  double cos_half_fov_;
  double sin_half_fov_;
};

/// Obstacle force from walls (Helbing and Molnar 1995, as pedsim): for every wall within
/// `range_m`, exp(-(d - radius) / sigma) along the unit vector from the wall's closest
/// point to the agent, where d is the distance to that point.
struct ObstacleForceParams {
  double sigma_m = 0.8;
  double range_m = 2.0;
};

Vec2 obstacle_force(const Vec2& position, double radius_m, const std::vector<Segment>& walls,
                    const ObstacleForceParams& params);

}  // namespace socnav::sim
