#pragma once
/// @file
/// Running one episode and recording it: the one episode loop that the expert, the
/// learned policies and the evaluation all use.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "socnav/sim/world.h"

namespace socnav::sim {

/// Chooses the robot's command from the current world.
using Controller = std::function<VelocityCommand(const World&)>;

struct EpisodeSummary {
  EpisodeOutcome outcome = EpisodeOutcome::Running;
  int collisions = 0;
  double travel_time_s = 0.0;
  double min_dist_m = 0.0;
  int steps = 0;
};

/// A recorded episode: the state of every agent at t = 0 and after each step.
struct Trajectory {
  std::string scenario;
  std::uint64_t seed = 0;
  double dt_s = 0.0;
  std::string platform;
  std::vector<Segment> walls;
  /// The obstacles as the episode's seed placed them.
  std::vector<Obstacle> obstacles;
  std::vector<double> t_s;
  std::vector<std::vector<AgentState>> frames;
  /// Where the driver recorded them (closed-loop rollouts), one per step, taken in
  /// frames[k]: the robot's action and the social-force expert's label in the same state,
  /// both in the robot's frame (x forward, y left) as fractions of its top speed (the data
  /// set's `action`). Empty otherwise.
  std::vector<std::array<double, 2>> actions, expert_actions;
  EpisodeSummary summary;
};

/// Throws socnav::Error when the start `World::reset(seed)` just drew would end the episode
/// before its first step: the robot starts within the goal radius of its goal, touching a
/// wall or a pedestrian (an error whatever `episode.on_collision` says, since no
/// controller could avoid that contact), or with a non-finite state. Such a start is a
/// scenario error, not an episode: the message names the scenario, the seed, the distance
/// against its limit and the scenario keys to look at, e.g.
///   scenario 'passing' seed 7: the episode would end at step 0: the robot starts 0.12 m
///   from its goal (goal radius 0.30 m); check robot.start and robot.goal in the scenario
/// Call it right after `reset`.
void require_valid_start(const World& world, std::uint64_t seed);

/// Resets `world` with `seed`, checks the start (`require_valid_start`) and steps it with
/// `controller` until the episode ends. When `trajectory` is given, every frame is
/// recorded into it.
EpisodeSummary run_episode(World& world, std::uint64_t seed, const Controller& controller,
                           Trajectory* trajectory = nullptr);

/// run_episode's two halves, for a driver that advances several episodes in lockstep (the
/// batched rollout engine): `start_episode` resets, checks the start and records the first
/// frame; `advance_episode` steps with `command`, records the frame and, once the episode
/// has ended, its summary. `trajectory` may be null.
const WorldState& start_episode(World& world, std::uint64_t seed, Trajectory* trajectory);
const WorldState& advance_episode(World& world, const VelocityCommand& command, Trajectory* trajectory);

EpisodeSummary summarise(const WorldState& state);

/// The episode of `seed` with the robot taken out of the scene, recorded to the scenario's
/// time limit: the start `reset(seed)` draws, then the robot stands still at its offstage
/// position (`offstage_position(0)`, past any scenario's coordinates and neighbour range). The social force
/// ends at the neighbour range and nothing in the pedestrians' motion is random after the
/// start, so they walk exactly as if no robot were there: the reference against which the
/// evaluation measures what the robot changed for them. The start is not checked.
Trajectory run_without_robot(World& world, std::uint64_t seed);

}  // namespace socnav::sim
