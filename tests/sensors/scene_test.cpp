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
