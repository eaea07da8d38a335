// Integration over real ROS 1: a rosmaster from Debian's packages on a free port, socnav_sim
// and socnav_navigator as their own processes, and this test watching the topics: the
// policy drives the robot to the goal of the passing scenario, and /cmd_vel falls to zero
// within 0.5 s after the depth topic stops.
//
// The policy is a generator whose weights are set by hand so that its action is the
// desired force (it drives straight at the goal, like the `straight` policy): a real policy
// file through the real preprocessing and inference, whose behaviour does not depend on a
// training run. SOCNAV_ROS_TEST_POLICY=FILE.socnav runs a trained one instead.

#include <arpa/inet.h>
#include <fcntl.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <netinet/in.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <signal.h>
#include <std_msgs/String.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "socnav/core/io.h"
#include "socnav/deploy/policy_file.h"
#include "socnav/learn/checkpoint.h"
#include "socnav/sim/config.h"

namespace {

namespace fs = std::filesystem;
using namespace socnav;
using WallClock = std::chrono::steady_clock;

double seconds_since(WallClock::time_point t) { return std::chrono::duration<double>(WallClock::now() - t).count(); }

int free_port() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  getsockname(s, reinterpret_cast<sockaddr*>(&a), &n);
  close(s);
  return ntohs(a.sin_port);
}

/// A child process with its output in `log`; stopped (SIGINT, then SIGKILL) on destruction.
class Process {
 public:
  Process(const std::vector<std::string>& args, const std::string& log) {
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
      dup2(fd, 2);
      std::vector<char*> argv;
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  ~Process() { stop(); }
  /// The exit code once the process ends within `timeout_s`, or -1.
  int exit_code(double timeout_s) {
    const auto start = WallClock::now();
    while (pid_ > 0 && seconds_since(start) < timeout_s) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return -1;
  }
  void stop() {
    if (pid_ <= 0) return;
    kill(pid_, SIGINT);
    for (int i = 0; i < 50; ++i) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) return void(pid_ = -1);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
};

/// action = desired force: relu(+-x) and relu(+-y) through the two hidden layers, recombined.
std::string straight_policy_file(const std::string& dir) {
  learn::Generator g(learn::GeneratorConfig{});
  {
    torch::NoGradGuard no_grad;
    for (auto& p : g->parameters()) p.zero_();
    auto params = g->named_parameters();
    const int image = g->config().hidden;  // the desired force's inputs follow the image features
    torch::Tensor joint = params["joint_fc.weight"], hidden = params["action_hidden.weight"],
                  out = params["action_out.weight"];
    for (int i = 0; i < 4; ++i) {
      joint[i][image + i / 2] = i % 2 == 0 ? 1.0f : -1.0f;
      hidden[i][i] = 1.0f;
      out[i / 2][i] = i % 2 == 0 ? 1.0f : -1.0f;
    }
  }
  learn::CheckpointMeta meta;
  meta.kind = "hand-built straight";
  meta.config = "epochs: 0\n";
  const std::string ckpt = dir + "/straight.pt";
  learn::save_checkpoint(ckpt, g, nullptr, meta);
  deploy::ExportRequest r;
  r.checkpoint = ckpt;
  r.out = dir + "/straight.socnav";
  r.platform = sim::load_platform(sim::ConfigPaths{SOCNAV_CONFIGS_DIR}.platform("turtlebot3_waffle"));
  r.software = "ros integration test";
  deploy::export_policy(r);
  return r.out;
}

struct Watch {
  std::mutex mutex;
  bool has_goal = false, has_pose = false;
  double goal_x = 0, goal_y = 0, x = 0, y = 0;
  WallClock::time_point last_depth{};
  std::vector<std::pair<WallClock::time_point, geometry_msgs::Twist>> commands;
  double max_speed = 0, max_turn = 0;
  bool moved = false;
};

class Ros : public ::testing::Test {};

TEST_F(Ros, PolicyDrivesToThePassingGoalAndCmdVelFallsToZeroWhenDepthStops) {
  const std::string dir = (fs::temp_directory_path() / ("socnav_ros_" + std::to_string(getpid()))).string();
  fs::create_directories(dir);
  const char* given = std::getenv("SOCNAV_ROS_TEST_POLICY");
  const std::string policy = given ? given : straight_policy_file(dir);
  const std::string master_uri = "http://127.0.0.1:" + std::to_string(free_port());
  setenv("ROS_MASTER_URI", master_uri.c_str(), 1);
  setenv("ROS_HOSTNAME", "127.0.0.1", 1);
  setenv("ROS_HOME", dir.c_str(), 1);
  setenv("ROS_LOG_DIR", dir.c_str(), 1);
  Process master({"/usr/bin/rosmaster", "--core", "-p", master_uri.substr(master_uri.rfind(':') + 1)},
                 dir + "/rosmaster.log");
  int argc = 1;
  char name[] = "socnav_ros_test";
  char* argv[] = {name, nullptr};
  ros::init(argc, argv, "socnav_ros_test", ros::init_options::NoSigintHandler | ros::init_options::AnonymousName);
  const auto start = WallClock::now();
  while (!ros::master::check()) {
    ASSERT_LT(seconds_since(start), 15.0) << "rosmaster did not come up; see " << dir << "/rosmaster.log";
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  // sim time, 4 times faster than real time: the Waffle's 40 s episode in about 10 s
  ros::param::set("/use_sim_time", true);
  // both go on after the episode's end: the test sends another goal
  Process sim({SOCNAV_ROS_SIM, "_scenario:=passing", "_seed:=" SOCNAV_ROS_TEST_SEED, "_speedup:=4.0",
               "_stop_at_end:=false"},
              dir + "/socnav_sim.log");
  Process navigator(
      {SOCNAV_ROS_NAVIGATOR, "_policy:=" + policy, "_camera_height_m:=0.104", "_stop_at_episode_end:=false"},
      dir + "/socnav_navigator.log");

  ros::NodeHandle nh;
  Watch w;
  const auto goal_sub = nh.subscribe<geometry_msgs::PoseStamped>(
      "/move_base_simple/goal", 1, [&](const geometry_msgs::PoseStampedConstPtr& m) {
        const std::lock_guard<std::mutex> lock(w.mutex);
        if (w.has_goal) return;  // the scenario's, not the one this test sends later
        w.has_goal = true;
        w.goal_x = m->pose.position.x, w.goal_y = m->pose.position.y;
      });
  const auto odom_sub = nh.subscribe<nav_msgs::Odometry>("/odom", 10, [&](const nav_msgs::OdometryConstPtr& m) {
    const std::lock_guard<std::mutex> lock(w.mutex);
    w.has_pose = true;
    w.x = m->pose.pose.position.x, w.y = m->pose.pose.position.y;
  });
  const auto depth_sub =
      nh.subscribe<sensor_msgs::Image>("/camera/depth/image_raw", 1, [&](const sensor_msgs::ImageConstPtr&) {
        const std::lock_guard<std::mutex> lock(w.mutex);
        w.last_depth = WallClock::now();
      });
  const auto cmd_sub = nh.subscribe<geometry_msgs::Twist>("/cmd_vel", 100, [&](const geometry_msgs::TwistConstPtr& m) {
    const std::lock_guard<std::mutex> lock(w.mutex);
    w.commands.emplace_back(WallClock::now(), *m);
    w.max_speed = std::max(w.max_speed, std::abs(m->linear.x));
    w.max_turn = std::max(w.max_turn, std::abs(m->angular.z));
    w.moved = w.moved || m->linear.x > 0.0;
  });
  ros::AsyncSpinner spinner(2);
  spinner.start();

  // the robot reaches the scenario's goal (0.3 m) with the policy driving
  const auto distance_to_goal = [&] {
    const std::lock_guard<std::mutex> lock(w.mutex);
    return w.has_goal && w.has_pose ? std::hypot(w.goal_x - w.x, w.goal_y - w.y) : INFINITY;
  };
  const auto driving = WallClock::now();
  while (distance_to_goal() >= 0.3 && seconds_since(driving) < 120.0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_LT(distance_to_goal(), 0.3) << "logs in " << dir;
  {
    const std::lock_guard<std::mutex> lock(w.mutex);
    EXPECT_TRUE(w.moved);
    EXPECT_LE(w.max_speed, 0.26 + 1e-9);
    EXPECT_LE(w.max_turn, 1.82 + 1e-9);
  }

  // a goal far away makes it drive again; then the simulator, and its depth topic, stop
  const ros::Publisher goal_pub = nh.advertise<geometry_msgs::PoseStamped>("/move_base_simple/goal", 1, true);
  geometry_msgs::PoseStamped far;
  far.header.frame_id = "odom";
  far.pose.position.x = -20.0;
  far.pose.orientation.w = 1.0;
  goal_pub.publish(far);
  const auto last_is_moving = [&] {
    const std::lock_guard<std::mutex> lock(w.mutex);
    return !w.commands.empty() && w.commands.back().second.angular.z != 0.0;
  };
  const auto asked = WallClock::now();
  while (!last_is_moving() && seconds_since(asked) < 10.0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(last_is_moving()) << "the navigator did not take the new goal; logs in " << dir;
  sim.stop();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  {
    const std::lock_guard<std::mutex> lock(w.mutex);
    double zero_after_s = INFINITY;
    bool stayed_zero = true;
    for (const auto& [t, c] : w.commands) {
      if (t <= w.last_depth) continue;
      const bool zero = c.linear.x == 0.0 && c.angular.z == 0.0;
      if (zero && std::isinf(zero_after_s)) zero_after_s = std::chrono::duration<double>(t - w.last_depth).count();
      if (!std::isinf(zero_after_s) && !zero) stayed_zero = false;
    }
    EXPECT_LT(zero_after_s, 0.5) << "logs in " << dir;
    EXPECT_TRUE(stayed_zero);
    std::printf("cmd_vel zero %.3f s after the last depth message\n", zero_after_s);
  }

  // a node that cannot start says why, on stderr, and exits 2 (names of their own, so that
  // the running navigator keeps its name)
  const std::vector<std::pair<std::vector<std::string>, std::string>> refusals{
      {{SOCNAV_ROS_NAVIGATOR, "__name:=bad_policy", "_policy:=" + dir + "/missing.socnav", "_camera_height_m:=0.104"},
       "socnav_navigator: error: " + dir + "/missing.socnav"},
      {{SOCNAV_ROS_NAVIGATOR, "__name:=no_policy"}, "socnav_navigator: error: ~policy is not set"},
      {{SOCNAV_ROS_SIM, "__name:=bad_scenario", "_scenario:=no_such_scenario"},
       "socnav_sim: error: unknown scenario 'no_such_scenario'"},
      {{SOCNAV_ROS_SIM, "__name:=other_robot", "_policy:=" + policy, "_platform:=sim_agent"},
       "socnav_sim: error: ~platform sim_agent is not the platform the ~policy file was trained for, "
       "turtlebot3_waffle"},
  };
  for (std::size_t i = 0; i < refusals.size(); ++i) {
    const std::string log = dir + "/refused_" + std::to_string(i) + ".log";
    Process node(refusals[i].first, log);
    EXPECT_EQ(node.exit_code(30.0), 2) << log;
    EXPECT_NE(read_file(log).find(refusals[i].second), std::string::npos) << read_file(log);
  }
  navigator.stop();

  // given the policy file, the simulator runs its robot and camera; at the episode's end it
  // says how it ended, and both nodes stop by themselves
  std::string outcome;
  const auto end_sub = nh.subscribe<std_msgs::String>("/socnav/episode_end", 1, [&](const std_msgs::StringConstPtr& m) {
    const std::lock_guard<std::mutex> lock(w.mutex);
    outcome = m->data;
  });
  Process own_sim({SOCNAV_ROS_SIM, "__name:=own_sim", "_policy:=" + policy, "_scenario:=passing",
                   "_seed:=" SOCNAV_ROS_TEST_SEED, "_speedup:=4.0"},
                  dir + "/own_sim.log");
  Process own_navigator({SOCNAV_ROS_NAVIGATOR, "__name:=own_navigator", "_policy:=" + policy,
                         "_camera_height_from_policy:=true"},
                        dir + "/own_navigator.log");
  EXPECT_EQ(own_sim.exit_code(120.0), 0) << read_file(dir + "/own_sim.log");
  EXPECT_EQ(own_navigator.exit_code(30.0), 0) << read_file(dir + "/own_navigator.log");
  EXPECT_NE(read_file(dir + "/own_sim.log").find("on turtlebot3_waffle"), std::string::npos)
      << read_file(dir + "/own_sim.log");
  // how it ended depends on the timing of the commands (ROS runs in wall time): a machine
  // under load can make the straight driver collide; the end is told and ends both either way
  std::string told;
  {
    const std::lock_guard<std::mutex> lock(w.mutex);
    told = outcome;
  }
  EXPECT_FALSE(told.empty() || told == "running") << told;
  EXPECT_NE(read_file(dir + "/own_sim.log").find("socnav_sim: " + told + " after"), std::string::npos)
      << read_file(dir + "/own_sim.log");
  EXPECT_NE(read_file(dir + "/own_navigator.log").find("the episode ended (" + told + "): stopping"),
            std::string::npos)
      << read_file(dir + "/own_navigator.log");
  master.stop();
  if (!HasFailure()) fs::remove_all(dir);  // the logs stay when something failed
}

// The simulator's launch file: the simulator reads the policy's robot and camera, the
// navigator takes the policy's camera height, and either node's end ends the launch.
TEST(RosLaunch, TheSimFileTakesTheRobotFromThePolicyAndEndsWithEitherNode) {
  const std::string launch =
      (fs::path(SOCNAV_ROS_NAVIGATOR).parent_path() / "launch" / "socnav_sim.launch").string();
  FILE* pipe = popen(("roslaunch --dump-params " + launch + " policy:=/runs/quick.socnav 2>&1").c_str(), "r");
  std::string params;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, pipe)) params.append(buf, n);
  ASSERT_EQ(pclose(pipe), 0) << params;
  for (const char* line : {"/socnav_sim/policy: /runs/quick.socnav", "/socnav_sim/platform: ''",
                           "/socnav_navigator/camera_height_from_policy: true"}) {
    EXPECT_NE(params.find(line), std::string::npos) << line << "\n" << params;
  }
  EXPECT_EQ(params.find("camera_height_m"), std::string::npos) << params;
  const std::string text = read_file(launch);
  std::size_t required = 0;
  for (std::size_t at = text.find("required=\"true\""); at != std::string::npos; at = text.find("required=\"true\"", at + 1))
    ++required;
  EXPECT_EQ(required, 2u) << "both nodes end the launch";
}

// The navigator-only launch file of a real TurtleBot3: each camera gets its depth topic and
// the crop that covers 70 degrees (2 fx tan 35 deg: 400 x 250 for the paper's R200 at
// fx = 285.6 px, 539 x 337 for a D435 at fx = 385 px), centred.
TEST(RosLaunch, TheTurtleBot3FileGivesEachCameraItsTopicAndCrop) {
  const std::string launch =
      (fs::path(SOCNAV_ROS_NAVIGATOR).parent_path() / "launch" / "socnav_turtlebot3.launch").string();
  const auto params = [&](const std::string& args) {
    FILE* pipe =
        popen(("roslaunch --dump-params " + launch + " policy:=/robot/waffle.socnav " + args + " 2>&1").c_str(), "r");
    std::string out;
    char buf[4096];
    while (std::size_t n = fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
    EXPECT_EQ(pclose(pipe), 0) << out;
    return out;
  };
  const std::string r200 = params("");
  for (const char* line :
       {"/socnav_navigator/depth_topic: /camera/depth/image_raw", "/socnav_navigator/crop_width_px: 400",
        "/socnav_navigator/crop_height_px: 250", "/socnav_navigator/crop_x_px: -1",
        "/socnav_navigator/camera_height_m: 0.104", "/socnav_navigator/policy: /robot/waffle.socnav"}) {
    EXPECT_NE(r200.find(line), std::string::npos) << line << "\n" << r200;
  }
  const std::string d435 = params("camera:=d435");
  for (const char* line : {"/socnav_navigator/depth_topic: /camera/depth/image_rect_raw",
                           "/socnav_navigator/crop_width_px: 539", "/socnav_navigator/crop_height_px: 337"}) {
    EXPECT_NE(d435.find(line), std::string::npos) << line << "\n" << d435;
  }
}

}  // namespace
