#include "socnav/sim/pedestrian_step.h"

#include <cmath>

namespace socnav::sim {
namespace {

/// Turns `heading` toward `target` by at most `max_step` radians.
double turn_toward(double heading, double target, double max_step) {
  const double err = wrap_angle(target - heading);
  if (std::abs(err) <= max_step) return target;
  return wrap_angle(heading + (err > 0 ? max_step : -max_step));
}

}  // namespace

Vec2 integrate_velocity(const Vec2& v, const Vec2& a, double v0, double retention, double dt) {
  Vec2 next = retention * v + a * dt;
  const double speed = next.norm();
  if (speed > v0) next *= v0 / speed;
  return next;
}

void move_pedestrian(AgentState& a, Vec2& facing, const Vec2& acc, const PedestrianDynamics& d, double dt) {
  a.velocity = integrate_velocity(a.velocity, acc, a.preferred_speed_mps, d.velocity_retention, dt);
  const double speed = a.velocity.norm();
  if (speed > 1e-6) {
    const double max_turn = deg_to_rad(d.max_turn_rate_dps) * dt;
    const double target = std::atan2(a.velocity.y(), a.velocity.x());
    a.heading = turn_toward(a.heading, target, max_turn);
    // when the turn is not limited the facing is the velocity's direction: no sin/cos
    facing = a.heading == target ? Vec2(a.velocity / speed) : unit_from_angle(a.heading);
  }
  a.position += a.velocity * dt;
}

void turn_back_at_goal(AgentState& a, double switch_radius_m) {
  if ((a.goal - a.position).norm() < switch_radius_m) std::swap(a.goal, a.start);
}

void step_pedestrian(AgentState& a, Vec2& facing, const std::vector<Body>& neighbours, const SocialForceModel& model,
                     const PedestrianDynamics& d, double dt) {
  Body self(a.position, a.velocity, a.heading);
  self.facing = facing;
  const Vec2 acc = d.k_soc * model.social_force(self, neighbours) +
                   d.k_des * SocialForceModel::desired_force(a.position, a.goal, a.preferred_speed_mps);
  move_pedestrian(a, facing, acc, d, dt);
  turn_back_at_goal(a, d.target_switch_radius_m);
}

}  // namespace socnav::sim
