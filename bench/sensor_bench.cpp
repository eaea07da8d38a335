// Depth (and depth + RGB) rendering of a six-pedestrian corridor scene from the robot's
// camera at 80 x 50, 160 x 100 and 400 x 250, one thread, and of the same scene with 10
// static obstacles in view. Targets (issues 3 and 21): at least 5,000 depth frames/s at
// 80 x 50, with and without the obstacles; cost proportional to the pixel count. And a frame
// (the scene built and rendered, as each closed-loop step does) among crowds of 1 to 1,000
// people at the density of socnav's crowd benchmark, 0.25 per square metre (issue 39).

#include <benchmark/benchmark.h>

#include <cmath>

#include "socnav/core/rng.h"
#include "socnav/sensors/camera.h"
#include "socnav/sim/world.h"

namespace {

using namespace socnav;

const sim::ConfigPaths kPaths{SOCNAV_CONFIGS_DIR};

/// The passing corridor with six walkers 1-3.5 m in front of the robot, three toward it
/// and three with it, so that every frame shows people, walls and floor.
sim::World six_pedestrians(bool with_obstacles = false) {
  sim::WorldSpec spec = sim::load_world_spec(kPaths, "passing");
  spec.scenario.pedestrians.clear();
  for (int i = 0; i < 6; ++i) {
    sim::PedestrianSpawn p;
    const double x = -3.5 + 0.45 * i, y = -1.2 + 0.48 * i;
    const bool toward = i % 2 == 0;
    p.start = {{x, x}, {y, y}, {toward ? 180.0 : 0.0, toward ? 180.0 : 0.0}};
    p.goal = {{toward ? -8.0 : 8.0, toward ? -8.0 : 8.0}, {y, y}};
    p.speed_mps = {1.0, 1.0};
    spec.scenario.pedestrians.push_back(p);
  }
  spec.scenario.robot.start = {{-5, -5}, {0, 0}, {0, 0}};
  // five pillars and five crates between the robot and 4 m ahead, all inside the view
  for (int k = 0; with_obstacles && k < 5; ++k) {
    sim::ObstacleSpawn pillar, crate;
    pillar.shape = sim::ObstacleShape::Cylinder;
    pillar.centre = {{-4.0 + 0.7 * k, -4.0 + 0.7 * k}, {0.9 - 0.1 * k, 0.9 - 0.1 * k}};
    pillar.radius_m = {0.15, 0.15};
    pillar.height_m = 2.5;
    crate.shape = sim::ObstacleShape::Box;
    crate.centre = {{-3.7 + 0.7 * k, -3.7 + 0.7 * k}, {-0.9 + 0.1 * k, -0.9 + 0.1 * k}};
    crate.size_x_m = {0.4, 0.4};
    crate.size_y_m = {0.3, 0.3};
    crate.yaw_deg = {25, 25};
    crate.height_m = 0.8;
    spec.scenario.obstacles.push_back(pillar);
    spec.scenario.obstacles.push_back(crate);
  }
  return sim::World(spec);
}

void render(benchmark::State& state, bool with_rgb, bool with_obstacles = false) {
  sim::World world = six_pedestrians(with_obstacles);
  const sensors::SensorConfig sensor = sensors::load_sensor_config(kPaths.resolve("sensors", "paper"));
  sensors::CameraConfig config = sensor.camera;
  config.width_px = int(state.range(0));
  config.height_px = int(state.range(1));
  sensors::DepthCamera camera(config);
  sensors::Scene scene;
  sensors::build_scene(world.spec(), world.state(), sensor.style, scene);
  const sensors::CameraPose pose = sensors::mounted_pose(world.state().robot(), world.spec().platform.camera);
  std::vector<float> depth;
  std::vector<std::uint8_t> rgb;
  for (auto _ : state) {
    camera.render(scene, pose, depth, with_rgb ? &rgb : nullptr);
    benchmark::DoNotOptimize(depth.data());
  }
  const double pixels = double(config.width_px) * config.height_px;
  state.SetItemsProcessed(state.iterations());
  state.counters["ns_per_pixel"] = benchmark::Counter(double(state.iterations()) * pixels,
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["primitives"] = double(scene.primitives().size());
}

/// `n` walkers spread uniformly over a square at 0.25 people per square metre, the robot in
/// its middle (sim_bench's crowd).
sim::World crowd(int n) {
  sim::WorldSpec spec;
  spec.sim = sim::load_sim_config(kPaths.sim("paper"));
  spec.scenario.name = "crowd";
  spec.scenario.timeout_s = 1e9;
  spec.scenario.test_seeds = {1};
  spec.scenario.robot.start = {{0, 0}, {0, 0}, {0, 0}};
  spec.scenario.robot.goal = {{1e6, 1e6}, {0, 0}};
  const double half = 0.5 * std::sqrt(n / 0.25);
  Rng rng(42);
  for (int i = 0; i < n; ++i) {
    sim::PedestrianSpawn p;
    const double x = rng.uniform(-half, half), y = rng.uniform(-half, half);
    p.start = {{x, x}, {y, y}, {0, 0}};
    p.goal = {{x + 6, x + 6}, {y, y}};
    // nobody on the robot itself: the nearest 0.6 m from its centre
    if (std::hypot(x, y) < 0.6) p.start.x = {x + 1.2, x + 1.2};
    spec.scenario.pedestrians.push_back(p);
  }
  return sim::World(spec);
}

void BM_DepthCrowd(benchmark::State& state) {
  sim::World world = crowd(int(state.range(0)));
  const sensors::SensorConfig sensor = sensors::load_sensor_config(kPaths.resolve("sensors", "paper"));
  sensors::DepthCamera camera(sensor.camera);
  sensors::Scene scene;
  std::vector<float> depth;
  for (auto _ : state) {
    sensors::build_scene(world.spec(), world.state(), sensor.style, scene);
    camera.render(scene, sensors::mounted_pose(world.state().robot(), world.spec().platform.camera), depth, nullptr);
    benchmark::DoNotOptimize(depth.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["pedestrians"] = double(state.range(0));
}

void BM_Depth(benchmark::State& state) { render(state, false); }
void BM_DepthAndRgb(benchmark::State& state) { render(state, true); }
void BM_DepthTenObstacles(benchmark::State& state) { render(state, false, true); }

void BM_BuildScene(benchmark::State& state) {
  sim::World world = six_pedestrians();
  sensors::Scene scene;
  const sensors::SceneStyle style;
  for (auto _ : state) {
    sensors::build_scene(world.spec(), world.state(), style, scene);
    benchmark::DoNotOptimize(scene.primitives().data());
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

BENCHMARK(BM_Depth)->Args({80, 50})->Args({160, 100})->Args({400, 250});
BENCHMARK(BM_DepthAndRgb)->Args({80, 50})->Args({160, 100})->Args({400, 250});
BENCHMARK(BM_DepthTenObstacles)->Args({80, 50});
BENCHMARK(BM_BuildScene);
BENCHMARK(BM_DepthCrowd)->Arg(1)->Arg(10)->Arg(50)->Arg(100)->Arg(500)->Arg(1000);
BENCHMARK_MAIN();
