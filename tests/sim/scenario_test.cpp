// The scenario files (the paper's six and the three with obstacles) and the expert on their test seeds.

#include <gtest/gtest.h>

#include <fstream>

#include "error_of.h"
#include "socnav/core/error.h"
#include "socnav/core/rng.h"
#include "socnav/expert/social_force_expert.h"
#include "socnav/sim/episode.h"
#include "test_worlds.h"

namespace socnav::sim {
namespace {

const ConfigPaths kPaths{SOCNAV_CONFIGS_DIR};

TEST(Scenarios, ThePapersSixInOrderThenTheObstacleAndRealCrowdScenariosWithTenTestSeeds) {
  const std::vector<std::string> expected{"passing",
                                          "overtaking",
                                          "crossing",
                                          "group_passing_out",
                                          "group_passing_between",
                                          "group_crossing",
                                          "pillar_corridor",
                                          "doorway",
                                          "hall_boxes",
                                          "crowd_eth",
                                          "crowd_hotel",
                                          "crowd_zara1",
                                          "crowd_univ",
                                          "crowd_eth_replay",
                                          "crowd_hotel_replay",
                                          "crowd_zara1_replay",
                                          "crowd_univ_replay"};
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

// The acceptance check: the expert reaches its goal without a collision in every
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

using testing::error_of_scenario;
const std::string kMinimal = testing::kMinimalScenario;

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

// A scenario's name names its episodes' files (trajectories/POLICY/NAME_SEED.json): one that
// could lead out of the output folder, or send every seed to one file, is refused on load.
TEST(Scenarios, ANameThatCannotBeAFileNameIsRefused) {
  const auto named = [](const std::string& name) {
    std::string yaml = kMinimal;
    return yaml.replace(0, 7, "name: " + name);
  };
  EXPECT_EQ(error_of_scenario(named("zara-1.b_2")), "");
  EXPECT_EQ(error_of_scenario(named("\"../../../pwned_scn\"")),
            "bad.yaml: name '../../../pwned_scn' does not start with a letter or digit (allowed: a letter or digit "
            "first, then letters, digits, '_', '.' and '-', at most 64 characters)");
  for (const char* bad : {"a/b", "\"a\\0b\"", "\"..\"", "\"a b\"", "\"\""}) {
    EXPECT_NE(error_of_scenario(named(bad)).find("bad.yaml: name "), std::string::npos) << bad;
  }
  EXPECT_NE(error_of_scenario(named("\"a\\0b\"")).find("'a\\x00b' holds a character"), std::string::npos);
  EXPECT_NE(error_of_scenario(named(std::string(65, 'a'))).find("has 65 characters"), std::string::npos);
}

// A scenario within every documented range can still ask for an episode too large to
// record (10,000 walkers for an hour: 360 million agent-steps, tens of GB). A recording is
// refused at its start, with the limit and the key that sets it; the unrecorded episode runs.
TEST(Scenarios, AnEpisodeTooLargeToRecordIsRefusedAtItsStart) {
  WorldSpec spec = load_world_spec(kPaths, "passing");
  spec.scenario.timeout_s = 3600;
  spec.sim.episode.max_recorded_agent_steps = 36001 * 2;  // the robot and its one walker, an hour at 10 Hz
  World world(spec);
  Trajectory t;
  EXPECT_NO_THROW(start_episode(world, 1, &t));
  spec.sim.episode.max_recorded_agent_steps -= 1;
  World over(spec);
  EXPECT_EQ(socnav::testing::error_of([&] { start_episode(over, 1, &t); }),
            "scenario 'passing' seed 1: recording its episode could take 72002 agent-steps (2 agents, up to 36001 "
            "steps), about 0.0 GB, more than the limit of 72001 (sim config episode.max_recorded_agent_steps)");
  EXPECT_NO_THROW(start_episode(over, 1, nullptr));
  EXPECT_EQ(SimConfig{}.episode.max_recorded_agent_steps, 2000000);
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
    EXPECT_NE(std::string(e.what()).find("(known: crossing, crowd_eth, crowd_eth_replay,"), std::string::npos)
        << e.what();
  }
  try {
    kPaths.scenario("pasing");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pasing.yaml (did you mean 'passing'?)"), std::string::npos) << e.what();
  }
}

// A start that would end the episode before its first step is a scenario error. The
// scenarios below put the robot (radius 0.25 m, goal radius 0.3 m: the defaults) at the
// origin; the distances in the messages follow from the numbers in the YAML.
struct Start {
  std::string walls = "[]";
  std::string goal = "{x: 5, y: 0}";
  std::string pedestrians;  // `pedestrians:` and `groups:` entries
};

std::string start_error(const Start& start) {
  const std::string yaml = "name: start\ndescription: d\ntimeout_s: 10\nlayout: {walls: " + start.walls +
                           "}\nrobot:\n  platform: sim_agent\n  start: {x: 0, y: 0}\n  goal: " + start.goal +
                           "\ntest_seeds: [7]\n" + start.pedestrians;
  WorldSpec spec;
  spec.scenario = parse_scenario(ConfigNode::parse(yaml, "start.yaml"));
  World world(spec);
  world.reset(7);
  try {
    require_valid_start(world, 7);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(StartCheck, AStartClearOfGoalWallsAndPeopleIsValid) {
  EXPECT_EQ(start_error({"[[-1, 0.26, 1, 0.26]]", "{x: 0.31, y: 0}",
                         "pedestrians:\n  - {start: {x: 0.51, y: 0}, goal: {x: 9, y: 0}, speed_mps: 1}\n"}),
            "");
}

TEST(StartCheck, RobotInsideGoalRadiusIsAnError) {
  EXPECT_EQ(start_error({"[]", "{x: 0.12, y: 0}", ""}),
            "scenario 'start' seed 7: the episode would end at step 0: the robot starts 0.12 m from its goal "
            "(goal radius 0.30 m); check robot.start and robot.goal in the scenario");
}

TEST(StartCheck, RobotTouchingAWallIsAnError) {
  EXPECT_EQ(start_error({"[[-1, 5, 1, 5], [-1, -0.1, 1, -0.1]]", "{x: 5, y: 0}", ""}),
            "scenario 'start' seed 7: the episode would end at step 0: the robot starts touching wall 1 (0.10 m "
            "from it, robot radius 0.25 m); check robot.start and layout.walls[1] in the scenario");
}

TEST(StartCheck, RobotTouchingAPedestrianIsAnError) {
  EXPECT_EQ(start_error({"[]", "{x: 5, y: 0}",
                         "pedestrians:\n  - {start: {x: 0.3, y: 0}, goal: {x: 9, y: 0}, speed_mps: 1}\n"}),
            "scenario 'start' seed 7: the episode would end at step 0: the robot starts touching pedestrian 1 "
            "(centres 0.30 m apart, contact below 0.50 m); check robot.start and pedestrians[0].start in the scenario");
}

// A group of two walking +y from (0, 0.3) with spacing 0.6 stands across its path at
// (+-0.3, 0.3), 0.42 m from the robot; with one lone pedestrian first, its members are ids
// 2 and 3.
TEST(StartCheck, RobotTouchingAGroupMemberNamesTheGroup) {
  EXPECT_EQ(start_error({"[]", "{x: 5, y: 0}",
                         "pedestrians:\n  - {start: {x: 0, y: -5}, goal: {x: 9, y: -5}, speed_mps: 1}\n"
                         "groups:\n  - {size: 2, spacing_m: 0.6, start: {x: 0, y: 0.3}, goal: {x: 0, y: 9}, "
                         "speed_mps: 1}\n"}),
            "scenario 'start' seed 7: the episode would end at step 0: the robot starts touching pedestrian 2 "
            "(centres 0.42 m apart, contact below 0.50 m); check robot.start and groups[0].start in the scenario");
}

// YAML cannot carry a NaN past the range checks; a spec built in code can.
TEST(StartCheck, NonFiniteStartIsAnError) {
  WorldSpec spec = testing::open_floor(Vec2(std::nan(""), 0));
  World world(spec);
  world.reset(3);
  try {
    require_valid_start(world, 3);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "scenario 'test' seed 3: the episode would end at step 0: the robot starts with a non-finite position, "
              "velocity, heading or goal; check the scenario's numbers");
  }
}

TEST(StartCheck, RunEpisodeRefusesAStartThatWouldEndAtStepZero) {
  WorldSpec spec = testing::open_floor(Vec2(0, 0), Vec2(0.2, 0));
  World world(spec);
  EXPECT_THROW(run_episode(world, 1, [](const World&) { return VelocityCommand{}; }), Error);
}

// The randomized starts of every scenario, as `socnav scenarios --check` draws them, and
// their test seeds are all real episodes.
TEST(StartCheck, SixScenariosHaveValidStarts) {
  for (const std::string& name : kPaths.scenario_names()) {
    World world(load_world_spec(kPaths, name));
    for (const std::uint64_t seed : world.spec().scenario.test_seeds) {
      world.reset(seed);
      EXPECT_NO_THROW(require_valid_start(world, seed)) << name << " seed " << seed;
    }
    for (std::uint64_t k = 0; k < 1000; ++k) {
      const std::uint64_t seed = Rng::derive(12345, k);
      world.reset(seed);
      EXPECT_NO_THROW(require_valid_start(world, seed)) << name << " seed " << seed;
    }
  }
}

// The paper's robot is 4.6 times slower than the walker the scenarios' 30 s limits are
// written for; with the limit stretched to 30 * 1.2 / 0.26 = 138 s it reaches the goal.
TEST(Scenarios, TurtlebotReachesGoalInPassingTestSeeds) {
  const expert::SocialForceExpert expert;
  World world(load_world_spec(kPaths, "passing", "paper", "turtlebot3_waffle"));
  EXPECT_NEAR(episode_timeout_s(world.spec()), 30.0 * 1.2 / 0.26, 1e-9);
  for (const std::uint64_t seed : world.spec().scenario.test_seeds) {
    const EpisodeSummary s = run_episode(world, seed, [&](const World& w) { return expert.command(w); });
    EXPECT_EQ(s.outcome, EpisodeOutcome::ReachedGoal) << "seed " << seed << ": " << to_string(s.outcome);
  }
}

// The reference's annotated example uses every key of the format; it must load as
// written, so the reference cannot drift from the parser.
TEST(ScenarioReference, AnnotatedExampleLoadsWithEveryKey) {
  std::ifstream in(std::string(SOCNAV_CONFIGS_DIR) + "/../docs/scenarios.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), {});
  const std::size_t section = doc.find("## An annotated example");
  ASSERT_NE(section, std::string::npos);
  const std::size_t begin = doc.find("```yaml\n", section) + 8;
  const std::string yaml = doc.substr(begin, doc.find("```", begin) - begin);
  const ScenarioSpec s = parse_scenario(ConfigNode::parse(yaml, "docs/scenarios.md"));
  EXPECT_EQ(s.name, "passing_with_group");
  EXPECT_EQ(s.walls.size(), 2u);
  ASSERT_EQ(s.pedestrians.size(), 1u);
  ASSERT_EQ(s.groups.size(), 1u);
  EXPECT_EQ(s.groups[0].size, 2);
  EXPECT_EQ(s.test_seeds.size(), 3u);
  EXPECT_NEAR(s.timeout_reference_speed_mps, 1.2, 1e-12);
}

}  // namespace
}  // namespace socnav::sim
