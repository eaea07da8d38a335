#include "socnav/eval/trajectory_io.h"

#include <nlohmann/json.hpp>

#include "socnav/core/io.h"

namespace socnav::eval {

using nlohmann::ordered_json;

namespace {

ordered_json agent_list(const std::vector<sim::AgentState>& agents) {
  ordered_json list = ordered_json::array();
  for (const sim::AgentState& a : agents) {
    list.push_back({{"id", a.id},
                    {"kind", sim::to_string(a.kind)},
                    {"radius_m", a.radius_m},
                    {"preferred_speed_mps", a.preferred_speed_mps},
                    {"group", a.group >= 0 ? ordered_json(a.group) : ordered_json(nullptr)}});
  }
  return list;
}

ordered_json state_list(const std::vector<sim::AgentState>& agents) {
  ordered_json list = ordered_json::array();
  for (const sim::AgentState& a : agents) {
    list.push_back({{"id", a.id},
                    {"x", a.position.x()},
                    {"y", a.position.y()},
                    {"vx", a.velocity.x()},
                    {"vy", a.velocity.y()},
                    {"heading", a.heading},
                    {"goal_x", a.goal.x()},
                    {"goal_y", a.goal.y()}});
  }
  return list;
}

}  // namespace

std::string trajectory_to_json(const sim::Trajectory& t) {
  ordered_json j;
  j["format"] = "socnav-trajectory";
  j["version"] = 1;
  j["scenario"] = t.scenario;
  j["seed"] = t.seed;
  j["dt_s"] = t.dt_s;
  j["platform"] = t.platform;
  j["agents"] = t.frames.empty() ? ordered_json::array() : agent_list(t.frames.front());
  ordered_json walls = ordered_json::array();
  for (const Segment& w : t.walls) walls.push_back({w.a.x(), w.a.y(), w.b.x(), w.b.y()});
  j["walls"] = walls;
  ordered_json steps = ordered_json::array();
  for (std::size_t k = 0; k < t.frames.size(); ++k) {
    steps.push_back({{"t_s", t.t_s[k]}, {"states", state_list(t.frames[k])}});
  }
  j["steps"] = std::move(steps);
  const sim::EpisodeSummary& s = t.summary;
  j["outcome"] = {{"result", sim::to_string(s.outcome)},
                  {"reached_goal", s.outcome == sim::EpisodeOutcome::ReachedGoal},
                  {"collisions", s.collisions},
                  {"travel_time_s", s.travel_time_s},
                  {"min_dist_m", s.min_dist_m}};
  return j.dump(1) + "\n";
}

void write_trajectory(const std::string& path, const sim::Trajectory& trajectory) {
  write_file_atomically(path, trajectory_to_json(trajectory));
}

}  // namespace socnav::eval
