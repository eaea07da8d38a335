#include "socnav/sim/world.h"

#include <cassert>
#include <cmath>
#include <limits>
#include <optional>

#include "body_contact.h"
#include "neighbour_grid.h"
#include "recorded_crowd.h"
#include "socnav/core/error.h"
#include "socnav/core/rng.h"
#include "socnav/sim/pedestrian_step.h"

namespace socnav::sim {
namespace {

constexpr double kGridCellM = 2.0;

double sample(Rng& rng, const Interval& i) { return rng.uniform(i.lo, i.hi); }

Vec2 sample_point(Rng& rng, const PointSampler& s) {
  const double x = sample(rng, s.x);
  return {x, sample(rng, s.y)};
}

struct Group {
  std::vector<int> members;
  double spacing_m = 0.0;
};

bool finite(const AgentState& a) {
  return std::isfinite(a.position.x()) && std::isfinite(a.position.y()) && std::isfinite(a.velocity.x()) &&
         std::isfinite(a.velocity.y()) && std::isfinite(a.heading);
}

}  // namespace

struct World::Impl {
  WorldSpec spec;
  SocialForceModel model;
  WorldState state;
  std::vector<Group> groups;
  // the force inputs of every agent, kept in step with `state` (and the grid over them)
  std::vector<Body> bodies;
  std::vector<Vec2> accelerations;
  NeighbourGrid grid;
  // state.obstacles, prepared for distance queries
  ObstacleField obstacle_field;
  // the scenario's recorded people, if it has any
  std::optional<RecordedCrowd> crowd;
  // which agents the body contact may push, and its scratch space
  std::vector<char> movable;
  ContactScratch contact_scratch;

  // the scenario's limit stretched for the platform's speed
  double timeout_s;

  explicit Impl(WorldSpec s) : spec(std::move(s)), model(spec.sim.social_force), timeout_s(episode_timeout_s(spec)) {}

  std::size_t agent_count() const { return state.agents.size(); }

  /// Brings `bodies` in step with `state`; facings (the heading's unit vectors) are
  /// recomputed from the heading only where `recompute_facing` is set, since the motion
  /// update already knows them.
  void refresh_bodies(bool recompute_facing) {
    for (std::size_t i = 0; i < agent_count(); ++i) {
      const AgentState& a = state.agents[i];
      Body& b = bodies[i];
      b.position = a.position;
      b.velocity = a.velocity;
      b.heading = a.heading;
      if (recompute_facing) b.facing = unit_from_angle(a.heading);
    }
    if (agent_count() > kPlainLoopAgents) {
      grid.build(bodies, kGridCellM, in_scene);
    }
  }

  bool force_driven(std::size_t i) const { return !crowd || crowd->force_driven(i); }

  /// Pedestrians pushed out of whatever they overlap, after the substep's contacts with the
  /// robot were counted. Where a contact ends the episode, its last frame keeps the robot's
  /// overlap as it happened.
  void keep_bodies_apart() {
    const BodyContact& contact = spec.sim.dynamics.contact;
    if (!contact.enabled) return;
    for (std::size_t i = 1; i < agent_count(); ++i) movable[i] = force_driven(i);
    const bool robot_takes_part = spec.sim.episode.on_collision == CollisionPolicy::Count;
    separate_bodies(state.agents, movable, robot_takes_part, spec.scenario.walls, obstacle_field, contact,
                    contact_scratch);
  }

  Vec2 social_force_on(std::size_t i) const {
    Vec2 sum = Vec2::Zero();
    const Body& self = bodies[i];
    auto add = [&](int j, const Body& other) {
      if (std::size_t(j) != i) sum += model.pair_force(self, other);
    };
    if (agent_count() > kPlainLoopAgents) {
      Vec2 lo, hi;
      model.perception_box(self, lo, hi);
      grid.for_each_in_box(lo, hi, add);
    } else {
      for (std::size_t j = 0; j < agent_count(); ++j) add(int(j), bodies[j]);
    }
    return sum;
  }

  Vec2 group_force_on(std::size_t i) const {
    const AgentState& a = state.agents[i];
    if (a.group < 0) return Vec2::Zero();
    const Group& g = groups[a.group];
    const GroupDynamics& gd = spec.sim.groups;
    Vec2 centre = Vec2::Zero();
    for (int m : g.members) centre += bodies[m].position;
    centre /= double(g.members.size());
    Vec2 force = Vec2::Zero();
    // coherence: back toward the centre when beyond the formation's half-width
    const double threshold = 0.5 * double(g.members.size() - 1) * g.spacing_m;
    const Vec2 to_centre = centre - a.position;
    const double dist = to_centre.norm();
    if (dist > threshold) force += gd.k_coherence * std::min(1.0, (dist - threshold) / gd.ramp_m) * (to_centre / dist);
    // repulsion: keep the formation's spacing
    for (int m : g.members) {
      if (std::size_t(m) == i) continue;
      const Vec2 away = a.position - bodies[m].position;
      const double d = away.norm();
      if (d < g.spacing_m && d > 1e-9) {
        force += gd.k_repulsion * std::min(1.0, (g.spacing_m - d) / gd.ramp_m) * (away / d);
      }
    }
    return force;
  }

  Vec2 acceleration_of(std::size_t i) const {
    const AgentState& a = state.agents[i];
    const PedestrianDynamics& d = spec.sim.dynamics;
    Vec2 acc = d.k_soc * social_force_on(i) +
               d.k_des * SocialForceModel::desired_force(a.position, a.goal, a.preferred_speed_mps);
    if (d.k_obs > 0.0) acc += d.k_obs * obstacle_force(a.position, a.radius_m, spec.scenario.walls, d.obstacle);
    if (!obstacle_field.empty() && d.static_obstacles.k > 0.0) {
      acc += d.static_obstacles.k * static_obstacle_force(a.position, a.radius_m, unit_or_zero(a.goal - a.position),
                                                          obstacle_field, d.static_obstacles,
                                                          spec.sim.social_force.dodge_right);
    }
    return acc + group_force_on(i);
  }

  void move_robot(double v_des, double omega_des, double dt) {
    const PlatformSpec& p = spec.platform;
    WorldState& s = state;
    s.robot_speed_mps += std::clamp(v_des - s.robot_speed_mps, -p.max_accel_mps2 * dt, p.max_accel_mps2 * dt);
    s.robot_turn_rate_rps +=
        std::clamp(omega_des - s.robot_turn_rate_rps, -p.max_angular_accel_rps2 * dt, p.max_angular_accel_rps2 * dt);
    AgentState& r = s.agents[0];
    r.heading = wrap_angle(r.heading + s.robot_turn_rate_rps * dt);
    bodies[0].facing = unit_from_angle(r.heading);
    r.velocity = s.robot_speed_mps * bodies[0].facing;
    r.position += r.velocity * dt;
  }

  /// Collisions, closest approach and the goal, after every substep (before `bodies`
  /// moves on). Distances to pedestrians are the closest approach along the substep's
  /// relative motion, so a fast pass cannot slip between two updates.
  void check_episode() {
    WorldState& s = state;
    const AgentState& r = s.agents[0];
    bool contact = false;
    for (std::size_t i = 1; i < agent_count(); ++i) {
      if (offstage(s.agents[i])) continue;
      const Segment relative{bodies[i].position - bodies[0].position, s.agents[i].position - r.position};
      const double d = distance_to(relative, Vec2::Zero());
      s.min_dist_m = std::min(s.min_dist_m, d);
      contact = contact || d < r.radius_m + s.agents[i].radius_m;
    }
    for (const Segment& w : spec.scenario.walls) contact = contact || distance_to(w, r.position) < r.radius_m;
    const std::optional<SurfacePoint> touched = obstacle_field.nearest_within(r.position, r.radius_m);
    const bool obstacle_contact = touched && touched->distance_m < r.radius_m;
    contact = contact || obstacle_contact;
    if (contact && !s.in_contact) ++s.collisions;
    s.in_contact = contact;

    for (const AgentState& a : s.agents) {
      if (!finite(a)) {
        s.outcome = EpisodeOutcome::NumericalError;
        return;
      }
    }
    if (contact && spec.sim.episode.on_collision == CollisionPolicy::EndEpisode) {
      s.outcome = obstacle_contact ? EpisodeOutcome::ObstacleCollision : EpisodeOutcome::Collision;
    } else if ((r.goal - r.position).norm() <= spec.sim.episode.goal_radius_m) {
      s.outcome = EpisodeOutcome::ReachedGoal;
    }
  }

  void place_agents(Rng& rng);
  void place_obstacles(Rng& rng);
  void initialise_episode();
};

void World::Impl::place_agents(Rng& rng) {
  const ScenarioSpec& sc = spec.scenario;
  std::size_t next = 0;
  auto place = [&](AgentKind kind, const Vec2& pos, double heading, const Vec2& goal, double speed, double radius,
                   int group) {
    AgentState& a = state.agents[next];
    a.id = int(next++);
    a.kind = kind;
    a.position = pos;
    a.heading = wrap_angle(heading);
    a.velocity = kind == AgentKind::Robot ? Vec2::Zero() : Vec2(speed * unit_from_angle(heading));
    a.goal = goal;
    a.start = pos;
    a.radius_m = radius;
    a.preferred_speed_mps = kind == AgentKind::Robot ? spec.platform.max_speed_mps : speed;
    a.group = group;
  };

  const Vec2 robot_start(sample(rng, sc.robot.start.x), sample(rng, sc.robot.start.y));
  const double robot_heading = deg_to_rad(sample(rng, sc.robot.start.heading_deg));
  place(AgentKind::Robot, robot_start, robot_heading, sample_point(rng, sc.robot.goal), 0.0, spec.platform.radius_m,
        -1);
  for (const PedestrianSpawn& p : sc.pedestrians) {
    const Vec2 pos(sample(rng, p.start.x), sample(rng, p.start.y));
    const double heading = deg_to_rad(sample(rng, p.start.heading_deg));
    const Vec2 goal = sample_point(rng, p.goal);
    place(AgentKind::Pedestrian, pos, heading, goal, sample(rng, p.speed_mps), p.radius_m, -1);
  }
  for (std::size_t g = 0; g < sc.groups.size(); ++g) {
    const GroupSpawn& spawn = sc.groups[g];
    const Vec2 centre(sample(rng, spawn.start.x), sample(rng, spawn.start.y));
    const double heading = deg_to_rad(sample(rng, spawn.start.heading_deg));
    const Vec2 goal = sample_point(rng, spawn.goal);
    const double spacing = sample(rng, spawn.spacing_m);
    const double speed = sample(rng, spawn.speed_mps);
    // members stand on a line across the walking direction and keep their slot to the goal
    const Vec2 across = perp_left(unit_or_zero(goal - centre));
    groups[g].spacing_m = spacing;
    for (int m = 0; m < spawn.size; ++m) {
      const double slot = (m - 0.5 * (spawn.size - 1)) * spacing;
      place(AgentKind::Pedestrian, centre + slot * across, heading, goal + slot * across, speed, spawn.radius_m,
            int(g));
    }
  }
  assert(next == agent_count() - (crowd ? crowd->slots() : 0));
}

void World::Impl::place_obstacles(Rng& rng) {
  const std::vector<ObstacleSpawn>& spawns = spec.scenario.obstacles;
  for (std::size_t k = 0; k < spawns.size(); ++k) {
    const ObstacleSpawn& spawn = spawns[k];
    Obstacle& o = state.obstacles[k];
    o.shape = spawn.shape;
    o.centre = sample_point(rng, spawn.centre);
    o.height_m = spawn.height_m;
    if (spawn.shape == ObstacleShape::Box) {
      const double size_x = sample(rng, spawn.size_x_m);
      o.half_size_m = 0.5 * Vec2(size_x, sample(rng, spawn.size_y_m));
      o.yaw_rad = wrap_angle(deg_to_rad(sample(rng, spawn.yaw_deg)));
    } else {
      o.radius_m = sample(rng, spawn.radius_m);
    }
  }
}

void World::Impl::initialise_episode() {
  state.t_s = 0.0;
  state.step = 0;
  state.robot_speed_mps = 0.0;
  state.robot_turn_rate_rps = 0.0;
  state.outcome = EpisodeOutcome::Running;
  state.collisions = 0;
  state.in_contact = false;
  state.min_dist_m = std::numeric_limits<double>::infinity();
  state.travel_time_s = 0.0;
  check_episode();
}

World::World(WorldSpec spec) : impl_(std::make_unique<Impl>(std::move(spec))) {
  const ScenarioSpec& sc = impl_->spec.scenario;
  std::size_t count = 1 + sc.pedestrians.size();
  impl_->groups.resize(sc.groups.size());
  for (std::size_t g = 0; g < sc.groups.size(); ++g) {
    for (int m = 0; m < sc.groups[g].size; ++m) impl_->groups[g].members.push_back(int(count++));
  }
  if (sc.crowd) {
    impl_->crowd.emplace(*sc.crowd, impl_->timeout_s, count);
    count += impl_->crowd->slots();
  }
  impl_->state.agents.resize(count);
  impl_->state.obstacles.resize(sc.obstacles.size());
  impl_->bodies.resize(count);
  impl_->accelerations.resize(count);
  impl_->movable.resize(count);
  reset(sc.test_seeds.empty() ? 0 : sc.test_seeds.front());
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

const WorldState& World::reset(std::uint64_t seed) {
  Rng rng(seed);
  impl_->place_agents(rng);
  impl_->place_obstacles(rng);
  if (impl_->crowd) impl_->crowd->reset(rng, impl_->state.robot(), impl_->state.agents);
  impl_->obstacle_field.assign(impl_->state.obstacles);
  // recorded people may stand inside each other where the recording has them
  impl_->keep_bodies_apart();
  impl_->refresh_bodies(true);
  impl_->initialise_episode();
  return impl_->state;
}

DriveCommand platform_controller(const VelocityCommand& command, const PlatformSpec& platform) {
  // point at the commanded direction, slow down while turning
  const Vec2 u(command.forward_mps, command.left_mps);
  const double u_norm = std::isfinite(u.norm()) ? u.norm() : 0.0;
  const double heading_error = u_norm > 1e-9 ? std::atan2(u.y(), u.x()) : 0.0;
  return {
      std::clamp(u_norm * std::max(0.0, std::cos(heading_error)), 0.0, platform.max_speed_mps),
      std::clamp(platform.heading_gain_per_s * heading_error, -platform.max_turn_rate_rps, platform.max_turn_rate_rps)};
}

const WorldState& World::step(const VelocityCommand& command) {
  return step_drive(platform_controller(command, impl_->spec.platform));
}

const WorldState& World::step_drive(const DriveCommand& drive) {
  Impl& w = *impl_;
  WorldState& s = w.state;
  if (s.done()) return s;
  const SimConfig& cfg = w.spec.sim;
  const double dt = cfg.integration_dt_s();
  const PlatformSpec& p = w.spec.platform;
  const auto limited = [](double v, double limit) { return std::isfinite(v) ? std::clamp(v, -limit, limit) : 0.0; };
  const double speed_mps = limited(drive.speed_mps, p.max_speed_mps);
  const double turn_rate_rps = limited(drive.turn_rate_rps, p.max_turn_rate_rps);

  for (int k = 0; k < cfg.substeps && !s.done(); ++k) {
    // forces from the state at the start of the substep (bodies), then move everyone
    for (std::size_t i = 1; i < w.agent_count(); ++i) {
      if (w.force_driven(i)) w.accelerations[i] = w.acceleration_of(i);
    }
    for (std::size_t i = 1; i < w.agent_count(); ++i) {
      if (!w.force_driven(i)) continue;
      move_pedestrian(s.agents[i], w.bodies[i].facing, w.accelerations[i], cfg.dynamics, dt);
      if (!w.crowd || !w.crowd->recorded(i)) turn_back_at_goal(s.agents[i], cfg.dynamics.target_switch_radius_m);
    }
    w.move_robot(speed_mps, turn_rate_rps, dt);
    s.t_s += dt;
    if (w.crowd) w.crowd->advance(s.t_s, cfg.dynamics.target_switch_radius_m, s.agents, w.bodies);
    w.check_episode();
    w.keep_bodies_apart();
    w.refresh_bodies(false);
  }
  ++s.step;
  if (!s.done() && s.t_s >= w.timeout_s - 1e-9) s.outcome = EpisodeOutcome::Timeout;
  if (s.done()) s.travel_time_s = s.t_s;
  return s;
}

const WorldState& World::state() const { return impl_->state; }
const WorldSpec& World::spec() const { return impl_->spec; }
const SocialForceModel& World::model() const { return impl_->model; }

Vec2 World::pedestrian_acceleration(std::size_t index) const {
  assert(index < impl_->agent_count());
  return impl_->acceleration_of(index);
}

Vec2 World::social_force_velocity(std::size_t index) const {
  const Impl& w = *impl_;
  const AgentState& a = w.state.agents[index];
  const Vec2 acc = w.acceleration_of(index);
  Vec2 v = a.velocity;
  for (int k = 0; k < w.spec.sim.substeps; ++k) {
    v = integrate_velocity(v, acc, a.preferred_speed_mps, w.spec.sim.dynamics.velocity_retention,
                           w.spec.sim.integration_dt_s());
  }
  return v;
}

double World::deepest_body_overlap_m() const {
  const Impl& w = *impl_;
  const std::vector<AgentState>& agents = w.state.agents;
  const auto counts = [&](std::size_t i) { return i > 0 && !offstage(agents[i]) && w.force_driven(i); };
  double deepest = 0.0;
  for (std::size_t i = 1; i < agents.size(); ++i) {
    if (offstage(agents[i])) continue;
    for (std::size_t j = i + 1; j < agents.size(); ++j) {
      if (offstage(agents[j]) || !(counts(i) || counts(j))) continue;
      deepest =
          std::max(deepest, agents[i].radius_m + agents[j].radius_m - (agents[i].position - agents[j].position).norm());
    }
    if (!counts(i)) continue;
    for (const Segment& wall : w.spec.scenario.walls) {
      deepest = std::max(deepest, agents[i].radius_m - distance_to(wall, agents[i].position));
    }
    if (const auto s = w.obstacle_field.nearest_within(agents[i].position, agents[i].radius_m)) {
      deepest = std::max(deepest, agents[i].radius_m - s->distance_m);
    }
  }
  return deepest;
}

void World::set_agents(const std::vector<AgentState>& agents) {
  Impl& w = *impl_;
  if (agents.size() != w.agent_count()) {
    throw Error("set_agents: expected " + std::to_string(w.agent_count()) + " agents, got " +
                std::to_string(agents.size()));
  }
  w.state.agents = agents;
  w.refresh_bodies(true);
  w.initialise_episode();
  w.state.robot_speed_mps = agents[0].velocity.norm();
}

const char* to_string(EpisodeOutcome outcome) {
  switch (outcome) {
    case EpisodeOutcome::Running:
      return "running";
    case EpisodeOutcome::ReachedGoal:
      return "reached_goal";
    case EpisodeOutcome::Timeout:
      return "timeout";
    case EpisodeOutcome::Collision:
      return "collision";
    case EpisodeOutcome::ObstacleCollision:
      return "obstacle_collision";
    case EpisodeOutcome::NumericalError:
      return "numerical_error";
  }
  return "unknown";
}

const char* to_string(AgentKind kind) { return kind == AgentKind::Robot ? "robot" : "pedestrian"; }

}  // namespace socnav::sim
