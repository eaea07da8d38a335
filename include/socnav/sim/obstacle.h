#pragma once
/// @file
/// Static obstacles: boxes and cylinders standing on the floor (pillars, benches, carts,
/// door frames). A scenario describes them with intervals (`ObstacleSpawn`, in
/// config.h); `World::reset` draws one `Obstacle` of each per seed, and they stay put for
/// the episode. World frame, metres, radians.

#include <optional>
#include <vector>

#include "socnav/core/geometry.h"

namespace socnav::sim {

enum class ObstacleShape { Box, Cylinder };

/// "box" or "cylinder".
const char* to_string(ObstacleShape shape);

/// One obstacle as it stands in an episode.
struct Obstacle {
  ObstacleShape shape = ObstacleShape::Cylinder;
  Vec2 centre = Vec2::Zero();
  /// Box: half its side lengths along its own x and y axes. Unused for a cylinder.
  Vec2 half_size_m = Vec2::Zero();
  /// Cylinder radius. Unused for a box.
  double radius_m = 0.0;
  /// Box: its own x axis, counter-clockwise from the world's. Unused for a cylinder.
  double yaw_rad = 0.0;
  /// How tall the camera sees it.
  double height_m = 1.0;
};

/// The obstacle's outline nearest to a point.
struct SurfacePoint {
  /// Signed distance from the point to the outline: negative inside the obstacle.
  double distance_m = 0.0;
  /// Outward unit normal at the nearest outline point (away from the obstacle).
  Vec2 normal = Vec2(1.0, 0.0);
};

/// The nearest point of `obstacle`'s outline (its footprint on the floor) to `p`.
SurfacePoint nearest_surface(const Obstacle& obstacle, const Vec2& p);

/// The corners of a box, counter-clockwise; empty for a cylinder.
std::vector<Vec2> box_corners(const Obstacle& box);

/// An episode's obstacles prepared for the many distance queries of a step: each box's
/// turn as a cosine and a sine, and a bounding circle that lets far obstacles be skipped
/// with one comparison. Gives the same distances and normals as `nearest_surface`.
class ObstacleField {
 public:
  /// Replaces the obstacles, reusing the storage.
  void assign(const std::vector<Obstacle>& obstacles);
  bool empty() const { return prepared_.empty(); }
  /// The nearest outline to `p` if one is within `max_distance_m` of it.
  std::optional<SurfacePoint> nearest_within(const Vec2& p, double max_distance_m) const;

 private:
  struct Prepared {
    Obstacle obstacle;
    double cos_yaw = 1.0, sin_yaw = 0.0;
    double bounding_radius_m = 0.0;
  };
  std::vector<Prepared> prepared_;
};

/// The force the nearest obstacle exerts on a walker: the walls' model (Helbing and
/// Molnar 1995, as pedsim), exp(-(d - radius) / sigma) along the outward normal, where d
/// is the distance from the walker's centre to the outline, plus a sideways term
/// `k_tangential` times as strong, scaled by how squarely the walker heads into the
/// obstacle. Without it a walker heading straight at a box face stalls there: the
/// normal force only ever pushes it back along its own path.
///
/// The sideways term points along the sum of the part of the walker's goal direction
/// along the outline (the side its goal leans to) and `keep_right` times the unit vector
/// to the walker's right (to its left where the social force dodges left): people keep
/// to one side, so two walkers meeting at a pillar go around it on opposite sides instead
/// of both squeezing through the same gap. It takes the left side only where the goal
/// leans left by more than `keep_right`. (A rule "right whenever within some angle of
/// square on" was tried and stalled walkers at that angle on a box face, where the two
/// sides' pushes alternated.)
struct StaticObstacleForceParams {
  /// Factor of the force in the walkers' dynamics (as k_obs for walls), 1/s^2 per unit force.
  double k = 6.0;
  double sigma_m = 0.25;
  /// Obstacles whose outline is farther than this exert nothing.
  double range_m = 1.0;
  double k_tangential = 1.0;
  double keep_right = 0.2;
};

/// The force from the nearest of `obstacles` on a walker of radius `radius_m` at
/// `position` that wants to walk along the unit vector `desired_direction`; `dodge_right`
/// picks the side `keep_right` favours. Zero beyond `range_m`. Not multiplied by `k`.
Vec2 static_obstacle_force(const Vec2& position, double radius_m, const Vec2& desired_direction,
                           const ObstacleField& obstacles, const StaticObstacleForceParams& params, bool dodge_right);

}  // namespace socnav::sim
