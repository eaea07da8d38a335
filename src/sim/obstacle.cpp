#include "socnav/sim/obstacle.h"

#include <algorithm>
#include <cmath>

namespace socnav::sim {

const char* to_string(ObstacleShape shape) { return shape == ObstacleShape::Box ? "box" : "cylinder"; }

namespace {

SurfacePoint nearest_on_cylinder(const Obstacle& c, const Vec2& p) {
  const Vec2 out = p - c.centre;
  const double r = out.norm();
  return {r - c.radius_m, r > 1e-12 ? Vec2(out / r) : Vec2(1.0, 0.0)};
}

// in the box's own frame: outside, the distance to the clamped point; inside, to the
// nearest face (negative)
SurfacePoint nearest_on_box(const Obstacle& b, double cos_yaw, double sin_yaw, const Vec2& p) {
  const Vec2 d = p - b.centre;
  const Vec2 q(cos_yaw * d.x() + sin_yaw * d.y(), -sin_yaw * d.x() + cos_yaw * d.y());
  const auto to_world = [&](const Vec2& v) {
    return Vec2(cos_yaw * v.x() - sin_yaw * v.y(), sin_yaw * v.x() + cos_yaw * v.y());
  };
  const Vec2 h = b.half_size_m;
  const Vec2 excess(std::abs(q.x()) - h.x(), std::abs(q.y()) - h.y());
  if (excess.x() > 0.0 || excess.y() > 0.0) {
    const Vec2 clamped(std::clamp(q.x(), -h.x(), h.x()), std::clamp(q.y(), -h.y(), h.y()));
    const Vec2 out = q - clamped;
    const double dist = out.norm();
    return {dist, to_world(out / dist)};
  }
  const bool x_face = excess.x() > excess.y();
  const Vec2 local = x_face ? Vec2(q.x() < 0.0 ? -1.0 : 1.0, 0.0) : Vec2(0.0, q.y() < 0.0 ? -1.0 : 1.0);
  return {std::max(excess.x(), excess.y()), to_world(local)};
}

}  // namespace

SurfacePoint nearest_surface(const Obstacle& obstacle, const Vec2& p) {
  if (obstacle.shape == ObstacleShape::Cylinder) return nearest_on_cylinder(obstacle, p);
  return nearest_on_box(obstacle, std::cos(obstacle.yaw_rad), std::sin(obstacle.yaw_rad), p);
}

void ObstacleField::assign(const std::vector<Obstacle>& obstacles) {
  prepared_.resize(obstacles.size());
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const Obstacle& o = obstacles[k];
    Prepared& p = prepared_[k];
    p.obstacle = o;
    p.cos_yaw = std::cos(o.yaw_rad);
    p.sin_yaw = std::sin(o.yaw_rad);
    p.bounding_radius_m = o.shape == ObstacleShape::Box ? o.half_size_m.norm() : o.radius_m;
  }
}

std::optional<SurfacePoint> ObstacleField::nearest_within(const Vec2& p, double max_distance_m) const {
  std::optional<SurfacePoint> nearest;
  double limit = max_distance_m;
  for (const Prepared& o : prepared_) {
    // the outline is no nearer than the bounding circle
    const double reach = limit + o.bounding_radius_m;
    if ((p - o.obstacle.centre).squaredNorm() > reach * reach) continue;
    const SurfacePoint s = o.obstacle.shape == ObstacleShape::Cylinder
                               ? nearest_on_cylinder(o.obstacle, p)
                               : nearest_on_box(o.obstacle, o.cos_yaw, o.sin_yaw, p);
    if (s.distance_m <= limit) {
      nearest = s;
      limit = s.distance_m;
    }
  }
  return nearest;
}

std::vector<Vec2> box_corners(const Obstacle& box) {
  if (box.shape != ObstacleShape::Box) return {};
  const Vec2 h = box.half_size_m;
  std::vector<Vec2> corners;
  for (const Vec2& local : {Vec2(h.x(), h.y()), Vec2(-h.x(), h.y()), Vec2(-h.x(), -h.y()), Vec2(h.x(), -h.y())}) {
    corners.push_back(box.centre + rotate(local, box.yaw_rad));
  }
  return corners;
}

Vec2 static_obstacle_force(const Vec2& position, double radius_m, const Vec2& desired_direction,
                           const ObstacleField& obstacles, const StaticObstacleForceParams& params, bool dodge_right) {
  // the nearest outline only, as pedsim's obstacle force
  const std::optional<SurfacePoint> nearest = obstacles.nearest_within(position, params.range_m);
  if (!nearest) return Vec2::Zero();
  const Vec2& n = nearest->normal;
  const double magnitude = std::exp(-(nearest->distance_m - radius_m) / params.sigma_m);
  // sideways along the outline, as strong as the walker heads into it
  const double heading_in = std::max(0.0, -n.dot(desired_direction));
  if (heading_in <= 0.0) return magnitude * n;
  const Vec2 lean = desired_direction - desired_direction.dot(n) * n;
  const Vec2 right_of_facing = perp_left(n);  // facing -n, its right hand side
  const Vec2 side = lean + params.keep_right * (dodge_right ? right_of_facing : Vec2(-right_of_facing));
  const Vec2 tangent = side.norm() > 1e-9 ? Vec2(side.normalized()) : right_of_facing;
  return magnitude * (n + params.k_tangential * heading_in * tangent);
}

}  // namespace socnav::sim
