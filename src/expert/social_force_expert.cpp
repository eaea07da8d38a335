#include "socnav/expert/social_force_expert.h"

namespace socnav::expert {

sim::VelocityCommand SocialForceExpert::command(const sim::World& world) const {
  const sim::AgentState& robot = world.state().robot();
  const Vec2 body = world_to_body(world.social_force_velocity(0), robot.heading);
  return {body.x(), body.y()};
}

}  // namespace socnav::expert
