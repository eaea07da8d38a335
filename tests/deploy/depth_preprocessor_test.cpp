// Depth preprocessing against hand-built frames (every expected number from the frame's
// construction), and against the simulator: a real-resolution rendering of a scene,
// encoded as a driver would and preprocessed, must read what the 80 x 50 camera renders.

#include "socnav/deploy/depth_preprocessor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "error_of.h"
#include "socnav/sensors/camera.h"
#include "socnav/sensors/observation.h"
#include "socnav/sim/world.h"

namespace socnav::deploy {
namespace {

using testing::error_of;

DepthFrameView view_of(const std::vector<std::uint16_t>& mm, int w, int h) {
  return {mm.data(), w, h, 0, DepthEncoding::Millimetres16, false};
}

// Each 5 x 5 cell (cu, cv) of a 400 x 250 crop at (x0, y0) of a 640 x 480 frame holds
// 1000 + 25 cu + 10 cv millimetres; outside the crop every pixel is 0 (no data).
std::vector<std::uint16_t> cell_pattern(int x0, int y0) {
  std::vector<std::uint16_t> mm(640 * 480, 0);
  for (int v = 0; v < 250; ++v) {
    for (int u = 0; u < 400; ++u) mm[std::size_t(y0 + v) * 640 + x0 + u] = std::uint16_t(1000 + 25 * (u / 5) + 10 * (v / 5));
  }
  return mm;
}

float cell_value_m(int cu, int cv) { return float(1000 + 25 * cu + 10 * cv) * 0.001f; }

TEST(DepthPreprocessor, CentredCropOfAMillimetreFrameGivesEachCellsDepthInMetres) {
  // centred: ((640 - 400) / 2, (480 - 250) / 2) = (120, 115)
  const std::vector<std::uint16_t> mm = cell_pattern(120, 115);
  DepthPreprocessor pre(DepthPreprocessorConfig{});
  std::vector<float> out;
  EXPECT_DOUBLE_EQ(pre.process(view_of(mm, 640, 480), out), 1.0);
  ASSERT_EQ(out.size(), 80u * 50u);
  for (int cv = 0; cv < 50; ++cv) {
    for (int cu = 0; cu < 80; ++cu) ASSERT_NEAR(out[cv * 80 + cu], cell_value_m(cu, cv), 1e-6) << cu << ", " << cv;
  }
}

TEST(DepthPreprocessor, ExplicitCropPositionIsHonouredToThePixel) {
  const std::vector<std::uint16_t> mm = cell_pattern(7, 3);
  DepthPreprocessorConfig c;
  c.crop.x_px = 7;
  c.crop.y_px = 3;
  DepthPreprocessor pre(c);
  std::vector<float> out;
  pre.process(view_of(mm, 640, 480), out);
  for (int cv = 0; cv < 50; ++cv) {
    for (int cu = 0; cu < 80; ++cu) ASSERT_NEAR(out[cv * 80 + cu], cell_value_m(cu, cv), 1e-6);
  }
  // one pixel to the right: each cell takes one column of its right neighbour, the last
  // one a column of 0s (invalid, left out of the mean)
  c.crop.x_px = 8;
  DepthPreprocessor shifted(c);
  shifted.process(view_of(mm, 640, 480), out);
  const int cv = 10;
  EXPECT_NEAR(out[cv * 80 + 0], (4 * cell_value_m(0, cv) + cell_value_m(1, cv)) / 5, 1e-6);
  EXPECT_NEAR(out[cv * 80 + 79], cell_value_m(79, cv), 1e-6);
}

TEST(DepthPreprocessor, MetreFrameWithRowPaddingResizesARampByAreaMeans) {
  // 32FC1, rows padded to 700 floats; z = 1 + 0.001 u over the whole frame
  const int w = 640, h = 480, stride = 700;
  std::vector<float> m(std::size_t(stride) * h, -1.0f);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) m[std::size_t(v) * stride + u] = 1.0f + 0.001f * float(u);
  }
  DepthPreprocessor pre(DepthPreprocessorConfig{});
  std::vector<float> out;
  pre.process({m.data(), w, h, stride * sizeof(float), DepthEncoding::Metres32, false}, out);
  for (int cu = 0; cu < 80; ++cu) {
    // the mean of columns 120 + 5 cu .. 124 + 5 cu is the middle one's
    EXPECT_NEAR(out[20 * 80 + cu], 1.0 + 0.001 * (120 + 5 * cu + 2), 1e-5);
  }
}

TEST(DepthPreprocessor, InvalidPixelsReadNoReturnAndStayOutOfTheMean) {
  // every pixel 2 m, then one cell gets one of each invalid kind, another is all invalid,
  // two have 12 and 13 of their 25 pixels valid
  const int w = 400, h = 250;
  std::vector<float> m(std::size_t(w) * h, 2.0f);
  const auto px = [&](int cu, int cv, int i) -> float& { return m[std::size_t(5 * cv + i / 5) * w + 5 * cu + i % 5]; };
  const float bad[] = {0.0f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity(), 0.03f /* nearer than 0.05 */, 3.6f /* beyond 3.5 */};
  for (int i = 0; i < 6; ++i) px(3, 3, i) = bad[i];
  for (int i = 0; i < 25; ++i) px(10, 10, i) = bad[i % 6];
  for (int i = 0; i < 13; ++i) px(20, 20, i) = 0.0f;  // 12 valid: below half
  for (int i = 0; i < 12; ++i) px(30, 30, i) = 0.0f;  // 13 valid
  DepthPreprocessor pre(DepthPreprocessorConfig{});
  std::vector<float> out;
  const double valid = pre.process({m.data(), w, h, 0, DepthEncoding::Metres32, false}, out);
  EXPECT_NEAR(valid, 1.0 - (6.0 + 25 + 13 + 12) / (w * h), 1e-12);
  EXPECT_FLOAT_EQ(out[3 * 80 + 3], 2.0f);
  EXPECT_EQ(out[10 * 80 + 10], sensors::kNoReturn);
  EXPECT_EQ(out[20 * 80 + 20], sensors::kNoReturn);
  EXPECT_FLOAT_EQ(out[30 * 80 + 30], 2.0f);
  EXPECT_FLOAT_EQ(out[0], 2.0f);
  for (float z : out) ASSERT_TRUE(std::isfinite(z));
}

TEST(DepthPreprocessor, BigEndianMillimetresAreSwapped) {
  std::vector<std::uint16_t> mm(400 * 250);
  const std::uint16_t value = 1234;
  const std::uint16_t swapped = std::uint16_t((value >> 8) | (value << 8));
  std::fill(mm.begin(), mm.end(), swapped);
  DepthPreprocessor pre(DepthPreprocessorConfig{});
  std::vector<float> out;
  pre.process({mm.data(), 400, 250, 0, DepthEncoding::Millimetres16, true}, out);
  EXPECT_FLOAT_EQ(out[0], 1.234f);
}

TEST(DepthPreprocessor, FramesThatCannotHoldTheCropAreRefusedWithOneLine) {
  DepthPreprocessor pre(DepthPreprocessorConfig{});
  std::vector<float> out;
  const std::vector<std::uint16_t> small(320 * 240, 1000);
  EXPECT_EQ(error_of([&] { pre.process(view_of(small, 320, 240), out); }),
            "depth frame 320 x 240 does not hold the crop 400 x 250 at (-40, -5)");
  EXPECT_EQ(error_of([&] { pre.process({nullptr, 640, 480, 0, DepthEncoding::Millimetres16, false}, out); }),
            "depth frame 640 x 480 has no pixels");
  EXPECT_EQ(error_of([&] { pre.process({small.data(), 320, 240, 100, DepthEncoding::Millimetres16, false}, out); }),
            "depth frame 320 x 240: row stride 100 bytes is shorter than a row (640)");
  EXPECT_EQ(parse_depth_encoding("32FC1"), DepthEncoding::Metres32);
  EXPECT_EQ(parse_depth_encoding("16UC1"), DepthEncoding::Millimetres16);
  EXPECT_EQ(error_of([] { parse_depth_encoding("rgb8"); }),
            "depth encoding 'rgb8' is not one of 16UC1 (millimetres), 32FC1 (metres)");
  DepthPreprocessorConfig c;
  c.crop.width_px = 40;
  EXPECT_EQ(error_of([&] { DepthPreprocessor{c}; }),
            "depth preprocessing: the crop (40 x 250) is smaller than the network's input (80 x 50)");
}

TEST(DepthPreprocessor, CropWidthForTheFieldOfView) {
  // 400 px cover 70 degrees at fx = 200 / tan(35 deg)
  EXPECT_EQ(crop_width_for_fov(200.0 / std::tan(35.0 * M_PI / 180.0), 70.0), 400);
  EXPECT_EQ(crop_width_for_fov(100.0, 90.0), 200);
  sensors::CameraConfig network;  // 80 x 50, 70 degrees
  EXPECT_EQ(error_of([&] { full_frame_camera(network, 640, 480, {400, 300, -1, -1}); }),
            "a 400 x 300 crop has another aspect ratio than the network's 80 x 50 input");
  EXPECT_EQ(error_of([&] { full_frame_camera(network, 320, 240, {}); }),
            "a 400 x 250 crop does not fit a 320 x 240 image");
}

// The same pose rendered at the camera's resolution and at the network's: a 640 x 480
// camera whose centred 400 x 250 crop covers the 80 x 50 camera's 70 degrees (same focal
// length per crop pixel: fx = 200 / tan(35 deg), a 96.5 degree full field of view), encoded
// in millimetres as a RealSense driver does, preprocessed; units, orientation (row 0 at the
// top, column 0 left), invalid pixels and range must agree.
TEST(DepthPreprocessor, RealResolutionRenderingPreprocessedAgreesWithTheSimulatedFrame) {
  const sim::ConfigPaths paths{SOCNAV_CONFIGS_DIR};
  sim::World world(sim::load_world_spec(paths, "passing", "paper", "turtlebot3_waffle"));
  world.reset(world.spec().scenario.test_seeds.front());
  // walk until the pedestrian is in view and near, so that the frame has a person, walls,
  // floor and no-return pixels beyond 3.5 m
  for (int k = 0; k < 45; ++k) world.step({0.2, 0.0});
  const sim::AgentState& robot = world.state().robot();
  const Vec2 to_pedestrian = world_to_body(world.state().agents[1].position - robot.position, robot.heading);
  ASSERT_LT(to_pedestrian.norm(), 3.0);
  ASSERT_LT(std::abs(std::atan2(to_pedestrian.y(), to_pedestrian.x())), deg_to_rad(30.0));
  sensors::SensorConfig sc = sensors::load_sensor_config(paths.resolve("sensors", "paper"));
  sensors::Scene scene;
  sensors::build_scene(world.spec(), world.state(), sc.style, scene);
  const sensors::CameraPose pose = sensors::mounted_pose(world.state().robot(), world.spec().platform.camera);

  sensors::DepthCamera sim_camera(sc.camera);
  std::vector<float> expected;
  sim_camera.render(scene, pose, expected);

  const sensors::CameraConfig hi = full_frame_camera(sc.camera, 640, 480, CropRegion{});
  const double fx = 200.0 / std::tan(deg_to_rad(sc.camera.hfov_deg / 2));
  sensors::DepthCamera real_camera(hi);
  ASSERT_NEAR(real_camera.focal_px(), fx, 1e-9);
  EXPECT_NEAR(hi.hfov_deg, 96.5, 0.05);
  std::vector<float> full;
  real_camera.render(scene, pose, full);
  std::vector<std::uint16_t> mm(full.size());
  for (std::size_t i = 0; i < full.size(); ++i) mm[i] = std::uint16_t(std::lround(full[i] * 1000.0f));

  DepthPreprocessor pre(DepthPreprocessorConfig{});
  std::vector<float> got;
  pre.process(view_of(mm, 640, 480), got);
  ASSERT_EQ(got.size(), expected.size());

  int both = 0, agree_validity = 0, close = 0, near = 0;
  std::vector<double> errors;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const bool e = expected[i] > 0.0f, g = got[i] > 0.0f;
    agree_validity += e == g;
    if (!e || !g) continue;
    ++both;
    errors.push_back(std::abs(double(got[i]) - expected[i]));
    close += errors.back() < 0.03;
  }
  std::sort(errors.begin(), errors.end());
  const std::size_t n = got.size();
  // the frame must show something near and something beyond range
  for (std::size_t i = 0; i < n; ++i) near += expected[i] > 0.0f && expected[i] < 2.5f;
  ASSERT_GT(near, 100);
  ASSERT_LT(both, int(n) - 100);
  // validity could differ only where a cell straddles 3.5 m or a silhouette (here: nowhere)
  EXPECT_GT(agree_validity, int(0.99 * n));
  // depth: the mean over a 5 x 5 area against the centre ray (0.3 mm median here, 95% within
  // 1.1 cm), far apart only at silhouettes
  EXPECT_LT(errors[errors.size() / 2], 0.002);
  EXPECT_GT(close, int(0.95 * both));
}

}  // namespace
}  // namespace socnav::deploy
