#pragma once
// Ray-primitive intersections for rays from the origin along a unit direction `d`, in
// float, after Inigo Quilez's well-known closed forms. Each returns the distance along
// the ray to the nearest hit in front of the origin, or a negative value for a miss;
// `normal` (when not null) receives the outward unit normal at the hit.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace socnav::sensors::detail {

using V3 = Eigen::Vector3f;

inline float sphere(const V3& d, const V3& c, float r, V3* normal) {
  const float b = d.dot(c);
  const float h = b * b - (c.squaredNorm() - r * r);
  if (h < 0.0f) return -1.0f;
  const float t = b - std::sqrt(h);
  if (normal && t > 0.0f) *normal = (t * d - c) / r;
  return t;
}

inline float capsule(const V3& d, const V3& pa, const V3& pb, float r, V3* normal) {
  const V3 ba = pb - pa;
  const V3 oa = -pa;
  const float baba = ba.squaredNorm();
  const float bard = ba.dot(d);
  const float baoa = ba.dot(oa);
  const float rdoa = d.dot(oa);
  const float oaoa = oa.squaredNorm();
  const float a = baba - bard * bard;
  float b = baba * rdoa - baoa * bard;
  float c = baba * oaoa - baoa * baoa - r * r * baba;
  float h = b * b - a * c;
  if (h < 0.0f) return -1.0f;
  const float t_body = (-b - std::sqrt(h)) / a;
  const float y = baoa + t_body * bard;
  if (y > 0.0f && y < baba) {
    if (normal) *normal = (t_body * d - pa - ba * (y / baba)) / r;
    return t_body;
  }
  // the spherical cap on the side the body hit fell off
  const V3 centre = y <= 0.0f ? pa : pb;
  return sphere(d, centre, r, normal);
}

inline float cylinder(const V3& d, const V3& pa, const V3& pb, float r, V3* normal) {
  const V3 ba = pb - pa;
  const V3 oc = -pa;
  const float baba = ba.squaredNorm();
  const float bard = ba.dot(d);
  const float baoc = ba.dot(oc);
  const float k2 = baba - bard * bard;
  const float k1 = baba * oc.dot(d) - baoc * bard;
  const float k0 = baba * oc.squaredNorm() - baoc * baoc - r * r * baba;
  float h = k1 * k1 - k2 * k0;
  if (h < 0.0f) return -1.0f;
  h = std::sqrt(h);
  float t = (-k1 - h) / k2;
  const float y = baoc + t * bard;
  if (y > 0.0f && y < baba) {
    if (normal) *normal = (t * d - pa - ba * (y / baba)) / r;
    return t;
  }
  // a flat cap
  t = ((y < 0.0f ? 0.0f : baba) - baoc) / bard;
  if (std::abs(k1 + k2 * t) < h) {
    if (normal) *normal = ba * ((y < 0.0f ? -1.0f : 1.0f) / std::sqrt(baba));
    return t;
  }
  return -1.0f;
}

/// An oriented box: centre `c`, unit axes `ax[3]`, half extents `half`.
inline float box(const V3& d, const V3& c, const V3* ax, const V3& half, V3* normal) {
  float t_near = -INFINITY, t_far = INFINITY;
  int near_axis = 0;
  float near_sign = 1.0f;
  for (int i = 0; i < 3; ++i) {
    const float o = -c.dot(ax[i]);  // origin in the box frame
    const float di = d.dot(ax[i]);
    const float inv = 1.0f / di;
    float t0 = (-half[i] - o) * inv, t1 = (half[i] - o) * inv;
    float sign = -1.0f;
    if (t0 > t1) {
      std::swap(t0, t1);
      sign = 1.0f;
    }
    if (t0 > t_near) {
      t_near = t0;
      near_axis = i;
      near_sign = sign;
    }
    t_far = std::min(t_far, t1);
  }
  if (t_near > t_far || t_far <= 0.0f || t_near <= 0.0f) return -1.0f;
  if (normal) *normal = near_sign * ax[near_axis];
  return t_near;
}

/// A parallelogram q0 + s u + w v, s and w in [0, 1], with u perpendicular to v and unit
/// normal n; the normal returned faces the ray's origin.
inline float parallelogram(const V3& d, const V3& q0, const V3& u, const V3& v, const V3& n, float uu, float vv,
                           V3* normal) {
  const float denom = n.dot(d);
  if (std::abs(denom) < 1e-9f) return -1.0f;
  const float t = n.dot(q0) / denom;
  if (t <= 0.0f) return -1.0f;
  const V3 rel = t * d - q0;
  const float s = rel.dot(u), w = rel.dot(v);
  if (s < 0.0f || s > uu || w < 0.0f || w > vv) return -1.0f;
  if (normal) *normal = denom < 0.0f ? n : V3(-n);
  return t;
}

}  // namespace socnav::sensors::detail
