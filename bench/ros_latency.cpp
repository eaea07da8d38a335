// End-to-end latency over ROS 1, from a published depth message to the /cmd_vel that
// socnav_navigator publishes for it: publishes a 640 x 480 16UC1 frame (a rendering of the
// passing scenario, as in deploy_bench), waits for the command, and repeats at 30 Hz;
// prints the median and 99th percentile. bench/ros_latency.sh starts a rosmaster and the
// navigator around it; `ros_latency --write-policy FILE` writes the policy file it runs.

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "deploy_fixtures.h"

using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--write-policy") {
    socnav::bench::write_untrained_policy(argv[2]);
    return 0;
  }
  ros::init(argc, argv, "socnav_ros_latency");
  const int frames = argc > 1 ? std::atoi(argv[1]) : 1000;
  ros::NodeHandle nh;
  const socnav::bench::RealFrame frame = socnav::bench::real_frame();
  const std::vector<std::uint16_t>& mm = frame.millimetres;
  const socnav::sim::AgentState& robot = frame.robot;
  sensor_msgs::Image image;
  image.header.frame_id = "camera_depth_optical_frame";
  image.width = 640;
  image.height = 480;
  image.encoding = "16UC1";
  image.step = 2 * 640;
  image.data.resize(mm.size() * 2);
  std::memcpy(image.data.data(), mm.data(), image.data.size());

  std::mutex mutex;
  std::condition_variable arrived;
  int commands = 0;
  const auto cmd_sub = nh.subscribe<geometry_msgs::Twist>(
      "/cmd_vel", 10,
      [&](const geometry_msgs::TwistConstPtr&) {
        {
          const std::lock_guard<std::mutex> lock(mutex);
          ++commands;
        }
        arrived.notify_one();
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  const ros::Publisher depth_pub = nh.advertise<sensor_msgs::Image>("/camera/depth/image_raw", 1);
  const ros::Publisher odom_pub = nh.advertise<nav_msgs::Odometry>("/odom", 1);
  const ros::Publisher goal_pub = nh.advertise<geometry_msgs::PoseStamped>("/move_base_simple/goal", 1, true);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  while (ros::ok() && (depth_pub.getNumSubscribers() == 0 || cmd_sub.getNumPublishers() == 0)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  geometry_msgs::PoseStamped goal;
  goal.header.frame_id = "odom";
  goal.pose.position.x = robot.goal.x(), goal.pose.position.y = robot.goal.y();
  goal.pose.orientation.w = 1.0;
  goal_pub.publish(goal);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));

  std::vector<double> ms;
  auto next = Clock::now();
  for (int k = 0; k < frames + 20 && ros::ok(); ++k) {
    nav_msgs::Odometry odom;
    odom.header.stamp = ros::Time::now();
    odom.header.frame_id = "odom";
    odom.pose.pose.position.x = robot.position.x(), odom.pose.pose.position.y = robot.position.y();
    odom.pose.pose.orientation.z = std::sin(robot.heading / 2),
    odom.pose.pose.orientation.w = std::cos(robot.heading / 2);
    odom_pub.publish(odom);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // the pose first, as a robot's odometry runs ahead
    std::unique_lock<std::mutex> lock(mutex);
    const int before = commands;
    const auto t0 = Clock::now();
    image.header.stamp = ros::Time::now();
    depth_pub.publish(image);
    const bool answered = arrived.wait_for(lock, std::chrono::milliseconds(500), [&] { return commands > before; });
    if (k >= 20 && answered) ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    lock.unlock();
    next += std::chrono::microseconds(33333);
    std::this_thread::sleep_until(next);
  }
  std::sort(ms.begin(), ms.end());
  if (ms.empty()) {
    std::fprintf(stderr, "no /cmd_vel came back\n");
    return 1;
  }
  std::printf(
      "depth message -> /cmd_vel over ROS: %zu of %d frames answered, median %.2f ms, p99 %.2f ms, max %.2f ms\n",
      ms.size(), frames, ms[ms.size() / 2], ms[std::min(ms.size() - 1, std::size_t(0.99 * double(ms.size())))],
      ms.back());
  return 0;
}
