#pragma once
/// @file
/// The expert: the social force model, as the robot's driver and as the labeller of
/// every recorded frame. It drives the robot as if it were a pedestrian walking at the
/// platform's top speed, through the policy's interface (a planar velocity in the
/// robot's frame).

#include "socnav/sim/world.h"

namespace socnav::expert {

/// What a camera can see, for labels that count only visible neighbours.
struct Perception {
  double fov_deg = 70.0;
  double range_m = 3.5;
};

/// Labels of one agent's frame, all in that agent's frame (x forward, y left).
struct FrameLabels {
  /// Unit vector toward the agent's target.
  Vec2 desired_force = Vec2::Zero();
  /// Social force (before the factor k_soc) from every other agent inside the camera's
  /// field of view and range: the pedestrians and, seen from a pedestrian, the robot.
  Vec2 social_force = Vec2::Zero();
  /// The velocity the social force model chooses next divided by the agent's top speed
  /// (the platform's for the robot, the preferred speed for a pedestrian): the policy's
  /// command space, one scale for both perspectives.
  Vec2 action = Vec2::Zero();
  /// Current velocity, m/s.
  Vec2 velocity = Vec2::Zero();
};

class SocialForceExpert {
 public:
  /// The command the social force model chooses for the world's robot now, m/s.
  sim::VelocityCommand command(const sim::World& world) const;

  /// Labels for agent `index` (0 is the robot) in the world's current state.
  FrameLabels label(const sim::World& world, std::size_t index, const Perception& camera) const;
};

}  // namespace socnav::expert
