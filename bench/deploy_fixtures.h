#pragma once
// What the deployment benchmarks run on: a policy file of the paper's generator, and the
// frame a real depth camera on the Waffle would publish in the passing scenario.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "socnav/deploy/depth_preprocessor.h"
#include "socnav/deploy/policy_file.h"
#include "socnav/learn/checkpoint.h"
#include "socnav/sensors/camera.h"
#include "socnav/sensors/scene.h"
#include "socnav/sim/world.h"

namespace socnav::bench {

/// Writes a policy file of the paper's generator for the Waffle (untrained: the same work
/// per decision as a trained one) to `path`, its checkpoint beside it.
inline void write_untrained_policy(const std::string& path) {
  torch::manual_seed(1);
  learn::Generator g(learn::GeneratorConfig{});
  learn::save_checkpoint(path + ".pt", g, nullptr, learn::CheckpointMeta{});
  deploy::ExportRequest r;
  r.checkpoint = path + ".pt";
  r.out = path;
  r.platform = sim::load_platform(sim::ConfigPaths{SOCNAV_CONFIGS_DIR}.platform("turtlebot3_waffle"));
  r.software = "socnav benchmark";
  deploy::export_policy(r);
}

/// The robot's camera in the passing scenario at 640 x 480 (the centred 400 x 250 crop
/// covering the simulated 70 degrees), 16UC1 millimetres, 4.5 s into test seed 1001 with
/// the pedestrian 2-3 m ahead; and the robot then.
struct RealFrame {
  std::vector<std::uint16_t> millimetres;
  sim::AgentState robot;
};

inline RealFrame real_frame() {
  const sim::ConfigPaths paths{SOCNAV_CONFIGS_DIR};
  sim::World world(sim::load_world_spec(paths, "passing", "paper", "turtlebot3_waffle"));
  world.reset(world.spec().scenario.test_seeds.front());
  for (int k = 0; k < 45; ++k) world.step({0.2, 0.0});
  const sensors::SensorConfig sc = sensors::load_sensor_config(paths.resolve("sensors", "paper"));
  sensors::Scene scene;
  sensors::build_scene(world.spec(), world.state(), sc.style, scene);
  sensors::DepthCamera camera(deploy::full_frame_camera(sc.camera, 640, 480, deploy::CropRegion{}));
  std::vector<float> depth;
  camera.render(scene, sensors::mounted_pose(world.state().robot(), world.spec().platform.camera), depth);
  RealFrame f{std::vector<std::uint16_t>(depth.size()), world.state().robot()};
  for (std::size_t i = 0; i < depth.size(); ++i) f.millimetres[i] = std::uint16_t(std::lround(depth[i] * 1000.0f));
  return f;
}

}  // namespace socnav::bench
