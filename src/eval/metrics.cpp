#include "socnav/eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "socnav/core/error.h"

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

double min_centre_distance(const sim::Trajectory& t, std::size_t usable) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < t.frames.front().size(); ++i) {
    if (usable == 1) best = std::min(best, relative(t.frames[0], i).norm());
    // closest approach along the straight relative motion of each step
    for (std::size_t k = 1; k < usable; ++k) {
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

double mean_abs_angular_accel(const sim::Trajectory& t, std::size_t usable) {
  if (usable < 3) return 0.0;
  auto omega = [&](std::size_t k) {
    return wrap_angle(t.frames[k][0].heading - t.frames[k - 1][0].heading) / (t.t_s[k] - t.t_s[k - 1]);
  };
  double sum = 0.0;
  for (std::size_t k = 2; k < usable; ++k) {
    // omega_k and omega_(k-1) belong to the steps' midpoints, half a step each side of frame k-1
    const double dt = 0.5 * (t.t_s[k] - t.t_s[k - 2]);
    sum += std::abs(omega(k) - omega(k - 1)) / dt;
  }
  return sum / double(usable - 2);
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
  if (intimate_m > personal_m) {
    throw Error("metrics: intimate_m = " + std::to_string(intimate_m) +
                " exceeds personal_m = " + std::to_string(personal_m) + " (intimate space lies inside personal space)");
  }
  if (!(std::isfinite(k_soc) && k_soc >= 0.0)) {
    throw Error("metrics: k_soc = " + std::to_string(k_soc) + " (must be finite and >= 0)");
  }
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

EpisodeMetrics compute_metrics(const sim::Trajectory& t, const MetricsConfig& config, const std::string& policy) {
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
  if (t.frames.front().size() > 1) m.min_dist_m = min_centre_distance(t, usable);
  m.path_length_m = path_length(t, usable);
  m.intimate_time_s = time_within(t, usable, config.intimate_m);
  m.personal_time_s = time_within(t, usable, config.personal_m);
  m.angular_accel_rps2 = mean_abs_angular_accel(t, usable);
  m.social_impulse_mps = social_impulse(t, usable, config);
  return m;
}

}  // namespace socnav::eval
