#pragma once
/// @file
/// The policy driving a real robot: depth frames and the goal in, (v, omega) out. The
/// observation is the one the policy saw in training (the preprocessed frame and the
/// desired force, the unit vector to the goal in the robot frame, as
/// `sensors::desired_force_in_frame`); the command is what the simulator's platform
/// controller makes of the action (`rollout::to_command`, `sim::platform_controller`), so it
/// never exceeds the platform's limits. It is zero, with the reason, when the goal is
/// reached or unknown, the latest depth frame (or pose) is older than its timeout, or the
/// input or the policy's output is invalid; problems are reported to `on_error`, never thrown.
///
/// Threads: one producer (frames, pose, goal: `submit_depth`, `set_pose`, `set_goal_*`) and
/// one consumer (`decide`) may run concurrently. The producer preprocesses; frames are
/// handed over through three buffers, so neither side waits for the other's work.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "socnav/core/geometry.h"
#include "socnav/deploy/depth_preprocessor.h"
#include "socnav/deploy/policy_file.h"
#include "socnav/sim/world.h"

namespace socnav::deploy {

struct NavigatorConfig {
  /// A depth frame older than this gives a zero command, seconds (the paper's 15 Hz
  /// camera delivers one every 0.067 s).
  double depth_timeout_s = 0.25;
  /// With the goal in the world frame: a pose older than this gives a zero command.
  double pose_timeout_s = 0.25;
  /// The goal counts as reached within this distance, metres (the simulator's episode rule).
  double goal_radius_m = 0.3;
  /// A frame with less than this fraction of its crop valid carries no measurement (a
  /// covered or failing camera; a NaN-filled frame): zero command. Within 3.5 m the floor
  /// alone fills 47% of the crop of a level camera 0.104 m high (the Waffle's) and 17% at
  /// 1 m, so a working camera does not fall below it.
  double min_valid_fraction = 0.01;
  /// Tighter limits than the platform's (0: the platform's own).
  double max_speed_mps = 0.0;
  double max_turn_rate_rps = 0.0;
  /// Crop and valid range instead of the policy file's (a camera with another focal length
  /// needs another crop); the output size is always the policy's input size.
  std::optional<DepthPreprocessorConfig> preprocessing;
  /// Receives one line per problem (a refused frame, once however often it is looked at;
  /// a policy output that is not finite), on the consumer's thread, from `decide`.
  std::function<void(const std::string&)> on_error;
};

/// Why the command is zero.
enum class StopReason {
  None,  ///< driving
  NoGoal,
  GoalReached,
  NoDepth,
  StaleDepth,
  InvalidDepth,
  NoPose,
  StalePose,
  InvalidOutput,
};
const char* to_string(StopReason reason);

struct NavigatorCommand {
  sim::DriveCommand drive;  ///< (speed_mps, turn_rate_rps), zero unless `stop == None`
  StopReason stop = StopReason::NoDepth;
  /// The policy's action (velocity / platform.max_speed_mps), when it ran.
  std::array<float, 2> action{};
  /// Age of the frame it used, seconds (NaN without one).
  double depth_age_s = 0.0;
  /// Producer stamp of the frame it used.
  double depth_stamp_s = 0.0;
};

struct NavigatorStats {
  std::uint64_t frames = 0;     ///< submitted
  std::uint64_t refused = 0;    ///< wrong size, encoding or too few valid pixels
  std::uint64_t dropped = 0;    ///< replaced by a newer frame before any decision used them
  std::uint64_t decisions = 0;  ///< policy runs
};

class Navigator {
 public:
  /// Throws socnav::Error for a bad config.
  Navigator(DeployedPolicy policy, NavigatorConfig config);
  ~Navigator();
  Navigator(const Navigator&) = delete;
  Navigator& operator=(const Navigator&) = delete;

  const PolicyInfo& policy_info() const;

  // producer
  /// Preprocesses a frame taken at `stamp_s` (any clock, the one `decide` is given).
  /// A frame that cannot be read is reported and makes the next decision stop.
  void submit_depth(const DepthFrameView& frame, double stamp_s);
  /// The robot's pose in the world (odometry), for a goal in the world frame.
  void set_pose(const Vec2& position_m, double heading_rad, double stamp_s);
  void set_goal_in_world(const Vec2& goal_m);
  /// A goal relative to the robot (x forward, y left), used as given by every decision
  /// until replaced: the caller keeps it current as the robot moves. Replaces a world goal.
  void set_goal_in_robot_frame(const Vec2& goal_m);
  void clear_goal();

  // consumer
  /// The command for time `now_s`, from the newest frame.
  NavigatorCommand decide(double now_s);

  /// Safe from any thread.
  NavigatorStats stats() const;

 private:
  struct Shared;
  NavigatorConfig config_;
  DeployedPolicy policy_;
  DepthPreprocessor preprocessor_;  // producer's
  std::unique_ptr<Shared> shared_;
};

}  // namespace socnav::deploy
