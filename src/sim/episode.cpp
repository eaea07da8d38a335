#include "socnav/sim/episode.h"

#include <cmath>
#include <cstdio>

#include "socnav/core/error.h"

namespace socnav::sim {
namespace {

std::string metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

bool finite(const AgentState& a) {
  return std::isfinite(a.position.x()) && std::isfinite(a.position.y()) && std::isfinite(a.velocity.x()) &&
         std::isfinite(a.velocity.y()) && std::isfinite(a.heading) && std::isfinite(a.goal.x()) &&
         std::isfinite(a.goal.y());
}

/// The scenario entry that placed pedestrian `id`: ids follow `pedestrians`, then `groups`.
std::string spawn_key(const ScenarioSpec& sc, int id) {
  std::size_t index = std::size_t(id - 1);
  if (index < sc.pedestrians.size()) return "pedestrians[" + std::to_string(index) + "]";
  index -= sc.pedestrians.size();
  for (std::size_t g = 0; g < sc.groups.size(); ++g) {
    if (index < std::size_t(sc.groups[g].size)) return "groups[" + std::to_string(g) + "]";
    index -= std::size_t(sc.groups[g].size);
  }
  return "pedestrians";
}

/// Which agent's start or goal an obstacle covers: within the agent's radius of its
/// outline, where the robot would start in contact or could never reach its goal, and a
/// pedestrian would start inside it or push against it forever.
std::string obstacle_problem(const WorldState& s, const ScenarioSpec& sc) {
  for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
    const Obstacle& o = s.obstacles[k];
    for (const AgentState& a : s.agents) {
      const bool robot = a.kind == AgentKind::Robot;
      const std::string who = robot ? "the robot's" : "pedestrian " + std::to_string(a.id) + "'s";
      const std::string key = robot ? "robot" : spawn_key(sc, a.id);
      const std::pair<Vec2, const char*> places[] = {{a.position, "start"}, {a.goal, "goal"}};
      for (const auto& [point, what] : places) {
        const double d = nearest_surface(o, point).distance_m;
        if (d >= a.radius_m) continue;
        return "obstacles[" + std::to_string(k) + "] (a " + to_string(o.shape) + ") covers " + who + " " + what + " (" +
               metres(d) + " m from its outline, radius " + metres(a.radius_m) + " m); check obstacles[" +
               std::to_string(k) + "] and " + key + "." + what + " in the scenario";
      }
    }
  }
  return "";
}

/// Why the start would end the episode at step 0 ("reason; check keys"), or "" when it would not.
/// The tests mirror `World`'s own episode rules: contact below the sum of radii, goal within its radius.
std::string start_problem(const World& world) {
  const WorldState& s = world.state();
  const ScenarioSpec& sc = world.spec().scenario;
  for (const AgentState& a : s.agents) {
    if (!finite(a)) {
      const std::string who = a.kind == AgentKind::Robot ? "the robot" : "pedestrian " + std::to_string(a.id);
      return who + " starts with a non-finite position, velocity, heading or goal; check the scenario's numbers";
    }
  }
  const AgentState& r = s.robot();
  for (std::size_t i = 1; i < s.agents.size(); ++i) {
    const AgentState& p = s.agents[i];
    const double d = (p.position - r.position).norm();
    if (d < r.radius_m + p.radius_m) {
      return "the robot starts touching pedestrian " + std::to_string(p.id) + " (centres " + metres(d) +
             " m apart, contact below " + metres(r.radius_m + p.radius_m) + " m); check robot.start and " +
             spawn_key(sc, p.id) + ".start in the scenario";
    }
  }
  for (std::size_t w = 0; w < sc.walls.size(); ++w) {
    const double d = distance_to(sc.walls[w], r.position);
    if (d < r.radius_m) {
      return "the robot starts touching wall " + std::to_string(w) + " (" + metres(d) + " m from it, robot radius " +
             metres(r.radius_m) + " m); check robot.start and layout.walls[" + std::to_string(w) + "] in the scenario";
    }
  }
  const std::string obstacle = obstacle_problem(s, sc);
  if (!obstacle.empty()) return obstacle;
  const double to_goal = (r.goal - r.position).norm();
  const double goal_radius = world.spec().sim.episode.goal_radius_m;
  if (to_goal <= goal_radius) {
    return "the robot starts " + metres(to_goal) + " m from its goal (goal radius " + metres(goal_radius) +
           " m); check robot.start and robot.goal in the scenario";
  }
  if (s.done()) return std::string("the world reports ") + to_string(s.outcome);
  return "";
}

/// Throws when recording the episode could hold more agent-steps than the sim config allows.
void require_recordable(const World& world, std::uint64_t seed) {
  const WorldSpec& spec = world.spec();
  const double steps = std::ceil(episode_timeout_s(spec) / spec.sim.control_dt_s) + 1;
  const double agent_steps = steps * double(world.state().agents.size());
  const std::int64_t limit = spec.sim.episode.max_recorded_agent_steps;
  if (agent_steps <= double(limit)) return;
  char text[320];
  std::snprintf(text, sizeof text,
                "scenario '%s' seed %llu: recording its episode could take %.0f agent-steps (%zu agents, up to %.0f "
                "steps), about %.1f GB, more than the limit of %lld (sim config episode.max_recorded_agent_steps)",
                spec.scenario.name.c_str(), static_cast<unsigned long long>(seed), agent_steps,
                world.state().agents.size(), steps, agent_steps * 100 / 1e9, static_cast<long long>(limit));
  throw Error(text);
}

}  // namespace

void require_valid_start(const World& world, std::uint64_t seed) {
  const std::string problem = start_problem(world);
  if (problem.empty()) return;
  throw Error("scenario '" + world.spec().scenario.name + "' seed " + std::to_string(seed) +
              ": the episode would end at step 0: " + problem);
}

EpisodeSummary summarise(const WorldState& s) {
  return {s.outcome, s.collisions, s.done() ? s.travel_time_s : s.t_s, s.min_dist_m, s.step};
}

namespace {

void record_start(const World& world, std::uint64_t seed, Trajectory& trajectory) {
  require_recordable(world, seed);
  const WorldState& s = world.state();
  trajectory = Trajectory{};
  trajectory.scenario = world.spec().scenario.name;
  trajectory.seed = seed;
  trajectory.dt_s = world.spec().sim.control_dt_s;
  trajectory.platform = world.spec().platform.name;
  trajectory.walls = world.spec().scenario.walls;
  trajectory.obstacles = s.obstacles;
  trajectory.t_s.push_back(s.t_s);
  trajectory.frames.push_back(s.agents);
}

}  // namespace

const WorldState& start_episode(World& world, std::uint64_t seed, Trajectory* trajectory) {
  const WorldState& s = world.reset(seed);
  require_valid_start(world, seed);
  if (trajectory) record_start(world, seed, *trajectory);
  return s;
}

const WorldState& advance_episode(World& world, const VelocityCommand& command, Trajectory* trajectory) {
  const WorldState& s = world.step(command);
  if (trajectory) {
    trajectory->t_s.push_back(s.t_s);
    trajectory->frames.push_back(s.agents);
    if (s.done()) trajectory->summary = summarise(s);
  }
  return s;
}

EpisodeSummary run_episode(World& world, std::uint64_t seed, const Controller& controller, Trajectory* trajectory) {
  const WorldState* s = &start_episode(world, seed, trajectory);
  while (!s->done()) s = &advance_episode(world, controller(world), trajectory);
  const EpisodeSummary summary = summarise(*s);
  if (trajectory) trajectory->summary = summary;
  return summary;
}

Trajectory run_without_robot(World& world, std::uint64_t seed) {
  std::vector<AgentState> agents = world.reset(seed).agents;
  agents[0].position = offstage_position(0);
  agents[0].velocity = Vec2::Zero();
  world.set_agents(agents);
  Trajectory trajectory;
  record_start(world, seed, trajectory);
  const WorldState* s = &world.state();
  while (!s->done()) s = &advance_episode(world, VelocityCommand{}, &trajectory);
  trajectory.summary = summarise(*s);
  return trajectory;
}

}  // namespace socnav::sim
