#include "socnav/sim/social_force.h"

#include <cmath>

namespace socnav::sim {

SocialForceModel::SocialForceModel(const SocialForceParams& params)
    : params_(params),
      range2_(params.neighbour_range_m * params.neighbour_range_m),
      cos_half_fov_(std::cos(deg_to_rad(params.fov_deg) / 2.0)),
      sin_half_fov_(std::sin(deg_to_rad(params.fov_deg) / 2.0)) {}

bool SocialForceModel::perceives(const Body& self, const Vec2& other_position) const {
  const Vec2 d = other_position - self.position;
  const double dist2 = d.squaredNorm();
  // inside the cone: angle(heading, d) <= fov/2, without an atan2
  return dist2 <= range2_ && dist2 > 0.0 && d.dot(self.facing) >= cos_half_fov_ * std::sqrt(dist2);
}

void SocialForceModel::perception_box(const Body& self, Vec2& lo, Vec2& hi) const {
  const double r = params_.neighbour_range_m;
  const Vec2& p = self.position;
  if (params_.fov_deg >= 180.0) {
    lo = p - Vec2(r, r);
    hi = p + Vec2(r, r);
    return;
  }
  // the apex, both edge rays' ends, and the arc's extreme points along the axes it crosses
  lo = hi = p;
  auto add = [&](const Vec2& q) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  };
  const Vec2& f = self.facing;
  const double c = cos_half_fov_, s = sin_half_fov_;
  add(p + r * Vec2(c * f.x() - s * f.y(), s * f.x() + c * f.y()));
  add(p + r * Vec2(c * f.x() + s * f.y(), -s * f.x() + c * f.y()));
  for (const Vec2& axis : {Vec2(1, 0), Vec2(0, 1), Vec2(-1, 0), Vec2(0, -1)}) {
    if (axis.dot(self.facing) >= cos_half_fov_) add(p + r * axis);
  }
}

Vec2 SocialForceModel::pair_force(const Body& self, const Body& other) const {
  const Vec2 d = other.position - self.position;
  const double dist2 = d.squaredNorm();
  if (dist2 > range2_ || dist2 <= 0.0) return Vec2::Zero();
  const double dist = std::sqrt(dist2);
  if (d.dot(self.facing) < cos_half_fov_ * dist) return Vec2::Zero();
  const Vec2 e = d / dist;
  const Vec2 interaction = params_.lambda * (self.velocity - other.velocity) + e;
  const double interaction_norm = interaction.norm();
  if (interaction_norm < 1e-12) return Vec2::Zero();
  const Vec2 t = interaction / interaction_norm;
  // signed angle from t to e; atan2 already lies in [-pi, pi] and -pi needs |t x e| = -0
  const double theta = std::atan2(cross(t, e), t.dot(e));
  const double b = params_.gamma * interaction_norm;
  const double nb_v = params_.n_prime * b * theta;
  const double nb_a = params_.n * b * theta;
  const double f_v = -std::exp(-dist / b - nb_v * nb_v);
  const double sign = theta > 0.0 ? 1.0 : (theta < 0.0 ? -1.0 : 0.0);
  const double f_a = -sign * std::exp(-dist / b - nb_a * nb_a);
  const Vec2 t_perp = params_.dodge_right ? perp_left(t) : Vec2(-perp_left(t));
  return f_v * t + f_a * t_perp;
}

Vec2 SocialForceModel::social_force(const Body& self, const std::vector<Body>& others) const {
  Vec2 sum = Vec2::Zero();
  for (const Body& other : others) sum += pair_force(self, other);
  return sum;
}

Vec2 SocialForceModel::desired_force(const Vec2& position, const Vec2& target, double preferred_speed_mps) {
  return preferred_speed_mps * unit_or_zero(target - position);
}

Vec2 obstacle_force(const Vec2& position, double radius_m, const std::vector<Segment>& walls,
                    const ObstacleForceParams& params) {
  Vec2 sum = Vec2::Zero();
  for (const Segment& wall : walls) {
    const Vec2 away = position - closest_point(wall, position);
    const double dist = away.norm();
    if (dist > params.range_m || dist < 1e-12) continue;
    sum += std::exp(-(dist - radius_m) / params.sigma_m) * (away / dist);
  }
  return sum;
}

}  // namespace socnav::sim
