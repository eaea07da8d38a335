#include "socnav/rollout/orca.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "socnav/core/config.h"

namespace socnav::rollout {
namespace {

constexpr double kEpsilon = 1e-9;

/// The velocities on the left of `direction` through `point` are permitted.
struct HalfPlane {
  Vec2 point = Vec2::Zero();
  Vec2 direction = Vec2(1.0, 0.0);
};

double det(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// The half-plane of velocities that keep `self` out of `other`'s velocity obstacle for
/// `horizon_s`, `share` of the avoidance taken by `self` (RVO2's construction).
HalfPlane half_plane(const OrcaBody& self, const OrcaBody& other, double horizon_s, double share, double dt_s) {
  const Vec2 relative_position = other.position - self.position;
  const Vec2 relative_velocity = self.velocity - other.velocity;
  const double dist_sq = relative_position.squaredNorm();
  const double r = self.radius_m + other.radius_m, r_sq = r * r;
  HalfPlane line;
  Vec2 u;
  if (dist_sq > r_sq) {
    const double inv_horizon = 1.0 / horizon_s;
    const Vec2 w = relative_velocity - inv_horizon * relative_position;
    const double w_length_sq = w.squaredNorm(), dot1 = w.dot(relative_position);
    if (dot1 < 0.0 && dot1 * dot1 > r_sq * w_length_sq) {
      // the nearest boundary is the cut-off circle's
      const double w_length = std::sqrt(w_length_sq);
      const Vec2 unit_w = w / w_length;
      line.direction = Vec2(unit_w.y(), -unit_w.x());
      u = (r * inv_horizon - w_length) * unit_w;
    } else {
      // a leg of the cone
      const double leg = std::sqrt(dist_sq - r_sq);
      const Vec2& p = relative_position;
      if (det(p, w) > 0.0) {
        line.direction = Vec2(p.x() * leg - p.y() * r, p.x() * r + p.y() * leg) / dist_sq;
      } else {
        line.direction = -Vec2(p.x() * leg + p.y() * r, -p.x() * r + p.y() * leg) / dist_sq;
      }
      u = relative_velocity.dot(line.direction) * line.direction - relative_velocity;
    }
  } else {
    // already touching: get out within this step
    const double inv_step = 1.0 / dt_s;
    const Vec2 w = relative_velocity - inv_step * relative_position;
    const double w_length = std::max(w.norm(), kEpsilon);
    const Vec2 unit_w = w.norm() > kEpsilon ? Vec2(w / w_length) : Vec2(-relative_position.normalized());
    line.direction = Vec2(unit_w.y(), -unit_w.x());
    u = (r * inv_step - w_length) * unit_w;
  }
  line.point = self.velocity + share * u;
  return line;
}

/// The optimum on line `line_no` within the speed disc and the lines before it; false when
/// that part of the line is empty.
bool program1(const std::vector<HalfPlane>& lines, std::size_t line_no, double radius, const Vec2& optimum,
              bool direction_opt, Vec2& result) {
  const HalfPlane& l = lines[line_no];
  const double dot = l.point.dot(l.direction);
  const double discriminant = dot * dot + radius * radius - l.point.squaredNorm();
  if (discriminant < 0.0) return false;
  const double root = std::sqrt(discriminant);
  double t_left = -dot - root, t_right = -dot + root;
  for (std::size_t i = 0; i < line_no; ++i) {
    const double denominator = det(l.direction, lines[i].direction);
    const double numerator = det(lines[i].direction, l.point - lines[i].point);
    if (std::fabs(denominator) <= kEpsilon) {
      if (numerator < 0.0) return false;  // parallel, and this line lies outside the other
      continue;
    }
    const double t = numerator / denominator;
    if (denominator >= 0.0) {
      t_right = std::min(t_right, t);
    } else {
      t_left = std::max(t_left, t);
    }
    if (t_left > t_right) return false;
  }
  if (direction_opt) {
    result = l.point + (optimum.dot(l.direction) > 0.0 ? t_right : t_left) * l.direction;
  } else {
    const double t = std::clamp(l.direction.dot(optimum - l.point), t_left, t_right);
    result = l.point + t * l.direction;
  }
  return true;
}

/// The velocity nearest `optimum` (or farthest along it, `direction_opt`) in the speed disc
/// and every half-plane; returns the index of the first line it could not satisfy, or
/// lines.size().
std::size_t program2(const std::vector<HalfPlane>& lines, double radius, const Vec2& optimum, bool direction_opt,
                     Vec2& result) {
  if (direction_opt) {
    result = optimum * radius;
  } else if (optimum.squaredNorm() > radius * radius) {
    result = optimum.normalized() * radius;
  } else {
    result = optimum;
  }
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (det(lines[i].direction, lines[i].point - result) <= 0.0) continue;
    const Vec2 before = result;
    if (!program1(lines, i, radius, optimum, direction_opt, result)) {
      result = before;
      return i;
    }
  }
  return lines.size();
}

/// No velocity satisfies every line from `begin` on: the one that violates the worst of
/// them least, the first `hard` lines (the static ones) kept.
void program3(const std::vector<HalfPlane>& lines, std::size_t hard, std::size_t begin, double radius, Vec2& result) {
  double distance = 0.0;
  for (std::size_t i = begin; i < lines.size(); ++i) {
    if (det(lines[i].direction, lines[i].point - result) <= distance) continue;
    std::vector<HalfPlane> projected(lines.begin(), lines.begin() + std::ptrdiff_t(hard));
    for (std::size_t j = hard; j < i; ++j) {
      HalfPlane line;
      const double determinant = det(lines[i].direction, lines[j].direction);
      if (std::fabs(determinant) <= kEpsilon) {
        if (lines[i].direction.dot(lines[j].direction) > 0.0) continue;  // same direction
        line.point = 0.5 * (lines[i].point + lines[j].point);
      } else {
        line.point = lines[i].point +
                     (det(lines[j].direction, lines[i].point - lines[j].point) / determinant) * lines[i].direction;
      }
      line.direction = (lines[j].direction - lines[i].direction).normalized();
      projected.push_back(line);
    }
    const Vec2 before = result;
    if (program2(projected, radius, Vec2(-lines[i].direction.y(), lines[i].direction.x()), true, result) <
        projected.size()) {
      result = before;  // in principle impossible: a rounding error
    }
    distance = det(lines[i].direction, lines[i].point - result);
  }
}

}  // namespace

OrcaConfig load_orca_config(const std::string& path) {
  const ConfigNode n = ConfigNode::load_file(path);
  OrcaConfig c;
  c.neighbour_range_m = n.number("neighbour_range_m", 0.1, 1000.0);
  c.time_horizon_s = n.number("time_horizon_s", 0.1, 100.0);
  c.obstacle_time_horizon_s = n.number("obstacle_time_horizon_s", 0.1, 100.0);
  c.safety_margin_m = n.number("safety_margin_m", 0.0, 1.0);
  c.responsibility = n.number("responsibility", 0.01, 1.0);
  c.slow_down_m = n.number("slow_down_m", 0.0, 10.0);
  n.reject_unknown_keys();
  return c;
}

Vec2 orca_velocity(const OrcaBody& self, const std::vector<OrcaBody>& moving, const std::vector<OrcaBody>& fixed,
                   const Vec2& preferred, double max_speed_mps, const OrcaConfig& config, double dt_s) {
  OrcaBody grown = self;
  grown.radius_m += config.safety_margin_m;
  // the static constraints first: the third program keeps them as they are
  std::vector<HalfPlane> lines;
  for (const OrcaBody& f : fixed) lines.push_back(half_plane(grown, f, config.obstacle_time_horizon_s, 1.0, dt_s));
  const std::size_t hard = lines.size();
  for (const OrcaBody& m : moving) {
    if ((m.position - self.position).norm() > config.neighbour_range_m) continue;
    lines.push_back(half_plane(grown, m, config.time_horizon_s, config.responsibility, dt_s));
  }
  Vec2 result;
  const std::size_t failed = program2(lines, max_speed_mps, preferred, false, result);
  if (failed < lines.size()) program3(lines, hard, failed, max_speed_mps, result);
  return result;
}

}  // namespace socnav::rollout
