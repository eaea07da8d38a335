// socnav_navigator: the policy driving a robot over ROS 1. Depth frames, odometry and the
// goal come in on the ROS spinner's thread (deploy::Navigator's producer); the main
// thread decides and publishes /cmd_vel right after each new frame (unless
// ~publish_on_frame is false) and at least at ~rate_hz, zero when the frame or the pose
// is stale (by its stamp, or by the wall clock when no message arrives at all: a frozen
// /clock must not keep the robot driving).
// Parameters (private, ~): see docs/deployment.md, "Running on ROS 1".

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <iostream>
#include <mutex>

#include "socnav/core/error.h"
#include "socnav/deploy/navigator.h"

namespace {

using namespace socnav;
using WallClock = std::chrono::steady_clock;

double yaw_of(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

template <typename T>
T param(const ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  T value;
  return nh.getParam(name, value) ? value : fallback;
}

/// Latencies of the last decisions, seconds: median and 99th percentile.
class LatencyWindow {
 public:
  void add(double s) {
    window_.push_back(s);
    if (window_.size() > 1000) window_.pop_front();
  }
  double quantile(double q) const {
    if (window_.empty()) return std::nan("");
    std::vector<double> sorted(window_.begin(), window_.end());
    std::sort(sorted.begin(), sorted.end());
    return sorted[std::min(sorted.size() - 1, std::size_t(q * double(sorted.size())))];
  }

 private:
  std::deque<double> window_;
};

diagnostic_msgs::KeyValue key_value(const std::string& key, const std::string& value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  kv.value = value;
  return kv;
}

/// The policy file ~policy names, refused when it was trained for another camera height
/// than ~camera_height_m. Beside socnav_sim, which renders the policy's own camera,
/// ~camera_height_from_policy takes the file's height instead.
deploy::DeployedPolicy load_policy(const ros::NodeHandle& pnh, std::string& path) {
  if (!pnh.getParam("policy", path)) throw Error("~policy is not set (the policy.socnav file to run)");
  double camera_height_m = 0.0;
  deploy::PolicyExpectations expect;
  if (pnh.getParam("camera_height_m", camera_height_m)) {
    expect.camera_height_m = camera_height_m;
  } else if (!param(pnh, "camera_height_from_policy", false)) {
    throw Error(
        "~camera_height_m is not set (this robot's camera height above the floor, metres; 0.104 on the Waffle)");
  }
  return deploy::DeployedPolicy::load(path, expect);
}

/// The stop rules and the crop, from the parameters (the policy file's crop by default).
deploy::NavigatorConfig navigator_config(const ros::NodeHandle& pnh, const deploy::PolicyInfo& info) {
  deploy::NavigatorConfig config;
  config.depth_timeout_s = param(pnh, "depth_timeout_s", config.depth_timeout_s);
  config.pose_timeout_s = param(pnh, "pose_timeout_s", config.pose_timeout_s);
  config.goal_radius_m = param(pnh, "goal_radius_m", config.goal_radius_m);
  config.max_speed_mps = param(pnh, "max_speed_mps", config.max_speed_mps);
  config.max_turn_rate_rps = param(pnh, "max_turn_rate_rps", config.max_turn_rate_rps);
  deploy::DepthPreprocessorConfig pre = info.preprocessing;
  pre.crop.width_px = param(pnh, "crop_width_px", pre.crop.width_px);
  pre.crop.height_px = param(pnh, "crop_height_px", pre.crop.height_px);
  pre.crop.x_px = param(pnh, "crop_x_px", pre.crop.x_px);
  pre.crop.y_px = param(pnh, "crop_y_px", pre.crop.y_px);
  config.preprocessing = pre;
  config.on_error = [](const std::string& e) { ROS_ERROR_THROTTLE(1.0, "socnav_navigator: %s", e.c_str()); };
  return config;
}

void log_start(const std::string& path, const deploy::PolicyInfo& info, const deploy::NavigatorConfig& config) {
  const auto limit = [](double tighter, double platform) {
    return tighter > 0 ? std::min(tighter, platform) : platform;
  };
  ROS_INFO("socnav_navigator: %s (%s, epoch %lld) for %s: %d x %d crop -> %d x %d, at most %.2f m/s, %.2f rad/s",
           path.c_str(), info.software.c_str(), static_cast<long long>(info.epoch), info.platform.name.c_str(),
           config.preprocessing->crop.width_px, config.preprocessing->crop.height_px, info.model.width_px,
           info.model.height_px, limit(config.max_speed_mps, info.platform.max_speed_mps),
           limit(config.max_turn_rate_rps, info.platform.max_turn_rate_rps));
}

/// The producer side, run by ROS's callbacks on one spinner thread: depth frames go to the
/// navigator and wake the decision loop.
class FrameInbox {
 public:
  explicit FrameInbox(deploy::Navigator& navigator) : navigator_(navigator) {}

  void on_depth(const sensor_msgs::ImageConstPtr& m) {
    last_frame_wall_ = WallClock::now().time_since_epoch().count();
    try {
      const deploy::DepthEncoding encoding = deploy::parse_depth_encoding(m->encoding);
      if (std::size_t(m->step) * m->height > m->data.size()) {
        throw Error("depth image holds " + std::to_string(m->data.size()) + " bytes, less than step * height");
      }
      const deploy::DepthFrameView view{m->data.data(), int(m->width), int(m->height),
                                        m->step,        encoding,      m->is_bigendian != 0};
      navigator_.submit_depth(view, m->header.stamp.toSec());
    } catch (const Error& e) {
      // not a frame at all: it is not handed over, so the last good one goes stale
      ++unreadable_;
      ROS_ERROR_THROTTLE(1.0, "socnav_navigator: %s", e.what());
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      fresh_ = true;
    }
    wake_.notify_one();
  }

  /// Waits up to `period` (or, when `on_frame`, until a new frame comes).
  void wait(std::chrono::duration<double> period, bool on_frame) {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait_for(lock, period, [&] { return on_frame && fresh_; });
    fresh_ = false;
  }

  /// Wall seconds since the last message on the depth topic.
  double since_frame_s() const {
    return std::chrono::duration<double>(WallClock::now().time_since_epoch() -
                                         WallClock::duration(last_frame_wall_.load()))
        .count();
  }
  std::uint64_t unreadable() const { return unreadable_.load(); }

 private:
  deploy::Navigator& navigator_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool fresh_ = false;
  std::atomic<WallClock::rep> last_frame_wall_{0};
  std::atomic<std::uint64_t> unreadable_{0};
};

diagnostic_msgs::DiagnosticArray diagnostics(const deploy::NavigatorStats& s, std::uint64_t unreadable,
                                             const LatencyWindow& latency, deploy::StopReason stop,
                                             const std::string& hardware) {
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  diagnostic_msgs::DiagnosticStatus status;
  status.name = "socnav_navigator";
  status.hardware_id = hardware;
  const bool ok =
      stop == deploy::StopReason::None || stop == deploy::StopReason::GoalReached || stop == deploy::StopReason::NoGoal;
  status.level = ok ? diagnostic_msgs::DiagnosticStatus::OK : diagnostic_msgs::DiagnosticStatus::WARN;
  status.message = deploy::to_string(stop);
  const auto ms = [](double seconds) {
    char number[32];
    std::snprintf(number, sizeof number, "%.3f", seconds * 1e3);
    return std::string(number);
  };
  status.values = {key_value("frames", std::to_string(s.frames)),
                   key_value("dropped_frames", std::to_string(s.dropped)),
                   key_value("refused_frames", std::to_string(s.refused + unreadable)),
                   key_value("decisions", std::to_string(s.decisions)),
                   key_value("latency_median_ms", ms(latency.quantile(0.5))),
                   key_value("latency_p99_ms", ms(latency.quantile(0.99)))};
  array.status.push_back(status);
  return array;
}

int run() {
  ros::NodeHandle nh, pnh("~");
  std::string policy_path;
  deploy::DeployedPolicy policy = load_policy(pnh, policy_path);
  const deploy::PolicyInfo info = policy.info();
  const deploy::NavigatorConfig config = navigator_config(pnh, info);
  const double rate_hz = param(pnh, "rate_hz", 15.0);
  if (!(rate_hz > 0.0)) throw Error("~rate_hz must be above 0");
  // false: publish at rate_hz only (a frame then waits up to one period for its decision)
  const bool publish_on_frame = param(pnh, "publish_on_frame", true);
  deploy::Navigator navigator(std::move(policy), config);
  log_start(policy_path, info, config);

  FrameInbox inbox(navigator);
  const auto on_odom = [&](const nav_msgs::OdometryConstPtr& m) {
    const auto& p = m->pose.pose;
    navigator.set_pose({p.position.x, p.position.y}, yaw_of(p.orientation), m->header.stamp.toSec());
  };
  const auto on_goal = [&](const geometry_msgs::PoseStampedConstPtr& m) {
    navigator.set_goal_in_world({m->pose.position.x, m->pose.position.y});
    ROS_INFO("socnav_navigator: goal (%.2f, %.2f) in %s", m->pose.position.x, m->pose.position.y,
             m->header.frame_id.c_str());
  };
  const ros::Subscriber depth_sub = nh.subscribe<sensor_msgs::Image>(
      param<std::string>(pnh, "depth_topic", "/camera/depth/image_raw"), 1,
      [&](const sensor_msgs::ImageConstPtr& m) { inbox.on_depth(m); }, ros::VoidConstPtr(),
      ros::TransportHints().tcpNoDelay());
  const ros::Subscriber odom_sub =
      nh.subscribe<nav_msgs::Odometry>(param<std::string>(pnh, "odom_topic", "/odom"), 10, on_odom);
  const ros::Subscriber goal_sub = nh.subscribe<geometry_msgs::PoseStamped>(
      param<std::string>(pnh, "goal_topic", "/move_base_simple/goal"), 1, on_goal);
  const ros::Publisher cmd_pub =
      nh.advertise<geometry_msgs::Twist>(param<std::string>(pnh, "cmd_vel_topic", "/cmd_vel"), 1);
  const ros::Publisher diag_pub = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 1);
  // a simulated episode's end (socnav_sim): stop rather than wait for poses that never come
  std::atomic<bool> episode_over{false};
  const bool stop_at_episode_end = param(pnh, "stop_at_episode_end", true);
  const ros::Subscriber end_sub = nh.subscribe<std_msgs::String>(
      param<std::string>(pnh, "episode_end_topic", "/socnav/episode_end"), 1,
      [&](const std_msgs::StringConstPtr& m) {
        ROS_INFO("socnav_navigator: the episode ended (%s)%s", m->data.c_str(),
                 stop_at_episode_end ? ": stopping" : "");
        episode_over = stop_at_episode_end;
      });
  ros::AsyncSpinner spinner(1);
  spinner.start();

  // the consumer: this thread decides and publishes
  LatencyWindow latency;
  deploy::StopReason last_stop = deploy::StopReason::NoDepth;
  auto next_diagnostics = WallClock::now();
  while (ros::ok() && !episode_over) {
    inbox.wait(std::chrono::duration<double>(1.0 / rate_hz), publish_on_frame);
    deploy::NavigatorCommand c = navigator.decide(ros::Time::now().toSec());
    if (c.stop == deploy::StopReason::None && inbox.since_frame_s() > config.depth_timeout_s) {
      c.drive = {};
      c.stop = deploy::StopReason::StaleDepth;
    }
    geometry_msgs::Twist twist;
    twist.linear.x = c.drive.speed_mps;
    twist.angular.z = c.drive.turn_rate_rps;
    cmd_pub.publish(twist);
    if (c.stop == deploy::StopReason::None) latency.add(ros::Time::now().toSec() - c.depth_stamp_s);
    if (c.stop != last_stop) {
      ROS_INFO("socnav_navigator: %s", deploy::to_string(c.stop));
      last_stop = c.stop;
    }
    if (WallClock::now() >= next_diagnostics) {
      next_diagnostics += std::chrono::seconds(1);
      diag_pub.publish(diagnostics(navigator.stats(), inbox.unreadable(), latency, c.stop, info.platform.name));
    }
  }
  // leave the robot standing
  cmd_pub.publish(geometry_msgs::Twist());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "socnav_navigator");
  try {
    return run();
  } catch (const std::exception& e) {
    // on stderr too: a node that stops before ROS's logging is set up says nothing otherwise
    std::cerr << "socnav_navigator: error: " << e.what() << std::endl;
    ROS_FATAL("socnav_navigator: %s", e.what());
    return 2;
  }
}
