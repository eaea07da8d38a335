#pragma once
/// @file
/// The constant description of a simulation (MuJoCo's "model"): pedestrian dynamics,
/// the robot platform and the scenario. Loaded from YAML and validated on load; every
/// error names the file, the key and the allowed range.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "socnav/core/config.h"
#include "socnav/sim/obstacle.h"
#include "socnav/sim/recording.h"
#include "socnav/sim/social_force.h"

namespace socnav::sim {

/// Bodies kept apart (`sim::separate_bodies`): off, people may interpenetrate, as the
/// social force model alone lets them where it is squeezed (a group between two boxes).
struct BodyContact {
  bool enabled = false;
  /// Sweeps over every contact per substep; each sweep resolves a pair exactly, and a few
  /// settle chains of touching bodies.
  int sweeps = 4;
};

/// How pedestrians (and the social-force expert) turn forces into motion.
struct PedestrianDynamics {
  double k_soc = 6.0;
  double k_des = 2.0;
  double k_obs = 0.0;
  /// Walls' force (k_obs, with `obstacle`'s sigma and range).
  ObstacleForceParams obstacle;
  /// Static obstacles' force, with its own factor: off for walls in the paper preset, it
  /// must be on for obstacles or people walk through them.
  StaticObstacleForceParams static_obstacles;
  /// v <- v * velocity_retention + a * dt, per integration substep.
  double velocity_retention = 0.8;
  /// The heading turns toward the velocity by at most this rate, degrees per second.
  double max_turn_rate_dps = 100.0;
  /// A pedestrian this close to its target swaps target and start and walks back.
  double target_switch_radius_m = 0.7;
  BodyContact contact;
};

/// Group cohesion (Moussaid et al. 2010, as in pedsim): members farther from the group's
/// centre of mass than (size - 1) / 2 * spacing are pulled back; members closer to each
/// other than the spacing are pushed apart.
struct GroupDynamics {
  double k_coherence = 1.5;
  double k_repulsion = 1.5;
  /// The pull and push grow linearly over this distance beyond their thresholds.
  double ramp_m = 0.5;
};

enum class CollisionPolicy { EndEpisode, Count };

struct EpisodeRules {
  double goal_radius_m = 0.3;
  CollisionPolicy on_collision = CollisionPolicy::EndEpisode;
  /// The most agents x steps a recorded episode may hold (about 100 bytes each in memory,
  /// 240 in its trajectory file): a recording that could grow past it is refused at its
  /// start rather than filling the memory.
  std::int64_t max_recorded_agent_steps = 2000000;
};

struct SimConfig {
  SocialForceParams social_force;
  PedestrianDynamics dynamics;
  GroupDynamics groups;
  EpisodeRules episode;
  /// One `World::step`, seconds.
  double control_dt_s = 0.1;
  /// Force integration substeps per control step.
  int substeps = 1;

  double integration_dt_s() const { return control_dt_s / substeps; }
};

/// Depth camera mounting on an agent (used by the sensors module).
struct CameraMount {
  double height_m = 1.0;
  double forward_offset_m = 0.0;
  double pitch_deg = 0.0;
};

/// A differential-drive robot platform.
struct PlatformSpec {
  std::string name = "sim_agent";
  double max_speed_mps = 1.2;
  double max_turn_rate_rps = 3.0;
  double max_accel_mps2 = 2.0;
  double max_angular_accel_rps2 = 10.0;
  /// Footprint radius for collisions, metres.
  double radius_m = 0.25;
  /// Body height (how other agents' cameras see it), metres.
  double height_m = 1.0;
  /// The controller turns at heading_gain * heading error, 1/s, before the limits.
  double heading_gain_per_s = 5.0;
  CameraMount camera;
};

/// A pose drawn uniformly from intervals.
struct PoseSampler {
  Interval x, y, heading_deg;
};
struct PointSampler {
  Interval x, y;
};

struct PedestrianSpawn {
  PoseSampler start;
  PointSampler goal;
  Interval speed_mps{1.2, 1.2};
  double radius_m = 0.25;
};

/// A group walking side by side: members on a line across the walking direction.
struct GroupSpawn {
  int size = 2;
  /// Centre-to-centre distance between neighbouring members.
  Interval spacing_m{0.7, 0.7};
  /// Pose of the group's centre.
  PoseSampler start;
  PointSampler goal;
  Interval speed_mps{1.2, 1.2};
  double radius_m = 0.25;
};

/// A box or a cylinder, each number fixed or drawn per seed from an interval.
struct ObstacleSpawn {
  ObstacleShape shape = ObstacleShape::Cylinder;
  PointSampler centre;
  /// Box: full side lengths along its own x and y axes.
  Interval size_x_m, size_y_m;
  /// Cylinder radius.
  Interval radius_m;
  /// Box orientation, degrees counter-clockwise.
  Interval yaw_deg{0.0, 0.0};
  double height_m = 1.0;
};

struct RobotSpawn {
  std::string platform = "sim_agent";
  PoseSampler start;
  PointSampler goal;
};

/// How the people of a recording move around the robot.
enum class CrowdMode {
  /// Along their recorded paths, whatever the robot does (SocNavBench's replay).
  Replay,
  /// As social-force pedestrians from their recorded start, toward waypoints of their
  /// recorded path at their recorded (median) speed: they react to the robot and to each
  /// other.
  Reactive,
};

const char* to_string(CrowdMode mode);

/// People taken from a recording (`crowd:` in a scenario). An episode is a window of the
/// recording: its start (recording time) is drawn per seed, its length is the episode's
/// time limit. Whoever is annotated at the window's start stands where the recording has
/// them; the others enter at their first annotation and leave after their last (replay) or
/// at their last waypoint (reactive).
struct RecordedCrowdSpec {
  /// The recording file, as the scenario names it (relative paths resolved).
  std::string recording_path;
  CrowdMode mode = CrowdMode::Reactive;
  /// Recording time of the episode's t = 0, seconds from its first frame, drawn per seed.
  Interval window_start_s;
  /// The recording's frame into the scenario's: rotated by rotate_deg about the origin,
  /// then shifted by translate_m.
  double rotate_deg = 0.0;
  Vec2 translate_m = Vec2::Zero();
  double radius_m = 0.25;
  /// Reactive: a waypoint every this many metres along the recorded path (and its end).
  double waypoint_spacing_m = 2.0;
  /// The recording in the scenario's frame, read once when the scenario loads.
  std::shared_ptr<const Recording> people;
};

struct ScenarioSpec {
  std::string name;
  std::string description;
  std::vector<Segment> walls;
  RobotSpawn robot;
  std::vector<PedestrianSpawn> pedestrians;
  std::vector<GroupSpawn> groups;
  /// Drawn after the agents, in this order.
  std::vector<ObstacleSpawn> obstacles;
  /// Recorded people, after the pedestrians and the groups' members.
  std::optional<RecordedCrowdSpec> crowd;
  /// Time limit, seconds, for a robot whose top speed is `timeout_reference_speed_mps`;
  /// `episode_timeout_s` stretches it for slower platforms.
  double timeout_s = 30.0;
  /// The top speed `timeout_s` was written for: the 1.2 m/s reference walker (sim_agent).
  double timeout_reference_speed_mps = 1.2;
  /// Fixed seeds of the scenario's test episodes.
  std::vector<std::uint64_t> test_seeds;
};

/// Everything a World is built from.
struct WorldSpec {
  SimConfig sim;
  PlatformSpec platform;
  ScenarioSpec scenario;
};

/// The episode's time limit on the spec's platform, seconds:
/// timeout_s * max(1, timeout_reference_speed_mps / platform.max_speed_mps). A robot at a
/// quarter of the reference speed needs four times as long for the same path, so the
/// Turtlebot3 Waffle (0.26 m/s) gets 4.6 times the limit; a faster robot keeps the
/// scenario's limit, since the pedestrians' walk sets the pace there.
double episode_timeout_s(const WorldSpec& spec);

SimConfig load_sim_config(const std::string& path);
SimConfig parse_sim_config(const ConfigNode& root);
PlatformSpec load_platform(const std::string& path);
PlatformSpec parse_platform(const ConfigNode& node);
/// The platform as YAML in the layout of configs/platforms/*.yaml (numbers round-trip).
std::string platform_yaml(const PlatformSpec& platform);
/// The platform in a few words for messages: "mybot (0.5 m/s, camera 0.4 m)".
std::string platform_summary(const PlatformSpec& platform);
CameraMount parse_camera_mount(const ConfigNode& node);
ScenarioSpec load_scenario(const std::string& path);
ScenarioSpec parse_scenario(const ConfigNode& root);

/// Where the YAML files live: `<root>/sim`, `<root>/platforms`, `<root>/scenarios`.
struct ConfigPaths {
  std::string root;

  /// A scenario name ("passing") or a path to a YAML file.
  std::string scenario(const std::string& name_or_path) const;
  std::string platform(const std::string& name_or_path) const;
  std::string sim(const std::string& name_or_path) const;
  /// Any preset: `<root>/<folder>/<name>.yaml`, or `name_or_path` itself when it is a path.
  std::string resolve(const std::string& folder, const std::string& name_or_path) const;
  /// Names of the scenarios in `<root>/scenarios`, in the paper's order (a) to (f) first.
  std::vector<std::string> scenario_names() const;
};

/// Loads a scenario, the platform it names (or `platform_override`) and the sim config.
WorldSpec load_world_spec(const ConfigPaths& paths, const std::string& scenario,
                          const std::string& sim_config = "paper", const std::string& platform_override = "");

}  // namespace socnav::sim
