#include "socnav/sensors/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "intersect.h"
#include "socnav/core/error.h"

namespace socnav::sensors {

using detail::V3;

void CameraConfig::validate() const {
  auto bad = [](const std::string& key, const std::string& why) { throw Error("camera." + key + " " + why); };
  if (width_px <= 0 || width_px > 8192) bad("width_px", "= " + std::to_string(width_px) + " must be in [1, 8192]");
  if (height_px <= 0 || height_px > 8192) {
    bad("height_px", "= " + std::to_string(height_px) + " must be in [1, 8192]");
  }
  if (!(hfov_deg > 0.0 && hfov_deg < 180.0)) bad("hfov_deg", "= " + std::to_string(hfov_deg) + " must be in (0, 180)");
  if (!(near_m > 0.0 && near_m < far_m)) bad("near_m", "must be positive and below far_m");
  if (!(far_m <= 1000.0)) bad("far_m", "must be at most 1000");
  if (noise.sigma_base_m < 0 || noise.sigma_per_m2 < 0) bad("noise", "sigmas must not be negative");
  if (!(noise.dropout_probability >= 0.0 && noise.dropout_probability <= 1.0)) {
    bad("noise.dropout_probability", "must be in [0, 1]");
  }
  if (noise.quantisation_m < 0) bad("noise.quantisation_m", "must not be negative");
}

CameraPose mounted_pose(const sim::AgentState& agent, const sim::CameraMount& mount) {
  CameraPose pose;
  const Vec2 p = agent.position + mount.forward_offset_m * unit_from_angle(agent.heading);
  pose.position = Vec3(p.x(), p.y(), mount.height_m);
  pose.yaw = agent.heading;
  pose.pitch = deg_to_rad(mount.pitch_deg);
  pose.owner = agent.id;
  return pose;
}

DepthCamera::DepthCamera(const CameraConfig& config) : config_(config) {
  config_.validate();
  const int w = config_.width_px, h = config_.height_px;
  focal_px_ = 0.5 * w / std::tan(deg_to_rad(config_.hfov_deg) / 2.0);
  const std::size_t n = std::size_t(w) * h;
  ray_x_.resize(n);
  ray_y_.resize(n);
  ray_z_.resize(n);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      // through the pixel's centre; +y is left (image u grows right), +z is up (v grows down)
      const Eigen::Vector3d d(1.0, -(u + 0.5 - 0.5 * w) / focal_px_, -(v + 0.5 - 0.5 * h) / focal_px_);
      const Eigen::Vector3d unit = d.normalized();
      const std::size_t i = std::size_t(v) * w + u;
      ray_x_[i] = float(unit.x());
      ray_y_[i] = float(unit.y());
      ray_z_[i] = float(unit.z());
    }
  }
  zbuffer_.resize(n);
  hit_.resize(n);
  normal_.resize(3 * n);
}

double DepthCamera::vfov_deg() const { return rad_to_deg(2.0 * std::atan(0.5 * config_.height_px / focal_px_)); }

namespace {

constexpr std::int32_t kNothing = -1;
constexpr std::int32_t kFloor = -2;

// A primitive in the camera frame, ready for intersection.
struct Local {
  PrimitiveKind kind;
  V3 a, b, u, v, n;
  V3 axes[3];
  float radius = 0, uu = 0, vv = 0;
  V3 lo, hi;  // camera-frame bounding box
};

struct Frame {
  Eigen::Matrix3d world_to_camera;  // rows: forward, left, up
  Eigen::Vector3d origin;
  V3 to_camera(const Vec3& p) const { return (world_to_camera * (p - origin)).cast<float>(); }
  V3 rotate(const Vec3& v) const { return (world_to_camera * v).cast<float>(); }
};

Frame make_frame(const CameraPose& pose) {
  const double cy = std::cos(pose.yaw), sy = std::sin(pose.yaw);
  const double cp = std::cos(pose.pitch), sp = std::sin(pose.pitch);
  Frame f;
  f.world_to_camera.row(0) = Eigen::RowVector3d(cy * cp, sy * cp, -sp);  // forward, tilted down by pitch
  f.world_to_camera.row(1) = Eigen::RowVector3d(-sy, cy, 0.0);           // left
  f.world_to_camera.row(2) = Eigen::RowVector3d(cy * sp, sy * sp, cp);   // up
  f.origin = pose.position;
  return f;
}

void bound(Local& l, const V3& p, float pad) {
  l.lo = l.lo.cwiseMin(p - V3::Constant(pad));
  l.hi = l.hi.cwiseMax(p + V3::Constant(pad));
}

Local localise(const Primitive& p, const Frame& f) {
  Local l;
  l.kind = p.kind;
  l.radius = float(p.radius);
  l.lo = V3::Constant(INFINITY);
  l.hi = V3::Constant(-INFINITY);
  switch (p.kind) {
    case PrimitiveKind::Sphere:
      l.a = f.to_camera(p.a);
      bound(l, l.a, l.radius);
      break;
    case PrimitiveKind::Capsule:
    case PrimitiveKind::Cylinder:
      l.a = f.to_camera(p.a);
      l.b = f.to_camera(p.b);
      bound(l, l.a, l.radius);
      bound(l, l.b, l.radius);
      break;
    case PrimitiveKind::Box: {
      l.a = f.to_camera(p.a);
      l.b = p.b.cast<float>();
      const double c = std::cos(p.yaw), s = std::sin(p.yaw);
      l.axes[0] = f.rotate(Vec3(c, s, 0));
      l.axes[1] = f.rotate(Vec3(-s, c, 0));
      l.axes[2] = f.rotate(Vec3(0, 0, 1));
      const V3 extent =
          l.axes[0].cwiseAbs() * l.b.x() + l.axes[1].cwiseAbs() * l.b.y() + l.axes[2].cwiseAbs() * l.b.z();
      l.lo = l.a - extent;
      l.hi = l.a + extent;
      break;
    }
    case PrimitiveKind::Wall: {
      const Vec3 a0(p.a.x(), p.a.y(), 0.0), b0(p.b.x(), p.b.y(), 0.0), top(0, 0, p.radius);
      l.a = f.to_camera(a0);
      l.u = f.rotate(b0 - a0);
      l.v = f.rotate(top);
      l.n = l.u.cross(l.v).normalized();
      l.uu = l.u.squaredNorm();
      l.vv = l.v.squaredNorm();
      for (const V3& c : {l.a, V3(l.a + l.u), V3(l.a + l.v), V3(l.a + l.u + l.v)}) bound(l, c, 0.0f);
      break;
    }
  }
  return l;
}

float intersect(const Local& l, const V3& d, V3* normal) {
  switch (l.kind) {
    case PrimitiveKind::Sphere:
      return detail::sphere(d, l.a, l.radius, normal);
    case PrimitiveKind::Capsule:
      return detail::capsule(d, l.a, l.b, l.radius, normal);
    case PrimitiveKind::Cylinder:
      return detail::cylinder(d, l.a, l.b, l.radius, normal);
    case PrimitiveKind::Box:
      return detail::box(d, l.a, l.axes, l.b, normal);
    case PrimitiveKind::Wall:
      return detail::parallelogram(d, l.a, l.u, l.v, l.n, l.uu, l.vv, normal);
  }
  return -1.0f;
}

}  // namespace

template <bool kShade>
void DepthCamera::cast(const Scene& scene, const CameraPose& pose) {
  const int w = config_.width_px, h = config_.height_px;
  const std::size_t n = std::size_t(w) * h;
  const Frame frame = make_frame(pose);
  const V3 up = frame.rotate(Vec3(0, 0, 1));
  const float height = float(pose.position.z());

  // the floor, analytically: where the ray drops to z = 0
  for (std::size_t i = 0; i < n; ++i) {
    const float down = ray_x_[i] * up.x() + ray_y_[i] * up.y() + ray_z_[i] * up.z();
    if (height > 0.0f && down < -1e-6f) {
      zbuffer_[i] = -height / down * ray_x_[i];
      hit_[i] = kFloor;
      if constexpr (kShade) normal_[3 * i] = up.x(), normal_[3 * i + 1] = up.y(), normal_[3 * i + 2] = up.z();
    } else {
      zbuffer_[i] = INFINITY;
      hit_[i] = kNothing;
    }
  }

  // depth has a range, a colour camera does not: the RGB pass keeps what lies beyond it
  // (the depth image is the same either way, since the nearest hit within range wins)
  const float cull = kShade ? INFINITY : float(config_.far_m), f = float(focal_px_);
  const float cu = 0.5f * w - 0.5f, cv = 0.5f * h - 0.5f;
  const std::vector<Primitive>& prims = scene.primitives();
  for (std::size_t k = 0; k < prims.size(); ++k) {
    if (prims[k].owner >= 0 && prims[k].owner == pose.owner) continue;
    const Local l = localise(prims[k], frame);
    // z-depth is the camera-frame x: skip what is wholly behind or beyond the depth range
    if (l.hi.x() < 1e-3f || l.lo.x() > cull) continue;
    // pixels under the box: u = cu - f y / x, v = cv - f z / x over the box's corners
    const float x0 = std::max(l.lo.x(), 1e-3f), x1 = l.hi.x();
    const float y_max = std::max(l.hi.y() / x0, l.hi.y() / x1), y_min = std::min(l.lo.y() / x0, l.lo.y() / x1);
    const float z_max = std::max(l.hi.z() / x0, l.hi.z() / x1), z_min = std::min(l.lo.z() / x0, l.lo.z() / x1);
    const int u0 = std::max(0, int(std::floor(cu - f * y_max))), u1 = std::min(w - 1, int(std::ceil(cu - f * y_min)));
    const int v0 = std::max(0, int(std::floor(cv - f * z_max))), v1 = std::min(h - 1, int(std::ceil(cv - f * z_min)));
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) {
        const std::size_t i = std::size_t(v) * w + u;
        const V3 d(ray_x_[i], ray_y_[i], ray_z_[i]);
        V3 nrm;
        const float t = intersect(l, d, kShade ? &nrm : nullptr);
        if (t <= 0.0f) continue;
        const float z = t * d.x();
        if (z < zbuffer_[i]) {
          zbuffer_[i] = z;
          hit_[i] = std::int32_t(k);
          if constexpr (kShade) normal_[3 * i] = nrm.x(), normal_[3 * i + 1] = nrm.y(), normal_[3 * i + 2] = nrm.z();
        }
      }
    }
  }
}

void DepthCamera::render(const Scene& scene, const CameraPose& pose, std::vector<float>& depth,
                         std::vector<std::uint8_t>* rgb, Rng* noise_rng) {
  if (config_.noise.enabled && !noise_rng) throw Error("DepthCamera: noise is enabled but no random generator given");
  const std::size_t n = zbuffer_.size();
  if (rgb) {
    cast<true>(scene, pose);
  } else {
    cast<false>(scene, pose);
  }
  depth.resize(n);
  const float near = float(config_.near_m), far = float(config_.far_m);
  for (std::size_t i = 0; i < n; ++i) {
    const float z = zbuffer_[i];
    depth[i] = (z >= near && z <= far) ? z : kNoReturn;
  }
  if (config_.noise.enabled) apply_noise(depth, *noise_rng);
  if (!rgb) return;

  // Lambert shading under a light from above and slightly behind-left, plus ambient
  const Frame frame = make_frame(pose);
  const V3 light = frame.rotate(Vec3(0.3, 0.4, 1.0).normalized());
  rgb->resize(3 * n);
  const std::vector<Primitive>& prims = scene.primitives();
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t* px = rgb->data() + 3 * i;
    if (hit_[i] == kNothing) {
      px[0] = px[1] = px[2] = 0;
      continue;
    }
    const Colour c = hit_[i] == kFloor ? scene.floor_colour : prims[hit_[i]].colour;
    const V3 nrm(normal_[3 * i], normal_[3 * i + 1], normal_[3 * i + 2]);
    const float shade = 0.4f + 0.6f * std::max(0.0f, nrm.dot(light));
    px[0] = std::uint8_t(std::lround(c.r * shade));
    px[1] = std::uint8_t(std::lround(c.g * shade));
    px[2] = std::uint8_t(std::lround(c.b * shade));
  }
}

void DepthCamera::apply_noise(std::vector<float>& depth, Rng& rng) const {
  const DepthNoise& nz = config_.noise;
  const float near = float(config_.near_m), far = float(config_.far_m);
  for (float& z : depth) {
    if (z == kNoReturn) continue;
    if (rng.uniform() < nz.dropout_probability) {
      z = kNoReturn;
      continue;
    }
    double noisy = z + (nz.sigma_base_m + nz.sigma_per_m2 * double(z) * z) * rng.normal();
    if (nz.quantisation_m > 0) noisy = std::round(noisy / nz.quantisation_m) * nz.quantisation_m;
    z = (noisy >= near && noisy <= far) ? float(noisy) : kNoReturn;
  }
}

}  // namespace socnav::sensors
