// socnav crowds through the real binary: what a user reads for a real scene, the one line
// for a missing or malformed file, and the presets `crowds calibrate` writes.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "run_socnav.h"
#include "socnav/sim/config.h"

namespace {

namespace fs = std::filesystem;
using socnav::testing::CommandRun;
using socnav::testing::failed_as_bad_input;
using socnav::testing::socnav;

const std::string kZara = std::string(SOCNAV_ETH_UCY_DIR) + "/crowds_zara01.txt";

TEST(CrowdsCli, InfoPrintsTheScenesCounts) {
  const CommandRun r = socnav("crowds info " + kZara);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* line : {"frames               868 (frame numbers step by 10, 0.4 s apart)",
                           "pedestrians          148", "duration             360.0 s"}) {
    EXPECT_NE(r.output.find(line), std::string::npos) << line << "\n" << r.output;
  }
}

TEST(CrowdsCli, PredictPrintsBothPredictorsErrors) {
  const CommandRun r = socnav("crowds predict " + kZara);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("constant velocity       0.425    0.945"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("social force            0.489    1.036"), std::string::npos) << r.output;
}

// the fold's preset, fitted without ZARA, scores on ZARA what docs/crowds.md reports
TEST(CrowdsCli, PredictTakesACalibratedPreset) {
  const CommandRun r = socnav("crowds predict " + kZara + " --sim-config eth_ucy_no_crowds_zara01");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("social force            0.470    0.997"), std::string::npos) << r.output;
}

TEST(CrowdsCli, MissingOrMalformedFileIsOneLine) {
  EXPECT_TRUE(failed_as_bad_input(socnav("crowds info /nonexistent/zara.txt"),
                                  "/nonexistent/zara.txt: cannot open the recording"));
  const fs::path bad = fs::temp_directory_path() / ("socnav_crowds_bad_" + std::to_string(getpid()) + ".txt");
  std::ofstream(bad) << "0 1 0 0\n10 1 0 0\n10 1 1 0\n";
  EXPECT_TRUE(failed_as_bad_input(socnav("crowds predict " + bad.string()),
                                  bad.string() + ":3: pedestrian 1 appears twice in frame 10 (first on line 2)"));
  fs::remove(bad);
}

/// A folder of its own for each test, removed after it.
class CrowdsCalibrateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("socnav_calibrate_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// A small scene: three walkers 20 frames each, bending left by `bend_m` a frame squared
  /// after their 8th frame, past one person who stands.
  std::string scene(const std::string& name, double bend_m) const {
    const fs::path path = dir_ / (name + ".txt");
    std::ofstream out(path);
    for (int k = 0; k < 20; ++k) {
      const double bend = k < 8 ? 0 : bend_m * (k - 7) * (k - 7);
      for (int id = 1; id <= 3; ++id) out << 10 * k << " " << id << " " << 0.5 * k << " " << 2.0 * id + bend << "\n";
      out << 10 * k << " 9 6 4.3\n";
    }
    return path.string();
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST_F(CrowdsCalibrateCli, WritesALoadablePresetThatNamesItsFit) {
  const std::string a = scene("a", 0.01), b = scene("b", 0.02), c = scene("c", 0.03), out = file("fit.yaml");
  const std::string args = "--train " + a + " " + b + " --test " + c + " --max-evaluations 6 --out " + out;
  const CommandRun r = socnav("crowds calibrate " + args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("in 6 evaluations"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("c                       4  "), std::string::npos) << r.output;

  const std::string preset = text_of(out);
  EXPECT_NE(preset.find("# Fitted on a, b; held out: c. Fitted by:\n"), std::string::npos) << preset;
  EXPECT_NE(preset.find("#   socnav crowds calibrate " + args + "\n"), std::string::npos) << preset;
  EXPECT_NE(preset.find("# Training ADE (the mean of the scenes' ADE): "), std::string::npos) << preset;
  // it loads as a preset, and the keys not fitted are paper's
  const socnav::sim::SimConfig fitted = socnav::sim::load_sim_config(out);
  const socnav::sim::SimConfig paper = socnav::sim::load_sim_config(SOCNAV_CONFIGS_DIR "/sim/paper.yaml");
  EXPECT_EQ(fitted.social_force.fov_deg, paper.social_force.fov_deg);
  EXPECT_EQ(fitted.dynamics.max_turn_rate_dps, paper.dynamics.max_turn_rate_dps);
}

TEST_F(CrowdsCalibrateCli, ReplacesAPresetOnlyWithForce) {
  const std::string a = scene("a", 0.01), out = file("fit.yaml");
  std::ofstream(out) << "mine\n";
  const std::string args = "crowds calibrate --train " + a + " --max-evaluations 2 --out " + out;
  EXPECT_TRUE(failed_as_bad_input(socnav(args), out + " already exists (a sim preset): add --force to replace it"));
  EXPECT_EQ(text_of(out), "mine\n");
  ASSERT_EQ(socnav(args + " --force").exit_code, 0);
  EXPECT_NO_THROW(socnav::sim::load_sim_config(out));
}

TEST_F(CrowdsCalibrateCli, BadInputsAreOneLineBeforeAnyWork) {
  const std::string a = scene("a", 0.01), b = scene("b", 0.02), out = file("fit.yaml");
  const std::string calibrate = "crowds calibrate --max-evaluations 2 --out " + out + " ";
  EXPECT_TRUE(failed_as_bad_input(socnav(calibrate + "--train " + a + " " + b + " --test " + b),
                                  "--test " + b + " is also a training scene"));
  EXPECT_TRUE(failed_as_bad_input(socnav(calibrate + "--train " + a + " " + a), "--train names " + a + " twice"));
  EXPECT_TRUE(failed_as_bad_input(socnav(calibrate + "--train " + a + " " + file("none.txt")),
                                  file("none.txt") + ": no such file (a recording)"));
  EXPECT_TRUE(failed_as_bad_input(socnav(calibrate + "--train " + a + " --sim-config nosuch"), "nosuch"));
  EXPECT_TRUE(failed_as_bad_input(socnav("crowds calibrate --leave-one-out " + a + " --out-dir " + file("presets")),
                                  "--leave-one-out needs two scenes or more"));
  fs::create_directories(file("elsewhere"));
  fs::copy_file(a, file("elsewhere/a.txt"));
  EXPECT_TRUE(
      failed_as_bad_input(socnav("crowds calibrate --leave-one-out " + a + " " + b + " " + file("elsewhere/a.txt") +
                                 " --out-dir " + file("presets")),
                          "--leave-one-out names two scenes called a (" + a + ", " + file("elsewhere/a.txt") + ")"));
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CrowdsCalibrateCli, LeaveOneOutFitsEachFoldAndPrintsTheTable) {
  const std::string a = scene("a", 0.01), b = scene("b", 0.02), c = scene("c", 0.03), presets = file("presets");
  const CommandRun r =
      socnav("crowds calibrate --max-evaluations 3 --leave-one-out " + a + " " + b + " " + c + " --out-dir " + presets);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name : {"a", "b", "c"}) {
    const std::string preset = presets + "/eth_ucy_no_" + name + ".yaml";
    EXPECT_NO_THROW(socnav::sim::load_sim_config(preset)) << preset;
    EXPECT_NE(r.output.find(std::string("\n") + name + "                       4  "), std::string::npos) << r.output;
  }
  // each fold's header names the one command that fits it alone
  EXPECT_NE(text_of(presets + "/eth_ucy_no_b.yaml")
                .find("#   socnav crowds calibrate --train " + a + " " + c + " --test " + b +
                      " --max-evaluations 3 --out " + presets + "/eth_ucy_no_b.yaml\n"),
            std::string::npos);
  EXPECT_NE(r.output.find("mean of scenes"), std::string::npos) << r.output;
}

}  // namespace
