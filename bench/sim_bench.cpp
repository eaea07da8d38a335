// World step cost: the nine scenarios, corridor crowds of scenario size (2-6 walkers), the
// same corridor with 10 static obstacles, and crowds of 1 to 1,000 at a fixed density, one
// thread. Targets (issue 2): at least 200,000 steps/s for six pedestrians, 2,000
// steps/s for 1,000, cost linear in crowd size; (issue 21) a step with 10 obstacles and 6
// pedestrians at most 1.5 times one without; (issue 39) the cost per pedestrian-step from 10
// to 1,000 pedestrians grows at most 2x.

#include <benchmark/benchmark.h>

#include <cmath>

#include "socnav/core/rng.h"
#include "socnav/expert/social_force_expert.h"
#include "socnav/sim/world.h"

namespace {

using namespace socnav;
using namespace socnav::sim;

const ConfigPaths kPaths{SOCNAV_CONFIGS_DIR};

Interval fixed(double v) { return {v, v}; }

void add_walker(WorldSpec& spec, const Vec2& from, const Vec2& to, double speed) {
  PedestrianSpawn p;
  p.start = {fixed(from.x()), fixed(from.y()), fixed(rad_to_deg(std::atan2(to.y() - from.y(), to.x() - from.x())))};
  p.goal = {fixed(to.x()), fixed(to.y())};
  p.speed_mps = fixed(speed);
  spec.scenario.pedestrians.push_back(p);
}

/// `n` walkers spread over a square at 0.25 people per m^2, each pacing back and forth
/// along its own 6 m leg in a random direction, so that the density stays uniform at
/// every crowd size; the robot stands in the middle. Walls would only add a constant.
WorldSpec crowd(int n) {
  WorldSpec spec;
  spec.sim = load_sim_config(kPaths.sim("paper"));
  // someone walking into the robot must not end the episode: a restart every few steps
  // would cost more in a larger crowd, where it comes sooner
  spec.sim.episode.on_collision = CollisionPolicy::Count;
  spec.scenario.name = "crowd";
  spec.scenario.timeout_s = 1e9;
  spec.scenario.test_seeds = {1};
  spec.scenario.robot.start = {fixed(0), fixed(0), fixed(0)};
  spec.scenario.robot.goal = {fixed(1e6), fixed(0)};
  const double half = 0.5 * std::sqrt(n / 0.25);
  Rng rng(42);
  for (int i = 0; i < n; ++i) {
    const Vec2 from(rng.uniform(-half, half), rng.uniform(-half, half));
    add_walker(spec, from, from + 6.0 * unit_from_angle(rng.uniform(-kPi, kPi)), rng.uniform(0.8, 1.4));
  }
  return spec;
}

/// `n` walkers in a 4 m corridor, half toward the robot, half with it: a scenario-sized world.
WorldSpec corridor(int n) {
  WorldSpec spec = load_world_spec(kPaths, "passing");
  spec.scenario.pedestrians.clear();
  spec.scenario.timeout_s = 1e9;
  for (int i = 0; i < n; ++i) {
    const double y = -1.2 + 2.4 * (i + 0.5) / n;
    if (i % 2 == 0) {
      add_walker(spec, Vec2(4.0 + i, y), Vec2(-8, y), 1.1);
    } else {
      add_walker(spec, Vec2(-3.0 + i, y), Vec2(8, y), 0.9);
    }
  }
  return spec;
}

/// corridor(n) with 10 obstacles along its sides, clear of every start: five pillars
/// (radius 0.2 m) by the left wall, five crates (0.6 m x 0.3 m, turned 20 degrees) by the
/// right one, so that walkers pass within the force's range of them.
WorldSpec corridor_with_obstacles(int n) {
  WorldSpec spec = corridor(n);
  for (int k = 0; k < 5; ++k) {
    ObstacleSpawn pillar;
    pillar.shape = ObstacleShape::Cylinder;
    pillar.centre = {fixed(-6.0 + 3.0 * k), fixed(1.7)};
    pillar.radius_m = fixed(0.2);
    ObstacleSpawn crate;
    crate.shape = ObstacleShape::Box;
    crate.centre = {fixed(-4.5 + 3.0 * k), fixed(-1.7)};
    crate.size_x_m = fixed(0.6);
    crate.size_y_m = fixed(0.3);
    crate.yaw_deg = fixed(20.0);
    spec.scenario.obstacles.push_back(pillar);
    spec.scenario.obstacles.push_back(crate);
  }
  return spec;
}

void step_world(benchmark::State& state, World& world, int pedestrians) {
  const VelocityCommand ahead{0.8, 0.0};
  std::uint64_t seed = 0;
  for (auto _ : state) {
    // restart every 20 s so that every run measures the same kind of state
    if (world.state().done() || world.state().step == 200) world.reset(++seed);
    benchmark::DoNotOptimize(world.step(ahead).t_s);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["pedestrians"] = pedestrians;
  state.counters["ns_per_ped_step"] = benchmark::Counter(double(state.iterations()) * pedestrians,
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_ScenarioStep(benchmark::State& state, const std::string& name) {
  World world(load_world_spec(kPaths, name));
  step_world(state, world, int(world.state().agents.size()) - 1);
}

void BM_CorridorStep(benchmark::State& state) {
  World world(corridor(int(state.range(0))));
  step_world(state, world, int(state.range(0)));
}

void BM_CorridorStepWithObstacles(benchmark::State& state) {
  World world(corridor_with_obstacles(int(state.range(0))));
  state.counters["obstacles"] = double(world.state().obstacles.size());
  step_world(state, world, int(state.range(0)));
}

std::size_t neighbour_pairs(const World& world) {
  const std::vector<AgentState>& agents = world.state().agents;
  std::size_t pairs = 0;
  for (std::size_t i = 1; i < agents.size(); ++i) {
    const Body self(agents[i].position, agents[i].velocity, agents[i].heading);
    for (std::size_t j = 0; j < agents.size(); ++j) {
      const Body other(agents[j].position, agents[j].velocity, agents[j].heading);
      pairs += j != i && world.model().pair_force(self, other).norm() > 0.0;
    }
  }
  return pairs;
}

// the mean number of others whose social force reaches a pedestrian, over the 20 s the
// benchmark steps (every second): a pedestrian's cost is mostly one pair force per such
// neighbour, and a small crowd's edge leaves each fewer
double mean_neighbours(World& world) {
  std::size_t pairs = 0, samples = 0;
  world.reset(1);
  for (int k = 0; k < 200; ++k) {
    if (k % 10 == 0) pairs += neighbour_pairs(world), ++samples;
    world.step({0.8, 0.0});
  }
  return double(pairs) / double(samples * (world.state().agents.size() - 1));
}

void BM_CrowdStep(benchmark::State& state) {
  World world(crowd(int(state.range(0))));
  step_world(state, world, int(state.range(0)));
  state.counters["neighbours"] = mean_neighbours(world);
}

void BM_ExpertCommand(benchmark::State& state) {
  World world(load_world_spec(kPaths, "group_crossing"));
  world.step(VelocityCommand{1.0, 0.0});
  const expert::SocialForceExpert expert;
  for (auto _ : state) benchmark::DoNotOptimize(expert.command(world).forward_mps);
  state.SetItemsProcessed(state.iterations());
}

const int kRegistered = [] {
  for (const char* name : {"passing", "overtaking", "crossing", "group_passing_out", "group_passing_between",
                           "group_crossing", "pillar_corridor", "doorway", "hall_boxes"}) {
    benchmark::RegisterBenchmark((std::string("BM_ScenarioStep/") + name).c_str(), BM_ScenarioStep, std::string(name));
  }
  return 0;
}();

}  // namespace

BENCHMARK(BM_CorridorStep)->Arg(2)->Arg(4)->Arg(6);
BENCHMARK(BM_CorridorStepWithObstacles)->Arg(6);
BENCHMARK(BM_CrowdStep)->Arg(1)->Arg(10)->Arg(50)->Arg(100)->Arg(500)->Arg(1000);
BENCHMARK(BM_ExpertCommand);
BENCHMARK_MAIN();
