// A policy trained for your own robot stays on it, through the real binary: a data set
// collected with a custom platform, BC on it, then evaluate, export, train-gail and a
// whole pipeline all use that platform by default and refuse another given by flag or
// config, in one line.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "run_socnav.h"
#include "socnav/core/io.h"
#include "socnav/deploy/policy_file.h"

namespace {

namespace fs = std::filesystem;
using socnav::testing::CommandRun;
using socnav::testing::failed_as_bad_input;
using socnav::testing::socnav;

class PlatformCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("socnav_platform_cli_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // half the default robot's speed, its camera at 0.4 m
    write("mybot.yaml",
          "name: mybot\nmax_speed_mps: 0.5\nmax_turn_rate_rps: 2.0\nmax_accel_mps2: 1.0\n"
          "max_angular_accel_rps2: 5.0\nradius_m: 0.2\nheight_m: 0.5\nheading_gain_per_s: 5.0\n"
          "camera: {height_m: 0.4, forward_offset_m: 0.0, pitch_deg: 0.0}\n");
    write("collect.yaml", "scenarios: [passing]\nplatform: " + path("mybot.yaml") +
                              "\nseed: 3\npairs: 120\neval_pairs: 30\neval_every_episodes: 2\n"
                              "record_every_steps: 4\npedestrian_perspectives: 0\nthreads: 2\n");
    write("bc.yaml",
          "model: {stem_channels: 4, stream_channels: 4, hidden: 8}\n"
          "optimizer: {learning_rate: 1.0e-3, rmsprop_alpha: 0.99, decay_every_epochs: 2, decay_factor: 0.5}\n"
          "loss: {action_weight: 1.0, social_force_weight: 1.0}\n"
          "epochs: 1\nbatch_size: 16\nseed: 1\nthreads: 2\ncheckpoint_every_epochs: 1\nshuffle_buffer: 1000\n");
    const CommandRun collect = socnav("collect --config " + path("collect.yaml") + " --out " + path("data.h5"));
    ASSERT_EQ(collect.exit_code, 0) << collect.output;
    const CommandRun bc =
        socnav("train-bc --config " + path("bc.yaml") + " --data " + path("data.h5") + " --out " + path("bc"));
    ASSERT_EQ(bc.exit_code, 0) << bc.output;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static void write(const std::string& name, const std::string& text) {
    socnav::write_file_atomically(path(name), text);
  }
  static std::string path(const std::string& name) { return (dir_ / name).string(); }
  static std::string gail_config(const std::string& world) {
    return "iterations: 1\nseed: 1\nthreads: 2\nworld: {scenarios: [passing]" + world +
           "}\nsampling: {draws: 1, episodes_per_draw: 1}\ncost: {collision: 10, gamma: 0.99, lambda: 0.95}\n"
           "critic: {channels: 4, hidden: 16, batch_size: 32, steps: 1, warmup_iterations: 0}\n"
           "value: {channels: 4, hidden: 16, epochs: 1}\nevaluation: {every: 1, episodes_per_scenario: 1}\n"
           "checkpoint_every: 1\n";
  }
  static fs::path dir_;
};

fs::path PlatformCli::dir_;

TEST_F(PlatformCli, EvaluateRunsEveryPolicyOnTheCheckpointsPlatformAndRefusesAnother) {
  const std::string policies = " --policy " + path("bc/best.pt") + " --policy expert --scenario passing --out ";
  const CommandRun r = socnav("evaluate" + policies + path("eval"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("platform mybot, the checkpoints'"), std::string::npos) << r.output;
  const nlohmann::json summary = nlohmann::json::parse(socnav::read_file(path("eval/summary.json")));
  EXPECT_EQ(summary.at("platforms").at("passing"), nlohmann::json::array({"mybot"}));
  // the expert drives mybot too: at 0.5 m/s its 10 m take at least 20 s, not sim_agent's 8
  EXPECT_GT(summary.at("results").at("passing").at("expert").at("metrics").at("travel_time_s").at("mean").get<double>(),
            19.0);

  EXPECT_TRUE(failed_as_bad_input(socnav("evaluate" + policies + path("eval2") + " --platform sim_agent"),
                                  "bc/best.pt was trained for platform mybot (0.5 m/s, camera 0.4 m), not "
                                  "--platform sim_agent's sim_agent (1.2 m/s, camera 1 m)"));
  EXPECT_FALSE(fs::exists(path("eval2/summary.json")));
  const CommandRun same = socnav("evaluate" + policies + path("eval3") + " --platform " + path("mybot.yaml"));
  EXPECT_EQ(same.exit_code, 0) << same.output;
}

TEST_F(PlatformCli, EvaluateNamesPoliciesAsToldAndRecordsWhatEachWasMadeFrom) {
  const CommandRun r = socnav("evaluate --policy start=" + path("bc/best.pt") +
                              " --policy walker=expert --policy straight --scenario passing --out " + path("named"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json summary = nlohmann::json::parse(socnav::read_file(path("named/summary.json")));
  EXPECT_EQ(summary.at("policies"), nlohmann::json::array({"start", "walker", "straight"}));
  EXPECT_EQ(summary.at("sources").at("start"), path("bc/best.pt"));
  EXPECT_EQ(summary.at("sources").at("walker"), "expert");
  EXPECT_EQ(summary.at("sources").at("straight"), "straight");
  EXPECT_TRUE(fs::exists(path("named/trajectories/start/passing_1001.json")));
  EXPECT_TRUE(failed_as_bad_input(
      socnav("evaluate --policy a=expert --policy a=straight --scenario passing --out " + path("twice")),
      "--policy a=...: the name is given twice"));
}

TEST_F(PlatformCli, DatasetInfoAndModelInfoShowThePlatform) {
  const CommandRun data = socnav("dataset info " + path("data.h5"));
  ASSERT_EQ(data.exit_code, 0) << data.output;
  EXPECT_NE(data.output.find("recorded on platform mybot (0.5 m/s, camera 0.4 m)"), std::string::npos) << data.output;
  const CommandRun model = socnav("model info --checkpoint " + path("bc/best.pt"));
  ASSERT_EQ(model.exit_code, 0) << model.output;
  EXPECT_NE(model.output.find("trained for     platform mybot (0.5 m/s, camera 0.4 m)"), std::string::npos)
      << model.output;
}

TEST_F(PlatformCli, ExportWritesTheCheckpointsPlatformAndRefusesAnother) {
  const CommandRun r = socnav("export --policy " + path("bc/best.pt") + " --out " + path("mybot.socnav"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const socnav::deploy::PolicyInfo info = socnav::deploy::DeployedPolicy::load(path("mybot.socnav"), {0.4}).info();
  EXPECT_EQ(info.platform.name, "mybot");
  EXPECT_DOUBLE_EQ(info.platform.max_speed_mps, 0.5);
  EXPECT_DOUBLE_EQ(info.platform.camera.height_m, 0.4);
  EXPECT_TRUE(failed_as_bad_input(socnav("export --policy " + path("bc/best.pt") + " --out " + path("waffle.socnav") +
                                         " --platform turtlebot3_waffle"),
                                  "was trained for platform mybot"));
  EXPECT_FALSE(fs::exists(path("waffle.socnav")));
}

TEST_F(PlatformCli, TrainGailSamplesOnTheBcPlatformAndItsCheckpointRecordsIt) {
  write("gail.yaml", gail_config(""));
  const CommandRun r = socnav("train-gail --config " + path("gail.yaml") + " --bc " + path("bc/best.pt") + " --data " +
                              path("data.h5") + " --out " + path("gail"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CommandRun e =
      socnav("evaluate --policy " + path("gail/best.pt") + " --scenario passing --out " + path("gail_eval"));
  ASSERT_EQ(e.exit_code, 0) << e.output;
  EXPECT_NE(e.output.find("platform mybot, the checkpoints'"), std::string::npos) << e.output;

  write("gail_sim_agent.yaml", gail_config(", platform: sim_agent"));
  EXPECT_TRUE(
      failed_as_bad_input(socnav("train-gail --config " + path("gail_sim_agent.yaml") + " --bc " + path("bc/best.pt") +
                                 " --data " + path("data.h5") + " --out " + path("gail_sim_agent")),
                          "train-gail: passing would run platform sim_agent but"));
}

// The critic's demonstrations must come from the BC start's robot and camera: another's
// were accepted, and the critic told them apart by that alone (AUC 1.00).
TEST_F(PlatformCli, TrainGailRefusesDemonstrationsOfAnotherRobotOrCamera) {
  write("gail_default.yaml", gail_config(""));
  write("collect_sim_agent.yaml", "scenarios: [passing]\nseed: 3\npairs: 60\neval_pairs: 20\n"
                                  "eval_every_episodes: 2\nrecord_every_steps: 4\npedestrian_perspectives: 0\nthreads: 2\n");
  ASSERT_EQ(socnav("collect --config " + path("collect_sim_agent.yaml") + " --out " + path("sim_agent.h5")).exit_code, 0);
  EXPECT_TRUE(failed_as_bad_input(socnav("train-gail --config " + path("gail_default.yaml") + " --bc " +
                                         path("bc/best.pt") + " --data " + path("sim_agent.h5") + " --out " +
                                         path("gail_other_robot")),
                                  "sim_agent.h5 was recorded on platform sim_agent but " + path("bc/best.pt") +
                                      " was trained on data of platform mybot"));
  std::string wide = socnav::read_file(std::string(SOCNAV_CONFIGS_DIR) + "/sensors/paper.yaml");
  wide.replace(wide.find("hfov_deg: 70.0"), 14, "hfov_deg: 87.0");
  write("wide.yaml", wide);
  write("collect_wide.yaml", socnav::read_file(path("collect.yaml")) + "sensor_config: " + path("wide.yaml") + "\n");
  ASSERT_EQ(socnav("collect --config " + path("collect_wide.yaml") + " --out " + path("wide.h5")).exit_code, 0);
  EXPECT_TRUE(failed_as_bad_input(socnav("train-gail --config " + path("gail_default.yaml") + " --bc " +
                                         path("bc/best.pt") + " --data " + path("wide.h5") + " --out " +
                                         path("gail_wide_data")),
                                  "wide.h5 was recorded with another camera than world.sensors renders (hfov_deg 70 "
                                  "and 87)"));
  // a BC start of the wide camera against the default sensors of the GAIL config
  ASSERT_EQ(socnav("train-bc --config " + path("bc.yaml") + " --data " + path("wide.h5") + " --out " + path("bc_wide"))
                .exit_code,
            0);
  EXPECT_TRUE(failed_as_bad_input(socnav("train-gail --config " + path("gail_default.yaml") + " --bc " +
                                         path("bc_wide/best.pt") + " --data " + path("wide.h5") + " --out " +
                                         path("gail_wide_bc")),
                                  "world.sensors renders another camera than " + path("bc_wide/best.pt") +
                                      " was trained on (hfov_deg 70 and 87)"));
  EXPECT_FALSE(fs::exists(path("gail_other_robot") + "/best.pt"));
}

// A camera of your own (wider, seeing farther) travels with the policy as the platform
// does: BC scales depth by its far limit, GAIL samples with it, and evaluate and export
// use it without being told, refusing another camera given by flag.
TEST_F(PlatformCli, ACameraOfYourOwnTravelsFromTheDataSetToEveryLaterCommand) {
  std::string wide = socnav::read_file(std::string(SOCNAV_CONFIGS_DIR) + "/sensors/paper.yaml");
  wide.replace(wide.find("hfov_deg: 70.0"), 14, "hfov_deg: 87.0");
  wide.replace(wide.find("far_m: 3.5"), 10, "far_m: 5.0");
  write("wide5.yaml", wide);
  write("collect_wide5.yaml", socnav::read_file(path("collect.yaml")) + "sensor_config: " + path("wide5.yaml") + "\n");
  ASSERT_EQ(socnav("collect --config " + path("collect_wide5.yaml") + " --out " + path("wide5.h5")).exit_code, 0);
  const CommandRun bc =
      socnav("train-bc --config " + path("bc.yaml") + " --data " + path("wide5.h5") + " --out " + path("bc_wide5"));
  ASSERT_EQ(bc.exit_code, 0) << bc.output;
  write("gail_wide5.yaml", gail_config(", sensors: " + path("wide5.yaml")));
  const CommandRun gail = socnav("train-gail --config " + path("gail_wide5.yaml") + " --bc " + path("bc_wide5/best.pt") +
                                 " --data " + path("wide5.h5") + " --out " + path("gail_wide5"));
  ASSERT_EQ(gail.exit_code, 0) << gail.output;

  const CommandRun exported =
      socnav("export --policy " + path("gail_wide5/best.pt") + " --out " + path("wide5.socnav"));
  ASSERT_EQ(exported.exit_code, 0) << exported.output;
  const socnav::deploy::PolicyInfo info = socnav::deploy::DeployedPolicy::load(path("wide5.socnav"), {0.4}).info();
  EXPECT_DOUBLE_EQ(info.hfov_deg, 87.0);
  EXPECT_DOUBLE_EQ(info.preprocessing.far_m, 5.0);
  EXPECT_DOUBLE_EQ(info.model.max_depth_m, 5.0);  // the network scales depth by the camera's far limit
  EXPECT_TRUE(failed_as_bad_input(socnav("export --policy " + path("gail_wide5/best.pt") + " --out " +
                                         path("paper.socnav") + " --sensor-config paper"),
                                  "was trained on another camera than --sensor-config paper (hfov_deg 87 and 70"));
  EXPECT_FALSE(fs::exists(path("paper.socnav")));

  const CommandRun e = socnav("evaluate --policy " + path("bc_wide5/best.pt") + " --policy " +
                              path("gail_wide5/best.pt") + " --policy expert --scenario passing --out " +
                              path("wide5_eval"));
  ASSERT_EQ(e.exit_code, 0) << e.output;
  const nlohmann::json summary = nlohmann::json::parse(socnav::read_file(path("wide5_eval/summary.json")));
  const std::string camera = summary.at("rendering").at("sensor_config").get<std::string>();
  EXPECT_NE(camera.find("hfov_deg: 87.0"), std::string::npos) << camera;
  EXPECT_NE(camera.find("far_m: 5.0"), std::string::npos) << camera;
  EXPECT_TRUE(failed_as_bad_input(socnav("evaluate --policy " + path("bc_wide5/best.pt") +
                                         " --scenario passing --sensor-config paper --out " + path("paper_eval")),
                                  "was trained on another camera than --sensor-config paper (hfov_deg 87 and 70"));
  EXPECT_TRUE(failed_as_bad_input(socnav("evaluate --policy " + path("bc_wide5/best.pt") + " --policy " +
                                         path("bc/best.pt") + " --scenario passing --out " + path("mixed_eval")),
                                  "evaluate policies of one camera together"));
}

// A preset of your own naming its stage configs by paths relative to itself: every stage
// runs, and the evaluation drives the data set's robot, with no platform key anywhere.
TEST_F(PlatformCli, APipelineOfYourOwnRunsEveryStageOnTheDataSetsPlatform) {
  write("pipeline_gail.yaml", gail_config(""));
  write("mine.yaml",
        "collect: collect.yaml\nbc: bc.yaml\ngail: pipeline_gail.yaml\n"
        "evaluate: {seeds: 0, scenarios: [passing], baselines: [straight], threads: 2}\n");
  const CommandRun r = socnav("pipeline --preset " + path("mine.yaml") + " --out " + path("pipe"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json summary = nlohmann::json::parse(socnav::read_file(path("pipe/eval/summary.json")));
  EXPECT_EQ(summary["platforms"]["passing"], nlohmann::json::array({"mybot"})) << summary["platforms"];
  EXPECT_NE(socnav::read_file(path("pipe/report.html")).find("<tr><td>platform</td><td>mybot</td></tr>"),
            std::string::npos);
}

}  // namespace
