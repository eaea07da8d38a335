#pragma once
/// @file
/// Per-episode metrics of a recorded `sim::Trajectory`: outcome, closest approach,
/// travel time, path length, time inside intimate and personal space, smoothness and the
/// social force the robot exerted on pedestrians, and the social-navigation guidelines'
/// metrics (Francis et al. 2023, HuNavSim): near misses, time to collision, path
/// efficiency and irregularity, time not moving, jerk, time in the social zone and inside
/// groups. Definitions, units and sources: docs/evaluation.md.
///
/// Between two recorded frames every agent is taken to move in a straight line at
/// constant speed (linear interpolation), so the distance metrics are exact for that
/// motion and do not depend on the control period.

#include <cstdint>
#include <optional>
#include <string>

#include "socnav/sim/config.h"
#include "socnav/sim/episode.h"

namespace socnav::eval {

/// How an episode ended; `sim::EpisodeOutcome::Collision` split by what the robot touched.
enum class Outcome { ReachedGoal, PedestrianCollision, WallCollision, ObstacleCollision, Timeout, NumericalError };

/// "reached_goal", "collision_pedestrian", "collision_wall", "obstacle_collision", "timeout",
/// "numerical_error".
const char* to_string(Outcome outcome);

struct MetricsConfig {
  /// Intimate space: body surface to body surface, metres (Hall's proxemics, as HuNavSim).
  double intimate_m = 0.45;
  /// Personal space: body surface to body surface, metres.
  double personal_m = 1.2;
  /// Outer edge of the social zone (Hall's 3.6 m), body surface to body surface; the zone
  /// starts at personal_m.
  double social_m = 3.6;
  /// Near misses: body gaps below these, metres (near_miss_m <= close_pass_m).
  double near_miss_m = 0.25;
  double close_pass_m = 0.5;
  /// The robot counts as not moving below this speed, m/s.
  double still_speed_mps = 0.05;
  /// A contact with a pedestrian is the robot's doing when the robot moved toward them
  /// faster than this on average over the window before it, m/s and s.
  double robot_caused_speed_mps = 0.1;
  double robot_caused_window_s = 0.5;
  /// The pedestrians' social force model, for the force the robot exerts on them.
  sim::SocialForceParams social_force;
  /// Factor of the social force in the pedestrians' dynamics (`PedestrianDynamics::k_soc`).
  double k_soc = 6.0;
  /// A pedestrian this close to its goal has reached it and turns back
  /// (`PedestrianDynamics::target_switch_radius_m`), metres.
  double target_switch_radius_m = 0.7;

  /// The metrics for worlds run with `sim`: its social force model and k_soc.
  static MetricsConfig for_sim(const sim::SimConfig& sim);
  /// Throws socnav::Error naming the field when a threshold is not positive and finite,
  /// k_soc is negative, or the zones are out of order (intimate_m > personal_m,
  /// personal_m > social_m, near_miss_m > close_pass_m).
  void validate() const;
};

/// One episode's metrics. SI units; times in seconds of simulated time.
struct EpisodeMetrics {
  std::string policy;
  std::string scenario;
  std::uint64_t seed = 0;
  Outcome outcome = Outcome::Timeout;
  /// Contacts begun (robot-pedestrian, robot-wall and robot-obstacle), from the trajectory's summary.
  int collisions = 0;
  /// Control steps recorded (frames - 1).
  int steps = 0;
  /// Simulated time from the first to the last frame.
  double duration_s = 0.0;
  /// Closest centre-to-centre robot-pedestrian distance over the episode (the paper's
  /// min-dist); absent when the scenario has no pedestrian.
  std::optional<double> min_dist_m;
  /// Time to the goal; present only when the episode reached it.
  std::optional<double> travel_time_s;
  /// Length of the robot centre's polyline through the frames.
  double path_length_m = 0.0;
  /// Time during which the gap between the robot's body and the nearest pedestrian's body
  /// (centre distance minus both radii) is below `intimate_m` / `personal_m`.
  double intimate_time_s = 0.0;
  double personal_time_s = 0.0;
  /// Smoothness: mean over steps of |omega_k - omega_(k-1)| / dt, where omega_k is the
  /// robot's heading change over step k divided by its duration (mean absolute angular
  /// acceleration, rad/s^2); 0 with fewer than three frames.
  double angular_accel_rps2 = 0.0;
  /// Disturbance of the crowd: the time integral of |k_soc * pair_force(pedestrian, robot)|
  /// (the social force term the robot adds to each pedestrian's acceleration) summed over
  /// pedestrians, m/s. The force of each step is taken at its start frame, as the
  /// simulator integrates it.
  double social_impulse_mps = 0.0;
  /// The closed-loop expert gap: the mean over steps of the Euclidean distance between
  /// the executed action and the social-force expert's label in the same state (both as
  /// fractions of the top speed, robot frame), in the states the policy itself visited;
  /// absent when the trajectory recorded no actions. Steps with a non-finite action or
  /// label are left out; absent when none is left.
  std::optional<double> expert_gap;

  /// The guidelines' metrics (docs/evaluation.md). Time with the body gap to the nearest
  /// pedestrian below `near_miss_m` / `close_pass_m`, and within [personal_m, social_m).
  double near_miss_time_s = 0.0;
  double close_pass_time_s = 0.0;
  double social_zone_time_s = 0.0;
  /// The smallest time to collision over the frames, each pedestrian and the robot going on
  /// at their recorded velocities (0 while touching); absent when never on a collision course.
  std::optional<double> min_ttc_s;
  /// Shortest possible length from the start to where the robot reached the goal, over the
  /// length it drove: straight, and around the walls and obstacles (only in a scenario with
  /// obstacles); present only for episodes that reached the goal.
  std::optional<double> path_efficiency, path_efficiency_obstacles;
  /// Turning beyond the turn to face the goal at the start: the sum of |heading changes|
  /// minus |bearing to the goal - initial heading|, at least 0 (Guzzi et al. 2013).
  double path_irregularity_rad = 0.0;
  /// Time during which the robot moved slower than `still_speed_mps`.
  double time_not_moving_s = 0.0;
  /// Mean magnitude of the rate of change of the robot's acceleration; 0 with fewer than
  /// three frames.
  double jerk_mps3 = 0.0;
  /// Time the robot's centre is inside a group's space (the convex hull of the members'
  /// centres grown by their radius), and how many times it entered one.
  double group_intrusion_time_s = 0.0;
  int group_intrusions = 0;
  /// Who hit whom: `collisions` split into those with a pedestrian that the robot did not
  /// cause (it moved toward them at no more than `robot_caused_speed_mps` on average over
  /// the `robot_caused_window_s` before the contact: someone walked into it) and the rest
  /// (the robot's: with a pedestrian it drove into, or a wall or obstacle).
  int robot_caused_collisions = 0;
  int pedestrian_caused_collisions = 0;

  /// The effect on the pedestrians, against the same scenario and seed run without the robot
  /// (`sim::run_without_robot`), frame by frame over the episode; absent without that run or
  /// without pedestrians. The mean over pedestrians of each one's mean distance from where
  /// it walked without the robot, and the largest such distance. A recorded person counts
  /// over the frames where they are in the scene in both runs, and not at all without one.
  std::optional<double> ped_deviation_mean_m, ped_deviation_max_m;
  /// The mean over walking pedestrians of how much later each reached its goal (a recorded
  /// person: their next waypoint, or where they left the scene), or, when it did not within
  /// the episode, would at its preferred speed from where the episode ended.
  std::optional<double> ped_delay_s;
  /// The mean over pedestrians of the extra work of their social force, sum over steps of
  /// |k_soc F . displacement| with the robot less without it, J/kg (m^2/s^2).
  std::optional<double> ped_extra_work_jpkg;
};

/// The outcome of a finished trajectory. A collision is a pedestrian or a wall one by the
/// last frame's geometry (the simulator stops at the substep of contact): whichever
/// contact is deepest, gap = centre distance - radii for pedestrians and distance to the
/// wall - robot radius for walls. Throws socnav::Error when the trajectory has no frame or
/// its summary says the episode is still running.
Outcome classify_outcome(const sim::Trajectory& trajectory);

/// All metrics of one episode; the effect on the pedestrians with `without_robot`, the same
/// scenario and seed run without the robot. Trailing frames with a non-finite state (a
/// numerical error) are left out of the distances and times. Throws socnav::Error as
/// `classify_outcome`, and when `without_robot` is of another scenario, seed or crowd, or
/// its frames are at other times.
EpisodeMetrics compute_metrics(const sim::Trajectory& trajectory, const MetricsConfig& config,
                               const std::string& policy, const sim::Trajectory* without_robot = nullptr);

}  // namespace socnav::eval
