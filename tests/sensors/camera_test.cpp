// The depth camera against analytic values: every expected number below comes from the
// pinhole model and the geometry of the scene, not from the renderer.

#include "socnav/sensors/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "socnav/core/error.h"

namespace socnav::sensors {
namespace {

// odd sizes put a pixel centre exactly on the optical axis
CameraConfig odd_camera(int w = 81, int h = 51) {
  CameraConfig c;
  c.width_px = w;
  c.height_px = h;
  return c;
}

CameraPose at_height(double h_m, double pitch_deg = 0.0) {
  CameraPose p;
  p.position = Vec3(0, 0, h_m);
  p.pitch = deg_to_rad(pitch_deg);
  return p;
}

Primitive cylinder(double x, double y, double r, double top_m = 2.0) {
  Primitive p;
  p.kind = PrimitiveKind::Cylinder;
  p.a = Vec3(x, y, 0.0);
  p.b = Vec3(x, y, top_m);
  p.radius = r;
  return p;
}

Primitive wall(double x0, double y0, double x1, double y1, double height_m = 2.5) {
  Primitive p;
  p.kind = PrimitiveKind::Wall;
  p.a = Vec3(x0, y0, 0);
  p.b = Vec3(x1, y1, 0);
  p.radius = height_m;
  return p;
}

// the unnormalised camera-frame ray of pixel (u, v): (1, a, b), so x along it is z-depth
double ray_a(const DepthCamera& cam, int u) { return -(u + 0.5 - 0.5 * cam.width()) / cam.focal_px(); }
double ray_b(const DepthCamera& cam, int v) { return -(v + 0.5 - 0.5 * cam.height()) / cam.focal_px(); }

float at(const std::vector<float>& img, const DepthCamera& cam, int u, int v) { return img[v * cam.width() + u]; }

TEST(DepthCamera, FocalLengthAndVerticalFieldOfViewFromAspectRatio) {
  const DepthCamera cam(CameraConfig{});  // 80 x 50, 70 degrees
  EXPECT_NEAR(cam.focal_px(), 40.0 / std::tan(deg_to_rad(35.0)), 1e-9);
  EXPECT_NEAR(cam.vfov_deg(), 2.0 * rad_to_deg(std::atan(25.0 / cam.focal_px())), 1e-9);
  EXPECT_NEAR(cam.vfov_deg(), 47.3, 0.1);
}

TEST(DepthCamera, CylinderAheadReadsDistanceMinusRadiusAndSpansItsAngle) {
  DepthCamera cam(odd_camera());
  const double d = 2.0, r = 0.3;
  Scene scene;
  scene.add(cylinder(d, 0.0, r));
  std::vector<float> depth;
  cam.render(scene, at_height(1.0), depth);
  const int cu = cam.width() / 2, cv = cam.height() / 2;
  EXPECT_NEAR(at(depth, cam, cu, cv), d - r, 1e-5);
  // on the horizon row a column sees the cylinder iff its ray is within asin(r/d) of the axis
  const double half_angle = std::asin(r / d);
  int covered = 0;
  for (int u = 0; u < cam.width(); ++u) {
    const double angle = std::atan(std::abs(ray_a(cam, u)));
    ASSERT_GT(std::abs(angle - half_angle), 1e-4) << "pick a geometry with no pixel on the silhouette";
    const bool expected = angle < half_angle;
    EXPECT_EQ(at(depth, cam, u, cv) > 0.0f, expected) << "column " << u;
    covered += expected;
    if (expected) {
      // (s - d)^2 + (a s)^2 = r^2, the near root
      const double a = ray_a(cam, u);
      const double s = (d - std::sqrt(d * d - (1 + a * a) * (d * d - r * r))) / (1 + a * a);
      EXPECT_NEAR(at(depth, cam, u, cv), s, 1e-5) << "column " << u;
    }
  }
  EXPECT_GT(covered, 10);
}

TEST(DepthCamera, WallFacingTheCameraReadsItsDistanceAboveTheFloor) {
  DepthCamera cam(CameraConfig{});
  const double d = 2.5, h = 1.0;
  Scene scene;
  scene.add(wall(d, -20, d, 20));
  std::vector<float> depth;
  cam.render(scene, at_height(h), depth);
  for (int v = 0; v < cam.height(); ++v) {
    const double b = ray_b(cam, v);
    // the floor is hit at z-depth h / -b, the wall at d: the nearer shows
    const double floor_z = b < 0 ? h / -b : INFINITY;
    const double expected = std::min(floor_z, d);
    for (int u = 0; u < cam.width(); ++u) {
      ASSERT_NEAR(at(depth, cam, u, v), expected, 1e-5) << u << ", " << v;
    }
  }
}

TEST(DepthCamera, FloorDepthsFollowHeightAndPitch) {
  for (const double pitch_deg : {0.0, 10.0, -5.0}) {
    DepthCamera cam(CameraConfig{});
    const double h = 0.104, theta = deg_to_rad(pitch_deg);
    std::vector<float> depth;
    cam.render(Scene{}, at_height(h, pitch_deg), depth);
    int floor_pixels = 0;
    for (int v = 0; v < cam.height(); ++v) {
      for (int u = 0; u < cam.width(); ++u) {
        // world-up component of the camera ray (1, a, b) tilted down by theta
        const double down = std::sin(theta) - ray_b(cam, v) * std::cos(theta);
        const double z = down > 0 ? h / down : 0.0;
        const double expected = (z >= 0.05 && z <= 3.5) ? z : 0.0;
        ASSERT_NEAR(at(depth, cam, u, v), expected, 2e-5 * std::max(1.0, expected))
            << pitch_deg << ": " << u << ", " << v;
        floor_pixels += expected > 0;
      }
    }
    EXPECT_GT(floor_pixels, 200) << pitch_deg;
  }
}

TEST(DepthCamera, NearerBodyOccludesFartherOne) {
  DepthCamera cam(odd_camera());
  Scene scene;
  scene.add(cylinder(3.0, 0.0, 0.4));
  scene.add(cylinder(1.5, 0.0, 0.1));  // thin and near, in front of the far one
  std::vector<float> depth;
  cam.render(scene, at_height(1.0), depth);
  const int cu = cam.width() / 2, cv = cam.height() / 2;
  EXPECT_NEAR(at(depth, cam, cu, cv), 1.4, 1e-5);
  // a column beside the thin one but inside the wide one's silhouette sees the far one
  int u = cu + 1;
  while (std::atan(std::abs(ray_a(cam, u))) < std::asin(0.1 / 1.5) + 0.01) ++u;
  ASSERT_LT(std::atan(std::abs(ray_a(cam, u))), std::asin(0.4 / 3.0) - 0.01);
  const double a = ray_a(cam, u);
  const double far_surface = (3.0 - std::sqrt(9.0 - (1 + a * a) * (9.0 - 0.16))) / (1 + a * a);
  EXPECT_NEAR(at(depth, cam, u, cv), far_surface, 1e-5);
}

TEST(DepthCamera, NothingOutsideTheFieldOfViewOrBeyondRange) {
  DepthCamera cam(CameraConfig{});
  std::vector<float> floor_only, depth;
  cam.render(Scene{}, at_height(1.0), floor_only);
  Scene scene;
  scene.add(cylinder(-2.0, 0.0, 0.3));                                                        // behind
  scene.add(cylinder(2.0 * std::cos(deg_to_rad(40)), 2.0 * std::sin(deg_to_rad(40)), 0.05));  // 40 deg left
  scene.add(wall(3.6, -10, 3.6, 10));                                                         // beyond 3.5 m
  cam.render(scene, at_height(1.0), depth);
  EXPECT_EQ(depth, floor_only);
  // the same wall at 3.4 m is seen; the 3.5 m limit cuts the floor in front of it too
  Scene near_wall;
  near_wall.add(wall(3.4, -10, 3.4, 10));
  cam.render(near_wall, at_height(1.0), depth);
  EXPECT_NEAR(at(depth, cam, 40, 10), 3.4, 1e-5);
  EXPECT_EQ(at(floor_only, cam, 40, 10), kNoReturn);
}

TEST(DepthCamera, ColourSeesBeyondTheDepthRangeWhileDepthDoesNot) {
  // a person 4.06 m ahead: no depth return (3.5 m range), but the colour camera shows them
  DepthCamera cam(odd_camera());
  Scene scene;
  Primitive person = cylinder(4.06 + 0.25, 0.0, 0.25);
  person.colour = Colour{200, 30, 30};
  scene.add(person);
  std::vector<float> depth, depth_alone;
  std::vector<std::uint8_t> rgb;
  cam.render(scene, at_height(1.0), depth, &rgb);
  cam.render(scene, at_height(1.0), depth_alone);
  const int cu = cam.width() / 2, cv = cam.height() / 2;
  EXPECT_EQ(at(depth, cam, cu, cv), kNoReturn);
  EXPECT_EQ(depth, depth_alone) << "rendering colour must not change the depth image";
  const std::uint8_t* px = rgb.data() + 3 * (cv * cam.width() + cu);
  EXPECT_GT(px[0], 2 * px[1]) << "the person's red, not black: r=" << int(px[0]) << " g=" << int(px[1]);
  EXPECT_GT(px[0], 60);
}

TEST(DepthCamera, OwnBodyIsInvisibleToItsCamera) {
  DepthCamera cam(odd_camera());
  Scene scene;
  Primitive torso = cylinder(0.0, 0.0, 0.17);
  torso.owner = 3;
  scene.add(torso);
  scene.add(wall(2.0, -10, 2.0, 10));
  CameraPose pose = at_height(1.0);
  pose.owner = 3;
  std::vector<float> depth;
  cam.render(scene, pose, depth);
  EXPECT_NEAR(at(depth, cam, cam.width() / 2, cam.height() / 2), 2.0, 1e-5);
}

TEST(DepthCamera, BoxAndSphereAndCapsuleAtKnownDistances) {
  DepthCamera cam(odd_camera());
  const int cu = cam.width() / 2, cv = cam.height() / 2;
  std::vector<float> depth;
  Primitive p;
  p.kind = PrimitiveKind::Box;
  p.a = Vec3(2.0, 0.0, 1.0);
  p.b = Vec3(0.2, 0.5, 0.3);
  p.yaw = 0.0;
  Scene box;
  box.add(p);
  cam.render(box, at_height(1.0), depth);
  EXPECT_NEAR(at(depth, cam, cu, cv), 1.8, 1e-5);
  // turned 45 degrees: the nearest edge is at 2 - 0.2 * sqrt(2) for a 0.2 x 0.2 square
  p.b = Vec3(0.2, 0.2, 0.3);
  p.yaw = kPi / 4;
  Scene turned;
  turned.add(p);
  cam.render(turned, at_height(1.0), depth);
  EXPECT_NEAR(at(depth, cam, cu, cv), 2.0 - 0.2 * std::sqrt(2.0), 1e-5);
  Scene ball;
  ball.add(Primitive{PrimitiveKind::Sphere, Vec3(1.5, 0, 1.0), Vec3::Zero(), 0.25, 0.0, {}, -1});
  cam.render(ball, at_height(1.0), depth);
  EXPECT_NEAR(at(depth, cam, cu, cv), 1.25, 1e-5);
  // a capsule lying across the view at eye height
  Scene lying;
  lying.add(Primitive{PrimitiveKind::Capsule, Vec3(2.0, -1, 1.0), Vec3(2.0, 1, 1.0), 0.1, 0.0, {}, -1});
  cam.render(lying, at_height(1.0), depth);
  EXPECT_NEAR(at(depth, cam, cu, cv), 1.9, 1e-5);
}

TEST(DepthCamera, BadConfigGivesClearError) {
  auto error_of = [](CameraConfig c) -> std::string {
    try {
      DepthCamera cam(c);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  CameraConfig c;
  c.width_px = 0;
  EXPECT_EQ(error_of(c), "camera.width_px = 0 must be in [1, 8192]");
  c = CameraConfig{};
  c.height_px = -5;
  EXPECT_EQ(error_of(c), "camera.height_px = -5 must be in [1, 8192]");
  for (const double fov : {0.0, 180.0, 200.0, -10.0}) {
    c = CameraConfig{};
    c.hfov_deg = fov;
    EXPECT_NE(error_of(c).find("camera.hfov_deg"), std::string::npos) << fov;
    EXPECT_NE(error_of(c).find("must be in (0, 180)"), std::string::npos) << fov;
  }
  EXPECT_EQ(error_of(CameraConfig{}), "");
}

TEST(DepthCamera, NoiseHasTheConfiguredStatisticsAndIsSeeded) {
  CameraConfig c;
  c.noise.enabled = true;
  DepthCamera cam(c);
  Scene scene;
  scene.add(wall(2.0, -20, 2.0, 20));
  std::vector<float> a, b;
  EXPECT_THROW(cam.render(scene, at_height(1.0), a), Error);
  Rng rng1(5), rng2(5);
  cam.render(scene, at_height(1.6), a, nullptr, &rng1);
  cam.render(scene, at_height(1.6), b, nullptr, &rng2);
  EXPECT_EQ(a, b);
  // upper half: all wall at 2.0 m; sigma = 0.001 + 0.0025 * 4 = 0.011 m
  int holes = 0, n = 0;
  double sum = 0, sum2 = 0;
  for (int v = 0; v < cam.height() / 2; ++v) {
    for (int u = 0; u < cam.width(); ++u) {
      const float z = at(a, cam, u, v);
      if (z == kNoReturn) {
        ++holes;
        continue;
      }
      EXPECT_NEAR(z * 1000.0, std::round(z * 1000.0), 1e-3) << "whole millimetres";
      sum += z - 2.0;
      sum2 += (z - 2.0) * (z - 2.0);
      ++n;
    }
  }
  const int total = n + holes;
  EXPECT_NEAR(double(holes) / total, 0.02, 0.012);  // 2000 pixels: 3 standard errors
  EXPECT_NEAR(sum / n, 0.0, 0.0015);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.011, 0.0015);
}

}  // namespace
}  // namespace socnav::sensors
