// Bodies that never overlap: pedestrians pushed out of each other, walls, obstacles and the
// robot when `dynamics.contact` is on, and free to interpenetrate when it is off.

#include <gtest/gtest.h>

#include <cmath>

#include "error_of.h"
#include "socnav/core/io.h"
#include "socnav/expert/social_force_expert.h"
#include "socnav/sim/episode.h"
#include "socnav/sim/world.h"
#include "test_worlds.h"

namespace socnav::sim {
namespace {

using testing::add_walker;
using testing::open_floor;

const ConfigPaths kPaths{SOCNAV_CONFIGS_DIR};

// the paper's dynamics with the social force off, so that only the contact keeps bodies apart
WorldSpec without_social_force(WorldSpec spec, bool contact) {
  spec.sim = load_sim_config(kPaths.sim("paper"));
  spec.sim.dynamics.k_soc = 0.0;
  spec.sim.dynamics.contact.enabled = contact;
  return spec;
}

// the deepest overlap over `steps` steps with the robot standing still
double deepest_over(World& world, int steps) {
  double deepest = world.deepest_body_overlap_m();
  for (int k = 0; k < steps && !world.state().done(); ++k) {
    world.step(VelocityCommand{});
    deepest = std::max(deepest, world.deepest_body_overlap_m());
  }
  return deepest;
}

TEST(BodyContact, TwoWalkersHeadOnStopAtTouchingInsteadOfWalkingThroughEachOther) {
  WorldSpec spec = open_floor();
  add_walker(spec, Vec2(-3, 0), Vec2(10, 0), 1.0);
  add_walker(spec, Vec2(3, 0), Vec2(-10, 0), 1.0);
  World through(without_social_force(spec, false));
  through.reset(1);
  EXPECT_NEAR(deepest_over(through, 60), 0.5, 0.11) << "without contact they pass right through";
  World apart(without_social_force(spec, true));
  apart.reset(1);
  EXPECT_LT(deepest_over(apart, 60), 1e-9);
  // pressed together, 0.5 m apart centre to centre, neither walks on into the other
  const std::vector<AgentState>& a = apart.state().agents;
  EXPECT_NEAR((a[1].position - a[2].position).norm(), 0.5, 1e-9);
  EXPECT_LT(a[1].velocity.x(), 1e-9);
}

TEST(BodyContact, AWalkerStaysOutOfAWallAndAnObstacle) {
  WorldSpec spec = open_floor();
  spec.scenario.walls = {Segment{Vec2(2, -5), Vec2(2, 5)}};
  add_walker(spec, Vec2(0, 0), Vec2(10, 0), 1.2);
  ObstacleSpawn pillar;
  pillar.shape = ObstacleShape::Cylinder;
  pillar.centre = {{0, 0}, {-3, -3}};
  pillar.radius_m = {0.3, 0.3};
  spec.scenario.obstacles = {pillar};
  add_walker(spec, Vec2(0, -6), Vec2(0, 10), 1.2);
  World off(without_social_force(spec, false));
  off.reset(1);
  EXPECT_GT(deepest_over(off, 50), 0.2) << "the obstacle force alone does not stop a walker heading straight in";
  World on(without_social_force(spec, true));
  on.reset(1);
  EXPECT_LT(deepest_over(on, 50), 1e-9);
  EXPECT_NEAR(on.state().agents[1].position.x(), 2.0 - 0.25, 1e-9) << "against the wall";
}

TEST(BodyContact, WhereContactsCountTheRobotPushesPeopleOutAndTheContactIsCountedOnce) {
  WorldSpec spec = open_floor(Vec2(0, 0), Vec2(100, 100));
  add_walker(spec, Vec2(3, 0), Vec2(-10, 0), 1.0);
  spec = without_social_force(spec, true);
  spec.sim.episode.on_collision = CollisionPolicy::Count;
  World world(spec);
  world.reset(1);
  for (int k = 0; k < 60; ++k) world.step(VelocityCommand{});
  EXPECT_NEAR((world.state().agents[1].position - world.state().robot().position).norm(), 0.5, 1e-9);
  EXPECT_EQ(world.state().collisions, 1);
  // where a contact ends the episode, its last frame keeps the overlap it ended on
  spec.sim.episode.on_collision = CollisionPolicy::EndEpisode;
  World ending(spec);
  ending.reset(1);
  while (!ending.state().done()) ending.step(VelocityCommand{});
  EXPECT_EQ(ending.state().outcome, EpisodeOutcome::Collision);
  EXPECT_LT((ending.state().agents[1].position - ending.state().robot().position).norm(), 0.5);
}

// the squeeze: group members between hall_boxes' boxes overlapped by up to 0.25 m
TEST(BodyContact, HallBoxesGroupsOverlapWithoutContactAndNeverWithIt) {
  const expert::SocialForceExpert expert;
  const auto deepest = [&](bool contact) {
    WorldSpec spec = load_world_spec(kPaths, "hall_boxes");
    spec.sim.dynamics.contact.enabled = contact;
    World world(spec);
    double worst = 0.0;
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
      world.reset(seed);
      while (!world.state().done()) {
        world.step(expert.command(world));
        worst = std::max(worst, world.deepest_body_overlap_m());
      }
    }
    return worst;
  };
  EXPECT_GT(deepest(false), 0.1);
  EXPECT_LE(deepest(true), 0.02);
}

TEST(BodyContact, ReplayedPeopleKeepTheirRecordedPathsAndOnlyTheWorldsWalkersGiveWay) {
  WorldSpec spec = load_world_spec(kPaths, "crowd_zara1_replay");
  spec.sim.dynamics.contact.enabled = true;
  World with(spec);
  spec.sim.dynamics.contact.enabled = false;
  World without(spec);
  with.reset(23002), without.reset(23002);
  for (int k = 0; k < 100; ++k) with.step(VelocityCommand{}), without.step(VelocityCommand{});
  for (std::size_t i = 1; i < with.state().agents.size(); ++i) {
    EXPECT_EQ(with.state().agents[i].position, without.state().agents[i].position) << "agent " << i;
  }
}

TEST(BodyContact, TheContactBlockIsOptionalAndChecked) {
  const std::string paper = socnav::read_file(kPaths.sim("paper"));
  EXPECT_TRUE(parse_sim_config(ConfigNode::parse(paper, "paper.yaml")).dynamics.contact.enabled);
  const std::string block = "  contact:\n    enabled: true\n    sweeps: 4\n";
  ASSERT_NE(paper.find(block), std::string::npos);
  std::string without = paper, zero_sweeps = paper;
  without.erase(without.find(block), block.size());
  EXPECT_FALSE(parse_sim_config(ConfigNode::parse(without, "old.yaml")).dynamics.contact.enabled)
      << "a preset written before contact existed runs as it did";
  zero_sweeps.replace(zero_sweeps.find(block), block.size(), "  contact:\n    enabled: true\n    sweeps: 0\n");
  const std::string error =
      socnav::testing::error_of([&] { parse_sim_config(ConfigNode::parse(zero_sweeps, "c.yaml")); });
  EXPECT_NE(error.find("c.yaml: dynamics.contact.sweeps = 0 is outside the allowed range [1, 100]"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace socnav::sim
