#pragma once
/// @file
/// One integration step of one pedestrian: the motion update `World` applies to each of
/// its pedestrians, public so that a pedestrian can also be stepped among neighbours that
/// move on their own (recorded people in the crowds module's social-force predictor).

#include <vector>

#include "socnav/sim/config.h"
#include "socnav/sim/social_force.h"
#include "socnav/sim/types.h"

namespace socnav::sim {

/// v <- v * velocity_retention + a * dt_s, clamped to `preferred_speed_mps`.
Vec2 integrate_velocity(const Vec2& velocity, const Vec2& acceleration, double preferred_speed_mps,
                        double velocity_retention, double dt_s);

/// Turns `acceleration` into motion over `dt_s` (typically 0.1 s): `integrate_velocity`; the heading turns toward
/// the velocity by at most max_turn_rate_dps; the position moves by v * dt. `facing` is
/// the heading's unit vector, kept in step with it.
void move_pedestrian(AgentState& pedestrian, Vec2& facing, const Vec2& acceleration, const PedestrianDynamics& dynamics,
                     double dt_s);

/// Within `switch_radius_m` of its goal a simulated pedestrian swaps goal and start and
/// walks back (a recorded person walks on to their next waypoint instead).
void turn_back_at_goal(AgentState& pedestrian, double switch_radius_m);

/// One step of `pedestrian` among `neighbours`: the desired force toward its goal and the
/// social force from the neighbours, with the dynamics' k_des and k_soc (no walls,
/// obstacles or groups), then `move_pedestrian` and `turn_back_at_goal`. The neighbours do
/// not move.
void step_pedestrian(AgentState& pedestrian, Vec2& facing, const std::vector<Body>& neighbours,
                     const SocialForceModel& model, const PedestrianDynamics& dynamics, double dt_s);

}  // namespace socnav::sim
