#include "socnav/eval/trajectory_io.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "socnav/core/error.h"
#include "socnav/core/io.h"
#include "socnav/core/json.h"
#include "socnav/core/text.h"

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

ordered_json obstacle_list(const std::vector<sim::Obstacle>& obstacles) {
  ordered_json list = ordered_json::array();
  for (const sim::Obstacle& o : obstacles) {
    ordered_json j = {{"shape", sim::to_string(o.shape)}, {"x", o.centre.x()}, {"y", o.centre.y()}};
    if (o.shape == sim::ObstacleShape::Box) {
      j["half_x_m"] = o.half_size_m.x();
      j["half_y_m"] = o.half_size_m.y();
      j["yaw_rad"] = o.yaw_rad;
    } else {
      j["radius_m"] = o.radius_m;
    }
    j["height_m"] = o.height_m;
    list.push_back(std::move(j));
  }
  return list;
}

}  // namespace

std::string trajectory_to_json(const sim::Trajectory& t) {
  ordered_json j;
  j["format"] = "socnav-trajectory";
  j["version"] = 2;
  j["scenario"] = t.scenario;
  j["seed"] = t.seed;
  j["dt_s"] = t.dt_s;
  j["platform"] = t.platform;
  j["agents"] = t.frames.empty() ? ordered_json::array() : agent_list(t.frames.front());
  ordered_json walls = ordered_json::array();
  for (const Segment& w : t.walls) walls.push_back({w.a.x(), w.a.y(), w.b.x(), w.b.y()});
  j["walls"] = walls;
  if (!t.obstacles.empty()) j["obstacles"] = obstacle_list(t.obstacles);
  ordered_json steps = ordered_json::array();
  for (std::size_t k = 0; k < t.frames.size(); ++k) {
    ordered_json step = {{"t_s", t.t_s[k]}, {"states", state_list(t.frames[k])}};
    if (k < t.actions.size()) {
      step["action"] = t.actions[k];
      step["expert_action"] = t.expert_actions.at(k);
    }
    steps.push_back(std::move(step));
  }
  j["steps"] = std::move(steps);
  const sim::EpisodeSummary& s = t.summary;
  j["outcome"] = {{"result", sim::to_string(s.outcome)},
                  {"reached_goal", s.outcome == sim::EpisodeOutcome::ReachedGoal},
                  {"collisions", s.collisions},
                  {"travel_time_s", s.travel_time_s},
                  {"min_dist_m", s.min_dist_m}};
  return j.dump() + "\n";
}

void write_trajectory(const std::string& path, const sim::Trajectory& trajectory) {
  write_file_atomically(path, trajectory_to_json(trajectory));
}

namespace {

// bounds far above any recording (an hour of 0.1 s steps, a crowd of a thousand), so that
// nothing is sized from an unchecked value
constexpr std::size_t kMaxAgents = 1000;
constexpr std::size_t kMaxSteps = 36000;
constexpr std::uint64_t kMaxTrajectoryBytes = 512ull << 20;
constexpr std::size_t kMaxWalls = 10000;
// the bounds a scenario file allows (sim/config_io.cpp), and sizes and speeds well beyond any body's
constexpr double kMaxCoordinate_m = 1e6, kMaxSize_m = 1e3, kMaxSpeed_mps = 1e3;

/// Reads the values of one trajectory file, each error naming where it is.
class TrajectoryParser {
 public:
  explicit TrajectoryParser(const std::string& path) : path_(path) {}

  /// `where` is a path into the file ("steps[3].states[1]"), empty for its top level.
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw Error(path_ + ": " + (where.empty() ? "" : where + ": ") + what);
  }
  static std::string at(const std::string& where, const char* key) { return where.empty() ? key : where + "." + key; }

  const nlohmann::json& member(const nlohmann::json& object, const char* key, const std::string& where) const {
    if (!object.is_object()) fail(where, "is not an object");
    const auto it = object.find(key);
    if (it == object.end()) fail(where, std::string("has no '") + key + "'");
    return *it;
  }
  double number(const nlohmann::json& object, const char* key, const std::string& where) const {
    const nlohmann::json& v = member(object, key, where);
    if (!v.is_number() || !std::isfinite(v.get<double>())) fail(at(where, key), "is not a finite number");
    return v.get<double>();
  }
  /// A number in [lo, hi]: a size or a place a world can have, not merely a finite one.
  double within(const nlohmann::json& object, const char* key, const std::string& where, double lo, double hi) const {
    const double v = number(object, key, where);
    if (v < lo || v > hi)
      fail(at(where, key), "is " + exact_number(v) + ", outside [" + exact_number(lo) + ", " + exact_number(hi) + "]");
    return v;
  }
  /// A whole number in [lo, hi] (an id, an index, a count: no int is made from 1e300).
  int whole(const nlohmann::json& object, const char* key, const std::string& where, int lo, int hi) const {
    const double v = number(object, key, where);
    if (v != std::floor(v) || v < lo || v > hi) {
      fail(at(where, key), "is not a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return int(v);
  }
  const nlohmann::json& list(const nlohmann::json& object, const char* key, const std::string& where,
                             std::size_t max_items) const {
    const nlohmann::json& v = member(object, key, where);
    if (!v.is_array()) fail(at(where, key), "is not a list");
    if (v.size() > max_items) {
      fail(at(where, key), "has " + std::to_string(v.size()) + " items, more than " + std::to_string(max_items));
    }
    return v;
  }
  std::array<double, 2> pair(const nlohmann::json& object, const char* key, const std::string& where) const {
    const nlohmann::json& v = list(object, key, where, 2);
    if (v.size() != 2 || !v[0].is_number() || !v[1].is_number() || !std::isfinite(v[0].get<double>()) ||
        !std::isfinite(v[1].get<double>())) {
      fail(at(where, key), "is not two finite numbers");
    }
    return {v[0].get<double>(), v[1].get<double>()};
  }
  std::string text(const nlohmann::json& object, const char* key, const std::string& where) const {
    const nlohmann::json& v = member(object, key, where);
    if (!v.is_string()) fail(at(where, key), "is not a string");
    return v.get<std::string>();
  }

 private:
  std::string path_;
};

sim::AgentKind agent_kind(const TrajectoryParser& p, const std::string& kind, const std::string& where) {
  for (const sim::AgentKind k : {sim::AgentKind::Robot, sim::AgentKind::Pedestrian}) {
    if (kind == sim::to_string(k)) return k;
  }
  p.fail(where + ".kind", "'" + kind + "' is neither robot nor pedestrian");
}

sim::EpisodeOutcome episode_outcome(const TrajectoryParser& p, const std::string& result) {
  for (const sim::EpisodeOutcome o :
       {sim::EpisodeOutcome::Running, sim::EpisodeOutcome::ReachedGoal, sim::EpisodeOutcome::Timeout,
        sim::EpisodeOutcome::Collision, sim::EpisodeOutcome::ObstacleCollision, sim::EpisodeOutcome::NumericalError}) {
    if (result == sim::to_string(o)) return o;
  }
  p.fail("outcome.result", "'" + result + "' is not an outcome");
}

std::vector<sim::AgentState> agents_of(const TrajectoryParser& p, const nlohmann::json& j) {
  std::vector<sim::AgentState> agents;
  const nlohmann::json& list = p.list(j, "agents", "", kMaxAgents);
  if (list.empty() || !list[0].is_object() || p.text(list[0], "kind", "agents[0]") != "robot") {
    p.fail("agents", "does not start with the robot");
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = "agents[" + std::to_string(i) + "]";
    sim::AgentState a;
    a.id = p.whole(list[i], "id", where, 0, int(kMaxAgents));
    if (a.id != int(i)) p.fail(where + ".id", "is " + std::to_string(a.id) + ", not its index");
    a.kind = agent_kind(p, p.text(list[i], "kind", where), where);
    a.radius_m = p.within(list[i], "radius_m", where, 0.01, 10.0);
    a.preferred_speed_mps = p.within(list[i], "preferred_speed_mps", where, 0.0, kMaxSpeed_mps);
    const nlohmann::json& group = p.member(list[i], "group", where);
    a.group = group.is_null() ? -1 : p.whole(list[i], "group", where, 0, int(kMaxAgents));
    agents.push_back(a);
  }
  return agents;
}

std::vector<sim::Obstacle> obstacles_of(const TrajectoryParser& p, const nlohmann::json& j) {
  std::vector<sim::Obstacle> obstacles;
  const nlohmann::json& list = p.list(j, "obstacles", "", 100000);
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string at = "obstacles[" + std::to_string(k) + "]";
    sim::Obstacle o;
    const std::string shape = p.text(list[k], "shape", at);
    if (shape != "box" && shape != "cylinder") p.fail(at + ".shape", "'" + shape + "' is neither box nor cylinder");
    o.shape = shape == "box" ? sim::ObstacleShape::Box : sim::ObstacleShape::Cylinder;
    o.centre = {p.within(list[k], "x", at, -kMaxCoordinate_m, kMaxCoordinate_m),
                p.within(list[k], "y", at, -kMaxCoordinate_m, kMaxCoordinate_m)};
    const auto positive = [&](const char* key) {
      const double v = p.within(list[k], key, at, 0.0, kMaxSize_m);
      if (!(v > 0.0)) p.fail(at + "." + key, "is not positive");
      return v;
    };
    if (o.shape == sim::ObstacleShape::Box) {
      o.half_size_m = {positive("half_x_m"), positive("half_y_m")};
      o.yaw_rad = p.number(list[k], "yaw_rad", at);
    } else {
      o.radius_m = positive("radius_m");
    }
    o.height_m = positive("height_m");
    obstacles.push_back(o);
  }
  return obstacles;
}

/// Step `k`'s states into `frame` (a copy of the agents, positions and goals filled in).
void read_states(const TrajectoryParser& p, const nlohmann::json& step, const std::string& where,
                 std::vector<sim::AgentState>& frame) {
  const nlohmann::json& states = p.list(step, "states", where, kMaxAgents);
  if (states.size() != frame.size()) {
    p.fail(where + ".states",
           "has " + std::to_string(states.size()) + " agents, the file " + std::to_string(frame.size()));
  }
  for (std::size_t i = 0; i < states.size(); ++i) {
    const std::string at = where + ".states[" + std::to_string(i) + "]";
    sim::AgentState& a = frame[i];
    if (p.number(states[i], "id", at) != a.id) p.fail(at + ".id", "is not agent " + std::to_string(a.id) + "'s");
    const auto place = [&](const char* key) {
      return p.within(states[i], key, at, -kMaxCoordinate_m, kMaxCoordinate_m);
    };
    const auto speed = [&](const char* key) { return p.within(states[i], key, at, -kMaxSpeed_mps, kMaxSpeed_mps); };
    // a recorded person waiting outside the scene stands at their offstage position
    const Vec2 written(p.number(states[i], "x", at), p.number(states[i], "y", at));
    a.position = written == sim::offstage_position(i) ? written : Vec2(place("x"), place("y"));
    a.velocity = {speed("vx"), speed("vy")};
    a.heading = p.number(states[i], "heading", at);
    a.goal = {place("goal_x"), place("goal_y")};
  }
}

}  // namespace

sim::Trajectory trajectory_from_json(const std::string& text, const std::string& path) {
  const nlohmann::json j = parse_json(text, path, "trajectory file");
  const TrajectoryParser p(path);
  const auto format = j.is_object() ? j.find("format") : j.end();
  if (!j.is_object() || format == j.end() || *format != "socnav-trajectory")
    p.fail("", "is not a trajectory file (format socnav-trajectory)");
  const double version = p.number(j, "version", "");
  if (version != 1 && version != 2) p.fail("version", "is " + exact_number(version) + "; this socnav reads 1 and 2");
  sim::Trajectory t;
  t.scenario = p.text(j, "scenario", "");
  const nlohmann::json& seed = p.member(j, "seed", "");
  if (!seed.is_number_unsigned()) p.fail("seed", "is not a whole number >= 0");
  t.seed = seed.get<std::uint64_t>();
  t.dt_s = p.number(j, "dt_s", "");
  if (!(t.dt_s > 0)) p.fail("dt_s", "is not positive");
  t.platform = p.text(j, "platform", "");
  const nlohmann::json& walls = p.list(j, "walls", "", kMaxWalls);
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const nlohmann::json& w = walls[k];
    if (!w.is_array() || w.size() != 4 || !std::all_of(w.begin(), w.end(), [](const nlohmann::json& v) {
          return v.is_number() && std::abs(v.get<double>()) <= kMaxCoordinate_m;
        })) {
      p.fail("walls[" + std::to_string(k) + "]", "is not four numbers within +-" + exact_number(kMaxCoordinate_m));
    }
    const Segment s{{w[0].get<double>(), w[1].get<double>()}, {w[2].get<double>(), w[3].get<double>()}};
    if ((s.b - s.a).norm() < 1e-9) p.fail("walls[" + std::to_string(k) + "]", "has zero length");
    t.walls.push_back(s);
  }
  if (j.contains("obstacles")) t.obstacles = obstacles_of(p, j);
  std::vector<sim::AgentState> frame = agents_of(p, j);
  const nlohmann::json& steps = p.list(j, "steps", "", kMaxSteps + 1);
  if (steps.empty()) p.fail("steps", "is empty");
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const std::string where = "steps[" + std::to_string(k) + "]";
    t.t_s.push_back(p.number(steps[k], "t_s", where));
    read_states(p, steps[k], where, frame);
    t.frames.push_back(frame);
    if (steps[k].contains("action")) {
      if (t.actions.size() != k) p.fail(where, "has an action where the steps before it have none");
      t.actions.push_back(p.pair(steps[k], "action", where));
      t.expert_actions.push_back(p.pair(steps[k], "expert_action", where));
    }
  }
  if (!t.actions.empty() && t.actions.size() + 1 != t.frames.size()) {
    p.fail("steps", "has actions in " + std::to_string(t.actions.size()) + " of its " +
                        std::to_string(t.frames.size() - 1) + " steps");
  }
  const nlohmann::json& outcome = p.member(j, "outcome", "");
  t.summary.outcome = episode_outcome(p, p.text(outcome, "result", "outcome"));
  t.summary.collisions = p.whole(outcome, "collisions", "outcome", 0, int(kMaxSteps));
  t.summary.travel_time_s = p.number(outcome, "travel_time_s", "outcome");
  // null where nobody came near (JSON has no infinity)
  const auto min_dist = outcome.find("min_dist_m");
  t.summary.min_dist_m = min_dist != outcome.end() && min_dist->is_null() ? std::numeric_limits<double>::infinity()
                                                                          : p.number(outcome, "min_dist_m", "outcome");
  t.summary.steps = int(t.frames.size()) - 1;
  return t;
}

sim::Trajectory read_trajectory(const std::string& path) {
  return trajectory_from_json(read_file(path, kMaxTrajectoryBytes), path);
}

}  // namespace socnav::eval
