#pragma once
// Hand-built trajectories whose metrics are known by construction: every agent moves in a
// straight line at constant velocity, so positions at any time are exact.

#include <unistd.h>

#include <filesystem>
#include <string>

#include "socnav/sim/episode.h"

namespace socnav::eval::testing {

/// An agent that moves from `start` with constant `velocity`, facing `heading`.
struct Mover {
  Vec2 start = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  double heading = 0.0;
  double radius_m = 0.25;
};

/// `steps` steps of `dt_s` with the robot (`agents[0]`) and pedestrians moving as given.
inline sim::Trajectory straight_lines(const std::vector<Mover>& agents, int steps, double dt_s,
                                      sim::EpisodeOutcome outcome, const std::string& scenario = "passing") {
  sim::Trajectory t;
  t.scenario = scenario;
  t.seed = 7;
  t.dt_s = dt_s;
  for (int k = 0; k <= steps; ++k) {
    const double time = k * dt_s;
    std::vector<sim::AgentState> frame;
    for (std::size_t i = 0; i < agents.size(); ++i) {
      sim::AgentState a;
      a.id = int(i);
      a.kind = i == 0 ? sim::AgentKind::Robot : sim::AgentKind::Pedestrian;
      a.position = agents[i].start + time * agents[i].velocity;
      a.velocity = agents[i].velocity;
      a.heading = agents[i].heading;
      a.radius_m = agents[i].radius_m;
      a.goal = agents[i].start + steps * dt_s * agents[i].velocity;
      frame.push_back(a);
    }
    t.t_s.push_back(time);
    t.frames.push_back(frame);
  }
  t.summary.outcome = outcome;
  t.summary.steps = steps;
  t.summary.travel_time_s = steps * dt_s;
  return t;
}

/// The robot driving along +x at 1 m/s for 10 s (x from 0 to 10), and `pedestrians`.
inline sim::Trajectory robot_pass(const std::vector<Mover>& pedestrians,
                                  sim::EpisodeOutcome outcome = sim::EpisodeOutcome::ReachedGoal, double dt_s = 0.1) {
  std::vector<Mover> agents = {Mover{Vec2(0, 0), Vec2(1, 0), 0.0}};
  agents.insert(agents.end(), pedestrians.begin(), pedestrians.end());
  return straight_lines(agents, int(std::lround(10.0 / dt_s)), dt_s, outcome);
}

/// A fresh folder under the system's temporary folder, removed on destruction.
class TempFolder {
 public:
  explicit TempFolder(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("socnav_eval_" + name + "_" + std::to_string(getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempFolder() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace socnav::eval::testing
