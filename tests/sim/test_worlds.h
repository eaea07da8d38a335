#pragma once
// Small hand-built worlds for the simulator tests.

#include "socnav/sim/world.h"

namespace socnav::sim::testing {

inline Interval fixed(double v) { return {v, v}; }

/// An open floor with the robot at `robot_at`, facing +x, its goal far away unless given.
inline WorldSpec open_floor(const Vec2& robot_at = Vec2(0, 100), const Vec2& robot_goal = Vec2(1000, 100)) {
  WorldSpec spec;
  spec.scenario.name = "test";
  spec.scenario.timeout_s = 60.0;
  spec.scenario.test_seeds = {1};
  spec.scenario.robot.start = {fixed(robot_at.x()), fixed(robot_at.y()), fixed(0)};
  spec.scenario.robot.goal = {fixed(robot_goal.x()), fixed(robot_goal.y())};
  return spec;
}

/// Adds a pedestrian walking from `from` toward `to` at `speed_mps`, facing its goal.
inline void add_walker(WorldSpec& spec, const Vec2& from, const Vec2& to, double speed_mps) {
  PedestrianSpawn p;
  const double heading_deg = rad_to_deg(std::atan2(to.y() - from.y(), to.x() - from.x()));
  p.start = {fixed(from.x()), fixed(from.y()), fixed(heading_deg)};
  p.goal = {fixed(to.x()), fixed(to.y())};
  p.speed_mps = fixed(speed_mps);
  spec.scenario.pedestrians.push_back(p);
}

}  // namespace socnav::sim::testing
