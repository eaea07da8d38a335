// The data and learning commands end to end on a small scale: collect, inspect, export,
// train, describe; and their errors.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "run_socnav.h"
#include "socnav/core/io.h"

namespace {

namespace fs = std::filesystem;

using socnav::testing::CommandRun;
using socnav::testing::socnav;

class Pipeline : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs each test in its own process, maybe at the same time: one folder each
    dir_ = fs::temp_directory_path() / ("socnav_pipeline_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    socnav::write_file_atomically((dir_ / "collect.yaml").string(),
                                  "scenarios: [passing, group_crossing]\nseed: 3\npairs: 240\neval_pairs: 60\n"
                                  "eval_every_episodes: 2\nrecord_every_steps: 4\npedestrian_perspectives: 1\n"
                                  "threads: 2\n");
    socnav::write_file_atomically((dir_ / "train.yaml").string(),
                                  "model: {stem_channels: 8, stream_channels: 8, hidden: 32}\n"
                                  "optimizer: {learning_rate: 1.0e-3, rmsprop_alpha: 0.99, decay_every_epochs: 2, "
                                  "decay_factor: 0.5}\nloss: {action_weight: 1.0, social_force_weight: 1.0}\n"
                                  "epochs: 3\nbatch_size: 32\nseed: 1\nthreads: 1\ncheckpoint_every_epochs: 2\n"
                                  "shuffle_buffer: 1000\n");
    collected_ = socnav("collect --config " + (dir_ / "collect.yaml").string() + " --out " + data());
  }
  static std::string data() { return (dir_ / "expert.h5").string(); }
  static fs::path dir_;
  static CommandRun collected_;
};

fs::path Pipeline::dir_;
CommandRun Pipeline::collected_;

TEST_F(Pipeline, CollectReportsProgressAndSplits) {
  ASSERT_EQ(collected_.exit_code, 0) << collected_.output;
  EXPECT_NE(collected_.output.find("240 pairs from"), std::string::npos) << collected_.output;
  EXPECT_NE(collected_.output.find("passing                  train    90  eval    30"), std::string::npos)
      << collected_.output;
  EXPECT_FALSE(fs::exists(data() + ".partial"));
}

TEST_F(Pipeline, DatasetInfoCountsPerScenarioPerspectiveAndSplit) {
  const CommandRun r = socnav("dataset info " + data());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("240 pairs, images 80 x 50"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("group_crossing"), std::string::npos);
  EXPECT_NE(r.output.find("desired_force"), std::string::npos);
  EXPECT_NE(r.output.find("no return"), std::string::npos);
}

TEST_F(Pipeline, DatasetExportWritesImagesAndRejectsBadIndex) {
  const std::string prefix = (dir_ / "pair").string();
  const CommandRun r = socnav("dataset export " + data() + " --index 5 --out " + prefix);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* suffix : {"_depth.png", "_depth_vis.png", "_rgb.png"}) EXPECT_TRUE(fs::exists(prefix + suffix));
  const CommandRun bad = socnav("dataset export " + data() + " --index 240 --out " + prefix);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--index 240 is outside [0, 239]"), std::string::npos) << bad.output;
}

TEST_F(Pipeline, CorruptDataSetIsOneLineError) {
  const std::string bytes = socnav::read_file(data());
  const std::string cut = (dir_ / "cut.h5").string();
  socnav::write_file_atomically(cut, bytes.substr(0, bytes.size() / 3));
  const CommandRun r = socnav("dataset info " + cut);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_NE(r.output.find(cut + ": "), std::string::npos) << r.output;
}

TEST_F(Pipeline, TrainWritesRunFolderRefusesOverwriteAndDescribesModel) {
  const std::string run = (dir_ / "bc").string();
  const CommandRun r =
      socnav("train-bc --config " + (dir_ / "train.yaml").string() + " --data " + data() + " --out " + run);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("epoch   3/3"), std::string::npos) << r.output;
  for (const char* f : {"metrics.csv", "losses.png", "best.pt", "last.pt", "epoch_0002.pt", "config.yaml"}) {
    EXPECT_TRUE(fs::exists(run + "/" + f)) << f;
  }
  const std::string csv = socnav::read_file(run + "/metrics.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4) << "a header and three epochs";
  const CommandRun again =
      socnav("train-bc --config " + (dir_ / "train.yaml").string() + " --data " + data() + " --out " + run);
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.output.find("already holds a run"), std::string::npos) << again.output;
  const CommandRun info = socnav("model info --checkpoint " + run + "/best.pt");
  ASSERT_EQ(info.exit_code, 0) << info.output;
  EXPECT_NE(info.output.find("parameters"), std::string::npos);
  EXPECT_NE(info.output.find("ms per decision"), std::string::npos);
}

TEST(ModelInfo, PaperModelSize) {
  const CommandRun r = socnav("model info --config " + std::string(SOCNAV_CONFIGS_DIR) + "/train/bc_paper.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("parameters          123726"), std::string::npos) << r.output;
}

}  // namespace
