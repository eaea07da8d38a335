#pragma once
// Small hand-built worlds for the simulator tests.

#include <string>

#include "socnav/core/error.h"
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

/// The smallest valid scenario file: one wall, the robot, one test seed.
inline const char* kMinimalScenario = R"(name: x
description: y
timeout_s: 10
layout:
  walls: [[0, 0, 1, 0]]
robot:
  platform: sim_agent
  start: {x: 0, y: 0}
  goal: {x: 5, y: 0}
test_seeds: [1]
)";

/// The error parsing `yaml` (as bad.yaml) gives, or "" when it parses.
inline std::string error_of_scenario(const std::string& yaml) {
  try {
    parse_scenario(ConfigNode::parse(yaml, "bad.yaml"));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace socnav::sim::testing
