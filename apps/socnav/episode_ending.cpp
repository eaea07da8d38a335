#include "episode_ending.h"

#include <fmt/format.h>

#include <limits>

#include "socnav/core/geometry.h"
#include "socnav/sim/obstacle.h"

namespace socnav::app {

std::string describe_ending(const sim::Trajectory& t, sim::EpisodeOutcome outcome) {
  if (outcome == sim::EpisodeOutcome::ReachedGoal || t.frames.empty() || t.frames.back().empty()) {
    return sim::to_string(outcome);
  }
  const std::vector<sim::AgentState>& last = t.frames.back();
  const sim::AgentState& robot = last[0];
  const std::string when = fmt::format("t = {:.1f} s at ({:.2f}, {:.2f})", t.t_s.back(), robot.position.x(),
                                       robot.position.y());
  if (outcome != sim::EpisodeOutcome::Collision) {
    return fmt::format("{}: the robot at {}, {:.2f} m from its goal", sim::to_string(outcome), when,
                       (robot.goal - robot.position).norm());
  }
  std::string touched;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < last.size(); ++i) {
    const double gap = (last[i].position - robot.position).norm() - last[i].radius_m - robot.radius_m;
    if (gap < nearest) nearest = gap, touched = fmt::format("pedestrian {}", last[i].id);
  }
  for (std::size_t w = 0; w < t.walls.size(); ++w) {
    const double gap = (closest_point(t.walls[w], robot.position) - robot.position).norm() - robot.radius_m;
    if (gap < nearest) nearest = gap, touched = fmt::format("layout.walls[{}]", w);
  }
  double obstacle_gap = std::numeric_limits<double>::infinity();
  std::size_t obstacle = 0;
  for (std::size_t o = 0; o < t.obstacles.size(); ++o) {
    const double gap = sim::nearest_surface(t.obstacles[o], robot.position).distance_m - robot.radius_m;
    if (gap < obstacle_gap) obstacle_gap = gap, obstacle = o;
  }
  if (obstacle_gap < nearest) {
    return fmt::format("collision: the robot touched obstacles[{}] at {}", obstacle, when);
  }
  std::string text = touched.rfind("pedestrian", 0) == 0
                         ? fmt::format("collision: {} touched the robot at {}", touched, when)
                         : fmt::format("collision: the robot touched {} at {}", touched, when);
  if (!t.obstacles.empty()) text += fmt::format(", {:.2f} m from obstacles[{}]", obstacle_gap, obstacle);
  return text;
}

}  // namespace socnav::app
