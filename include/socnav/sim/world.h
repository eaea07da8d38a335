#pragma once
/// @file
/// The simulated world: walls, pedestrians under the social force model, and one
/// differential-drive robot driven by `VelocityCommand`s. Built once from a `WorldSpec`;
/// `reset` and `step` touch only preallocated state. Worlds share nothing, so many can
/// step in parallel threads.

#include <cstdint>
#include <memory>
#include <vector>

#include "socnav/sim/config.h"
#include "socnav/sim/types.h"

namespace socnav::sim {

/// The full changing state of a world (MuJoCo's "data").
struct WorldState {
  double t_s = 0.0;
  int step = 0;
  /// agents[0] is the robot; pedestrians follow, with ids 1..N.
  std::vector<AgentState> agents;
  /// The scenario's obstacles as `reset` drew them; they do not move.
  std::vector<Obstacle> obstacles;
  /// Robot's current forward speed and turn rate (the unicycle's state).
  double robot_speed_mps = 0.0;
  double robot_turn_rate_rps = 0.0;

  EpisodeOutcome outcome = EpisodeOutcome::Running;
  /// Contacts begun so far (robot-pedestrian, robot-wall and robot-obstacle).
  int collisions = 0;
  /// True while the robot touches a pedestrian, a wall or an obstacle.
  bool in_contact = false;
  /// Closest centre-to-centre robot-pedestrian distance so far, metres.
  double min_dist_m = 0.0;
  /// Time at which the robot reached its goal (or the episode ended), seconds.
  double travel_time_s = 0.0;

  const AgentState& robot() const { return agents.front(); }
  bool done() const { return outcome != EpisodeOutcome::Running; }
};

/// What the platform's controller asks of a differential drive: forward speed and turn
/// rate, both within the platform's limits.
struct DriveCommand {
  double speed_mps = 0.0;
  double turn_rate_rps = 0.0;
};

/// The platform controller that `World::step` runs (and a real robot runs in deployment):
/// turn toward the commanded direction at `heading_gain_per_s` times the heading error,
/// clamped to `max_turn_rate_rps`; drive at the command's length times the cosine of that
/// error (nothing while it points backwards), clamped to [0, max_speed_mps]. A non-finite
/// command gives zero.
DriveCommand platform_controller(const VelocityCommand& command, const PlatformSpec& platform);

class World {
 public:
  explicit World(WorldSpec spec);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  /// Draws a new start from the scenario's intervals; the same seed gives the same start.
  const WorldState& reset(std::uint64_t seed);

  /// Advances one control period (`sim.control_dt_s`) with the robot commanded by
  /// `command`; a finished episode does not move.
  const WorldState& step(const VelocityCommand& command);
  /// The same with the robot commanded in the platform controller's output instead (what
  /// a real robot's /cmd_vel carries): clamped to +-max_speed_mps and +-max_turn_rate_rps,
  /// zero where not finite; the acceleration limits apply as for `step`.
  const WorldState& step_drive(const DriveCommand& drive);

  const WorldState& state() const;
  const WorldSpec& spec() const;
  const SocialForceModel& model() const;

  /// Acceleration the social force model gives agent `index` in the current state,
  /// as if it were a pedestrian (desired, social, obstacle and group terms with their
  /// factors). For the robot (index 0) this is what the social-force expert follows.
  Vec2 pedestrian_acceleration(std::size_t index) const;

  /// Velocity agent `index` would reach after one control period under the social force
  /// model, with the rest of the scene frozen, clamped to its preferred speed.
  Vec2 social_force_velocity(std::size_t index) const;

  /// The deepest overlap in the current state between two bodies of which the world moves at
  /// least one (its pedestrians, reactive recorded people), or between one of those and a
  /// wall or obstacle, metres; 0 when nothing overlaps. The robot's contacts are collisions
  /// and replayed people's overlaps are the recording's: neither counts.
  double deepest_body_overlap_m() const;

  /// Places agents by hand (tests, tools); sizes and kinds must match the scenario. The
  /// robot keeps |velocity| as its speed along its heading; the episode restarts with the
  /// obstacles where they stand.
  void set_agents(const std::vector<AgentState>& agents);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace socnav::sim
