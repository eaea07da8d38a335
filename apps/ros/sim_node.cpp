// socnav_sim: a socnav scenario as a robot on ROS 1. Every control step (10 Hz of sim
// time; ~speedup times faster in wall time, with /clock) it steps the world with the last
// /cmd_vel (zero when older than ~cmd_timeout_s), renders the robot's depth camera at the
// real camera's resolution (a 640 x 480 image whose centred 400 x 250 crop covers the
// simulated 70 degrees: deploy::full_frame_camera) as 16UC1 millimetres, and publishes it
// with camera_info, /odom, /tf, the pedestrians and walls as markers and, once, the
// scenario's goal on /move_base_simple/goal. Parameters (private, ~): README "Running on ROS 1".

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <thread>

#include "socnav/core/error.h"
#include "socnav/core/rng.h"
#include "socnav/deploy/depth_preprocessor.h"
#include "socnav/sensors/camera.h"
#include "socnav/sensors/scene.h"
#include "socnav/sim/world.h"

namespace {

using namespace socnav;
using WallClock = std::chrono::steady_clock;

template <typename T>
T param(const ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  T value;
  return nh.getParam(name, value) ? value : fallback;
}

geometry_msgs::Quaternion yaw_quaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(yaw / 2);
  q.w = std::cos(yaw / 2);
  return q;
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

visualization_msgs::Marker marker(const ros::Time& t, const std::string& frame, const std::string& ns, int id,
                                  int type, float r, float g, float b) {
  visualization_msgs::Marker m;
  m.header.stamp = t;
  m.header.frame_id = frame;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.color.r = r, m.color.g = g, m.color.b = b, m.color.a = 1.0f;
  return m;
}

int run() {
  ros::NodeHandle nh, pnh("~");
  const sim::ConfigPaths paths{param<std::string>(pnh, "configs", SOCNAV_DEFAULT_CONFIGS)};
  const std::string scenario = param<std::string>(pnh, "scenario", "passing");
  sim::World world(sim::load_world_spec(paths, scenario, param<std::string>(pnh, "sim_config", "paper"),
                                        param<std::string>(pnh, "platform", "turtlebot3_waffle")));
  const sensors::SensorConfig sensor =
      sensors::load_sensor_config(paths.resolve("sensors", param<std::string>(pnh, "sensor_config", "paper")));
  const int seed_param = param(pnh, "seed", -1);
  const std::uint64_t seed =
      seed_param >= 0 ? std::uint64_t(seed_param) : world.spec().scenario.test_seeds.at(0);
  world.reset(seed);
  const sim::PlatformSpec& platform = world.spec().platform;
  deploy::CropRegion crop;
  crop.width_px = param(pnh, "crop_width_px", crop.width_px);
  crop.height_px = param(pnh, "crop_height_px", crop.height_px);
  sensors::DepthCamera camera(deploy::full_frame_camera(sensor.camera, param(pnh, "image_width_px", 640),
                                                        param(pnh, "image_height_px", 480), crop));
  const double speedup = param(pnh, "speedup", 1.0);
  if (!(speedup > 0.0)) throw Error("~speedup must be above 0");
  const bool publish_clock = param(pnh, "publish_clock", speedup != 1.0);
  const double cmd_timeout_s = param(pnh, "cmd_timeout_s", 0.5);
  const std::string odom_frame = param<std::string>(pnh, "odom_frame", "odom");
  const std::string base_frame = param<std::string>(pnh, "base_frame", "base_footprint");
  const std::string camera_frame = param<std::string>(pnh, "camera_frame", "camera_depth_optical_frame");

  const ros::Publisher clock_pub = nh.advertise<rosgraph_msgs::Clock>("/clock", 1);
  const ros::Publisher depth_pub = nh.advertise<sensor_msgs::Image>("/camera/depth/image_raw", 1);
  const ros::Publisher info_pub = nh.advertise<sensor_msgs::CameraInfo>("/camera/depth/camera_info", 1);
  const ros::Publisher odom_pub = nh.advertise<nav_msgs::Odometry>("/odom", 10);
  const ros::Publisher tf_pub = nh.advertise<tf2_msgs::TFMessage>("/tf", 10);
  const ros::Publisher tf_static_pub = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);
  const ros::Publisher markers_pub = nh.advertise<visualization_msgs::MarkerArray>("/pedestrians", 1);
  const ros::Publisher goal_pub = nh.advertise<geometry_msgs::PoseStamped>("/move_base_simple/goal", 1, true);

  // /cmd_vel on the spinner thread
  std::mutex cmd_mutex;
  sim::DriveCommand cmd;
  auto cmd_wall = WallClock::time_point{};
  const ros::Subscriber cmd_sub = nh.subscribe<geometry_msgs::Twist>(
      "/cmd_vel", 1,
      [&](const geometry_msgs::TwistConstPtr& m) {
        const std::lock_guard<std::mutex> lock(cmd_mutex);
        cmd = {m->linear.x, m->angular.z};
        cmd_wall = WallClock::now();
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::AsyncSpinner spinner(1);
  spinner.start();

  const double dt_s = world.spec().sim.control_dt_s;
  const ros::Time t0 = publish_clock ? ros::Time(1.0) : ros::Time::now();
  const auto clock_at = [&] { return t0 + ros::Duration(world.state().t_s); };
  // the camera on the robot, as the sensors module mounts it; optical frame: z forward,
  // x right, y down
  {
    geometry_msgs::Quaternion optical;
    optical.x = -0.5, optical.y = 0.5, optical.z = -0.5, optical.w = 0.5;
    tf2_msgs::TFMessage s;
    s.transforms.push_back(transform(clock_at(), base_frame, camera_frame, platform.camera.forward_offset_m, 0.0,
                                     platform.camera.height_m, optical));
    tf_static_pub.publish(s);
  }
  sensor_msgs::CameraInfo info;
  info.header.frame_id = camera_frame;
  info.width = std::uint32_t(camera.width());
  info.height = std::uint32_t(camera.height());
  info.distortion_model = "plumb_bob";
  info.D.assign(5, 0.0);
  const double f = camera.focal_px(), cx = 0.5 * camera.width(), cy = 0.5 * camera.height();
  info.K = {f, 0, cx, 0, f, cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {f, 0, cx, 0, 0, f, cy, 0, 0, 0, 1, 0};

  sensors::Scene scene;
  std::vector<float> depth;
  Rng noise_rng(Rng::derive(seed, 0xca3e7a));  // draws the sensor config's depth noise, when it is on
  sensor_msgs::Image image;
  image.header.frame_id = camera_frame;
  image.width = info.width;
  image.height = info.height;
  image.encoding = "16UC1";
  image.step = 2 * image.width;
  image.data.resize(std::size_t(image.step) * image.height);
  ROS_INFO("socnav_sim: %s seed %llu on %s, %dx%d depth at %.0f Hz sim time, speedup %.1f%s", scenario.c_str(),
           static_cast<unsigned long long>(seed), platform.name.c_str(), camera.width(), camera.height(), 1.0 / dt_s,
           speedup, publish_clock ? ", /clock" : "");
  bool goal_sent = false, end_reported = false;
  auto next_wall = WallClock::now();
  while (ros::ok()) {
    const ros::Time now = clock_at();
    if (publish_clock) {
      rosgraph_msgs::Clock c;
      c.clock = now;
      clock_pub.publish(c);
    }
    const sim::AgentState& robot = world.state().robot();
    if (!goal_sent) {
      geometry_msgs::PoseStamped goal;
      goal.header.stamp = now;
      goal.header.frame_id = odom_frame;
      goal.pose.position.x = robot.goal.x();
      goal.pose.position.y = robot.goal.y();
      goal.pose.orientation.w = 1.0;
      goal_pub.publish(goal);
      goal_sent = true;
    }
    // the robot's camera
    sensors::build_scene(world.spec(), world.state(), sensor.style, scene);
    camera.render(scene, sensors::mounted_pose(robot, platform.camera), depth, nullptr, &noise_rng);
    auto* mm = reinterpret_cast<std::uint16_t*>(image.data.data());
    for (std::size_t i = 0; i < depth.size(); ++i) mm[i] = std::uint16_t(std::lround(depth[i] * 1000.0f));
    image.header.stamp = info.header.stamp = now;
    depth_pub.publish(image);
    info_pub.publish(info);
    // odometry and its transform
    nav_msgs::Odometry odom;
    odom.header.stamp = now;
    odom.header.frame_id = odom_frame;
    odom.child_frame_id = base_frame;
    odom.pose.pose.position.x = robot.position.x();
    odom.pose.pose.position.y = robot.position.y();
    odom.pose.pose.orientation = yaw_quaternion(robot.heading);
    odom.twist.twist.linear.x = world.state().robot_speed_mps;
    odom.twist.twist.angular.z = world.state().robot_turn_rate_rps;
    odom_pub.publish(odom);
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(transform(now, odom_frame, base_frame, robot.position.x(), robot.position.y(), 0.0,
                                      odom.pose.pose.orientation));
    tf_pub.publish(tf);
    // pedestrians (cylinders), walls (lines), the goal (a sphere)
    visualization_msgs::MarkerArray markers;
    const auto& agents = world.state().agents;
    for (std::size_t i = 1; i < agents.size(); ++i) {
      visualization_msgs::Marker m =
          marker(now, odom_frame, "pedestrians", int(i), visualization_msgs::Marker::CYLINDER, 0.2f, 0.4f, 0.9f);
      m.pose.position.x = agents[i].position.x();
      m.pose.position.y = agents[i].position.y();
      m.pose.position.z = 0.85;
      m.scale.x = m.scale.y = 2 * agents[i].radius_m;
      m.scale.z = 1.7;
      markers.markers.push_back(m);
    }
    visualization_msgs::Marker walls =
        marker(now, odom_frame, "walls", 0, visualization_msgs::Marker::LINE_LIST, 0.8f, 0.76f, 0.69f);
    walls.scale.x = 0.05;
    for (const Segment& w : world.spec().scenario.walls) {
      for (const Vec2& p : {w.a, w.b}) {
        geometry_msgs::Point point;
        point.x = p.x(), point.y = p.y();
        walls.points.push_back(point);
      }
    }
    markers.markers.push_back(walls);
    visualization_msgs::Marker goal =
        marker(now, odom_frame, "goal", 0, visualization_msgs::Marker::SPHERE, 0.9f, 0.2f, 0.2f);
    goal.pose.position.x = robot.goal.x(), goal.pose.position.y = robot.goal.y();
    goal.scale.x = goal.scale.y = goal.scale.z = 2 * world.spec().sim.episode.goal_radius_m;
    markers.markers.push_back(goal);
    markers_pub.publish(markers);

    // the next step, with the last command unless it is stale
    next_wall += std::chrono::duration_cast<WallClock::duration>(std::chrono::duration<double>(dt_s / speedup));
    std::this_thread::sleep_until(next_wall);
    sim::DriveCommand drive;
    {
      const std::lock_guard<std::mutex> lock(cmd_mutex);
      if (std::chrono::duration<double>(WallClock::now() - cmd_wall).count() * speedup <= cmd_timeout_s) drive = cmd;
    }
    world.step_drive(drive);
    if (world.state().done() && !end_reported) {
      ROS_INFO("socnav_sim: %s after %.1f s, %d collisions, min-dist %.2f m", sim::to_string(world.state().outcome),
               world.state().travel_time_s, world.state().collisions, world.state().min_dist_m);
      end_reported = true;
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
    ROS_FATAL("socnav_sim: %s", e.what());
    return 2;
  }
}
