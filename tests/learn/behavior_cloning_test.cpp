// Behavior cloning on a tiny synthetic data set: it learns, the schedule is applied,
// and an interrupted run resumes to exactly the result of an uninterrupted one.

#include "socnav/learn/behavior_cloning.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "socnav/core/error.h"
#include "socnav/core/io.h"
#include "socnav/learn/checkpoint.h"
#include "tiny_dataset.h"

namespace socnav::learn {
namespace {

namespace fs = std::filesystem;

BcConfig tiny_config(int epochs) {
  BcConfig c;
  c.model.stem_channels = 8;
  c.model.stream_channels = 8;
  c.model.hidden = 32;
  c.learning_rate = 1e-3;
  c.epochs = epochs;
  c.batch_size = 16;
  c.threads = 1;
  c.checkpoint_every_epochs = 1;
  c.source = "tiny " + std::to_string(epochs);
  return c;
}

std::string fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("socnav_bc_" + name);
  fs::remove_all(dir);
  return dir.string();
}

bool same_parameters(const std::string& a, const std::string& b) {
  Generator ga = load_generator(a), gb = load_generator(b);
  const auto pa = ga->parameters(), pb = gb->parameters();
  for (std::size_t i = 0; i < pa.size(); ++i) {
    if (!torch::equal(pa[i], pb[i])) return false;
  }
  return true;
}

TEST(BehaviorCloning, LearningRateDecaysByStepsOfTwentyEpochs) {
  const BcConfig c;  // 1e-4, x0.9 every 20 epochs
  EXPECT_DOUBLE_EQ(learning_rate_at(c, 0), 1e-4);
  EXPECT_DOUBLE_EQ(learning_rate_at(c, 19), 1e-4);
  EXPECT_NEAR(learning_rate_at(c, 20), 1e-4 * 0.9, 1e-18);
  EXPECT_NEAR(learning_rate_at(c, 39), 1e-4 * 0.9, 1e-18);
  EXPECT_NEAR(learning_rate_at(c, 40), 1e-4 * 0.81, 1e-18);
  EXPECT_NEAR(learning_rate_at(c, 199), 1e-4 * std::pow(0.9, 9), 1e-18);
}

// With the rate decayed to zero after the first epoch, later epochs must not move the
// weights: the schedule reaches the optimizer.
TEST(BehaviorCloning, ScheduleReachesTheOptimizer) {
  const std::string data = testing::write_tiny_dataset("schedule", 8, 8);
  BcConfig c = tiny_config(3);
  c.decay_every_epochs = 1;
  c.decay_factor = 0.0;
  const std::string dir = fresh_dir("schedule");
  const BcSummary s = train_bc(c, data, dir);
  EXPECT_EQ(s.history[1].learning_rate, 0.0);
  EXPECT_TRUE(same_parameters(dir + "/epoch_0001.pt", dir + "/epoch_0003.pt"));
  EXPECT_NE(s.history[0].train_total.mean, s.history[2].train_total.mean);  // the first epoch did learn
}

TEST(BehaviorCloning, BothTasksLossesFallTenfoldAndHeldOutFalls) {
  const std::string data = testing::write_tiny_dataset("learn");
  const std::string dir = fresh_dir("learn");
  const BcSummary s = train_bc(tiny_config(30), data, dir);
  ASSERT_TRUE(s.complete);
  EXPECT_EQ(s.train_pairs, 15 * 12);
  EXPECT_EQ(s.eval_pairs, 5 * 12);
  const EpochMetrics &first = s.history.front(), &last = s.history.back();
  EXPECT_LT(last.train_action.mean, first.train_action.mean / 10) << first.train_action.mean;
  EXPECT_LT(last.train_social_force.mean, first.train_social_force.mean / 10) << first.train_social_force.mean;
  EXPECT_LT(last.eval_total.mean, first.eval_total.mean / 2);
  EXPECT_GT(last.train_action.std, 0.0);
  // the run folder has what a user looks for
  for (const char* f : {"metrics.csv", "last.pt", "best.pt", "config.yaml", "epoch_0030.pt"}) {
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  }
  EXPECT_THROW(train_bc(tiny_config(30), data, dir), Error) << "a second run must not overwrite the first";
}

TEST(BehaviorCloning, ResumeEqualsUninterruptedRun) {
  const std::string data = testing::write_tiny_dataset("resume", 8, 10);
  const std::string whole = fresh_dir("whole"), split = fresh_dir("split");
  const BcSummary a = train_bc(tiny_config(4), data, whole);
  BcOptions stop_early;
  stop_early.should_stop = [] { return true; };
  const BcSummary b1 = train_bc(tiny_config(4), data, split, stop_early);
  EXPECT_FALSE(b1.complete);
  EXPECT_EQ(b1.history.size(), 1u);
  BcOptions resume;
  resume.resume = true;
  const BcSummary b2 = train_bc(tiny_config(4), data, split, resume);
  ASSERT_TRUE(b2.complete);
  ASSERT_EQ(b2.history.size(), 4u);
  EXPECT_TRUE(same_parameters(whole + "/last.pt", split + "/last.pt"));
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(a.history[i].train_total.mean, b2.history[i].train_total.mean) << i;
    EXPECT_EQ(a.history[i].eval_total.mean, b2.history[i].eval_total.mean) << i;
  }
  EXPECT_EQ(a.best_epoch, b2.best_epoch);
}

TEST(BehaviorCloning, ResumeRefusesOtherConfigOrData) {
  const std::string data = testing::write_tiny_dataset("refuse", 8, 8);
  const std::string dir = fresh_dir("refuse");
  train_bc(tiny_config(1), data, dir);
  BcOptions resume;
  resume.resume = true;
  BcConfig other = tiny_config(1);
  other.source = "changed";
  EXPECT_THROW(train_bc(other, data, dir, resume), Error);
  const std::string other_data = testing::write_tiny_dataset("refuse2", 8, 9);
  EXPECT_THROW(train_bc(tiny_config(1), other_data, dir, resume), Error);
}

TEST(BehaviorCloning, ConfigFilesLoadAndBadValuesAreNamed) {
  const BcConfig paper = load_bc_config(std::string(SOCNAV_CONFIGS_DIR) + "/train/bc_paper.yaml");
  EXPECT_EQ(paper.epochs, 200);
  EXPECT_DOUBLE_EQ(paper.learning_rate, 1e-4);
  EXPECT_EQ(paper.decay_every_epochs, 20);
  EXPECT_DOUBLE_EQ(paper.decay_factor, 0.9);
  EXPECT_NO_THROW(load_bc_config(std::string(SOCNAV_CONFIGS_DIR) + "/train/bc_quick.yaml"));
  std::string text = read_file(std::string(SOCNAV_CONFIGS_DIR) + "/train/bc_paper.yaml");
  text.replace(text.find("learning_rate: 1.0e-4"), 21, "learning_rate: 5");
  const std::string bad = (fs::temp_directory_path() / "socnav_bc_bad.yaml").string();
  write_file_atomically(bad, text);
  try {
    load_bc_config(bad);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), bad + ": optimizer.learning_rate = 5 is outside the allowed range [1e-09, 1]");
  }
}

}  // namespace
}  // namespace socnav::learn
