// socnav_sim: a socnav scenario as a robot on ROS 1. Every control step (10 Hz of sim
// time; ~speedup times faster in wall time, with /clock) it steps the world with the last
// /cmd_vel (zero when older than ~cmd_timeout_s), renders the robot's depth camera at the
// real camera's resolution (a 640 x 480 image whose centred 400 x 250 crop covers the
// simulated 70 degrees: deploy::full_frame_camera) as 16UC1 millimetres, and publishes it
// with camera_info, /odom, /tf, the pedestrians and walls as markers and, once, the
// scenario's goal on /move_base_simple/goal. Given the ~policy file the navigator runs, it
// simulates the robot and the camera that file was trained for. At the episode's end it
// publishes the outcome on /socnav/episode_end and stops (~stop_at_end). Parameters
// (private, ~): docs/deployment.md, "Running on ROS 1".

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>

#include "scene_markers.h"
#include "socnav/core/error.h"
#include "socnav/core/rng.h"
#include "socnav/deploy/depth_preprocessor.h"
#include "socnav/deploy/policy_file.h"
#include "socnav/sensors/camera.h"
#include "socnav/sensors/scene.h"
#include "socnav/sim/world.h"

namespace {

using namespace socnav;
using ros_nodes::scene_markers;
using ros_nodes::yaw_quaternion;
using WallClock = std::chrono::steady_clock;

template <typename T>
T param(const ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  T value;
  return nh.getParam(name, value) ? value : fallback;
}

geometry_msgs::TransformStamped transform(const ros::Time& t, const std::string& parent, const std::string& child,
                                          double x, double y, double z, const geometry_msgs::Quaternion& q) {
  geometry_msgs::TransformStamped tf;
  tf.header.stamp = t;
  tf.header.frame_id = parent;
  tf.child_frame_id = child;
  tf.transform.translation.x = x;
  tf.transform.translation.y = y;
  tf.transform.translation.z = z;
  tf.transform.rotation = q;
  return tf;
}

/// The frames the simulator publishes in.
struct Frames {
  std::string odom, base, camera;
};

sensor_msgs::CameraInfo camera_info(const sensors::DepthCamera& camera, const std::string& frame) {
  sensor_msgs::CameraInfo info;
  info.header.frame_id = frame;
  info.width = std::uint32_t(camera.width());
  info.height = std::uint32_t(camera.height());
  info.distortion_model = "plumb_bob";
  info.D.assign(5, 0.0);
  const double f = camera.focal_px(), cx = 0.5 * camera.width(), cy = 0.5 * camera.height();
  info.K = {f, 0, cx, 0, f, cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {f, 0, cx, 0, 0, f, cy, 0, 0, 0, 1, 0};
  return info;
}

/// The camera on the robot, as the sensors module mounts it; optical frame: z forward, x
/// right, y down.
tf2_msgs::TFMessage camera_mount(const ros::Time& t, const sim::PlatformSpec& platform, const Frames& frames) {
  geometry_msgs::Quaternion optical;
  optical.x = -0.5, optical.y = 0.5, optical.z = -0.5, optical.w = 0.5;
  tf2_msgs::TFMessage s;
  s.transforms.push_back(transform(t, frames.base, frames.camera, platform.camera.forward_offset_m, 0.0,
                                   platform.camera.height_m, optical));
  return s;
}

nav_msgs::Odometry odometry(const ros::Time& t, const sim::WorldState& state, const Frames& frames) {
  const sim::AgentState& robot = state.robot();
  nav_msgs::Odometry odom;
  odom.header.stamp = t;
  odom.header.frame_id = frames.odom;
  odom.child_frame_id = frames.base;
  odom.pose.pose.position.x = robot.position.x();
  odom.pose.pose.position.y = robot.position.y();
  odom.pose.pose.orientation = yaw_quaternion(robot.heading);
  odom.twist.twist.linear.x = state.robot_speed_mps;
  odom.twist.twist.angular.z = state.robot_turn_rate_rps;
  return odom;
}

geometry_msgs::PoseStamped goal_pose(const ros::Time& t, const sim::AgentState& robot, const std::string& frame) {
  geometry_msgs::PoseStamped goal;
  goal.header.stamp = t;
  goal.header.frame_id = frame;
  goal.pose.position.x = robot.goal.x();
  goal.pose.position.y = robot.goal.y();
  goal.pose.orientation.w = 1.0;
  return goal;
}

/// The robot's depth frame as a 16UC1 image in millimetres, as a RealSense driver sends it.
class DepthImage {
 public:
  // the noise stream draws the sensor config's depth noise, when it is on
  DepthImage(sensors::DepthCamera& camera, const std::string& frame, std::uint64_t seed)
      : camera_(camera), noise_(Rng::derive(seed, 0xca3e7a)) {
    image_.header.frame_id = frame;
    image_.width = std::uint32_t(camera.width());
    image_.height = std::uint32_t(camera.height());
    image_.encoding = "16UC1";
    image_.step = 2 * image_.width;
    image_.data.resize(std::size_t(image_.step) * image_.height);
  }

  const sensor_msgs::Image& render(const ros::Time& t, const sim::World& world, const sensors::SensorConfig& sensor) {
    sensors::build_scene(world.spec(), world.state(), sensor.style, scene_);
    camera_.render(scene_, sensors::mounted_pose(world.state().robot(), world.spec().platform.camera), depth_, nullptr,
                   &noise_);
    auto* mm = reinterpret_cast<std::uint16_t*>(image_.data.data());
    for (std::size_t i = 0; i < depth_.size(); ++i) mm[i] = std::uint16_t(std::lround(depth_[i] * 1000.0f));
    image_.header.stamp = t;
    return image_;
  }

 private:
  sensors::DepthCamera& camera_;
  sensors::Scene scene_;
  std::vector<float> depth_;
  Rng noise_;
  sensor_msgs::Image image_;
};

/// The last /cmd_vel, taken on the spinner thread; a stale one reads as zero.
class CommandInbox {
 public:
  void take(const geometry_msgs::TwistConstPtr& m) {
    const std::lock_guard<std::mutex> lock(mutex_);
    cmd_ = {m->linear.x, m->angular.z};
    wall_ = WallClock::now();
  }
  sim::DriveCommand current(double timeout_s, double speedup) {
    const std::lock_guard<std::mutex> lock(mutex_);
    const bool fresh = std::chrono::duration<double>(WallClock::now() - wall_).count() * speedup <= timeout_s;
    return fresh ? cmd_ : sim::DriveCommand{};
  }

 private:
  std::mutex mutex_;
  sim::DriveCommand cmd_;
  WallClock::time_point wall_{};
};

/// The world to simulate: ~platform, else the ~policy file's platform, else the Waffle;
/// a ~platform other than the policy's is refused.
sim::WorldSpec world_spec(const ros::NodeHandle& pnh, const sim::ConfigPaths& paths, const std::string& scenario,
                          const std::optional<deploy::PolicyInfo>& policy) {
  const std::string given = param<std::string>(pnh, "platform", "");
  sim::WorldSpec spec = sim::load_world_spec(paths, scenario, param<std::string>(pnh, "sim_config", "paper"),
                                             given.empty() && !policy ? "turtlebot3_waffle" : given);
  if (!policy) return spec;
  if (given.empty()) {
    spec.platform = policy->platform;
  } else if (sim::platform_yaml(spec.platform) != sim::platform_yaml(policy->platform)) {
    throw Error("~platform " + given + " is not the platform the ~policy file was trained for, " +
                sim::platform_summary(policy->platform) + ": drop ~platform to simulate that one");
  }
  return spec;
}

int run() {
  ros::NodeHandle nh, pnh("~");
  const sim::ConfigPaths paths{param<std::string>(pnh, "configs", SOCNAV_DEFAULT_CONFIGS)};
  const std::string scenario = param<std::string>(pnh, "scenario", "passing");
  std::optional<deploy::PolicyInfo> policy;
  if (const std::string file = param<std::string>(pnh, "policy", ""); !file.empty()) {
    policy = deploy::DeployedPolicy::load(file).info();
  }
  sim::World world(world_spec(pnh, paths, scenario, policy));
  sensors::SensorConfig sensor =
      sensors::load_sensor_config(paths.resolve("sensors", param<std::string>(pnh, "sensor_config", "paper")));
  deploy::CropRegion crop;
  if (policy) {
    // the camera the policy was trained with, behind the crop it expects
    sensor.camera.hfov_deg = policy->hfov_deg;
    sensor.camera.near_m = policy->preprocessing.near_m;
    sensor.camera.far_m = policy->preprocessing.far_m;
    crop = policy->preprocessing.crop;
  }
  const int seed_param = param(pnh, "seed", -1);
  const std::uint64_t seed = seed_param >= 0 ? std::uint64_t(seed_param) : world.spec().scenario.test_seeds.at(0);
  world.reset(seed);
  const sim::PlatformSpec& platform = world.spec().platform;
  crop.width_px = param(pnh, "crop_width_px", crop.width_px);
  crop.height_px = param(pnh, "crop_height_px", crop.height_px);
  sensors::DepthCamera camera(deploy::full_frame_camera(sensor.camera, param(pnh, "image_width_px", 640),
                                                        param(pnh, "image_height_px", 480), crop));
  const double speedup = param(pnh, "speedup", 1.0);
  if (!(speedup > 0.0)) throw Error("~speedup must be above 0");
  const bool publish_clock = param(pnh, "publish_clock", speedup != 1.0);
  const double cmd_timeout_s = param(pnh, "cmd_timeout_s", 0.5);
  const bool stop_at_end = param(pnh, "stop_at_end", true);
  const Frames frames{param<std::string>(pnh, "odom_frame", "odom"),
                      param<std::string>(pnh, "base_frame", "base_footprint"),
                      param<std::string>(pnh, "camera_frame", "camera_depth_optical_frame")};

  const ros::Publisher clock_pub = nh.advertise<rosgraph_msgs::Clock>("/clock", 1);
  const ros::Publisher depth_pub = nh.advertise<sensor_msgs::Image>("/camera/depth/image_raw", 1);
  const ros::Publisher info_pub = nh.advertise<sensor_msgs::CameraInfo>("/camera/depth/camera_info", 1);
  const ros::Publisher odom_pub = nh.advertise<nav_msgs::Odometry>("/odom", 10);
  const ros::Publisher tf_pub = nh.advertise<tf2_msgs::TFMessage>("/tf", 10);
  const ros::Publisher tf_static_pub = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);
  const ros::Publisher markers_pub = nh.advertise<visualization_msgs::MarkerArray>("/pedestrians", 1);
  const ros::Publisher goal_pub = nh.advertise<geometry_msgs::PoseStamped>("/move_base_simple/goal", 1, true);
  const ros::Publisher end_pub = nh.advertise<std_msgs::String>("/socnav/episode_end", 1, true);
  CommandInbox commands;
  const ros::Subscriber cmd_sub = nh.subscribe<geometry_msgs::Twist>(
      "/cmd_vel", 1, [&](const geometry_msgs::TwistConstPtr& m) { commands.take(m); }, ros::VoidConstPtr(),
      ros::TransportHints().tcpNoDelay());
  ros::AsyncSpinner spinner(1);
  spinner.start();

  const double dt_s = world.spec().sim.control_dt_s;
  const ros::Time t0 = publish_clock ? ros::Time(1.0) : ros::Time::now();
  const auto clock_at = [&] { return t0 + ros::Duration(world.state().t_s); };
  tf_static_pub.publish(camera_mount(clock_at(), platform, frames));
  sensor_msgs::CameraInfo info = camera_info(camera, frames.camera);
  DepthImage image(camera, frames.camera, seed);
  goal_pub.publish(goal_pose(clock_at(), world.state().robot(), frames.odom));
  ROS_INFO("socnav_sim: %s seed %llu on %s, %dx%d depth at %.0f Hz sim time, speedup %.1f%s", scenario.c_str(),
           static_cast<unsigned long long>(seed), platform.name.c_str(), camera.width(), camera.height(), 1.0 / dt_s,
           speedup, publish_clock ? ", /clock" : "");
  bool end_reported = false;
  auto next_wall = WallClock::now();
  while (ros::ok()) {
    const ros::Time now = clock_at();
    if (publish_clock) {
      rosgraph_msgs::Clock c;
      c.clock = now;
      clock_pub.publish(c);
    }
    depth_pub.publish(image.render(now, world, sensor));
    info.header.stamp = now;
    info_pub.publish(info);
    const nav_msgs::Odometry odom = odometry(now, world.state(), frames);
    odom_pub.publish(odom);
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(transform(now, frames.odom, frames.base, odom.pose.pose.position.x,
                                      odom.pose.pose.position.y, 0.0, odom.pose.pose.orientation));
    tf_pub.publish(tf);
    markers_pub.publish(scene_markers(now, world, frames.odom));

    // the next step, with the last command unless it is stale
    next_wall += std::chrono::duration_cast<WallClock::duration>(std::chrono::duration<double>(dt_s / speedup));
    std::this_thread::sleep_until(next_wall);
    world.step_drive(commands.current(cmd_timeout_s, speedup));
    if (world.state().done() && !end_reported) {
      ROS_INFO("socnav_sim: %s after %.1f s, %d collisions, min-dist %.2f m", sim::to_string(world.state().outcome),
               world.state().travel_time_s, world.state().collisions, world.state().min_dist_m);
      std_msgs::String end;
      end.data = sim::to_string(world.state().outcome);
      end_pub.publish(end);
      end_reported = true;
      if (stop_at_end) {
        // long enough for the latched outcome and the last frame to reach the subscribers
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        ROS_INFO("socnav_sim: the episode is over: stopping (~stop_at_end)");
        break;
      }
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "socnav_sim");
  try {
    return run();
  } catch (const std::exception& e) {
    // on stderr too: a node that stops before ROS's logging is set up says nothing otherwise
    std::cerr << "socnav_sim: error: " << e.what() << std::endl;
    ROS_FATAL("socnav_sim: %s", e.what());
    return 2;
  }
}
