// `socnav scenarios --check` and the input checks of `socnav simulate`, as a user meets them.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "run_socnav.h"
#include "socnav/core/io.h"

namespace {

namespace fs = std::filesystem;

using socnav::testing::CommandRun;
using socnav::testing::socnav;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("socnav_scenarios_cli_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

void expect_one_line_error(const CommandRun& r, const std::string& fragment) {
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find(fragment), std::string::npos) << r.output;
}

const std::string kConfigs = SOCNAV_CONFIGS_DIR;

// A corridor scenario whose robot start and goal are given by the caller.
std::string write_scenario(const fs::path& dir, const std::string& start_x, const std::string& goal_x,
                           const std::string& extra = "") {
  const std::string path = (dir / "s.yaml").string();
  socnav::write_file_atomically(path,
                                "name: s\ndescription: d\ntimeout_s: 20\nlayout:\n  walls: [[-9, -2, 9, -2]]\n"
                                "robot:\n  platform: sim_agent\n  start: {x: " +
                                    start_x + ", y: 0}\n  goal: {x: " + goal_x + ", y: 0}\ntest_seeds: [1, 2]\n" +
                                    extra);
  return path;
}

TEST(SimulateChecks, StartInsideTheGoalIsAScenarioError) {
  const fs::path dir = scratch("goal");
  const std::string scenario = write_scenario(dir, "0", "0.12");
  expect_one_line_error(
      socnav("simulate --scenario " + scenario + " --seed 7 --out " + (dir / "t.json").string()),
      "socnav: error: scenario 's' seed 7: the episode would end at step 0: the robot starts 0.12 m from its goal "
      "(goal radius 0.30 m); check robot.start and robot.goal in the scenario");
  EXPECT_FALSE(fs::exists(dir / "t.json"));
}

// bad obstacle YAML, as a user writes it: one line naming the file and the key, exit 2
TEST(ScenarioChecks, BadObstaclesAreOneLineErrors) {
  const fs::path dir = scratch("obstacles");
  const auto check = [&](const std::string& obstacles) {
    return socnav("scenarios --check " + write_scenario(dir, "0", "5", "obstacles:\n" + obstacles));
  };
  const std::string file = (dir / "s.yaml").string();
  expect_one_line_error(check("  - {shape: box, centre: {x: 2, y: 0}, size_m: {x: -1, y: 1}}\n"),
                        file + ": obstacles[0].size_m.x = -1 is outside the allowed range [0.01, 1000]");
  expect_one_line_error(check("  - {shape: cylinder, centre: {x: .nan, y: 0}, radius_m: 0.3}\n"),
                        file + ": obstacles[0].centre.x");
  expect_one_line_error(check("  - {shape: cylinder, centre: [2, 0], radius_m: 0.3}\n"),
                        file + ": obstacles[0].centre");
  expect_one_line_error(check("  shape: cylinder\n"), file + ": obstacles must be a list");
  // on the goal (5, 0): the seed's start is refused, with the seed and the keys to look at
  expect_one_line_error(check("  - {shape: cylinder, centre: {x: 5.1, y: 0}, radius_m: 0.4}\n"),
                        "scenario 's' seed 1: the episode would end at step 0: obstacles[0] (a cylinder) covers the "
                        "robot's goal");
  expect_one_line_error(socnav("simulate --scenario " + file + " --seed 3 --out " + (dir / "t.json").string()),
                        "seed 3: the episode would end at step 0: obstacles[0] (a cylinder) covers the robot's goal");
  EXPECT_FALSE(fs::exists(dir / "t.json"));
}

// a valid scenario the expert cannot finish: a wall of boxes across the corridor
TEST(ScenarioChecks, AScenarioWhoseExpertFailsATestSeedIsRejected) {
  const fs::path dir = scratch("blocked");
  const std::string blocked = write_scenario(
      dir, "0", "5", "obstacles:\n  - {shape: box, centre: {x: 2.5, y: 0}, size_m: {x: 0.4, y: 3.9}}\n");
  // who stopped it, when and where: the robot stands in front of the boxes' face at x = 2.3
  const CommandRun failed = socnav("scenarios --check " + blocked);
  expect_one_line_error(failed, "the social-force expert does not reach the goal in test seed 1 (timeout: the robot at t = ");
  EXPECT_NE(failed.output.find("m from its goal)"), std::string::npos) << failed.output;
  // a corridor too narrow to pass the walker: the first three failures said, then the count
  std::string squeeze = socnav::read_file(kConfigs + "/scenarios/passing.yaml");
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"name: passing", "name: squeeze"},
           {"[-9, -2, 9, -2]", "[-9, -0.45, 9, -0.45]"},
           {"[-9, 2, 9, 2]", "[-9, 0.45, 9, 0.45]"},
           {"y: [-0.3, 0.3], heading", "y: [-0.05, 0.05], heading"},
           {"y: [-0.4, 0.4], heading", "y: [-0.05, 0.05], heading"},
           {"goal: {x: -8.0, y: [-0.3, 0.3]}", "goal: {x: -8.0, y: 0.0}"}}) {
    ASSERT_NE(squeeze.find(from), std::string::npos) << from;
    squeeze.replace(squeeze.find(from), from.size(), to);
  }
  socnav::write_file_atomically((dir / "squeeze.yaml").string(), squeeze);
  const CommandRun squeezed = socnav("scenarios --check " + (dir / "squeeze.yaml").string());
  expect_one_line_error(squeezed, "does not reach the goal in test seed 1001 (collision: the robot touched layout.walls[");
  EXPECT_NE(squeezed.output.find("] at t = 3.4 s at (-2.00, -0.20)); seed 1002 ("), std::string::npos) << squeezed.output;
  EXPECT_NE(squeezed.output.find(") and 7 more; move the obstacles"), std::string::npos) << squeezed.output;
  // the pillar corridor, where it does
  const CommandRun ok = socnav("scenarios --check pillar_corridor");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("10 reached the goal, 0 collided, 0 timed out; the scenario has 1 obstacle\n"),
            std::string::npos)
      << ok.output;
}

TEST(SimulateChecks, NegativeSeedIsRejected) {
  const fs::path dir = scratch("seed");
  expect_one_line_error(socnav("simulate --scenario passing --seed -1 --out " + (dir / "t.json").string()),
                        "--seed -1 is outside the allowed range [0, 18446744073709551615]");
  expect_one_line_error(socnav("simulate --scenario passing --seed 1e3 --out " + (dir / "t.json").string()),
                        "--seed '1e3' is not a whole number");
  EXPECT_FALSE(fs::exists(dir / "t.json"));
}

TEST(SimulateChecks, OutputFolderIsRejectedBeforeRunning) {
  const fs::path dir = scratch("out_folder");
  expect_one_line_error(socnav("simulate --scenario passing --seed 1 --out " + dir.string()),
                        dir.string() + ": is a folder; give a file name");
}

TEST(SimulateChecks, ExistingOutputIsReplacedOnlyWithForce) {
  const fs::path dir = scratch("force");
  const std::string out = (dir / "t.json").string();
  socnav::write_file_atomically(out, "keep me");
  expect_one_line_error(socnav("simulate --scenario passing --seed 1 --out " + out),
                        out + " already exists (a trajectory file): add --force to replace it");
  EXPECT_EQ(socnav::read_file(out), "keep me");
  ASSERT_EQ(socnav("simulate --scenario passing --seed 1 --force --out " + out).exit_code, 0);
  EXPECT_NE(socnav::read_file(out).find("\"socnav-trajectory\""), std::string::npos);
  EXPECT_FALSE(fs::exists(out + ".lock"));
}

TEST(SimulateChecks, ScenarioFolderIsAClearError) {
  const fs::path dir = scratch("scenario_folder");
  expect_one_line_error(socnav("simulate --scenario " + dir.string() + " --seed 1 --out " + (dir / "t.json").string()),
                        dir.string() + ": is a folder, not a file");
}

// A preset name and the path of the same file are the same input.
TEST(SimulateChecks, PresetNamesAndPathsGiveTheSameEpisode) {
  const fs::path dir = scratch("names");
  const std::string a = (dir / "a.json").string(), b = (dir / "b.json").string();
  ASSERT_EQ(socnav("simulate --scenario passing --sim-config paper --platform turtlebot3_waffle --seed 3 --out " + a)
                .exit_code,
            0);
  ASSERT_EQ(socnav("simulate --scenario " + kConfigs + "/scenarios/passing.yaml --sim-config " + kConfigs +
                   "/sim/paper.yaml --platform " + kConfigs + "/platforms/turtlebot3_waffle.yaml --seed 3 --out " + b)
                .exit_code,
            0);
  const std::string text = socnav::read_file(a);
  EXPECT_NE(text.find("\"turtlebot3_waffle\""), std::string::npos);
  EXPECT_EQ(text, socnav::read_file(b));
}

TEST(ScenariosCheck, GoodScenariosGiveOneSummaryLineEach) {
  const CommandRun r = socnav("scenarios --check passing --check " + kConfigs + "/scenarios/crossing.yaml");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string summary =
      "valid: 10 test seeds and 1000 random starts; expert on sim_agent (timeout 30.0 s) in the test seeds: 10 reached "
      "the goal, 0 collided, 0 timed out\n";
  EXPECT_EQ(r.output, "passing (" + kConfigs + "/scenarios/passing.yaml): " + summary + "crossing (" + kConfigs +
                          "/scenarios/crossing.yaml): " + summary);
}

TEST(ScenariosCheck, SlowPlatformGetsTheStretchedTimeout) {
  const CommandRun r = socnav("scenarios --check passing --platform turtlebot3_waffle");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("expert on turtlebot3_waffle (timeout 138.5 s) in the test seeds: 10 reached the goal, 0 "
                          "collided, 0 timed out"),
            std::string::npos)
      << r.output;
}

// Start x uniform in [0, 3] and the goal at x = 3.2: about 1 start in 30 lies within the
// 0.3 m goal radius, which the test seeds may miss but 1,000 random starts do not.
TEST(ScenariosCheck, StartThatEndsAtStepZeroFailsTheCheck) {
  const fs::path dir = scratch("check_bad");
  const std::string scenario = write_scenario(dir, "[0, 3]", "3.2");
  const CommandRun r = socnav("scenarios --check " + scenario);
  expect_one_line_error(r, "socnav: error: " + scenario + ": scenario 's' seed ");
  EXPECT_NE(r.output.find("the episode would end at step 0: the robot starts 0."), std::string::npos) << r.output;
}

// The test runs in the build folder; the scenario's ../plat/mybot.yaml is beside its own folder.
TEST(ScenariosCheck, APlatformPathIsTakenFromTheScenarioFile) {
  const fs::path dir = scratch("relative_platform");
  fs::create_directories(dir / "scenarios");
  fs::create_directories(dir / "plat");
  std::string platform = socnav::read_file(kConfigs + "/platforms/sim_agent.yaml");
  platform.replace(platform.find("name: sim_agent"), 15, "name: mybot");
  socnav::write_file_atomically((dir / "plat" / "mybot.yaml").string(), platform);
  std::string scenario = socnav::read_file(kConfigs + "/scenarios/passing.yaml");
  scenario.replace(scenario.find("platform: sim_agent"), 19, "platform: ../plat/mybot.yaml");
  scenario.replace(scenario.find("name: passing"), 13, "name: mine");
  const std::string path = (dir / "scenarios" / "mine.yaml").string();
  socnav::write_file_atomically(path, scenario);
  const CommandRun r = socnav("scenarios --check " + path);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("expert on mybot"), std::string::npos) << r.output;
}

// The wall at y = -2; the walker starts at y = -3, beyond it, and walks to y = 0.
TEST(ScenariosCheck, AWalkerBehindAWallIsWarnedAbout) {
  const fs::path dir = scratch("behind_wall");
  const std::string scenario = write_scenario(
      dir, "-5", "5",
      "pedestrians:\n  - start: {x: 4, y: -3, heading_deg: 180}\n    goal: {x: -8, y: 0}\n    speed_mps: 1.0\n");
  const CommandRun r = socnav("scenarios --check " + scenario);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(scenario + ": pedestrians[0] starts behind a wall: the way from its start (4, -3) to its "
                                     "goal (-8, 0) crosses layout.walls[0] [-9, -2, 9, -2]"),
            std::string::npos)
      << r.output;
  // the same walker inside the corridor is no warning
  const CommandRun inside =
      socnav("scenarios --check " + write_scenario(dir, "-5", "5",
                                                   "pedestrians:\n  - start: {x: 4, y: 1, "
                                                   "heading_deg: 180}\n    goal: {x: -8, y: 0}\n    speed_mps: 1.0\n"));
  EXPECT_EQ(inside.exit_code, 0) << inside.output;
  EXPECT_EQ(inside.output.find("behind a wall"), std::string::npos) << inside.output;
}

TEST(ScenariosCheck, AFileOfYourOwnNamedLikeABuiltInScenarioIsRefused) {
  const fs::path dir = scratch("same_name");
  const std::string path = (dir / "my_passing.yaml").string();
  socnav::write_file_atomically(path, socnav::read_file(kConfigs + "/scenarios/passing.yaml"));
  expect_one_line_error(socnav("scenarios --check " + path),
                        path + ": name 'passing' is the built-in scenario " + kConfigs +
                            "/scenarios/passing.yaml's; give yours a name of its own");
}

TEST(ScenariosCheck, KeyErrorNamesFileAndKey) {
  const fs::path dir = scratch("check_key");
  const std::string scenario = write_scenario(dir, "0", "5", "colour: red\n");
  expect_one_line_error(socnav("scenarios --check " + scenario),
                        scenario + ": colour is not a known key here (a typo?)");
}

}  // namespace
