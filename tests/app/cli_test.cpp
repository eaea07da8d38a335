// The socnav command line as a user meets it: outputs, determinism and error handling.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "run_socnav.h"
#include "socnav/core/io.h"

namespace {

namespace fs = std::filesystem;

using socnav::testing::CommandRun;
using socnav::testing::socnav;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("socnav_cli_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

TEST(Cli, ScenariosListsSixWithDescriptions) {
  const CommandRun r = socnav("scenarios");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(lines(r.output), 6);
  EXPECT_EQ(r.output.rfind("passing ", 0), 0u);
}

TEST(Cli, SimulateIsByteIdenticalForTheSameSeed) {
  const fs::path dir = scratch("determinism");
  ASSERT_EQ(socnav("simulate --scenario group_crossing --seed 9 --out " + (dir / "a.json").string()).exit_code, 0);
  ASSERT_EQ(socnav("simulate --scenario group_crossing --seed 9 --out " + (dir / "b.json").string()).exit_code, 0);
  ASSERT_EQ(socnav("simulate --scenario group_crossing --seed 10 --out " + (dir / "c.json").string()).exit_code, 0);
  const std::string a = socnav::read_file((dir / "a.json").string());
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, socnav::read_file((dir / "b.json").string()));
  EXPECT_NE(a, socnav::read_file((dir / "c.json").string()));
}

void expect_one_line_error(const CommandRun& r, const std::string& fragment) {
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find(fragment), std::string::npos) << r.output;
}

TEST(Cli, UnknownScenarioIsOneLineAndExitTwo) {
  expect_one_line_error(socnav("simulate --scenario nowhere --seed 1 --out /tmp/x.json"), "unknown scenario 'nowhere'");
}

TEST(Cli, MalformedYamlIsOneLineAndExitTwo) {
  const fs::path dir = scratch("malformed");
  socnav::write_file_atomically((dir / "broken.yaml").string(), "name: [unclosed\n");
  expect_one_line_error(
      socnav("simulate --scenario " + (dir / "broken.yaml").string() + " --seed 1 --out " + (dir / "x.json").string()),
      "broken.yaml: malformed YAML at line");
}

TEST(Cli, OutOfRangeParameterIsOneLineAndExitTwo) {
  const fs::path dir = scratch("range");
  std::string text = socnav::read_file(std::string(SOCNAV_CONFIGS_DIR) + "/sim/paper.yaml");
  text.replace(text.find("fov_deg: 70.0"), 13, "fov_deg: 500");
  socnav::write_file_atomically((dir / "sim.yaml").string(), text);
  expect_one_line_error(socnav("simulate --scenario passing --seed 1 --sim-config " + (dir / "sim.yaml").string() +
                               " --out " + (dir / "x.json").string()),
                        "sim.yaml: social_force.fov_deg = 500 is outside the allowed range [1, 360]");
  EXPECT_FALSE(fs::exists(dir / "x.json"));
}

TEST(Cli, MissingFlagIsExitTwo) { EXPECT_EQ(socnav("simulate --scenario passing").exit_code, 2); }

TEST(Cli, RenderWritesDepthVisualisationAndRgbPngs) {
  const fs::path dir = scratch("render");
  const std::string prefix = (dir / "frame").string();
  const CommandRun r = socnav("render --scenario group_crossing --seed 6001 --step 30 --out " + prefix);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string depth = socnav::read_file(prefix + "_depth.png");
  // PNG header: IHDR width 80, height 50, bit depth 16, grey
  ASSERT_GT(depth.size(), 26u);
  EXPECT_EQ(std::uint8_t(depth[19]), 80);
  EXPECT_EQ(std::uint8_t(depth[23]), 50);
  EXPECT_EQ(std::uint8_t(depth[24]), 16);
  EXPECT_EQ(std::uint8_t(depth[25]), 0);
  const std::string rgb = socnav::read_file(prefix + "_rgb.png");
  EXPECT_EQ(std::uint8_t(rgb[24]), 8);
  EXPECT_EQ(std::uint8_t(rgb[25]), 2);  // truecolour
  EXPECT_TRUE(fs::exists(prefix + "_depth_vis.png"));
}

TEST(Cli, RenderRejectsBadAgentAndBadCameraConfig) {
  const fs::path dir = scratch("render_bad");
  expect_one_line_error(socnav("render --scenario passing --seed 1 --step 0 --agent 7 --out " + (dir / "x").string()),
                        "--agent 7: this scenario has agents 0 to 1");
  std::string text = socnav::read_file(std::string(SOCNAV_CONFIGS_DIR) + "/sensors/paper.yaml");
  text.replace(text.find("width_px: 80"), 12, "width_px: 0");
  socnav::write_file_atomically((dir / "cam.yaml").string(), text);
  expect_one_line_error(socnav("render --scenario passing --seed 1 --step 0 --sensor-config " +
                               (dir / "cam.yaml").string() + " --out " + (dir / "x").string()),
                        "cam.yaml: camera.width_px = 0 is outside the allowed range [1, 8192]");
}

TEST(Cli, DemoWritesTableTrajectoriesAndFigure) {
  const fs::path dir = scratch("demo");
  const CommandRun r = socnav("demo --expert-only --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name :
       {"passing", "overtaking", "crossing", "group_passing_out", "group_passing_between", "group_crossing"}) {
    EXPECT_NE(r.output.find(std::string(name) + " "), std::string::npos) << name;
  }
  EXPECT_NE(r.output.find("10/10"), std::string::npos);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "trajectories"), fs::directory_iterator()), 60);
  EXPECT_TRUE(fs::exists(dir / "expert_trajectories.png"));
}

}  // namespace
