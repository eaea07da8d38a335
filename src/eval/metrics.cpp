#include "socnav/eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include "crowd_effect.h"
#include "socnav/core/error.h"
#include "socnav/eval/free_path.h"

namespace socnav::eval {
namespace {

using Frame = std::vector<sim::AgentState>;

std::string episode_name(const sim::Trajectory& t) {
  return "trajectory of scenario '" + t.scenario + "' seed " + std::to_string(t.seed);
}

void check_shape(const sim::Trajectory& t) {
  if (t.frames.empty()) throw Error(episode_name(t) + ": no frame recorded");
  if (t.t_s.size() != t.frames.size()) {
    throw Error(episode_name(t) + ": " + std::to_string(t.t_s.size()) + " times for " +
                std::to_string(t.frames.size()) + " frames (must be equal)");
  }
  for (const Frame& f : t.frames) {
    if (f.size() != t.frames.front().size() || f.empty()) {
      throw Error(episode_name(t) + ": frames hold different numbers of agents (must be the same, robot first)");
    }
  }
  if (t.summary.outcome == sim::EpisodeOutcome::Running) {
    throw Error(episode_name(t) + ": the episode has not ended (outcome 'running'); evaluate finished episodes only");
  }
}

bool finite(const Frame& frame) {
  for (const sim::AgentState& a : frame) {
    if (!std::isfinite(a.position.x()) || !std::isfinite(a.position.y()) || !std::isfinite(a.velocity.x()) ||
        !std::isfinite(a.velocity.y()) || !std::isfinite(a.heading)) {
      return false;
    }
  }
  return true;
}

// frames before the first non-finite one: what the distances and times can use
std::size_t finite_prefix(const sim::Trajectory& t) {
  std::size_t n = 0;
  while (n < t.frames.size() && finite(t.frames[n])) ++n;
  return n;
}

// robot-to-pedestrian vector of pedestrian i in frame k
Vec2 relative(const Frame& frame, std::size_t i) { return frame[i].position - frame[0].position; }

// whether pedestrian i is in the scene at both ends of the step from frame k - 1 to k: a
// recorded person's step onto or off the stage is no motion through the scene
bool on_stage(const sim::Trajectory& t, std::size_t k, std::size_t i) {
  return !sim::offstage(t.frames[k - 1][i]) && !sim::offstage(t.frames[k][i]);
}

double min_centre_distance(const sim::Trajectory& t, std::size_t usable) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < t.frames.front().size(); ++i) {
    if (usable == 1 && !sim::offstage(t.frames[0][i])) best = std::min(best, relative(t.frames[0], i).norm());
    // closest approach along the straight relative motion of each step
    for (std::size_t k = 1; k < usable; ++k) {
      if (!on_stage(t, k, i)) continue;
      const Segment motion{relative(t.frames[k - 1], i), relative(t.frames[k], i)};
      best = std::min(best, distance_to(motion, Vec2::Zero()));
    }
  }
  return best;
}

// the part [s0, s1] of a step (s from 0 to 1) where |a + s b| < radius, or nothing
std::optional<std::pair<double, double>> inside_part(const Vec2& a, const Vec2& b, double radius) {
  const double bb = b.squaredNorm(), ab = a.dot(b), c = a.squaredNorm() - radius * radius;
  if (bb < 1e-18) return c < 0.0 ? std::optional(std::pair(0.0, 1.0)) : std::nullopt;
  const double disc = ab * ab - bb * c;
  if (disc <= 0.0) return std::nullopt;
  const double root = std::sqrt(disc);
  const double s0 = std::max(0.0, (-ab - root) / bb), s1 = std::min(1.0, (-ab + root) / bb);
  if (s1 <= s0) return std::nullopt;
  return std::pair(s0, s1);
}

// time during which some pedestrian's body is closer than `gap_m` to the robot's body
double time_within(const sim::Trajectory& t, std::size_t usable, double gap_m) {
  double total = 0.0;
  std::vector<std::pair<double, double>> parts;
  for (std::size_t k = 1; k < usable; ++k) {
    const Frame &f0 = t.frames[k - 1], &f1 = t.frames[k];
    parts.clear();
    for (std::size_t i = 1; i < f0.size(); ++i) {
      if (!on_stage(t, k, i)) continue;
      const Vec2 a = relative(f0, i);
      const auto part = inside_part(a, relative(f1, i) - a, gap_m + f0[0].radius_m + f0[i].radius_m);
      if (part) parts.push_back(*part);
    }
    // union of the pedestrians' parts, so two close pedestrians do not count twice
    std::sort(parts.begin(), parts.end());
    double covered = 0.0, end = 0.0;
    for (const auto& [s0, s1] : parts) {
      if (s1 > end) covered += s1 - std::max(s0, end), end = s1;
    }
    total += covered * (t.t_s[k] - t.t_s[k - 1]);
  }
  return total;
}

double path_length(const sim::Trajectory& t, std::size_t usable) {
  double length = 0.0;
  for (std::size_t k = 1; k < usable; ++k) length += (t.frames[k][0].position - t.frames[k - 1][0].position).norm();
  return length;
}

double magnitude(double x) { return std::abs(x); }
double magnitude(const Vec2& v) { return v.norm(); }

// the mean over frames of |q_k - q_(k-1)| / dt for a rate q_k of step k (frames k-1 to k):
// q_k and q_(k-1) belong to the steps' midpoints, half a step each side of frame k-1
template <typename Rate>
double mean_change_rate(const sim::Trajectory& t, std::size_t usable, const Rate& q) {
  if (usable < 3) return 0.0;
  double sum = 0.0;
  for (std::size_t k = 2; k < usable; ++k) {
    const auto change = decltype(q(k))(q(k) - q(k - 1));
    sum += magnitude(change) / (0.5 * (t.t_s[k] - t.t_s[k - 2]));
  }
  return sum / double(usable - 2);
}

double mean_abs_angular_accel(const sim::Trajectory& t, std::size_t usable) {
  return mean_change_rate(t, usable, [&](std::size_t k) {
    return wrap_angle(t.frames[k][0].heading - t.frames[k - 1][0].heading) / (t.t_s[k] - t.t_s[k - 1]);
  });
}

// the acceleration of each step from the recorded velocities, then its rate of change
double mean_jerk(const sim::Trajectory& t, std::size_t usable) {
  return mean_change_rate(t, usable, [&](std::size_t k) {
    return Vec2((t.frames[k][0].velocity - t.frames[k - 1][0].velocity) / (t.t_s[k] - t.t_s[k - 1]));
  });
}

// the earliest time at which the relative position p + v t comes within `radius`, or nothing
std::optional<double> time_to_contact(const Vec2& p, const Vec2& v, double radius) {
  const double c = p.squaredNorm() - radius * radius;
  if (c <= 0.0) return 0.0;
  const double a = v.squaredNorm(), b = p.dot(v);
  if (b >= 0.0 || a < 1e-18) return std::nullopt;  // not closing in
  const double disc = b * b - a * c;
  if (disc < 0.0) return std::nullopt;  // the closest approach stays outside
  return (-b - std::sqrt(disc)) / a;
}

std::optional<double> min_time_to_collision(const sim::Trajectory& t, std::size_t usable) {
  std::optional<double> best;
  for (std::size_t k = 0; k < usable; ++k) {
    const Frame& f = t.frames[k];
    for (std::size_t i = 1; i < f.size(); ++i) {
      const auto ttc = time_to_contact(relative(f, i), f[i].velocity - f[0].velocity, f[0].radius_m + f[i].radius_m);
      if (ttc && (!best || *ttc < *best)) best = ttc;
    }
  }
  return best;
}

// the turning that facing the goal at the start does not explain (Guzzi et al. 2013)
double path_irregularity(const sim::Trajectory& t, std::size_t usable) {
  double turned = 0.0;
  for (std::size_t k = 1; k < usable; ++k) {
    turned += std::abs(wrap_angle(t.frames[k][0].heading - t.frames[k - 1][0].heading));
  }
  const sim::AgentState& start = t.frames[0][0];
  const Vec2 to_goal = start.goal - start.position;
  const double needed =
      to_goal.norm() > 1e-12 ? std::abs(wrap_angle(std::atan2(to_goal.y(), to_goal.x()) - start.heading)) : 0.0;
  return std::max(0.0, turned - needed);
}

// steps whose mean speed (their displacement over their duration) is below the threshold
double time_not_moving(const sim::Trajectory& t, std::size_t usable, double still_speed_mps) {
  double total = 0.0;
  for (std::size_t k = 1; k < usable; ++k) {
    const double dt = t.t_s[k] - t.t_s[k - 1];
    if ((t.frames[k][0].position - t.frames[k - 1][0].position).norm() < still_speed_mps * dt) total += dt;
  }
  return total;
}

// the convex hull of `points` (Andrew's monotone chain), counter-clockwise
std::vector<Vec2> convex_hull(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(),
            [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (points.size() < 3) return points;
  std::vector<Vec2> hull(2 * points.size());
  std::size_t n = 0;
  const auto add = [&](const Vec2& p, std::size_t floor) {
    while (n >= floor + 2 && cross(hull[n - 1] - hull[n - 2], p - hull[n - 2]) <= 0.0) --n;
    hull[n++] = p;
  };
  for (const Vec2& p : points) add(p, 0);
  const std::size_t lower = n - 1;
  for (std::size_t i = points.size() - 1; i-- > 0;) add(points[i], lower);
  hull.resize(n - 1);
  return hull;
}

double distance_to_hull(const std::vector<Vec2>& hull, const Vec2& p) {
  if (hull.size() == 1) return (p - hull[0]).norm();
  double d = std::numeric_limits<double>::infinity();
  bool inside = hull.size() >= 3;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Segment edge{hull[i], hull[(i + 1) % hull.size()]};
    d = std::min(d, distance_to(edge, p));
    inside = inside && cross(edge.b - edge.a, p - edge.a) >= 0.0;
  }
  return inside ? 0.0 : d;
}

// the members of each group of two or more, by the agents' group index
std::vector<std::vector<std::size_t>> groups_of(const Frame& frame) {
  std::map<int, std::vector<std::size_t>> members;
  for (std::size_t i = 1; i < frame.size(); ++i) {
    if (frame[i].group >= 0) members[frame[i].group].push_back(i);
  }
  std::vector<std::vector<std::size_t>> groups;
  for (auto& [id, m] : members) {
    if (m.size() >= 2) groups.push_back(std::move(m));
  }
  return groups;
}

// whether the robot's centre is inside the group's space at s in [0, 1] of the step f0 -> f1
bool inside_group(const Frame& f0, const Frame& f1, double s, const std::vector<std::size_t>& members) {
  const auto at = [&](std::size_t i) { return Vec2((1.0 - s) * f0[i].position + s * f1[i].position); };
  std::vector<Vec2> centres;
  double radius = 0.0;
  for (const std::size_t i : members) centres.push_back(at(i)), radius = std::max(radius, f0[i].radius_m);
  return distance_to_hull(convex_hull(centres), at(0)) < radius;
}

struct GroupIntrusion {
  double time_s = 0.0;
  int entries = 0;
};

// the group spaces change shape as the members walk, so each step is sampled at the
// midpoints of kGroupSamples equal parts: times are right to dt / kGroupSamples per crossing
constexpr int kGroupSamples = 10;

GroupIntrusion group_intrusion(const sim::Trajectory& t, std::size_t usable) {
  const std::vector<std::vector<std::size_t>> groups = groups_of(t.frames.front());
  GroupIntrusion out;
  std::vector<bool> was_inside(groups.size(), false);
  for (std::size_t k = 1; k < usable && !groups.empty(); ++k) {
    for (int j = 0; j < kGroupSamples; ++j) {
      const double s = (j + 0.5) / kGroupSamples;
      bool any = false;
      for (std::size_t g = 0; g < groups.size(); ++g) {
        const bool inside = inside_group(t.frames[k - 1], t.frames[k], s, groups[g]);
        out.entries += inside && !was_inside[g];
        was_inside[g] = inside;
        any = any || inside;
      }
      // inside two groups at once counts once
      if (any) out.time_s += (t.t_s[k] - t.t_s[k - 1]) / kGroupSamples;
    }
  }
  return out;
}

// the shortest possible length from the start to where the robot reached the goal over the
// length it drove: straight, and around walls and obstacles where the scenario has obstacles
void add_path_efficiency(const sim::Trajectory& t, std::size_t usable, EpisodeMetrics& m) {
  if (m.outcome != Outcome::ReachedGoal || !(m.path_length_m > 0.0)) return;
  const sim::AgentState &start = t.frames.front()[0], &end = t.frames[usable - 1][0];
  m.path_efficiency = (end.position - start.position).norm() / m.path_length_m;
  if (t.obstacles.empty()) return;
  const auto shortest = shortest_free_path_m(start.position, end.position, t.walls, t.obstacles, start.radius_m);
  if (shortest) m.path_efficiency_obstacles = *shortest / m.path_length_m;
}

sim::Body body(const sim::AgentState& a) { return sim::Body(a.position, a.velocity, a.heading); }

double social_impulse(const sim::Trajectory& t, std::size_t usable, const MetricsConfig& config) {
  const sim::SocialForceModel model(config.social_force);
  double impulse = 0.0;
  for (std::size_t k = 0; k + 1 < usable; ++k) {
    const Frame& f = t.frames[k];
    const sim::Body robot = body(f[0]);
    double force = 0.0;
    for (std::size_t i = 1; i < f.size(); ++i) force += config.k_soc * model.pair_force(body(f[i]), robot).norm();
    impulse += force * (t.t_s[k + 1] - t.t_s[k]);
  }
  return impulse;
}

// the robot's mean speed toward `toward` over the `window_s` before frame k
double approach_speed_mps(const sim::Trajectory& t, std::size_t k, const Vec2& toward, double window_s) {
  std::size_t from = k;
  while (from > 0 && t.t_s[k] - t.t_s[from - 1] <= window_s + 1e-9) --from;
  const double elapsed_s = t.t_s[k] - t.t_s[from];
  if (elapsed_s <= 0.0) return 0.0;
  const Vec2 moved = t.frames[k][0].position - t.frames[from][0].position;
  return moved.dot(unit_or_zero(toward)) / elapsed_s;
}

// contacts with pedestrians that began while the robot was not moving toward them: each step
// where some pedestrian's body comes to touch the robot's along the step's relative motion,
// as the simulator tests it, after a step where it did not
int pedestrian_caused_contacts(const sim::Trajectory& t, std::size_t usable, const MetricsConfig& config) {
  int caused = 0;
  for (std::size_t i = 1; i < t.frames.front().size(); ++i) {
    bool touching = false;
    for (std::size_t k = 1; k < usable; ++k) {
      const double contact_m = t.frames[k][0].radius_m + t.frames[k][i].radius_m;
      const bool now = on_stage(t, k, i) && distance_to(Segment{relative(t.frames[k - 1], i), relative(t.frames[k], i)},
                                                        Vec2::Zero()) < contact_m;
      if (now && !touching &&
          approach_speed_mps(t, k, relative(t.frames[k], i), config.robot_caused_window_s) <=
              config.robot_caused_speed_mps) {
        ++caused;
      }
      touching = now;
    }
  }
  return caused;
}

std::optional<double> mean_expert_gap(const sim::Trajectory& t) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < t.actions.size() && k < t.expert_actions.size(); ++k) {
    const double dx = t.actions[k][0] - t.expert_actions[k][0], dy = t.actions[k][1] - t.expert_actions[k][1];
    const double gap = std::hypot(dx, dy);
    if (!std::isfinite(gap)) continue;
    sum += gap;
    ++n;
  }
  if (n == 0) return std::nullopt;
  return sum / n;
}

}  // namespace

const char* to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::ReachedGoal:
      return "reached_goal";
    case Outcome::PedestrianCollision:
      return "collision_pedestrian";
    case Outcome::WallCollision:
      return "collision_wall";
    case Outcome::ObstacleCollision:
      return "obstacle_collision";
    case Outcome::Timeout:
      return "timeout";
    case Outcome::NumericalError:
      return "numerical_error";
  }
  return "unknown";
}

MetricsConfig MetricsConfig::for_sim(const sim::SimConfig& sim) {
  MetricsConfig c;
  c.social_force = sim.social_force;
  c.k_soc = sim.dynamics.k_soc;
  c.target_switch_radius_m = sim.dynamics.target_switch_radius_m;
  return c;
}

void MetricsConfig::validate() const {
  auto positive = [](const char* key, double v) {
    if (!(std::isfinite(v) && v > 0.0)) {
      throw Error(std::string("metrics: ") + key + " = " + std::to_string(v) + " (must be a positive finite number)");
    }
  };
  positive("intimate_m", intimate_m);
  positive("personal_m", personal_m);
  positive("social_m", social_m);
  positive("near_miss_m", near_miss_m);
  positive("close_pass_m", close_pass_m);
  positive("still_speed_mps", still_speed_mps);
  positive("robot_caused_speed_mps", robot_caused_speed_mps);
  positive("robot_caused_window_s", robot_caused_window_s);
  const auto ordered = [](const char* inner, double a, const char* outer, double b, const char* why) {
    if (a > b) {
      throw Error(std::string("metrics: ") + inner + " = " + std::to_string(a) + " exceeds " + outer + " = " +
                  std::to_string(b) + " (" + why + ")");
    }
  };
  ordered("intimate_m", intimate_m, "personal_m", personal_m, "intimate space lies inside personal space");
  ordered("personal_m", personal_m, "social_m", social_m, "the social zone starts where personal space ends");
  ordered("near_miss_m", near_miss_m, "close_pass_m", close_pass_m, "a near miss is the closer of the two");
  const auto not_negative = [](const char* key, double v) {
    if (!(std::isfinite(v) && v >= 0.0)) {
      throw Error(std::string("metrics: ") + key + " = " + std::to_string(v) + " (must be finite and >= 0)");
    }
  };
  not_negative("k_soc", k_soc);
  not_negative("target_switch_radius_m", target_switch_radius_m);
}

Outcome classify_outcome(const sim::Trajectory& t) {
  check_shape(t);
  switch (t.summary.outcome) {
    case sim::EpisodeOutcome::ReachedGoal:
      return Outcome::ReachedGoal;
    case sim::EpisodeOutcome::Timeout:
      return Outcome::Timeout;
    case sim::EpisodeOutcome::NumericalError:
      return Outcome::NumericalError;
    case sim::EpisodeOutcome::ObstacleCollision:
      return Outcome::ObstacleCollision;
    default:
      break;
  }
  // the deepest contact in the frame where the simulator stopped
  const Frame& last = t.frames.back();
  const sim::AgentState& robot = last[0];
  double pedestrian_gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < last.size(); ++i) {
    pedestrian_gap =
        std::min(pedestrian_gap, (last[i].position - robot.position).norm() - robot.radius_m - last[i].radius_m);
  }
  double wall_gap = std::numeric_limits<double>::infinity();
  for (const Segment& w : t.walls) wall_gap = std::min(wall_gap, distance_to(w, robot.position) - robot.radius_m);
  return wall_gap < pedestrian_gap ? Outcome::WallCollision : Outcome::PedestrianCollision;
}

EpisodeMetrics compute_metrics(const sim::Trajectory& t, const MetricsConfig& config, const std::string& policy,
                               const sim::Trajectory* without_robot) {
  EpisodeMetrics m;
  m.outcome = classify_outcome(t);
  m.policy = policy;
  m.scenario = t.scenario;
  m.seed = t.seed;
  m.collisions = t.summary.collisions;
  m.steps = int(t.frames.size()) - 1;
  m.expert_gap = mean_expert_gap(t);
  m.duration_s = t.t_s.back() - t.t_s.front();
  if (m.outcome == Outcome::ReachedGoal) m.travel_time_s = m.duration_s;
  const std::size_t usable = finite_prefix(t);
  if (usable == 0) return m;
  // absent too where nobody came on stage (a recorded crowd's empty window)
  if (const double d = min_centre_distance(t, usable); std::isfinite(d)) m.min_dist_m = d;
  m.path_length_m = path_length(t, usable);
  m.intimate_time_s = time_within(t, usable, config.intimate_m);
  m.personal_time_s = time_within(t, usable, config.personal_m);
  m.angular_accel_rps2 = mean_abs_angular_accel(t, usable);
  m.social_impulse_mps = social_impulse(t, usable, config);
  m.near_miss_time_s = time_within(t, usable, config.near_miss_m);
  m.close_pass_time_s = time_within(t, usable, config.close_pass_m);
  // the union of each pedestrian's zone grows with the gap, so the band is a difference
  m.social_zone_time_s = std::max(0.0, time_within(t, usable, config.social_m) - m.personal_time_s);
  m.min_ttc_s = min_time_to_collision(t, usable);
  m.pedestrian_caused_collisions = std::min(m.collisions, pedestrian_caused_contacts(t, usable, config));
  m.robot_caused_collisions = m.collisions - m.pedestrian_caused_collisions;
  add_path_efficiency(t, usable, m);
  m.path_irregularity_rad = path_irregularity(t, usable);
  m.time_not_moving_s = time_not_moving(t, usable, config.still_speed_mps);
  m.jerk_mps3 = mean_jerk(t, usable);
  const GroupIntrusion groups = group_intrusion(t, usable);
  m.group_intrusion_time_s = groups.time_s;
  m.group_intrusions = groups.entries;
  if (without_robot) add_crowd_effect(t, *without_robot, usable, config, m);
  return m;
}

}  // namespace socnav::eval
