// Bodies built from the simulator's state, as the camera sees them, and image files.

#include "socnav/sensors/scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "socnav/core/error.h"
#include "socnav/sensors/camera.h"
#include "socnav/sensors/image_io.h"

namespace socnav::sensors {
namespace {

sim::AgentState pedestrian(int id, const Vec2& at, double heading, double speed) {
  sim::AgentState a;
  a.id = id;
  a.kind = sim::AgentKind::Pedestrian;
  a.position = at;
  a.heading = heading;
  a.velocity = speed * unit_from_angle(heading);
  return a;
}

sim::AgentState robot_at(const Vec2& at) {
  sim::AgentState r;
  r.id = 0;
  r.kind = sim::AgentKind::Robot;
  r.position = at;
  return r;
}

CameraPose eye(double height_m = 1.0) {
  CameraPose p;
  p.position = Vec3(0, 0, height_m);
  p.owner = 99;
  return p;
}

TEST(Scene, PedestrianPixelsHaveThatPedestriansColour) {
  sim::WorldSpec spec;
  sim::WorldState state;
  state.agents = {robot_at(Vec2(-20, 0)), pedestrian(1, Vec2(2.0, 0.6), kPi, 0.0),
                  pedestrian(2, Vec2(2.0, -0.6), kPi, 0.0)};
  Scene scene;
  build_scene(spec, state, SceneStyle{}, scene);
  DepthCamera cam(CameraConfig{81, 51, 70.0, 0.05, 3.5, {}});
  std::vector<float> depth;
  std::vector<std::uint8_t> rgb;
  cam.render(scene, eye(), depth, &rgb);
  for (const auto& [id, y] : {std::pair{1, 0.6}, std::pair{2, -0.6}}) {
    // the torso's axis, one row above the horizon (1.0 m + a little, inside 0.85-1.45 m)
    const int u = int(std::lround(40.0 - cam.focal_px() * y / 2.0));
    const int v = 24;
    const std::size_t i = std::size_t(v) * 81 + u;
    const Colour want = pedestrian_colour(id);
    const double shade = double(rgb[3 * i]) / want.r;
    EXPECT_GT(shade, 0.35);
    EXPECT_NEAR(rgb[3 * i + 1], want.g * shade, 2.0) << id;
    EXPECT_NEAR(rgb[3 * i + 2], want.b * shade, 2.0) << id;
    // and the depth there is the torso's front: about 2 - 0.17 m
    EXPECT_NEAR(depth[i], 2.0 - 0.17, 0.03) << id;
  }
}

TEST(Scene, PedestrianColoursAreDistinctAndNotGrey) {
  for (int i = 1; i <= 12; ++i) {
    const Colour a = pedestrian_colour(i);
    EXPECT_GT(std::max({a.r, a.g, a.b}) - std::min({a.r, a.g, a.b}), 100) << i;
    for (int j = 1; j < i; ++j) {
      const Colour b = pedestrian_colour(j);
      EXPECT_GT(std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b), 40) << i << " vs " << j;
    }
  }
}

std::vector<float> view_of(const sim::AgentState& walker, double t_s) {
  sim::WorldSpec spec;
  sim::WorldState state;
  state.t_s = t_s;
  state.agents = {robot_at(Vec2(-20, 0)), walker};
  Scene scene;
  build_scene(spec, state, SceneStyle{}, scene);
  DepthCamera cam(CameraConfig{160, 100, 70.0, 0.05, 3.5, {}});
  std::vector<float> depth;
  cam.render(scene, eye(), depth);
  return depth;
}

// seen from the side, a walker's legs move between frames; someone standing is still
TEST(Scene, LegsSwingWithWalkingSpeed) {
  const auto walking = pedestrian(1, Vec2(2.5, 0), kPi / 2, 1.2);
  const auto standing = pedestrian(1, Vec2(2.5, 0), kPi / 2, 0.0);
  int changed_walking = 0, changed_standing = 0;
  const auto w0 = view_of(walking, 0.0), w1 = view_of(walking, 0.3);
  const auto s0 = view_of(standing, 0.0), s1 = view_of(standing, 0.3);
  for (std::size_t i = 0; i < w0.size(); ++i) {
    changed_walking += std::abs(w0[i] - w1[i]) > 0.05f;
    changed_standing += std::abs(s0[i] - s1[i]) > 0.05f;
  }
  EXPECT_GT(changed_walking, 100);
  EXPECT_EQ(changed_standing, 0);
}

TEST(Scene, RobotIsABoxOfItsFootprintAndHeight) {
  sim::WorldSpec spec;
  spec.platform.radius_m = 0.22;
  spec.platform.height_m = 0.141;
  sim::WorldState state;
  state.agents = {robot_at(Vec2(1.5, 0))};
  Scene scene;
  build_scene(spec, state, SceneStyle{}, scene);
  ASSERT_EQ(scene.primitives().size(), 1u);
  const Primitive& box = scene.primitives()[0];
  EXPECT_EQ(box.kind, PrimitiveKind::Box);
  EXPECT_NEAR(box.b.x(), 0.22 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(box.a.z() + box.b.z(), 0.141, 1e-12);
  // a low camera looking at it sees its face at 1.5 - 0.156 m
  DepthCamera cam(CameraConfig{81, 51, 70.0, 0.05, 3.5, {}});
  std::vector<float> depth;
  cam.render(scene, eye(0.07), depth);
  EXPECT_NEAR(depth[25 * 81 + 40], 1.5 - 0.22 / std::sqrt(2.0), 1e-5);
}

TEST(Scene, WallsStandOnTheFloorSegments) {
  sim::WorldSpec spec;
  spec.scenario.walls = {{Vec2(-1, 2), Vec2(5, 2)}};
  sim::WorldState state;
  state.agents = {robot_at(Vec2(0, 0))};
  Scene scene;
  SceneStyle style;
  style.wall_height_m = 2.5;
  build_scene(spec, state, style, scene);
  ASSERT_EQ(scene.primitives().size(), 2u);
  EXPECT_EQ(scene.primitives()[0].kind, PrimitiveKind::Wall);
  EXPECT_EQ(scene.primitives()[0].radius, 2.5);
}

// Obstacles through build_scene, seen by the camera of a robot standing at (1, -0.5) and
// facing 20 degrees left of +x. Expected depths come from the footprint's geometry in the
// camera's frame: the ray of pixel (u, v) runs along (1, a, b) in (forward, left, up), so
// the hit's forward distance is its z-depth.
struct TurnedRobotView {
  const Vec2 robot_position{1.0, -0.5};
  const double heading = deg_to_rad(20.0);
  DepthCamera cam{CameraConfig{81, 51, 70.0, 0.05, 10.0, {}}};
  std::vector<float> depth;
  std::vector<std::uint8_t> rgb;

  void render(const sim::Obstacle& o) {
    sim::WorldState state;
    sim::AgentState r = robot_at(robot_position);
    r.heading = heading;
    state.agents = {r};
    state.obstacles = {o};
    Scene scene;
    build_scene(sim::WorldSpec{}, state, SceneStyle{}, scene);
    CameraPose pose;
    pose.position = Vec3(robot_position.x(), robot_position.y(), 1.0);
    pose.yaw = heading;
    pose.owner = 0;
    cam.render(scene, pose, depth, &rgb);
  }
  /// A world point in the camera's floor plane: (forward, left).
  Vec2 local(const Vec2& p) const { return world_to_body(p - robot_position, heading); }
  double a(int u) const { return -(u + 0.5 - 0.5 * cam.width()) / cam.focal_px(); }
  double b(int v) const { return -(v + 0.5 - 0.5 * cam.height()) / cam.focal_px(); }
  float at(int u, int v) const { return depth[std::size_t(v) * cam.width() + u]; }
};

/// The forward distance s at which the floor-plane ray (1, a) first meets a circle, or -1.
double ray_circle(double a, const Vec2& c, double r) {
  const double k = c.x() + a * c.y();
  const double disc = k * k - (1 + a * a) * (c.squaredNorm() - r * r);
  return disc < 0 ? -1.0 : (k - std::sqrt(disc)) / (1 + a * a);
}

/// The same for a rectangle (centre c, half sizes h, turned by yaw), by the slab method in
/// the rectangle's own frame.
double ray_rectangle(double a, const Vec2& c, const Vec2& h, double yaw) {
  const Vec2 origin = rotate(-c, -yaw), dir = rotate(Vec2(1.0, a), -yaw);
  double lo = -1e9, hi = 1e9;
  for (int i = 0; i < 2; ++i) {
    if (std::abs(dir[i]) < 1e-15) {
      if (std::abs(origin[i]) > h[i]) return -1.0;
      continue;
    }
    double t0 = (-h[i] - origin[i]) / dir[i], t1 = (h[i] - origin[i]) / dir[i];
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  }
  return lo <= hi && lo > 0 ? lo : -1.0;
}

/// Compares every pixel whose ray meets the footprint at a height inside (0, height) with
/// `expected(a)`, away from silhouettes and the top edge; returns how many it compared.
template <typename Expected>
int compare_depths(const TurnedRobotView& view, double height_m, Expected expected) {
  int compared = 0;
  for (int v = 0; v < view.cam.height(); ++v) {
    for (int u = 0; u < view.cam.width(); ++u) {
      const double s = expected(view.a(u));
      const double z = 1.0 + view.b(v) * s;  // the hit's height
      const bool near_edge = std::abs(expected(view.a(u) + 0.6 / view.cam.focal_px()) - s) > 0.05 ||
                             std::abs(expected(view.a(u) - 0.6 / view.cam.focal_px()) - s) > 0.05;
      if (s <= 0 || near_edge || z < 0.02 || z > height_m - 0.02) continue;
      EXPECT_NEAR(view.at(u, v), s, 1e-3) << "pixel " << u << ", " << v;
      ++compared;
    }
  }
  return compared;
}

TEST(Scene, CylinderObstacleDepthToTheMillimetre) {
  sim::Obstacle pillar;
  pillar.shape = sim::ObstacleShape::Cylinder;
  pillar.centre = {3.5, 0.6};
  pillar.radius_m = 0.35;
  pillar.height_m = 1.6;
  TurnedRobotView view;
  view.render(pillar);
  const Vec2 c = view.local(pillar.centre);
  const int compared = compare_depths(view, pillar.height_m, [&](double a) { return ray_circle(a, c, 0.35); });
  EXPECT_GT(compared, 100);
}

TEST(Scene, RotatedBoxObstacleDepthToTheMillimetre) {
  sim::Obstacle crate;
  crate.shape = sim::ObstacleShape::Box;
  crate.centre = {3.0, 0.2};
  crate.half_size_m = {0.6, 0.25};
  crate.yaw_rad = deg_to_rad(55.0);
  crate.height_m = 0.8;  // below the camera: the top is seen from above
  TurnedRobotView view;
  view.render(crate);
  const Vec2 c = view.local(crate.centre);
  const double yaw = crate.yaw_rad - view.heading;
  const int compared = compare_depths(view, crate.height_m,
                                      [&](double a) { return ray_rectangle(a, c, crate.half_size_m, yaw); });
  EXPECT_GT(compared, 50);
}

TEST(Scene, ObstaclesHaveTheirOwnColour) {
  sim::Obstacle pillar;
  pillar.centre = {3.5, 0.6};
  pillar.radius_m = 0.35;
  pillar.height_m = 2.5;
  TurnedRobotView view;
  view.render(pillar);
  const Vec2 c = view.local(pillar.centre);
  // the pixel on the pillar's axis, at the horizon
  const int u = int(std::lround(40.5 - view.cam.focal_px() * c.y() / c.x() - 0.5));
  const std::size_t i = std::size_t(25) * 81 + u;
  const Colour want = SceneStyle{}.obstacle;
  const double shade = double(view.rgb[3 * i]) / want.r;
  EXPECT_GT(shade, 0.35);
  EXPECT_NEAR(view.rgb[3 * i + 1], want.g * shade, 2.0);
  EXPECT_NEAR(view.rgb[3 * i + 2], want.b * shade, 2.0);
  // no pedestrian wears it: each of theirs has a channel at 255
  for (int id = 1; id <= 50; ++id) {
    const Colour p = pedestrian_colour(id);
    EXPECT_EQ(std::max({p.r, p.g, p.b}), 255) << id;
  }
  EXPECT_LT(std::max({want.r, want.g, want.b}), 200);
}

TEST(ImageFiles, DepthPngIsSixteenBitMillimetres) {
  const std::string path = (std::filesystem::temp_directory_path() / "socnav_depth_test.png").string();
  const std::vector<float> depth{0.0f, 1.2344f, 3.5f, 0.0504f, 2.0f, 1.0f};
  write_depth_png(path, depth, 3, 2);
  const cv::Mat back = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_16UC1);
  ASSERT_EQ(back.cols, 3);
  EXPECT_EQ(back.at<std::uint16_t>(0, 0), 0);
  EXPECT_EQ(back.at<std::uint16_t>(0, 1), 1234);
  EXPECT_EQ(back.at<std::uint16_t>(0, 2), 3500);
  EXPECT_EQ(back.at<std::uint16_t>(1, 0), 50);
  EXPECT_THROW(write_depth_png(path, depth, 4, 2), Error);
}

TEST(ImageFiles, RgbPngKeepsChannelOrder) {
  const std::string path = (std::filesystem::temp_directory_path() / "socnav_rgb_test.png").string();
  write_rgb_png(path, {255, 0, 0, 0, 0, 255}, 2, 1);
  const cv::Mat back = cv::imread(path, cv::IMREAD_COLOR);  // BGR
  EXPECT_EQ(back.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(back.at<cv::Vec3b>(0, 1), cv::Vec3b(255, 0, 0));
}

TEST(ImageFiles, DepthVisualisationIsWarmNearCoolFarAndBlackForNoReturn) {
  const std::string path = (std::filesystem::temp_directory_path() / "socnav_vis_test.png").string();
  write_depth_vis_png(path, {0.0f, 0.3f, 3.4f}, 3, 1, 3.5);
  const cv::Mat back = cv::imread(path, cv::IMREAD_COLOR);  // BGR
  ASSERT_EQ(back.cols, 3);
  EXPECT_EQ(back.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
  const cv::Vec3b near = back.at<cv::Vec3b>(0, 1), far = back.at<cv::Vec3b>(0, 2);
  EXPECT_GT(near[2], 2 * near[0]) << "near is red";
  EXPECT_GT(far[0], far[2] + 30) << "far is blue";
}

}  // namespace
}  // namespace socnav::sensors
