#include "socnav/deploy/navigator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <vector>

#include "socnav/core/error.h"
#include "socnav/rollout/policy.h"
#include "socnav/sensors/observation.h"

namespace socnav::deploy {

const char* to_string(StopReason reason) {
  switch (reason) {
    case StopReason::None: return "driving";
    case StopReason::NoGoal: return "no goal";
    case StopReason::GoalReached: return "goal reached";
    case StopReason::NoDepth: return "no depth frame yet";
    case StopReason::StaleDepth: return "depth frame too old";
    case StopReason::InvalidDepth: return "depth frame refused";
    case StopReason::NoPose: return "no pose yet";
    case StopReason::StalePose: return "pose too old";
    case StopReason::InvalidOutput: return "policy output not finite";
  }
  return "?";
}

namespace {

/// One preprocessed frame (or the reason it was refused).
struct Slot {
  std::vector<float> depth;
  double stamp_s = 0.0;
  bool valid = false;
  std::string error;
  std::uint64_t sequence = 0;  // 0: none yet
};

enum class GoalFrame { None, World, Robot };

}  // namespace

struct Navigator::Shared {
  mutable std::mutex mutex;
  // producer's slot, the handed-over one, consumer's; swapped under the mutex
  Slot back, middle, front;
  bool middle_fresh = false;
  GoalFrame goal_frame = GoalFrame::None;
  Vec2 goal = Vec2::Zero();
  bool has_pose = false;
  Vec2 position = Vec2::Zero();
  double heading = 0.0, pose_stamp_s = 0.0;
  std::uint64_t reported_sequence = 0;  // the last refused frame reported (consumer's)
  NavigatorStats stats;
};

Navigator::Navigator(DeployedPolicy policy, NavigatorConfig config)
    : config_(std::move(config)),
      policy_(std::move(policy)),
      preprocessor_([&] {
        DepthPreprocessorConfig p = config_.preprocessing.value_or(policy_.info().preprocessing);
        p.output_width_px = policy_.info().model.width_px;
        p.output_height_px = policy_.info().model.height_px;
        return p;
      }()),
      shared_(std::make_unique<Shared>()) {
  const auto positive = [](double v, const char* name) {
    if (!(v > 0.0)) throw Error(std::string("navigator: ") + name + " must be above 0");
  };
  positive(config_.depth_timeout_s, "depth_timeout_s");
  positive(config_.pose_timeout_s, "pose_timeout_s");
  positive(config_.goal_radius_m, "goal_radius_m");
  if (!(config_.min_valid_fraction >= 0.0 && config_.min_valid_fraction <= 1.0)) {
    throw Error("navigator: min_valid_fraction must be in [0, 1]");
  }
  if (!(config_.max_speed_mps >= 0.0) || !(config_.max_turn_rate_rps >= 0.0)) {
    throw Error("navigator: max_speed_mps and max_turn_rate_rps must be at least 0 (0: the platform's)");
  }
  const std::size_t n = std::size_t(preprocessor_.config().output_width_px) * preprocessor_.config().output_height_px;
  for (Slot* s : {&shared_->back, &shared_->middle, &shared_->front}) s->depth.resize(n);
}

Navigator::~Navigator() = default;

const PolicyInfo& Navigator::policy_info() const { return policy_.info(); }

void Navigator::submit_depth(const DepthFrameView& frame, double stamp_s) {
  Shared& s = *shared_;
  // the producer's slot is its own: preprocess outside the lock
  Slot& b = s.back;
  b.stamp_s = stamp_s;
  b.error.clear();
  try {
    const double valid = preprocessor_.process(frame, b.depth);
    b.valid = valid >= config_.min_valid_fraction;
    if (!b.valid) {
      b.error = "depth frame has " + std::to_string(valid * 100.0) +
                "% valid pixels in its crop (0 / NaN / out of range elsewhere): no measurement to drive by";
    }
  } catch (const Error& e) {
    b.valid = false;
    b.error = e.what();
  }
  const std::lock_guard<std::mutex> lock(s.mutex);
  ++s.stats.frames;
  if (!b.valid) ++s.stats.refused;
  if (s.middle_fresh) ++s.stats.dropped;
  b.sequence = s.stats.frames;
  std::swap(s.back, s.middle);
  s.middle_fresh = true;
}

void Navigator::set_pose(const Vec2& position_m, double heading_rad, double stamp_s) {
  const std::lock_guard<std::mutex> lock(shared_->mutex);
  shared_->has_pose = true;
  shared_->position = position_m;
  shared_->heading = heading_rad;
  shared_->pose_stamp_s = stamp_s;
}

void Navigator::set_goal_in_world(const Vec2& goal_m) {
  const std::lock_guard<std::mutex> lock(shared_->mutex);
  shared_->goal_frame = GoalFrame::World;
  shared_->goal = goal_m;
}

void Navigator::set_goal_in_robot_frame(const Vec2& goal_m) {
  const std::lock_guard<std::mutex> lock(shared_->mutex);
  shared_->goal_frame = GoalFrame::Robot;
  shared_->goal = goal_m;
}

void Navigator::clear_goal() {
  const std::lock_guard<std::mutex> lock(shared_->mutex);
  shared_->goal_frame = GoalFrame::None;
}

NavigatorStats Navigator::stats() const {
  const std::lock_guard<std::mutex> lock(shared_->mutex);
  return shared_->stats;
}

NavigatorCommand Navigator::decide(double now_s) {
  Shared& s = *shared_;
  NavigatorCommand out;
  out.depth_age_s = std::numeric_limits<double>::quiet_NaN();
  // take the newest frame and a snapshot of the goal and pose
  sim::AgentState robot;  // the robot as desired_force_in_frame sees it
  GoalFrame goal_frame;
  bool has_pose;
  double pose_stamp_s;
  {
    const std::lock_guard<std::mutex> lock(s.mutex);
    if (s.middle_fresh) {
      std::swap(s.middle, s.front);
      s.middle_fresh = false;
    }
    goal_frame = s.goal_frame;
    has_pose = s.has_pose;
    pose_stamp_s = s.pose_stamp_s;
    robot.position = goal_frame == GoalFrame::World ? s.position : Vec2::Zero();
    robot.heading = goal_frame == GoalFrame::World ? s.heading : 0.0;
    robot.goal = s.goal;
  }
  const Slot& f = s.front;
  const auto stop = [&](StopReason reason) {
    out.stop = reason;
    return out;
  };

  if (goal_frame == GoalFrame::None) return stop(StopReason::NoGoal);
  if (goal_frame == GoalFrame::World) {
    if (!has_pose) return stop(StopReason::NoPose);
    if (std::abs(now_s - pose_stamp_s) > config_.pose_timeout_s) return stop(StopReason::StalePose);
  }
  if ((robot.goal - robot.position).norm() < config_.goal_radius_m) return stop(StopReason::GoalReached);
  if (f.sequence == 0) return stop(StopReason::NoDepth);
  out.depth_stamp_s = f.stamp_s;
  out.depth_age_s = now_s - f.stamp_s;
  if (!f.valid) {
    // report each refused frame once, however often it is looked at
    if (f.sequence != s.reported_sequence && config_.on_error) config_.on_error(f.error);
    s.reported_sequence = f.sequence;
    return stop(StopReason::InvalidDepth);
  }
  // a stamp from the future beyond the timeout is a clock problem: as stale
  if (std::abs(out.depth_age_s) > config_.depth_timeout_s) return stop(StopReason::StaleDepth);

  const sim::PlatformSpec& platform = policy_.info().platform;
  out.action = policy_.act(f.depth.data(), sensors::desired_force_in_frame(robot));
  {
    const std::lock_guard<std::mutex> lock(s.mutex);
    ++s.stats.decisions;
  }
  if (!std::isfinite(out.action[0]) || !std::isfinite(out.action[1])) {
    if (config_.on_error) config_.on_error("policy output is not finite: zero command");
    return stop(StopReason::InvalidOutput);
  }
  sim::DriveCommand d = sim::platform_controller(rollout::to_command(out.action, platform), platform);
  if (config_.max_speed_mps > 0.0) d.speed_mps = std::min(d.speed_mps, config_.max_speed_mps);
  if (config_.max_turn_rate_rps > 0.0) {
    d.turn_rate_rps = std::clamp(d.turn_rate_rps, -config_.max_turn_rate_rps, config_.max_turn_rate_rps);
  }
  out.drive = d;
  out.stop = StopReason::None;
  return out;
}

}  // namespace socnav::deploy
