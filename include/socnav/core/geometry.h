#pragma once
/// @file
/// Planar geometry: vectors, angles, frames and wall segments. Angles are radians,
/// counter-clockwise from the world x axis; lengths are metres.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace socnav {

using Vec2 = Eigen::Vector2d;

constexpr double kPi = 3.14159265358979323846;

inline double deg_to_rad(double deg) { return deg * kPi / 180.0; }
inline double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

/// Wraps an angle to (-pi, pi].
inline double wrap_angle(double a) {
  if (a > -kPi && a <= kPi) return a;  // the common case, without a division
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

/// z component of the 3-D cross product.
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// `v` turned by +90 degrees (to its left).
inline Vec2 perp_left(const Vec2& v) { return {-v.y(), v.x()}; }

inline Vec2 unit_from_angle(double a) { return {std::cos(a), std::sin(a)}; }

inline Vec2 rotate(const Vec2& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

/// A world-frame vector expressed in a frame turned by `heading` (x forward, y left).
inline Vec2 world_to_body(const Vec2& v, double heading) { return rotate(v, -heading); }
inline Vec2 body_to_world(const Vec2& v, double heading) { return rotate(v, heading); }

/// Unit vector of `v`, or zero when `v` is (almost) zero.
inline Vec2 unit_or_zero(const Vec2& v) {
  const double n = v.norm();
  return n > 1e-12 ? Vec2(v / n) : Vec2::Zero();
}

/// A straight wall between two points.
struct Segment {
  Vec2 a = Vec2::Zero();
  Vec2 b = Vec2::Zero();
};

/// The point of `s` closest to `p`.
inline Vec2 closest_point(const Segment& s, const Vec2& p) {
  const Vec2 ab = s.b - s.a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return s.a;
  const double t = std::clamp((p - s.a).dot(ab) / len2, 0.0, 1.0);
  return s.a + t * ab;
}

inline double distance_to(const Segment& s, const Vec2& p) { return (p - closest_point(s, p)).norm(); }

/// Whether two segments cross, each point strictly on the other's opposite sides (touching
/// end points and collinear overlaps do not count).
inline bool segments_cross(const Segment& s, const Segment& t) {
  const auto side = [](const Vec2& a, const Vec2& b, const Vec2& p) {
    const Vec2 ab = b - a, ap = p - a;
    return ab.x() * ap.y() - ab.y() * ap.x();
  };
  return side(s.a, s.b, t.a) * side(s.a, s.b, t.b) < 0 && side(t.a, t.b, s.a) * side(t.a, t.b, s.b) < 0;
}

}  // namespace socnav
