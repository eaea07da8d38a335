// The six scenario files and the expert on their test seeds.

#include <gtest/gtest.h>

#include <fstream>

#include "socnav/core/error.h"
#include "socnav/expert/social_force_expert.h"
#include "socnav/sim/episode.h"

namespace socnav::sim {
namespace {

const ConfigPaths kPaths{SOCNAV_CONFIGS_DIR};

TEST(Scenarios, SixInThePapersOrderWithTenTestSeeds) {
  const std::vector<std::string> expected{
      "passing", "overtaking", "crossing", "group_passing_out", "group_passing_between", "group_crossing"};
  ASSERT_EQ(kPaths.scenario_names(), expected);
  for (const auto& name : expected) {
    const ScenarioSpec s = load_scenario(kPaths.scenario(name));
    EXPECT_EQ(s.name, name);
    EXPECT_EQ(s.test_seeds.size(), 10u) << name;
    EXPECT_FALSE(s.description.empty());
  }
}

TEST(Scenarios, GroupGapsLeaveRoomOnlyWhereTheyShould) {
  const double robot_diameter = 2 * load_platform(kPaths.platform("sim_agent")).radius_m;
  const auto gap = [](const GroupSpawn& g) { return g.spacing_m.hi - 2 * g.radius_m; };
  EXPECT_LT(gap(load_scenario(kPaths.scenario("group_passing_out")).groups.at(0)), robot_diameter);
  const GroupSpawn wide = load_scenario(kPaths.scenario("group_passing_between")).groups.at(0);
  EXPECT_GT(wide.spacing_m.lo - 2 * wide.radius_m, 2 * robot_diameter);
}

TEST(Scenarios, OvertakingHasASlowWalker) {
  const ScenarioSpec s = load_scenario(kPaths.scenario("overtaking"));
  EXPECT_NEAR(0.5 * (s.pedestrians.at(0).speed_mps.lo + s.pedestrians.at(0).speed_mps.hi), 0.5, 1e-9);
}

// The issue's acceptance check: the expert reaches its goal without a collision in every
// scenario's ten test episodes.
TEST(Scenarios, ExpertReachesGoalWithoutCollisionOnEveryTestSeed) {
  const expert::SocialForceExpert expert;
  for (const std::string& name : kPaths.scenario_names()) {
    World world(load_world_spec(kPaths, name));
    for (const std::uint64_t seed : world.spec().scenario.test_seeds) {
      const EpisodeSummary s = run_episode(world, seed, [&](const World& w) { return expert.command(w); });
      EXPECT_EQ(s.outcome, EpisodeOutcome::ReachedGoal) << name << " seed " << seed << ": " << to_string(s.outcome);
      EXPECT_EQ(s.collisions, 0) << name << " seed " << seed;
      // every test episode is an encounter: someone comes within 3 m
      EXPECT_LT(s.min_dist_m, 3.0) << name << " seed " << seed;
    }
  }
}

std::string error_of_scenario(const std::string& yaml) {
  try {
    parse_scenario(ConfigNode::parse(yaml, "bad.yaml"));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const char* kMinimal = R"(name: x
description: y
timeout_s: 10
layout:
  walls: [[0, 0, 1, 0]]
robot:
  platform: sim_agent
  start: {x: 0, y: 0}
  goal: {x: 5, y: 0}
test_seeds: [1]
)";

TEST(Scenarios, BadFilesGiveClearErrors) {
  EXPECT_EQ(error_of_scenario(kMinimal), "");
  EXPECT_EQ(error_of_scenario(std::string(kMinimal) + "colour: red\n"),
            "bad.yaml: colour is not a known key here (a typo?)");
  EXPECT_EQ(error_of_scenario(std::string(kMinimal) +
                              "groups:\n  - {size: 2, spacing_m: 0.3, start: {x: 0, y: 0}, goal: {x: 1, y: 0}, "
                              "speed_mps: 1}\n"),
            "bad.yaml: groups[0].spacing_m must be at least twice radius_m (members would overlap)");
  std::string zero_wall = kMinimal;
  zero_wall.replace(zero_wall.find("[[0, 0, 1, 0]]"), 14, "[[1, 1, 1, 1]]");
  EXPECT_EQ(error_of_scenario(zero_wall), "bad.yaml: layout.walls[0] has zero length");
  std::string slow =
      std::string(kMinimal) + "pedestrians:\n  - {start: {x: 1, y: 1}, goal: {x: 2, y: 2}, speed_mps: [0.5, 9]}\n";
  EXPECT_EQ(error_of_scenario(slow),
            "bad.yaml: pedestrians[0].speed_mps[1] = 9 is outside the allowed range [0.05, 5]");
}

TEST(Scenarios, SimConfigRangeErrorNamesFileAndKey) {
  const std::string path = kPaths.sim("paper");
  std::string text;
  {
    std::ifstream in(path);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  text.replace(text.find("k_soc: "), 7, "k_soc: -");
  try {
    parse_sim_config(ConfigNode::parse(text, "edited.yaml"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("edited.yaml: dynamics.k_soc = -"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("outside the allowed range [0, 1000]"), std::string::npos) << e.what();
  }
}

TEST(Scenarios, UnknownScenarioNamesWhereItLooked) {
  try {
    kPaths.scenario("nope");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown scenario 'nope'"), std::string::npos);
  }
}

}  // namespace
}  // namespace socnav::sim
