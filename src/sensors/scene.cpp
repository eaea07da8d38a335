#include "socnav/sensors/scene.h"

#include <cmath>

namespace socnav::sensors {

Colour pedestrian_colour(int id) {
  // hues spread by the golden angle; full saturation, bright: distinct from walls and floor
  const double h = std::fmod(0.1 + 0.618033988749895 * id, 1.0) * 6.0;
  const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;
  switch (int(h)) {
    case 0:
      r = 1, g = x;
      break;
    case 1:
      r = x, g = 1;
      break;
    case 2:
      g = 1, b = x;
      break;
    case 3:
      g = x, b = 1;
      break;
    case 4:
      r = x, b = 1;
      break;
    default:
      r = 1, b = x;
      break;
  }
  auto byte = [](double v) { return std::uint8_t(std::lround(40 + 215 * v)); };
  return {byte(r), byte(g), byte(b)};
}

namespace {

void add_walls(const sim::WorldSpec& spec, const SceneStyle& style, Scene& scene) {
  for (const Segment& w : spec.scenario.walls) {
    Primitive p;
    p.kind = PrimitiveKind::Wall;
    p.a = Vec3(w.a.x(), w.a.y(), 0.0);
    p.b = Vec3(w.b.x(), w.b.y(), 0.0);
    p.radius = style.wall_height_m;
    p.colour = style.wall;
    scene.add(p);
  }
}

void add_obstacles(const std::vector<sim::Obstacle>& obstacles, const SceneStyle& style, Scene& scene) {
  for (const sim::Obstacle& o : obstacles) {
    Primitive p;
    p.colour = style.obstacle;
    if (o.shape == sim::ObstacleShape::Box) {
      p.kind = PrimitiveKind::Box;
      p.a = Vec3(o.centre.x(), o.centre.y(), 0.5 * o.height_m);
      p.b = Vec3(o.half_size_m.x(), o.half_size_m.y(), 0.5 * o.height_m);
      p.yaw = o.yaw_rad;
    } else {
      p.kind = PrimitiveKind::Cylinder;
      p.a = Vec3(o.centre.x(), o.centre.y(), 0.0);
      p.b = Vec3(o.centre.x(), o.centre.y(), o.height_m);
      p.radius = o.radius_m;
    }
    scene.add(p);
  }
}

void add_part(Scene& scene, PrimitiveKind kind, const Vec3& a, const Vec3& b, double radius, Colour colour, int owner) {
  Primitive p;
  p.kind = kind;
  p.a = a;
  p.b = b;
  p.radius = radius;
  p.colour = colour;
  p.owner = owner;
  scene.add(p);
}

// legs, arms, torso and head; limbs swing about the hips and shoulders in the walking
// direction with an amplitude that grows with speed
void add_pedestrian(const sim::AgentState& a, double t_s, const BodyModel& m, Scene& scene) {
  const Colour colour = pedestrian_colour(a.id);
  const double speed = a.velocity.norm();
  const Vec3 fwd(std::cos(a.heading), std::sin(a.heading), 0.0);
  const Vec3 left(-fwd.y(), fwd.x(), 0.0);
  const Vec3 base(a.position.x(), a.position.y(), 0.0);
  const Vec3 up(0, 0, 1);
  const double gait = std::min(1.0, speed / 1.2);
  // gait phase from time and speed (the scene has no memory of distance walked), offset per person
  const double phase = 2.0 * kPi * (t_s * speed / m.stride_m) + 1.7 * a.id;
  const double leg_swing = deg_to_rad(m.leg_swing_deg) * gait * std::sin(phase);
  const double arm_swing = deg_to_rad(m.arm_swing_deg) * gait * std::sin(phase);
  const double leg_len = m.hip_height_m - m.leg_radius_m;
  for (const double side : {1.0, -1.0}) {
    const Vec3 hip = base + side * m.hip_half_width_m * left + m.hip_height_m * up;
    const double swing = side * leg_swing;
    const Vec3 foot = hip + leg_len * (std::sin(swing) * fwd - std::cos(swing) * up);
    add_part(scene, PrimitiveKind::Capsule, hip, foot, m.leg_radius_m, colour, a.id);
    const Vec3 shoulder = base + side * m.shoulder_half_width_m * left + (m.torso_top_m - 0.05) * up;
    const double arm = -side * arm_swing;
    const Vec3 hand = shoulder + m.arm_length_m * (std::sin(arm) * fwd - std::cos(arm) * up);
    add_part(scene, PrimitiveKind::Capsule, shoulder, hand, m.arm_radius_m, colour, a.id);
  }
  add_part(scene, PrimitiveKind::Cylinder, base + (m.hip_height_m - 0.05) * up, base + m.torso_top_m * up,
           m.torso_radius_m, colour, a.id);
  add_part(scene, PrimitiveKind::Sphere, base + m.head_centre_m * up, Vec3::Zero(), m.head_radius_m, colour, a.id);
}

void add_robot(const sim::AgentState& r, const sim::PlatformSpec& platform, const SceneStyle& style, Scene& scene) {
  // the largest square inside the footprint circle
  const double half = platform.radius_m / std::sqrt(2.0);
  Primitive p;
  p.kind = PrimitiveKind::Box;
  p.a = Vec3(r.position.x(), r.position.y(), 0.5 * platform.height_m);
  p.b = Vec3(half, half, 0.5 * platform.height_m);
  p.yaw = r.heading;
  p.colour = style.robot;
  p.owner = r.id;
  scene.add(p);
}

}  // namespace

void build_scene(const sim::WorldSpec& spec, const sim::WorldState& state, const SceneStyle& style, Scene& scene) {
  scene.clear();
  scene.floor_colour = style.floor;
  add_walls(spec, style, scene);
  add_obstacles(state.obstacles, style, scene);
  for (const sim::AgentState& a : state.agents) {
    // someone not in the scene (yet, or any more) is nothing to see
    if (sim::offstage(a)) continue;
    if (a.kind == sim::AgentKind::Robot) {
      add_robot(a, spec.platform, style, scene);
    } else {
      add_pedestrian(a, state.t_s, style.body, scene);
    }
  }
}

}  // namespace socnav::sensors
