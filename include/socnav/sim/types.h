#pragma once
/// @file
/// The state the simulator exposes: agents, commands, episode outcomes.

#include <cstddef>
#include <string>

#include "socnav/core/geometry.h"

namespace socnav::sim {

enum class AgentKind { Robot, Pedestrian };

/// One agent (the robot or a pedestrian) as the world shows it. SI units, world frame.
struct AgentState {
  int id = 0;
  AgentKind kind = AgentKind::Pedestrian;
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  /// Facing direction, radians; the social force's field of view is centred on it.
  double heading = 0.0;
  Vec2 goal = Vec2::Zero();
  /// Where a pedestrian walks back to when it reaches its goal.
  Vec2 start = Vec2::Zero();
  double radius_m = 0.25;
  double preferred_speed_mps = 1.2;
  /// Group index, or -1 for an agent walking alone.
  int group = -1;
};

/// Where an agent waits while it is not in the scene: a recorded person before their first
/// annotation or after they have left, the robot of a run without it. Past any scenario's
/// coordinates (1e6 m) and any neighbour range, and each agent 1 km from the next, so that
/// nothing there touches, sees or pushes anything.
inline constexpr double kOffstageM = 1e7;
inline Vec2 offstage_position(std::size_t agent_index) { return {kOffstageM + 1e3 * double(agent_index), kOffstageM}; }
/// True for an agent at its offstage position (metrics, figures and the viewer leave it out).
inline bool offstage(const Vec2& position) { return position.x() >= 0.5 * kOffstageM; }
inline bool offstage(const AgentState& agent) { return offstage(agent.position); }

/// The policy-facing command: a planar velocity in the robot's own frame, m/s
/// (x forward, y left). The platform controller turns it into (v, omega).
struct VelocityCommand {
  double forward_mps = 0.0;
  double left_mps = 0.0;
};

enum class EpisodeOutcome {
  Running,
  ReachedGoal,
  Timeout,
  /// The robot touched a pedestrian or a wall.
  Collision,
  /// The robot touched a static obstacle ("obstacle_collision").
  ObstacleCollision,
  /// A state went non-finite (NaN or inf); the episode stops instead of propagating it.
  NumericalError,
};

const char* to_string(EpisodeOutcome outcome);

/// True for both kinds of collision: with a pedestrian or wall, and with an obstacle.
inline bool is_collision(EpisodeOutcome outcome) {
  return outcome == EpisodeOutcome::Collision || outcome == EpisodeOutcome::ObstacleCollision;
}
const char* to_string(AgentKind kind);

}  // namespace socnav::sim
