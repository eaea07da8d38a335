#include "socnav/expert/social_force_expert.h"

#include <cassert>

namespace socnav::expert {

sim::VelocityCommand SocialForceExpert::command(const sim::World& world) const {
  const sim::AgentState& robot = world.state().robot();
  const Vec2 body = world_to_body(world.social_force_velocity(0), robot.heading);
  return {body.x(), body.y()};
}

FrameLabels SocialForceExpert::label(const sim::World& world, std::size_t index, const Perception& camera) const {
  const auto& agents = world.state().agents;
  assert(index < agents.size());
  const sim::AgentState& self = agents[index];
  FrameLabels labels;
  labels.desired_force = world_to_body(unit_or_zero(self.goal - self.position), self.heading);
  labels.velocity = world_to_body(self.velocity, self.heading);

  // the model's social force, but with the camera's field of view and range
  sim::SocialForceParams seen = world.model().params();
  seen.fov_deg = camera.fov_deg;
  seen.neighbour_range_m = camera.range_m;
  const sim::SocialForceModel visible(seen);
  const sim::Body me(self.position, self.velocity, self.heading);
  Vec2 social = Vec2::Zero();
  for (std::size_t j = 0; j < agents.size(); ++j) {
    if (j != index)
      social += visible.pair_force(me, sim::Body(agents[j].position, agents[j].velocity, agents[j].heading));
  }
  labels.social_force = world_to_body(social, self.heading);

  labels.action = world_to_body(world.social_force_velocity(index), self.heading) / self.preferred_speed_mps;
  return labels;
}

}  // namespace socnav::expert
