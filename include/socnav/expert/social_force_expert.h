#pragma once
/// @file
/// The expert: the robot driven by the social force model as if it were a pedestrian
/// walking at the platform's top speed. It speaks the policy's interface, a planar
/// velocity in the robot's frame.

#include "socnav/sim/world.h"

namespace socnav::expert {

class SocialForceExpert {
 public:
  /// The command the social force model chooses for the world's robot now.
  sim::VelocityCommand command(const sim::World& world) const;
};

}  // namespace socnav::expert
