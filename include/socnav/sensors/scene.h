#pragma once
/// @file
/// What cameras see: a floor (z = 0), walls and bodies built from primitives, in world
/// coordinates (x, y as in the simulator, z up, metres). `build_scene` turns the
/// simulator's state into one; tests and tools can add primitives by hand.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "socnav/sim/world.h"

namespace socnav::sensors {

using Vec3 = Eigen::Vector3d;

struct Colour {
  std::uint8_t r = 0, g = 0, b = 0;
};

enum class PrimitiveKind : std::uint8_t {
  Sphere,    ///< centre `a`, `radius`
  Capsule,   ///< segment `a`-`b`, `radius`
  Cylinder,  ///< flat-capped, axis `a`-`b`, `radius`
  Box,       ///< centre `a`, half extents `b`, turned by `yaw` about z
  Wall,      ///< vertical rectangle over the floor segment `a`-`b` (z ignored), `radius` = height
};

struct Primitive {
  PrimitiveKind kind = PrimitiveKind::Sphere;
  Vec3 a = Vec3::Zero();
  Vec3 b = Vec3::Zero();
  double radius = 0.0;
  double yaw = 0.0;
  Colour colour;
  /// Agent id this belongs to (a camera on that agent does not see it), or -1.
  int owner = -1;
};

/// Adult body proportions and gait, metres and degrees.
struct BodyModel {
  double hip_height_m = 0.90;
  double hip_half_width_m = 0.10;
  double leg_radius_m = 0.075;
  double torso_top_m = 1.45;
  double torso_radius_m = 0.17;
  double shoulder_half_width_m = 0.23;
  double arm_length_m = 0.60;
  double arm_radius_m = 0.045;
  double head_centre_m = 1.62;
  double head_radius_m = 0.11;
  /// Legs swing this far at 1.2 m/s, proportionally slower at lower speed.
  double leg_swing_deg = 25.0;
  double arm_swing_deg = 18.0;
  /// Distance covered per full gait cycle (two steps).
  double stride_m = 1.4;
};

struct SceneStyle {
  double wall_height_m = 2.5;
  BodyModel body;
  Colour floor{105, 105, 115};
  Colour wall{205, 195, 175};
  Colour robot{60, 60, 70};
  /// Static obstacles: a muted brown, darker than the walls and unlike any pedestrian
  /// (whose colours always have a channel at 255).
  Colour obstacle{150, 110, 70};
};

/// The clothes colour of pedestrian `id`: distinct, saturated, never grey.
Colour pedestrian_colour(int id);

class Scene {
 public:
  void clear() { primitives_.clear(); }
  void add(const Primitive& p) { primitives_.push_back(p); }
  const std::vector<Primitive>& primitives() const { return primitives_; }
  Colour floor_colour{105, 105, 115};

 private:
  std::vector<Primitive> primitives_;
};

/// Fills `scene` (cleared first; its storage is reused) with the walls, the obstacles
/// (upright cylinders and boxes of their height), every pedestrian's body (legs and arms
/// swinging with its speed) and the robot as a box of its footprint and height.
void build_scene(const sim::WorldSpec& spec, const sim::WorldState& state, const SceneStyle& style, Scene& scene);

}  // namespace socnav::sensors
