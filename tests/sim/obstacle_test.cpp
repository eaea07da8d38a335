// Static obstacles: their geometry, the force walkers feel, the scenario keys that place
// them, the robot's obstacle collisions and the three obstacle scenarios.

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "socnav/core/error.h"
#include "socnav/core/rng.h"
#include "socnav/expert/social_force_expert.h"
#include "socnav/sim/episode.h"
#include "test_worlds.h"

namespace socnav::sim {
namespace {

using testing::fixed;

const ConfigPaths kPaths{SOCNAV_CONFIGS_DIR};

Obstacle cylinder(const Vec2& c, double r) {
  Obstacle o;
  o.shape = ObstacleShape::Cylinder;
  o.centre = c;
  o.radius_m = r;
  return o;
}

Obstacle box(const Vec2& c, const Vec2& half, double yaw_deg) {
  Obstacle o;
  o.shape = ObstacleShape::Box;
  o.centre = c;
  o.half_size_m = half;
  o.yaw_rad = deg_to_rad(yaw_deg);
  return o;
}

ObstacleField field_of(const std::vector<Obstacle>& obstacles) {
  ObstacleField f;
  f.assign(obstacles);
  return f;
}

void expect_vec(const Vec2& got, const Vec2& want, const std::string& what) {
  EXPECT_NEAR(got.x(), want.x(), 1e-12) << what;
  EXPECT_NEAR(got.y(), want.y(), 1e-12) << what;
}

TEST(Obstacle, CylinderSurfaceIsTheRadiusAway) {
  const Obstacle c = cylinder({1, 1}, 1.0);
  // a 3-4-5 triangle from the centre: 5 - 1 = 4 m out, along (0.6, 0.8)
  SurfacePoint s = nearest_surface(c, {4, 5});
  EXPECT_NEAR(s.distance_m, 4.0, 1e-12);
  expect_vec(s.normal, {0.6, 0.8}, "outside");
  s = nearest_surface(c, {1.5, 1});
  EXPECT_NEAR(s.distance_m, -0.5, 1e-12);
  expect_vec(s.normal, {1, 0}, "inside");
}

TEST(Obstacle, RotatedBoxFacesCornersAndInside) {
  // a 2 m x 1 m box turned 30 degrees; points placed in its own frame, then turned
  const Vec2 c(1, 2);
  const double yaw = deg_to_rad(30);
  const Obstacle b = box(c, {1.0, 0.5}, 30);
  const auto at = [&](double x, double y) { return Vec2(c + rotate(Vec2(x, y), yaw)); };
  SurfacePoint s = nearest_surface(b, at(2.0, 0.1));  // 1 m beyond the +x face
  EXPECT_NEAR(s.distance_m, 1.0, 1e-12);
  expect_vec(s.normal, rotate(Vec2(1, 0), yaw), "face");
  s = nearest_surface(b, at(1.3, 0.9));  // past the corner (1, 0.5) by (0.3, 0.4): 0.5 m
  EXPECT_NEAR(s.distance_m, 0.5, 1e-12);
  expect_vec(s.normal, rotate(Vec2(0.6, 0.8), yaw), "corner");
  s = nearest_surface(b, at(-0.2, -0.35));  // inside, 0.15 m from the -y face
  EXPECT_NEAR(s.distance_m, -0.15, 1e-12);
  expect_vec(s.normal, rotate(Vec2(0, -1), yaw), "inside");
  const std::vector<Vec2> corners = box_corners(b);
  ASSERT_EQ(corners.size(), 4u);
  expect_vec(corners[0], at(1.0, 0.5), "corner 0");
  expect_vec(corners[2], at(-1.0, -0.5), "corner 2");
}

TEST(Obstacle, ThePreparedFieldFindsWhatNearestSurfaceFinds) {
  const std::vector<Obstacle> obstacles{cylinder({0, 0}, 0.5), box({3, 1}, {1.0, 0.3}, 37), box({-2, 2}, {0.2, 0.6}, -80)};
  const ObstacleField field = field_of(obstacles);
  Rng rng(3);
  int found = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec2 p(rng.uniform(-4, 6), rng.uniform(-3, 5));
    double best = 1e9;
    Vec2 normal;
    for (const Obstacle& o : obstacles) {
      const SurfacePoint s = nearest_surface(o, p);
      if (s.distance_m < best) best = s.distance_m, normal = s.normal;
    }
    const std::optional<SurfacePoint> got = field.nearest_within(p, 1.0);
    ASSERT_EQ(got.has_value(), best <= 1.0) << p.transpose();
    if (!got) continue;
    ++found;
    EXPECT_EQ(got->distance_m, best);
    EXPECT_EQ(got->normal, normal);
  }
  EXPECT_GT(found, 300);
}

TEST(Obstacle, ForceIsTheWallModelFromTheNearestOutline) {
  StaticObstacleForceParams p;
  p.sigma_m = 0.3;
  p.range_m = 1.5;
  // walking along +y beside a pillar on its left: only the normal push, exp(-(d - r) / sigma)
  const ObstacleField pillars = field_of({cylinder({0, 0}, 0.5), cylinder({0, 10}, 0.5)});
  const Vec2 f = static_obstacle_force({1.3, 0}, 0.25, {0, 1}, pillars, p, true);
  EXPECT_NEAR(f.x(), std::exp(-(0.8 - 0.25) / 0.3), 1e-12);
  EXPECT_NEAR(f.y(), 0.0, 1e-12);
  // beyond range_m: nothing
  EXPECT_EQ(static_obstacle_force({2.1, 0}, 0.25, {0, 1}, pillars, p, true), Vec2::Zero());
  EXPECT_EQ(static_obstacle_force({0, 5}, 0.25, {0, 1}, ObstacleField{}, p, true), Vec2::Zero());
}

TEST(Obstacle, HeadOnAWalkerIsPushedBackAndToItsRight) {
  StaticObstacleForceParams p;
  p.k_tangential = 1.0;
  p.keep_right = 0.2;
  // walking +x straight at a box face 0.5 m ahead: back along -x, and to the right (-y)
  const ObstacleField wall = field_of({box({1.5, 0}, {0.5, 2.0}, 0)});
  const double m = std::exp(-(0.5 - 0.25) / p.sigma_m);
  Vec2 f = static_obstacle_force({0.5, 0}, 0.25, {1, 0}, wall, p, true);
  EXPECT_NEAR(f.x(), -m, 1e-12);
  EXPECT_NEAR(f.y(), -m, 1e-12);  // full strength, since the walker heads squarely in
  f = static_obstacle_force({0.5, 0}, 0.25, {1, 0}, wall, p, false);
  EXPECT_NEAR(f.y(), m, 1e-12);
  // a goal leaning left by more than keep_right: around the left side
  const Vec2 lean_left = Vec2(1, 0.5).normalized();
  f = static_obstacle_force({0.5, 0}, 0.25, lean_left, wall, p, true);
  EXPECT_GT(f.y(), 0.0);
  EXPECT_NEAR(f.y(), m * lean_left.x(), 1e-12);  // heading_in * unit tangent
}

WorldSpec floor_with(const std::vector<ObstacleSpawn>& obstacles, const Vec2& goal = {10, 0}) {
  WorldSpec spec = testing::open_floor({0, 0}, goal);
  spec.scenario.obstacles = obstacles;
  return spec;
}

ObstacleSpawn fixed_pillar(const Vec2& c, double r) {
  ObstacleSpawn o;
  o.shape = ObstacleShape::Cylinder;
  o.centre = {fixed(c.x()), fixed(c.y())};
  o.radius_m = fixed(r);
  return o;
}

TEST(Obstacle, DrivingIntoAPillarIsAnObstacleCollision) {
  World world(floor_with({fixed_pillar({2.0, 0.0}, 0.3)}));
  world.reset(1);
  const WorldState* s = &world.state();
  int steps = 0;
  while (!s->done() && steps++ < 100) s = &world.step({1.2, 0.0});
  EXPECT_EQ(s->outcome, EpisodeOutcome::ObstacleCollision);
  EXPECT_STREQ(to_string(s->outcome), "obstacle_collision");
  EXPECT_TRUE(is_collision(s->outcome));
  EXPECT_EQ(s->collisions, 1);
  // it ended at the substep of contact: the centre is within radius of the outline, not deep inside
  const double gap = nearest_surface(s->obstacles[0], s->robot().position).distance_m;
  EXPECT_LT(gap, 0.25);
  EXPECT_GT(gap, 0.25 - 1.2 * 0.1 - 1e-9);
}

TEST(Obstacle, TheExpertGoesAroundAPillarOnItsWay) {
  World world(floor_with({fixed_pillar({5.0, 0.05}, 0.4)}));
  const expert::SocialForceExpert expert;
  Trajectory t;
  const EpisodeSummary s = run_episode(world, 1, [&](const World& w) { return expert.command(w); }, &t);
  EXPECT_EQ(s.outcome, EpisodeOutcome::ReachedGoal);
  double closest = 1e9, widest = 0;
  for (const auto& frame : t.frames) {
    closest = std::min(closest, nearest_surface(t.obstacles.at(0), frame[0].position).distance_m);
    widest = std::max(widest, std::abs(frame[0].position.y()));
  }
  EXPECT_GT(closest, 0.25);  // never touched it
  EXPECT_GT(widest, 0.5);    // and had to step aside to pass
}

TEST(Obstacle, EachSeedDrawsItsOwnObstaclesWithinTheIntervals) {
  ObstacleSpawn crate;
  crate.shape = ObstacleShape::Box;
  crate.centre = {{3, 4}, {-1, 1}};
  crate.size_x_m = {0.5, 1.0};
  crate.size_y_m = {0.2, 0.4};
  crate.yaw_deg = {0, 90};
  crate.height_m = 0.8;
  World world(floor_with({crate}));
  std::vector<Obstacle> first;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const Obstacle o = world.reset(seed).obstacles.at(0);
    EXPECT_EQ(o.shape, ObstacleShape::Box);
    EXPECT_TRUE(o.centre.x() >= 3 && o.centre.x() <= 4 && o.centre.y() >= -1 && o.centre.y() <= 1);
    EXPECT_TRUE(o.half_size_m.x() >= 0.25 && o.half_size_m.x() <= 0.5);
    EXPECT_TRUE(o.half_size_m.y() >= 0.1 && o.half_size_m.y() <= 0.2);
    EXPECT_TRUE(o.yaw_rad >= 0 && o.yaw_rad <= kPi / 2 + 1e-12);
    EXPECT_EQ(o.height_m, 0.8);
    if (seed == 1) first.push_back(o);
    if (seed == 2) {
      EXPECT_NE(o.centre, first[0].centre);
    }
  }
  EXPECT_EQ(world.reset(1).obstacles.at(0).centre, first[0].centre);
}

std::string start_error(const WorldSpec& spec, std::uint64_t seed) {
  World world(spec);
  world.reset(seed);
  try {
    require_valid_start(world, seed);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Obstacle, AnObstacleOnAStartOrGoalIsAScenarioErrorNamingTheSeed) {
  EXPECT_EQ(start_error(floor_with({fixed_pillar({5, 0}, 0.3)}), 1), "");
  EXPECT_EQ(start_error(floor_with({fixed_pillar({10.2, 0}, 0.3)}), 4),
            "scenario 'test' seed 4: the episode would end at step 0: obstacles[0] (a cylinder) covers the "
            "robot's goal (-0.10 m from its outline, radius 0.25 m); check obstacles[0] and robot.goal in the "
            "scenario");
  EXPECT_NE(start_error(floor_with({fixed_pillar({5, 0}, 0.3), fixed_pillar({0.4, 0}, 0.3)}), 7)
                .find("seed 7: the episode would end at step 0: obstacles[1] (a cylinder) covers the robot's start"),
            std::string::npos);
  WorldSpec walker = floor_with({fixed_pillar({5, 5}, 0.5)});
  testing::add_walker(walker, {5, 3}, {5, 5.2}, 1.0);
  EXPECT_NE(start_error(walker, 2).find("covers pedestrian 1's goal"), std::string::npos);
  EXPECT_NE(start_error(walker, 2).find("check obstacles[0] and pedestrians[0].goal"), std::string::npos);
}

// the minimal scenario with `obstacles_yaml` added
std::string error_of_obstacles(const std::string& obstacles_yaml) {
  return testing::error_of_scenario(std::string(testing::kMinimalScenario) + obstacles_yaml);
}

TEST(Obstacle, BadObstacleKeysNameTheKeyAndTheRange) {
  EXPECT_EQ(error_of_obstacles("obstacles:\n  - {shape: cylinder, centre: {x: 1, y: 2}, radius_m: 0.3}\n"), "");
  EXPECT_EQ(error_of_obstacles("obstacles:\n  - {shape: cylinder, centre: {x: 1, y: 2}, radius_m: -0.3}\n"),
            "bad.yaml: obstacles[0].radius_m = -0.3 is outside the allowed range [0.01, 100]");
  EXPECT_EQ(error_of_obstacles("obstacles:\n  - {shape: box, centre: {x: 1, y: 2}, size_m: {x: 1, y: -2}}\n"),
            "bad.yaml: obstacles[0].size_m.y = -2 is outside the allowed range [0.01, 1000]");
  EXPECT_NE(error_of_obstacles("obstacles:\n  - {shape: box, centre: {x: .nan, y: 2}, size_m: {x: 1, y: 2}}\n")
                .find("bad.yaml: obstacles[0].centre.x"),
            std::string::npos);
  EXPECT_NE(error_of_obstacles("obstacles:\n  - {shape: cylinder, centre: [1, 2], radius_m: 0.3}\n")
                .find("bad.yaml: obstacles[0].centre"),
            std::string::npos);
  EXPECT_EQ(error_of_obstacles("obstacles:\n  shape: cylinder\n"), "bad.yaml: obstacles must be a list");
  EXPECT_NE(error_of_obstacles("obstacles:\n  - {shape: cone, centre: {x: 1, y: 2}}\n").find("obstacles[0].shape"),
            std::string::npos);
  EXPECT_EQ(error_of_obstacles("obstacles:\n  - {shape: cylinder, centre: {x: 1, y: 2}, radius_m: 0.3, "
                              "size_m: {x: 1, y: 1}}\n"),
            "bad.yaml: obstacles[0].size_m is not a known key here (a typo?)");
  EXPECT_EQ(error_of_obstacles("obstacles:\n  - {shape: box, centre: {x: 1, y: 2}, size_m: {x: 1, y: 1}, "
                              "yaw_deg: [0, 900]}\n"),
            "bad.yaml: obstacles[0].yaw_deg[1] = 900 is outside the allowed range [-720, 720]");
}

// The annotated example of docs/scenarios.md, parsed as a user would copy it.
TEST(Obstacle, TheDocumentedExampleParses) {
  std::ifstream in(std::string(SOCNAV_CONFIGS_DIR) + "/../docs/scenarios.md");
  ASSERT_TRUE(in) << "docs/scenarios.md";
  const std::string doc((std::istreambuf_iterator<char>(in)), {});
  const std::string marker = "<!-- obstacle example: parsed by tests/sim/obstacle_test.cpp -->\n```yaml\n";
  const std::size_t begin = doc.find(marker);
  ASSERT_NE(begin, std::string::npos) << "the example's marker is gone";
  const std::size_t start = begin + marker.size();
  const std::string yaml = doc.substr(start, doc.find("```", start) - start);
  const ScenarioSpec s = parse_scenario(ConfigNode::parse(yaml, "docs/scenarios.md"));
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[0].shape, ObstacleShape::Cylinder);
  EXPECT_EQ(s.obstacles[1].shape, ObstacleShape::Box);
  EXPECT_LT(s.obstacles[1].yaw_deg.lo, s.obstacles[1].yaw_deg.hi);  // drawn per seed
  World world(WorldSpec{load_sim_config(kPaths.sim("paper")), load_platform(kPaths.platform("sim_agent")), s});
  for (const std::uint64_t seed : s.test_seeds) {
    world.reset(seed);
    EXPECT_NO_THROW(require_valid_start(world, seed));
  }
}

const std::vector<std::string> kObstacleScenarios{"pillar_corridor", "doorway", "hall_boxes"};

TEST(Obstacle, ThreeScenariosWithTenTestSeedsEach) {
  for (const std::string& name : kObstacleScenarios) {
    const ScenarioSpec s = load_scenario(kPaths.scenario(name));
    EXPECT_FALSE(s.obstacles.empty()) << name;
    EXPECT_EQ(s.test_seeds.size(), 10u) << name;
  }
  EXPECT_EQ(load_scenario(kPaths.scenario("pillar_corridor")).obstacles.at(0).shape, ObstacleShape::Cylinder);
  EXPECT_EQ(load_scenario(kPaths.scenario("doorway")).obstacles.size(), 2u);
  EXPECT_GE(load_scenario(kPaths.scenario("hall_boxes")).groups.at(0).size, 3);
}

// The check: over 1,000 seeded episodes of every obstacle scenario (the expert
// driving), no pedestrian's centre is ever inside an obstacle.
TEST(Obstacle, NoPedestrianCentreEntersAnObstacleIn1000EpisodesEach) {
  const expert::SocialForceExpert expert;
  for (const std::string& name : kObstacleScenarios) {
    World world(load_world_spec(kPaths, name));
    double deepest = 1e9;
    int episodes = 0;
    for (std::uint64_t k = 0; k < 1000; ++k) {
      const std::uint64_t seed = Rng::derive(4242, k);
      world.reset(seed);
      require_valid_start(world, seed);
      const WorldState* s = &world.state();
      while (!s->done()) {
        for (std::size_t i = 1; i < s->agents.size(); ++i) {
          for (const Obstacle& o : s->obstacles) {
            deepest = std::min(deepest, nearest_surface(o, s->agents[i].position).distance_m);
          }
        }
        s = &world.step(expert.command(world));
      }
      ++episodes;
    }
    EXPECT_EQ(episodes, 1000);
    EXPECT_GT(deepest, 0.0) << name << ": a pedestrian's centre came " << deepest << " m inside an obstacle";
  }
}

}  // namespace
}  // namespace socnav::sim
